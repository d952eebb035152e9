// perception/vision_experiment.h on hand-made logs whose truth/ was deleted (the experiments
// read the TrialLog only): the floor, the ceiling and the self-supervision learn the two
// colours of the hand-made world, identically at 1 and 2 threads; the comparison tables.
#include "perception/vision_experiment.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "perception/terrain_map.h"
#include "tests/perception/vision_test_log.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;
using triallog::TerrainClass;

class VisionExperimentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("lagr_vision_experiment_" + std::to_string(::getpid()));
    testlog::Write(root_ / "train");
    testlog::Options o;
    o.x0 = 3, o.y0 = -2, o.yaw0 = 0.4;
    testlog::Write(root_ / "test", o);
    fs::remove_all(root_ / "train" / "truth");
    fs::remove_all(root_ / "test" / "truth");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root_, ec);
  }
  static ExperimentSuite Suite() {
    ExperimentSuite s;
    s.name = "handmade";
    s.seed = 7;
    s.vision.max_train_per_class = 200;
    s.vision.classifier.folds = 2;
    return s;
  }
  // The proprio experiment's path predictions of the test log: its human labels, as a perfect
  // proprio classifier would give.
  static ProprioResult Predictions(const triallog::TrialLog& log, bool stray = false) {
    ProprioResult r;
    for (const auto& w : MakeWindows(log, 0.2, 0.5).prediction) {
      ProprioResult::Prediction p;
      p.move_index = w.move_index;
      p.constant_velocity = w.constant_velocity;
      p.t0_s = w.t0_s, p.t1_s = w.t1_s;
      p.raw = p.filtered = w.t0_s < 3 ? TerrainClass::kGrass : TerrainClass::kBramble;
      if (stray && w.t0_s > 1.95 && w.t0_s < 2.15) p.filtered = TerrainClass::kPavement;
      r.path_predictions.push_back(p);
    }
    return r;
  }
  struct Loaded {
    VisionLocale train, test;
    VisionInputs Inputs() const { return {{&train}, &test}; }
  };
  static Loaded Load(int threads, bool stray = false) {
    const ExperimentSuite s = Suite();
    Loaded l;
    l.train = LoadVisionLocale("train", "train", (root_ / "train").string(), s.vision, 0.2, 0.5,
                               nullptr, threads);
    const auto log = triallog::ReadTrialLog((root_ / "test").string());
    const auto pred = PredictedSpans(log, Predictions(log, stray));
    l.test = LoadVisionLocale("test", "test", (root_ / "test").string(), s.vision, 0.2, 0.5, &pred,
                              threads);
    return l;
  }
  static fs::path root_;
};
fs::path VisionExperimentTest::root_;

TEST_F(VisionExperimentTest, TheThreeExperimentsLearnTheTwoColours) {
  const Loaded l = Load(2);
  for (const std::string which : {"floor", "ceiling", "selfsup"}) {
    const VisionRun r = RunVisionExperiment(which, l.Inputs(), Suite(), 2);
    EXPECT_EQ(r.classes, (std::vector<TerrainClass>{TerrainClass::kGrass, TerrainClass::kBramble}))
        << which;
    EXPECT_GT(r.result.test_points, 300) << which;
    for (auto k : {TerrainClass::kGrass, TerrainClass::kBramble}) {
      const ClassMetrics* m = r.result.metrics.Find(k);
      ASSERT_NE(m, nullptr) << which;
      EXPECT_GT(m->recall, 0.95) << which << " " << triallog::ClassName(k);
    }
    // Tested outside the path only.
    for (const auto& p : r.test) EXPECT_FALSE(l.test.stops[p.stop].points[p.point].inside);
    EXPECT_EQ(r.train_available[static_cast<int>(TerrainClass::kGrass)] > 0, true) << which;
  }
}

TEST_F(VisionExperimentTest, IdenticalAtOneAndTwoThreads) {
  const Loaded a = Load(1), b = Load(2);
  for (const std::string which : {"floor", "ceiling", "selfsup"}) {
    const VisionRun ra = RunVisionExperiment(which, a.Inputs(), Suite(), 1);
    const VisionRun rb = RunVisionExperiment(which, b.Inputs(), Suite(), 2);
    EXPECT_EQ(ra.predictions, rb.predictions) << which;
    EXPECT_EQ(ra.result.train_counts, rb.result.train_counts) << which;
    const auto ta = MakeComparisonTable("recall", {}, ra, ra, ra, ra.classes);
    const auto tb = MakeComparisonTable("recall", {}, rb, rb, rb, rb.classes);
    EXPECT_EQ(ta.Csv(), tb.Csv()) << which;
  }
}

TEST_F(VisionExperimentTest, ComparisonTableHasTheThesisColumns) {
  const Loaded l = Load(2);
  const VisionRun c = RunVisionExperiment("ceiling", l.Inputs(), Suite(), 2);
  const auto t = MakeComparisonTable("precision-without-treeBig", {}, c, c, c, c.classes);
  EXPECT_EQ(t.columns,
            (std::vector<std::string>{"proprio", "vision floor", "self-sup", "vision ceiling"}));
  ASSERT_EQ(t.values.size(), 2u);
  EXPECT_FALSE(t.values[0][0].has_value());  // no proprio confusion: NA
  ASSERT_TRUE(t.average[3].has_value());
  EXPECT_GT(*t.average[3], 0.9);
  EXPECT_NE(t.Markdown().find("| average |"), std::string::npos);
  EXPECT_THROW(MakeComparisonTable("f1", {}, c, c, c, c.classes), std::invalid_argument);
}

TEST_F(VisionExperimentTest, AScarceClassIsLeftOutWithAWarning) {
  const Loaded l = Load(2, true);
  const VisionRun r = RunVisionExperiment("selfsup", l.Inputs(), Suite(), 2);
  const int pavement = static_cast<int>(TerrainClass::kPavement);
  EXPECT_GT(r.train_available[pavement], 0);
  EXPECT_LT(r.train_available[pavement], 20);
  EXPECT_EQ(r.result.train_counts[pavement], 0);
  EXPECT_EQ(r.classes, (std::vector<TerrainClass>{TerrainClass::kGrass, TerrainClass::kBramble}));
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("class pavement left out"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(RunVisionExperiment("ceiling", l.Inputs(), Suite(), 2).warnings.empty());
}

TEST_F(VisionExperimentTest, TerrainMapVotesPredictionsIntoTheTrialFrame) {
  const Loaded l = Load(2);
  const VisionRun r = RunVisionExperiment("ceiling", l.Inputs(), Suite(), 2);
  const auto fx = MakeSuitePatchFeatures(Suite().vision);
  const TerrainMap m = BuildTerrainMap(l.test, *r.model, *fx, 0.2, 2);
  EXPECT_EQ(m.votes.size(), static_cast<size_t>(m.width) * m.height);
  // V at the test stop (3, -2, 0.4 rad) to L.
  auto winner = [&](double x, double y) {
    const double c = std::cos(0.4), s = std::sin(0.4);
    int col = 0, row = 0;
    EXPECT_TRUE(m.CellOf(3 + c * x - s * y, -2 + s * x + c * y, &col, &row));
    return m.Winner(col, row);
  };
  EXPECT_EQ(winner(3.05, 1.55), static_cast<int>(TerrainClass::kGrass));
  EXPECT_EQ(winner(3.05, -1.55), static_cast<int>(TerrainClass::kBramble));
  int64_t votes = 0;
  for (const auto& v : m.votes)
    for (int32_t n : v) votes += n;
  int64_t points = 0;
  for (const auto& s : l.test.stops) points += static_cast<int64_t>(s.points.size());
  EXPECT_EQ(votes, points);
  const TerrainMap m1 = BuildTerrainMap(l.test, *r.model, *fx, 0.2, 1);
  EXPECT_EQ(m1.votes, m.votes);
  EXPECT_THROW(BuildTerrainMap(l.test, *r.model, *fx, 0, 1), std::invalid_argument);
}

TEST_F(VisionExperimentTest, SelfSupervisionNeedsPredictions) {
  const ExperimentSuite s = Suite();
  const VisionLocale t =
      LoadVisionLocale("test", "test", (root_ / "test").string(), s.vision, 0.2, 0.5, nullptr, 1);
  VisionInputs in{{&t}, &t};
  EXPECT_THROW(RunVisionExperiment("selfsup", in, s, 1), std::invalid_argument);
  EXPECT_THROW(RunVisionExperiment("roof", in, s, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
