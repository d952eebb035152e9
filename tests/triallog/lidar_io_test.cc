// The lidar files of a TrialLog (triallog/lidar_ply.h, triallog/lidar_io.h) on hand-made clouds:
// what the reader refuses, and a truth file that does not match its cloud.
#include "triallog/lidar_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "triallog/lidar_ply.h"

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("lagr_lidar_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The reader refuses what the format does not allow, naming the file and the header line.
TEST(LidarIoTest, ReaderRejectsMalformedFiles) {
  LidarCloud c;
  c.stop = 1;
  LidarPoint p;
  p.x = 1, p.y = 2, p.z = 3, p.t = 4, p.range = 5, p.intensity = 0.5f;
  c.points = {p, p};
  TempDir dir;
  const fs::path good = dir.path / "good.ply";
  WriteLidarPly(good.string(), c);
  const std::string bytes = ReadBytes(good);
  EXPECT_EQ(ReadLidarPly(good.string()).size(), 2u);
  const size_t body = bytes.find("end_header\n") + 11;
  auto expect_error = [&](const std::string& content, const std::string& what) {
    const fs::path f = dir.path / "bad.ply";
    std::ofstream(f, std::ios::binary) << content;
    try {
      ReadLidarPly(f.string());
      ADD_FAILURE() << "accepted: " << what;
    } catch (const TrialLogError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(f.string(), 0), 0u) << e.what();
    }
  };
  expect_error(bytes.substr(0, bytes.size() - 3), "truncated");
  expect_error(bytes + "x", "expected " + std::to_string(bytes.size() - body));
  auto replace = [&](std::string s, const std::string& from, const std::string& to) {
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expect_error(replace(bytes, "binary_little_endian", "ascii"),
               ":2: error: expected 'format binary_little_endian 1.0'");
  expect_error(replace(bytes, "property float beam\n", "property float bearing\n"),
               "unknown property 'bearing'");
  expect_error(replace(bytes, "property float roll\n", "property double roll\n"),
               "property 'roll' must be float");
  expect_error(replace(bytes, "property float intensity\n", ""), "missing property 'intensity'");
  expect_error(replace(bytes, "end_header\n", "element face 0\nend_header\n"), "a second element");
  std::string nan = bytes;
  const float bad = NAN;
  std::memcpy(nan.data() + body + 4, &bad, 4);  // y of vertex 0
  expect_error(nan, "vertex 0: y is not finite");
  std::string ret3 = bytes;
  ret3[body + 12 + 8 + 8] = 3;  // x y z t range intensity, then return
  expect_error(ret3, "return must be 1 or 2");
  try {
    ReadLidarPly((dir.path / "missing.ply").string());
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const TrialLogError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
  // The writer leaves nothing behind when it cannot write (the folder is a file here).
  std::ofstream(dir.path / "a_file") << "x";
  EXPECT_THROW(WriteLidarPly((dir.path / "a_file" / "x.ply").string(), c), std::runtime_error);
  EXPECT_TRUE(fs::is_regular_file(dir.path / "a_file"));
  EXPECT_EQ(StopCloudFileName(7), "stop_007.ply");
  EXPECT_EQ(StopCloudFileName(1234), "stop_1234.ply");
}

// A cloud and its truth written by the writer read back field by field; a truth file with
// another number of points than its cloud is refused, naming both counts.
TEST(LidarIoTest, TruthMustHaveOnePointPerCloudPoint) {
  LidarCloud c;
  c.stop = 4;
  for (int i = 0; i < 3; ++i) {
    LidarPoint p;
    p.x = 1.5f + i, p.y = -2, p.z = 0.25f, p.t = 10 + 0.001 * i, p.range = 3, p.intensity = 0.7f;
    p.ret = static_cast<uint8_t>(1 + i % 2), p.returns = 2, p.roll = 0.1f, p.pitch = -0.2f;
    p.beam = 0.3f, p.scan = 77, p.beam_index = static_cast<uint16_t>(i);
    p.cls = static_cast<uint8_t>(i + 2), p.part = 1, p.object = 9u + i, p.true_range = 2.9f;
    p.true_w = {4.f, 5.f, 6.f + i};
    c.points.push_back(p);
  }
  TempDir dir;
  WriteStopCloud(dir.path.string(), c);
  const LidarCloud r = ReadStopCloud(dir.path.string(), 4, /*with_truth=*/true);
  ASSERT_EQ(r.points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const LidarPoint &a = c.points[i], &b = r.points[i];
    EXPECT_EQ(b.x, a.x);
    EXPECT_EQ(b.t, a.t);
    EXPECT_EQ(b.ret, a.ret);
    EXPECT_EQ(b.beam_index, a.beam_index);
    EXPECT_EQ(b.cls, a.cls);
    EXPECT_EQ(b.object, a.object);
    EXPECT_EQ(b.true_w, a.true_w);
  }
  // The same stop with one point fewer in the cloud than in its truth.
  LidarCloud fewer = c;
  fewer.points.pop_back();
  WriteLidarPly(LidarPlyPath(dir.path.string(), 4), fewer);
  try {
    ReadStopCloud(dir.path.string(), 4, true);
    ADD_FAILURE() << "a truth file of 3 points was accepted for a cloud of 2";
  } catch (const TrialLogError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(LidarTruthPlyPath(dir.path.string(), 4) + ": error: ", 0), 0u) << what;
    EXPECT_NE(what.find("truth of 3 points, but its cloud has 2"), std::string::npos) << what;
  }
  // Without the truth the cloud alone still reads.
  EXPECT_EQ(ReadStopCloud(dir.path.string(), 4, false).points.size(), 2u);
}

}  // namespace
}  // namespace lagr::triallog
