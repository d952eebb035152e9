// The committed BorealTC excerpt (tests/data/borealtc_excerpt/: ten real runs, 12 s each):
// imported, then a reduced cross-validated experiment through perception's own code (the same
// LoadLocale and RunCrossValidation as `lagrsim experiment proprio` with proprio.protocol).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>

#include "importers/borealtc.h"
#include "perception/cross_validation.h"

namespace lagr::importers {
namespace {

namespace fs = std::filesystem;
const fs::path kExcerpt = fs::path(LAGR_SOURCE_DIR) / "tests/data/borealtc_excerpt";

class BorealTcExcerpt : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each case in its own process, in parallel.
    logs_ = new fs::path(fs::temp_directory_path() /
                         ("lagr_borealtc_excerpt_test_" + std::to_string(::getpid())));
    fs::remove_all(*logs_);
    result_ =
        new BorealImportResult(ImportBorealTc(kExcerpt.string(), logs_->string(), {2, false}));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*logs_);
    delete logs_;
    delete result_;
  }

  // A reduced suite: 2 s windows overlapping by 80 % of four channels (of ten: 120 s of data
  // give too few windows for 90 features), a small grid, 2-fold grid search.
  static perception::ExperimentSuite Suite(const std::string& protocol) {
    perception::ExperimentSuite s;
    s.name = "excerpt";
    s.pipeline.overlap = 0.8;
    s.classifier.folds = 2;
    s.classifier.log2_c = {1, 5};
    s.classifier.log2_gamma = {-3, -1};
    s.proprio.sensors = {"imu-az", "imu-wx", "cur-left", "cur-right"};
    s.proprio.window_s = 2;
    s.proprio.mode_filter = 1;
    s.proprio.protocol = protocol;
    s.proprio.folds = 5;
    return s;
  }

  static perception::CvResult Run(const std::string& protocol) {
    const perception::ExperimentSuite s = Suite(protocol);
    std::vector<perception::LocaleData> locales;
    for (const auto& run : result_->runs)
      locales.push_back(
          perception::LoadLocale(run.name, "train", (*logs_ / run.name).string(), s.pipeline, 2));
    std::vector<const perception::LocaleData*> pool;
    for (const auto& l : locales) pool.push_back(&l);
    return perception::RunCrossValidation(pool, {s.proprio.sensors, s.proprio.window_s}, s,
                                          *perception::ParseCvProtocol(protocol));
  }

  static fs::path* logs_;
  static BorealImportResult* result_;
};
fs::path* BorealTcExcerpt::logs_ = nullptr;
BorealImportResult* BorealTcExcerpt::result_ = nullptr;

TEST_F(BorealTcExcerpt, ImportsEveryRun) {
  ASSERT_EQ(result_->runs.size(), 10u);
  EXPECT_EQ(result_->classes,
            (std::vector<std::string>{"asphalt", "flooring", "ice", "sandy-loam", "snow"}));
  for (const auto& r : result_->runs) {
    SCOPED_TRACE(r.name);
    EXPECT_TRUE(r.cut.settled);
    EXPECT_GT(r.cut.t_cv_end - r.cut.t_cv_start, 8);  // of 12 s
    EXPECT_EQ(r.clipped, 0);
  }
}

TEST_F(BorealTcExcerpt, GroupedByRunNoRunInTwoFolds) {
  const perception::CvResult r = Run("grouped-locales");
  ASSERT_EQ(r.folds.size(), 5u);
  std::set<std::string> seen;
  int64_t points = 0;
  for (const auto& f : r.folds) {
    EXPECT_EQ(f.test_locales.size(), 2u);
    for (const auto& n : f.test_locales) EXPECT_TRUE(seen.insert(n).second) << n;
    points += f.test_points;
  }
  EXPECT_EQ(seen.size(), 10u);
  EXPECT_EQ(r.confusion.Total(), points);
  EXPECT_GT(points, 200);
  // No accuracy is asserted: with one or two 12 s runs per class in training, runs of other
  // speeds are not recognised (about chance); the full copy's numbers are in docs/borealtc.md.
}

TEST_F(BorealTcExcerpt, StratifiedOverWindows) {
  const perception::CvResult r = Run("stratified-windows");
  ASSERT_EQ(r.folds.size(), 5u);
  for (const auto& f : r.folds) EXPECT_GT(f.test_locales.size(), 5u);
  EXPECT_EQ(r.metrics.classes.size(), 5u);
  // Five classes: chance is 20 %; windows of the same runs are in training (about 90 %).
  EXPECT_GT(r.accuracy, 0.7) << perception::CvReportMarkdown(r);
  EXPECT_NE(perception::CvReportMarkdown(r).find("| sandy-loam |"), std::string::npos);
}

}  // namespace
}  // namespace lagr::importers
