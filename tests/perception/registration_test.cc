// perception/registration.h on hand-made logs (tests/perception/vision_test_log.h): footprint
// geometry, the hard-class extension, inside / outside, labels of overlapping footprints,
// projection through trial.yaml's calibration alone, border patches dropped, and the bad-log
// corpus tests/data/bad_logs/registration/ (NAME.expected: the exact error, {LOG} standing for
// the log's folder).
#include "perception/registration.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <set>

#include "perception/vision_experiment.h"
#include "tests/perception/vision_test_log.h"
#include "triallog/trial_log.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;
using triallog::TerrainClass;
const fs::path kBadDir = fs::path(LAGR_TEST_DATA) / "bad_logs" / "registration";

fs::path TempDir(const std::string& what) {
  std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(name.begin(), name.end(), '/', '_');  // parameterised: "ExactError/0"
  return fs::temp_directory_path() /
         ("lagr_registration_" + std::to_string(::getpid()) + "_" + what + "_" + name);
}

class RegistrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir("log");
    testlog::Options o;
    o.x0 = 10, o.y0 = 5, o.yaw0 = std::numbers::pi / 2;  // facing +y of L
    testlog::Write(dir_, o);
    log_ = triallog::ReadTrialLog(dir_.string());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  // Registers stop 0 against the log's path and `labelled` spans.
  StopRegistration Register(const std::vector<LabelledSpan>& labelled,
                            RegistrationOptions opt = {}) {
    const auto path = MakeFootprints(log_, PathSpans(log_, 0.2, 0.5), 0);
    return RegisterStop(log_, LogCalibration(log_), 0, path,
                        {MakeFootprints(log_, labelled, opt.hard_extension_m)}, opt);
  }
  fs::path dir_;
  triallog::TrialLog log_;
};

// The registered point of grid point (x, y) of V, or null.
const RegisteredPoint* At(const StopRegistration& r, double x, double y) {
  for (const auto& p : r.points)
    if (std::abs(p.p_v[0] - x) < 1e-4 && std::abs(p.p_v[1] - y) < 1e-4) return &p;
  return nullptr;
}

TEST_F(RegistrationTest, FootprintIsTheWheelTrackWideRectangleBetweenTwoPoses) {
  const auto f = MakeFootprints(log_, std::vector<LabelledSpan>{{1, 3, TerrainClass::kGrass}}, 0.3);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NEAR(f[0].p0[0], 10, 1e-9);
  EXPECT_NEAR(f[0].p0[1], 5, 1e-9);
  EXPECT_NEAR(f[0].d[0], 0, 1e-9);
  EXPECT_NEAR(f[0].d[1], 1, 1e-9);
  EXPECT_NEAR(f[0].length_m, 2, 1e-9);
  EXPECT_NEAR(f[0].half_width_m, 0.33, 1e-9);
  EXPECT_FALSE(f[0].extended);
  EXPECT_TRUE(f[0].Contains(10.32, 6));
  EXPECT_FALSE(f[0].Contains(10.34, 6));
  EXPECT_FALSE(f[0].Contains(9.66, 6));
  EXPECT_TRUE(f[0].Contains(10, 6.99));
  EXPECT_FALSE(f[0].Contains(10, 7.01));
  EXPECT_FALSE(f[0].Contains(10, 4.99));
  const auto c = f[0].Corners();  // rear right, front right, front left, rear left
  EXPECT_NEAR(c[0][0], 10.33, 1e-9);
  EXPECT_NEAR(c[0][1], 5, 1e-9);
  EXPECT_NEAR(c[2][0], 9.67, 1e-9);
  EXPECT_NEAR(c[2][1], 7, 1e-9);
  EXPECT_NEAR(f[0].Centre()[1], 6, 1e-9);
}

TEST_F(RegistrationTest, HardClassesExtendForwardBrambleDoesNot) {
  const std::vector<LabelledSpan> spans = {{3, 5, TerrainClass::kTreeBig},
                                           {3, 5, TerrainClass::kBush},
                                           {3, 5, TerrainClass::kBramble},
                                           {3, 5, TerrainClass::kGrass},
                                           {3, 5, std::nullopt}};
  const auto f = MakeFootprints(log_, spans, 0.3);
  const std::vector<double> want = {2.3, 2.3, 2, 2, 2};
  for (size_t i = 0; i < f.size(); ++i) {
    EXPECT_NEAR(f[i].length_m, want[i], 1e-9) << i;
    EXPECT_EQ(f[i].extended, want[i] > 2.1) << i;
    EXPECT_EQ(f[i].Contains(10, 9.25), want[i] > 2.1) << i;
  }
  EXPECT_THROW(MakeFootprints(log_, std::vector<LabelledSpan>{{3, 2, std::nullopt}}, 0.3),
               std::invalid_argument);
}

TEST_F(RegistrationTest, InsideOutsideAndLabelsOfTheGrid) {
  const StopRegistration r = Register(HumanSpans(log_, 0.2, 0.5));
  EXPECT_EQ(r.cloud_points, 61 * 51 + 2);
  EXPECT_EQ(r.in_window, 61 * 51 + 1);    // the point at t = 2.5 s is outside the window
  EXPECT_EQ(r.in_front, r.in_range - 1);  // the point behind
  ASSERT_GT(r.points.size(), 500u);
  int checked = 0;
  for (const auto& p : r.points) {
    const double x = p.p_v[0], y = p.p_v[1];
    // (x, y) of V at the stop pose (10, 5, 90 deg) in L.
    EXPECT_NEAR(p.p_l[0], 10 - y, 1e-4);
    EXPECT_NEAR(p.p_l[1], 5 + x, 1e-4);
    auto away = [&](double b) { return std::abs(x - b) > 0.05; };
    if (!(away(0) && away(0.2) && away(2) && away(3.8) && away(4))) continue;
    const bool in_band = std::abs(y) < 0.33;
    EXPECT_EQ(p.inside, in_band && x < 4) << x << " " << y;
    ASSERT_EQ(p.labels.size(), 1u);
    const int want = in_band && x > 0.2 && x < 3.8 ? static_cast<int>(testlog::ClassAt(x, y)) : -1;
    EXPECT_EQ(p.labels[0], want) << x << " " << y;
    ++checked;
  }
  EXPECT_GT(checked, 400);
  ASSERT_NE(At(r, 3.9, 0), nullptr);  // inside the path, beyond the labelled windows
  EXPECT_TRUE(At(r, 3.9, 0)->inside);
  EXPECT_EQ(At(r, 3.9, 0)->labels[0], -1);
}

TEST_F(RegistrationTest, HardExtensionLabelsPointsJustBeyondTheWindow) {
  const auto bush = Register({{3, 5, TerrainClass::kBush}});
  ASSERT_NE(At(bush, 4.2, 0), nullptr);
  EXPECT_TRUE(At(bush, 4.2, 0)->inside);
  EXPECT_EQ(At(bush, 4.2, 0)->labels[0], static_cast<int>(TerrainClass::kBush));
  EXPECT_FALSE(At(bush, 4.4, 0)->inside);
  const auto bramble = Register({{3, 5, TerrainClass::kBramble}});
  EXPECT_FALSE(At(bramble, 4.2, 0)->inside);
  EXPECT_EQ(At(bramble, 3.5, 0)->labels[0], static_cast<int>(TerrainClass::kBramble));
}

TEST_F(RegistrationTest, OverlapsGoToTheMajorityThenTheNearestCentre) {
  const auto r = Register({{1, 3, TerrainClass::kGrass}, {2, 4, TerrainClass::kBramble}});
  EXPECT_EQ(At(r, 1.4, 0)->labels[0], static_cast<int>(TerrainClass::kGrass));
  EXPECT_EQ(At(r, 1.6, 0)->labels[0], static_cast<int>(TerrainClass::kBramble));
  const auto m = Register({{1, 3, TerrainClass::kGrass},
                           {1.5, 3.5, TerrainClass::kGrass},
                           {2, 4, TerrainClass::kBramble}});
  EXPECT_EQ(m.points.size(), r.points.size());
  EXPECT_EQ(At(m, 1.6, 0)->labels[0], static_cast<int>(TerrainClass::kGrass));    // 2 : 1
  EXPECT_EQ(At(m, 2.4, 0)->labels[0], static_cast<int>(TerrainClass::kBramble));  // 1 : 1
}

TEST_F(RegistrationTest, OnlyFootprintsAfterTheStopCount) {
  const auto r = Register({{0.9, 3, TerrainClass::kGrass}});  // starts before the stop ends
  for (const auto& p : r.points) EXPECT_EQ(p.labels[0], -1);
}

TEST_F(RegistrationTest, ProjectsThroughTrialYamlsCalibrationAndDropsBorderPatches) {
  const StopRegistration r = Register({});
  const auto cam = testlog::LeftCamera();
  for (const auto& p : r.points) {
    std::vector<cv::Point3d> v = {{p.p_v[0], p.p_v[1], p.p_v[2]}};
    const auto px = triallog::ProjectPoints(cam, v);
    EXPECT_EQ(p.u, std::lround(px[0].x));
    EXPECT_EQ(p.v, std::lround(px[0].y));
    EXPECT_GE(p.u - 14, 0);
    EXPECT_GE(p.v - 14, 0);
    EXPECT_LE(p.u + 14, 200);
    EXPECT_LE(p.v + 14, 200);
  }
  EXPECT_NE(At(r, 1.2, 0), nullptr);  // v = 183: the patch (169..196) fits
  EXPECT_EQ(At(r, 1.1, 0), nullptr);  // v = 191 inside the image, its patch is not
  // The same log with cx moved 7 px in trial.yaml: every pixel moves with it.
  const fs::path shifted = TempDir("shifted");
  testlog::Options o;
  o.x0 = 10, o.y0 = 5, o.yaw0 = std::numbers::pi / 2, o.cx_shift_px = 7;
  testlog::Write(shifted, o);
  const auto log2 = triallog::ReadTrialLog(shifted.string());
  const auto r2 = RegisterStop(log2, LogCalibration(log2), 0, {}, {}, {});
  fs::remove_all(shifted);
  std::map<int, const RegisteredPoint*> by_index;
  for (const auto& p : r.points) by_index[p.index] = &p;
  int same = 0;
  for (const auto& p : r2.points)
    if (by_index.count(p.index)) {
      EXPECT_EQ(p.u, by_index[p.index]->u + 7);
      EXPECT_EQ(p.v, by_index[p.index]->v);
      ++same;
    }
  EXPECT_GT(same, 400);
}

TEST_F(RegistrationTest, RangeLimits) {
  RegistrationOptions opt;
  opt.max_range_m = 5;
  const auto r = Register({}, opt);
  const auto all = Register({});
  EXPECT_LT(r.in_range, all.in_range);
  for (const auto& p : r.points) EXPECT_LE(std::hypot(p.p_v[0], p.p_v[1], p.p_v[2] - 1), 5 + 1e-4);
}

TEST_F(RegistrationTest, SameAtOneAndTwoThreads) {
  const auto path = MakeFootprints(log_, PathSpans(log_, 0.2, 0.5), 0);
  const std::vector<std::vector<Footprint>> labs = {
      MakeFootprints(log_, HumanSpans(log_, 0.2, 0.5), 0.3)};
  const auto a = RegisterLog(log_, path, labs, {}, 1);
  const auto b = RegisterLog(log_, path, labs, {}, 2);
  ASSERT_EQ(a.size(), b.size());
  for (size_t s = 0; s < a.size(); ++s) {
    ASSERT_EQ(a[s].points.size(), b[s].points.size());
    for (size_t i = 0; i < a[s].points.size(); ++i) {
      EXPECT_EQ(a[s].points[i].index, b[s].points[i].index);
      EXPECT_EQ(a[s].points[i].labels, b[s].points[i].labels);
    }
  }
}

// The bad-log corpus: each edit of the good log and the exact error of LoadVisionLocale.
using Edit = std::function<void(const fs::path& dir, const std::vector<LabelledSpan>** pred)>;
const std::vector<LabelledSpan> kNoPrediction;

std::map<std::string, Edit> Edits() {
  auto rewrite = [](const fs::path& dir, testlog::Options o) { testlog::Write(dir, o); };
  return {
      {"no_calibration", [=](const fs::path& d, auto**) { rewrite(d, {.calibration = false}); }},
      {"no_lidar", [=](const fs::path& d, auto**) { rewrite(d, {.lidar = false}); }},
      {"stop_without_images", [=](const fs::path& d, auto**) { rewrite(d, {.cameras = false}); }},
      {"no_cameras_no_lidar",
       [=](const fs::path& d, auto**) { rewrite(d, {.cameras = false, .lidar = false}); }},
      {"empty_footprint_set",
       [](const fs::path&, const std::vector<LabelledSpan>** pred) { *pred = &kNoPrediction; }},
  };
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Replace(std::string s, const std::string& a, const std::string& b) {
  for (size_t at = s.find(a); at != std::string::npos; at = s.find(a, at + b.size()))
    s.replace(at, a.size(), b);
  return s;
}

class BadRegistrationLogTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BadRegistrationLogTest, ExactError) {
  const fs::path dir = TempDir(GetParam());
  testlog::Write(dir);
  const std::vector<LabelledSpan>* pred = nullptr;
  Edits().at(GetParam())(dir, &pred);
  std::string got = "(no error)";
  try {
    LoadVisionLocale("bad", "test", dir.string(), VisionSpec{}, 0.2, 0.5, pred, 1);
  } catch (const std::exception& e) {
    got = e.what();
  }
  fs::remove_all(dir);
  std::string want = ReadText(kBadDir / (GetParam() + ".expected"));
  while (!want.empty() && want.back() == '\n') want.pop_back();
  EXPECT_EQ(got, Replace(want, "{LOG}", dir.string()));
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadRegistrationLogTest, ::testing::ValuesIn([] {
                           std::vector<std::string> names;
                           for (const auto& [name, edit] : Edits()) names.push_back(name);
                           return names;
                         }()));

TEST(BadRegistrationLogCorpusTest, EveryExpectedFileHasAnEdit) {
  std::set<std::string> files, edits;
  for (const auto& e : fs::directory_iterator(kBadDir))
    if (e.path().extension() == ".expected") files.insert(e.path().stem().string());
  for (const auto& [name, edit] : Edits()) edits.insert(name);
  EXPECT_EQ(files, edits);
}

}  // namespace
}  // namespace lagr::perception
