// Tests of atomic files, ParallelFor, number formatting and geometry (core/).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/geometry.h"
#include "core/parallel.h"

namespace lagr::core {
namespace {
namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lagr_core_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::string> Entries() const {
    std::vector<std::string> r;
    for (const auto& e : fs::directory_iterator(dir_)) r.push_back(e.path().filename().string());
    std::sort(r.begin(), r.end());
    return r;
  }
  static std::string Read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesAndReplacesLeavingNoTemporary) {
  const fs::path p = dir_ / "sub" / "a.txt";
  WriteFileAtomic(p, "first");
  ASSERT_TRUE(fs::exists(p));
  EXPECT_EQ(Read(p), "first");
  WriteFileAtomic(p, std::string("sec\0nd", 6));
  EXPECT_EQ(Read(p), std::string("sec\0nd", 6));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ / "sub"), fs::directory_iterator{}), 1);
}

TEST_F(AtomicFileTest, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path p = dir_ / "a.txt";
  WriteFileAtomic(p, "old");
  // A file-size limit makes the write itself fail part-way (SIGXFSZ ignored: write returns EFBIG).
  struct rlimit old_lim {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_lim), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit lim = old_lim;
  lim.rlim_cur = 1000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &lim), 0);
  std::string what;
  try {
    WriteFileAtomic(p, std::string(1 << 20, 'x'));
  } catch (const IoError& e) {
    what = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_lim);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_NE(what.find(p.string() + ": error: write failed"), std::string::npos) << what;
  EXPECT_EQ(Read(p), "old");
  EXPECT_EQ(Entries(), std::vector<std::string>{"a.txt"});
}

TEST_F(AtomicFileTest, UnwritableFolderNamesThePath) {
  const fs::path blocker = dir_ / "file";
  WriteFileAtomic(blocker, "x");
  try {
    WriteFileAtomic(blocker / "inside.txt", "y");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((blocker / "inside.txt").string() + ": error: ", 0), 0u)
        << e.what();
  }
}

TEST_F(AtomicFileTest, AtomicDirCommitsRefusesAndCleansUp) {
  const fs::path d = dir_ / "log";
  {
    AtomicDir a(d, false);
    WriteFileAtomic(a.path() / "x", "1");
    EXPECT_FALSE(fs::exists(d));
    a.Commit();
  }
  EXPECT_EQ(Read(d / "x"), "1");
  EXPECT_THROW(AtomicDir(d, false), IoError);
  {
    AtomicDir a(d, true);
    WriteFileAtomic(a.path() / "y", "2");
    // Not committed: the old folder stays exactly as it was and the temporary one goes.
  }
  EXPECT_TRUE(fs::exists(d / "x"));
  EXPECT_FALSE(fs::exists(d / "y"));
  EXPECT_EQ(Entries(), std::vector<std::string>{"log"});
  {
    AtomicDir a(d, true);
    WriteFileAtomic(a.path() / "y", "2");
    a.Commit();
  }
  EXPECT_FALSE(fs::exists(d / "x"));
  EXPECT_EQ(Read(d / "y"), "2");
  EXPECT_EQ(Entries(), std::vector<std::string>{"log"});
}

TEST(ParallelFor, EveryTaskOnceAtAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(1000, 0);
    std::atomic<int> max_worker{0};
    ParallelFor(1000, threads, [&](int64_t i, int w) {
      ++hits[i];
      int m = max_worker.load();
      while (w > m && !max_worker.compare_exchange_weak(m, w)) {
      }
    });
    for (int h : hits) ASSERT_EQ(h, 1);
    EXPECT_LT(max_worker.load(), threads);
  }
  ParallelFor(0, 4, [](int64_t, int) { FAIL(); });
}

TEST(ParallelFor, RethrowsTheLowestFailingTask) {
  for (int threads : {1, 2, 4}) {
    try {
      ParallelFor(200, threads, [](int64_t i, int) {
        if (i == 37 || i == 150) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 37");
    }
  }
}

TEST(Format, KnownValues) {
  EXPECT_EQ(FormatNumber(1e6), "1000000");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(Fixed(2.0 / 3, 3), "0.667");
  EXPECT_EQ(General(-0.0, 10), "0");
  EXPECT_EQ(General(0.125, 10), "0.125");
  EXPECT_EQ(Full(0.1), "0.10000000000000001");
  EXPECT_EQ(Rounded(0.125, 2), "0.13");  // half away from zero, as printed
  EXPECT_EQ(Rounded(-0.125, 2), "-0.13");
  EXPECT_DOUBLE_EQ(RoundTo(0.8749, 2), 0.87);
  EXPECT_DOUBLE_EQ(RoundTo(0.8749999999, 2), 0.88);  // within the nudge: a printed 0.875
}

TEST(Geometry, RotationsAreOrthonormalAndCompose) {
  const Mat3 R = Rpy(0.3, -0.2, 1.1);
  const Mat3 I = Mul(R, Transpose(R));
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(I[i], (i % 4 == 0) ? 1.0 : 0.0, 1e-15);
  // Rz(90 deg) turns x into y.
  const Vec3 y = Apply(Rz(kPi / 2), {1, 0, 0});
  EXPECT_NEAR(y[0], 0, 1e-15);
  EXPECT_NEAR(y[1], 1, 1e-15);
  const Transform X_AB = Transform::Of({1, 2, 3, 0.1, 0.2, 0.3});
  const Vec3 p = X_AB.Inverse() * (X_AB * Vec3{0.5, -0.25, 2});
  EXPECT_NEAR(p[0], 0.5, 1e-14);
  EXPECT_NEAR(p[1], -0.25, 1e-14);
  EXPECT_NEAR(p[2], 2, 1e-14);
  EXPECT_NEAR(WrapPi(3 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(WrapPi(-0.5), -0.5, 1e-15);
}

TEST(Geometry, RayBoxEntry) {
  const Box b{{1, -1, -1}, {2, 1, 1}};
  EXPECT_DOUBLE_EQ(RayBoxEntry(b, {0, 0, 0}, {1, 0, 0}), 1.0);
  EXPECT_TRUE(std::isinf(RayBoxEntry(b, {0, 0, 0}, {-1, 0, 0})));
  EXPECT_TRUE(std::isinf(RayBoxEntry(b, {0, 2, 0}, {1, 0, 0})));  // parallel, outside the slab
  EXPECT_DOUBLE_EQ(RayBoxEntry(b, {1.5, 0, 0}, {0, 0, 1}), 0.0);  // starts inside
  EXPECT_TRUE(b.Contains({1.5, 0, 0}));
  EXPECT_FALSE(b.Contains({0.5, 0, 0}));
}

}  // namespace
}  // namespace lagr::core
