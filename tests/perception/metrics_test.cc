#include "perception/metrics.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <vector>

namespace lagr::perception {
namespace {

using triallog::TerrainClass;
constexpr TerrainClass kGrass = TerrainClass::kGrass, kLeaves = TerrainClass::kGrassLeaves,
                       kPavement = TerrainClass::kPavement, kVegSoft = TerrainClass::kVegSoft,
                       kBramble = TerrainClass::kBramble, kBush = TerrainClass::kBush,
                       kTree = TerrainClass::kTreeBig;

// The thesis's confusion matrices, transcribed as printed: rows = predicted, columns = actual,
// both in the order grass, grass-leaves, pavement, vegSoft, bramble, bush, treeBig.

// Table 5.7: validation veg2-1, snowball, 0.2 s.
const ConfusionMatrix kTable5_7(ConfusionMatrix::Counts{{
    {46, 0, 0, 0, 0, 0, 0},
    {16, 0, 0, 0, 0, 0, 0},
    {25, 0, 0, 0, 0, 0, 0},
    {29, 0, 0, 0, 15, 0, 0},
    {10, 0, 0, 0, 24, 0, 0},
    {0, 0, 0, 0, 3, 0, 0},
    {1, 0, 0, 0, 0, 0, 0},
}});
// Table 5.10: validation veg2-1, (vt500-bumper, adxl-axle-up), 0.2 s.
const ConfusionMatrix kTable5_10(ConfusionMatrix::Counts{{
    {112, 0, 0, 0, 0, 0, 0},
    {1, 0, 0, 0, 0, 0, 0},
    {1, 0, 0, 0, 0, 0, 0},
    {2, 0, 0, 0, 2, 0, 0},
    {11, 0, 0, 0, 40, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});
// Table 5.14 (= Table 7.4): test bramble1-1, (vt500-bumper, adxl-axle-up), mode-filtered.
const ConfusionMatrix kTable5_14(ConfusionMatrix::Counts{{
    {0, 0, 0, 0, 0, 0, 0},
    {0, 35, 0, 0, 0, 0, 0},
    {0, 0, 18, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 14, 7, 0, 41, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});
// Table 5.15: test bramble1-1, snowball.
const ConfusionMatrix kTable5_15(ConfusionMatrix::Counts{{
    {0, 14, 0, 0, 0, 0, 0},
    {0, 35, 8, 0, 0, 0, 0},
    {0, 0, 13, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 4, 0, 41, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});
// Table 7.7: vision floor, bramble1-1.
const ConfusionMatrix kTable7_7(ConfusionMatrix::Counts{{
    {0, 1010, 17, 0, 1, 0, 0},
    {0, 11806, 1427, 0, 382, 0, 76},
    {0, 17, 11072, 0, 497, 0, 0},
    {0, 185, 0, 0, 0, 0, 0},
    {0, 1304, 1775, 0, 1445, 0, 28},
    {0, 7204, 0, 0, 1, 0, 4},
    {0, 76, 300, 0, 1730, 0, 582},
}});
// Table 7.10: vision ceiling, bramble1-1 outside the path.
const ConfusionMatrix kTable7_10(ConfusionMatrix::Counts{{
    {0, 0, 0, 0, 0, 0, 0},
    {0, 14451, 135, 0, 74, 0, 70},
    {0, 573, 9973, 0, 438, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 1304, 321, 0, 2889, 0, 620},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});
// Table 7.13: self-supervision, bramble1-1 outside the path.
const ConfusionMatrix kTable7_13(ConfusionMatrix::Counts{{
    {0, 0, 0, 0, 0, 0, 0},
    {0, 13178, 154, 0, 102, 0, 94},
    {0, 230, 9992, 0, 709, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 2920, 283, 0, 2590, 0, 596},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});

// Tables 7.14–7.16 report the three classes inside the robot's path.
const std::vector<TerrainClass> kInsidePath = {kLeaves, kPavement, kBramble};

double R2(double v) { return RoundTo(v, 2); }

const ClassMetrics& Get(const Metrics& m, TerrainClass c) {
  const ClassMetrics* cm = m.Find(c);
  if (!cm) throw std::runtime_error("class not evaluated");
  return *cm;
}

TEST(MetricsTest, ColumnSumsMatchTheDataPointTables) {
  // Table 5.6: 127 grass and 42 bramble validation points; Table 5.13: 49, 25, 41 test points.
  EXPECT_EQ(kTable5_7.ActualCount(kGrass), 127);
  EXPECT_EQ(kTable5_7.ActualCount(kBramble), 42);
  EXPECT_EQ(kTable5_10.ActualCount(kGrass), 127);
  EXPECT_EQ(kTable5_10.ActualCount(kBramble), 42);
  for (const ConfusionMatrix* m : {&kTable5_14, &kTable5_15}) {
    EXPECT_EQ(m->ActualCount(kLeaves), 49);
    EXPECT_EQ(m->ActualCount(kPavement), 25);
    EXPECT_EQ(m->ActualCount(kBramble), 41);
  }
  // Tables 7.6 and 7.9.
  EXPECT_EQ(kTable7_7.ActualCount(kLeaves), 21602);
  EXPECT_EQ(kTable7_7.ActualCount(kPavement), 14591);
  EXPECT_EQ(kTable7_7.ActualCount(kBramble), 4056);
  EXPECT_EQ(kTable7_7.ActualCount(kTree), 690);
  for (const ConfusionMatrix* m : {&kTable7_10, &kTable7_13}) {
    EXPECT_EQ(m->ActualCount(kLeaves), 16328);
    EXPECT_EQ(m->ActualCount(kPavement), 10429);
    EXPECT_EQ(m->ActualCount(kBramble), 3401);
    EXPECT_EQ(m->ActualCount(kTree), 690);
  }
  EXPECT_EQ(kTable5_7.PresentClasses(), (std::vector<TerrainClass>{kGrass, kBramble}));
  EXPECT_EQ(kTable5_7.Total(), 169);
  EXPECT_EQ(kTable5_7.PredictedCount(kVegSoft), 44);
}

TEST(MetricsTest, Table5_8FromTable5_7) {
  const Metrics m = ComputeMetrics(kTable5_7);
  ASSERT_EQ(m.classes.size(), 2u);  // only grass and bramble are present
  EXPECT_EQ(m.classes[0].cls, kGrass);
  EXPECT_EQ(m.classes[1].cls, kBramble);
  // Table 5.8 as printed.
  EXPECT_EQ(R2(Get(m, kGrass).recall), 0.36);
  EXPECT_EQ(R2(*Get(m, kGrass).normalised_precision), 1.00);
  EXPECT_EQ(R2(Get(m, kBramble).recall), 0.57);
  EXPECT_EQ(R2(*Get(m, kBramble).normalised_precision), 0.88);
  // Exact values: 46/127, 24/42, (24/42) / (24/42 + 10/127).
  EXPECT_DOUBLE_EQ(Get(m, kGrass).recall, 46.0 / 127);
  EXPECT_DOUBLE_EQ(Get(m, kBramble).recall, 24.0 / 42);
  EXPECT_DOUBLE_EQ(*Get(m, kGrass).normalised_precision, 1.0);
  EXPECT_NEAR(*Get(m, kBramble).normalised_precision, (24.0 / 42) / (24.0 / 42 + 10.0 / 127),
              1e-15);
  // Plain precision counts every predicted point: 46/46 and 24/34.
  EXPECT_DOUBLE_EQ(*Get(m, kGrass).precision, 1.0);
  EXPECT_DOUBLE_EQ(*Get(m, kBramble).precision, 24.0 / 34);
  // §5.6.1: min recall 0.36, min normalised precision 0.88, min of min 0.36 (Table 5.9, row 11).
  EXPECT_EQ(R2(m.min_recall), 0.36);
  EXPECT_EQ(R2(*m.min_normalised_precision), 0.88);
  EXPECT_EQ(R2(m.min_of_min), 0.36);
  EXPECT_DOUBLE_EQ(m.min_of_min, 46.0 / 127);
}

TEST(MetricsTest, Table5_11FromTable5_10) {
  const Metrics m = ComputeMetrics(kTable5_10);
  ASSERT_EQ(m.classes.size(), 2u);
  EXPECT_EQ(R2(Get(m, kGrass).recall), 0.88);
  EXPECT_EQ(R2(*Get(m, kGrass).normalised_precision), 1.00);
  EXPECT_EQ(R2(Get(m, kBramble).recall), 0.95);
  EXPECT_EQ(R2(*Get(m, kBramble).normalised_precision), 0.92);
  EXPECT_DOUBLE_EQ(Get(m, kGrass).recall, 112.0 / 127);
  EXPECT_DOUBLE_EQ(Get(m, kBramble).recall, 40.0 / 42);
  // Table 5.9, row 1: min of min 0.88 for (vt500-bumper, adxl-axle-up) at 0.20 s.
  EXPECT_EQ(R2(m.min_of_min), 0.88);
  // §5.6.1: "the normalized precision for bramble only improves by 4%" (0.88 -> 0.92).
  const Metrics snowball = ComputeMetrics(kTable5_7);
  EXPECT_EQ(
      R2(*Get(m, kBramble).normalised_precision - *Get(snowball, kBramble).normalised_precision),
      0.04);
}

TEST(MetricsTest, Tables5_16And5_17FromTables5_14And5_15) {
  const Metrics snow = ComputeMetrics(kTable5_15), best = ComputeMetrics(kTable5_14);
  // Table 5.16: recall.
  EXPECT_EQ(R2(Get(snow, kLeaves).recall), 0.71);
  EXPECT_EQ(R2(Get(snow, kPavement).recall), 0.52);
  EXPECT_EQ(R2(Get(snow, kBramble).recall), 1.00);
  EXPECT_EQ(R2(snow.mean_recall), 0.74);
  EXPECT_EQ(R2(Get(best, kLeaves).recall), 0.71);
  EXPECT_EQ(R2(Get(best, kPavement).recall), 0.72);
  EXPECT_EQ(R2(Get(best, kBramble).recall), 1.00);
  EXPECT_EQ(R2(best.mean_recall), 0.81);
  // Table 5.17: normalised precision. The snowball's grass row (14 grass-leaves points) is not
  // evaluated: grass is absent from the test data.
  EXPECT_EQ(R2(*Get(snow, kLeaves).normalised_precision), 0.69);
  EXPECT_EQ(R2(*Get(snow, kPavement).normalised_precision), 1.00);
  EXPECT_EQ(R2(*Get(snow, kBramble).normalised_precision), 0.86);
  EXPECT_EQ(R2(*snow.mean_normalised_precision), 0.85);
  EXPECT_EQ(R2(*Get(best, kLeaves).normalised_precision), 1.00);
  EXPECT_EQ(R2(*Get(best, kPavement).normalised_precision), 1.00);
  EXPECT_EQ(R2(*Get(best, kBramble).normalised_precision), 0.64);
  EXPECT_EQ(R2(*best.mean_normalised_precision), 0.88);
  EXPECT_EQ(snow.Find(kGrass), nullptr);
}

// Tables 7.14–7.16 from Tables 5.14, 7.7, 7.13 and 7.10, over the three classes inside the
// path (treeBig is present in the vision test data but not reported or averaged). Table 7.16
// ignores the treeBig column for self-supervision and the ceiling only; its proprio and floor
// columns are repeated from Table 7.15.
struct Column {
  const char* name;
  const ConfusionMatrix* m;
  double recall[3], recall_avg;          // Table 7.14
  double np[3], np_avg;                  // Table 7.15
  bool tree_ignored;                     // Table 7.16 drops the treeBig column
  double np_no_tree[3], np_no_tree_avg;  // Table 7.16
};
// clang-format off
const Column kColumns[] = {
    {"proprio",        &kTable5_14, {0.71, 0.72, 1.00}, 0.81, {1.00, 1.00, 0.64}, 0.88,
     false, {1.00, 1.00, 0.64}, 0.88},
    {"vision floor",   &kTable7_7,  {0.55, 0.76, 0.36}, 0.56, {0.64, 0.86, 0.62}, 0.71,
     false, {0.64, 0.86, 0.62}, 0.71},
    {"self-sup",       &kTable7_13, {0.81, 0.96, 0.76}, 0.84, {0.82, 0.81, 0.42}, 0.68,
     true,  {0.95, 0.81, 0.79}, 0.85},
    {"vision ceiling", &kTable7_10, {0.89, 0.96, 0.85}, 0.90, {0.87, 0.85, 0.46}, 0.73,
     true,  {0.96, 0.85, 0.88}, 0.90},
};
// clang-format on

std::vector<double> RecallsOf(const Metrics& m) {
  std::vector<double> v;
  for (const ClassMetrics& c : m.classes) v.push_back(c.recall);
  return v;
}
std::vector<double> NormPrecisionsOf(const Metrics& m) {
  std::vector<double> v;
  for (const ClassMetrics& c : m.classes) v.push_back(*c.normalised_precision);
  return v;
}

TEST(MetricsTest, Tables7_14To7_16) {
  for (const Column& col : kColumns) {
    SCOPED_TRACE(col.name);
    const Metrics m = ComputeMetrics(*col.m, kInsidePath);
    ASSERT_EQ(m.classes.size(), 3u);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(R2(m.classes[i].recall), col.recall[i]) << i;
      EXPECT_EQ(R2(*m.classes[i].normalised_precision), col.np[i]) << i;
    }
    // The printed averages are means of the printed values (see metrics.h).
    EXPECT_EQ(MeanOfRounded(RecallsOf(m)), col.recall_avg);
    EXPECT_EQ(MeanOfRounded(NormPrecisionsOf(m)), col.np_avg);
    // Table 7.16: the treeBig column ignored.
    const ConfusionMatrix m16 = col.tree_ignored ? col.m->WithoutActual(kTree) : *col.m;
    const Metrics nt = ComputeMetrics(m16, kInsidePath);
    for (int i = 0; i < 3; ++i)
      EXPECT_EQ(R2(*nt.classes[i].normalised_precision), col.np_no_tree[i]) << i;
    EXPECT_EQ(MeanOfRounded(NormPrecisionsOf(nt)), col.np_no_tree_avg);
    // Recall does not depend on other columns.
    for (int i = 0; i < 3; ++i) EXPECT_EQ(nt.classes[i].recall, m.classes[i].recall);
  }
}

TEST(MetricsTest, Table7_14FloorAverageIsTheMeanOfPrintedValues) {
  // The one printed average where the two conventions differ: the exact mean recall of the
  // vision floor is 0.5539 (prints 0.55); the thesis prints 0.56 = mean(0.55, 0.76, 0.36).
  const Metrics m = ComputeMetrics(kTable7_7, kInsidePath);
  EXPECT_NEAR(m.mean_recall, 0.5539, 1e-4);
  EXPECT_EQ(R2(m.mean_recall), 0.55);
  EXPECT_EQ(MeanOfRounded(RecallsOf(m)), 0.56);
  std::ostringstream exact, thesis;
  WriteMetricsMarkdown(exact, m);
  WriteMetricsMarkdown(thesis, m, {.decimals = 2, .thesis_averages = true});
  EXPECT_NE(exact.str().find("| average | 0.55 |"), std::string::npos) << exact.str();
  EXPECT_NE(thesis.str().find("| average | 0.56 |"), std::string::npos) << thesis.str();
  // Averaging over every present class (SPEC.md §10 default) would include treeBig.
  const Metrics all = ComputeMetrics(kTable7_7);
  EXPECT_EQ(all.classes.size(), 4u);
  EXPECT_EQ(R2(all.mean_recall), 0.63);
}

TEST(MetricsTest, PresentClassNeverPredicted) {
  // Self-supervision never predicts treeBig: recall 0, precisions undefined, min of min 0.
  const Metrics m = ComputeMetrics(kTable7_13);
  const ClassMetrics& tree = Get(m, kTree);
  EXPECT_EQ(tree.recall, 0.0);
  EXPECT_EQ(tree.predicted_count, 0);
  EXPECT_FALSE(tree.precision.has_value());
  EXPECT_FALSE(tree.normalised_precision.has_value());
  EXPECT_EQ(m.min_recall, 0.0);
  EXPECT_EQ(m.min_of_min, 0.0);
  // Averages of precision skip the undefined value: the mean over the other three.
  const Metrics three = ComputeMetrics(kTable7_13, kInsidePath);
  EXPECT_DOUBLE_EQ(*m.mean_normalised_precision, *three.mean_normalised_precision);
  EXPECT_DOUBLE_EQ(m.mean_recall, three.mean_recall * 3 / 4);
  std::ostringstream md, csv;
  WriteMetricsMarkdown(md, m);
  EXPECT_NE(md.str().find("| treeBig | 0.00 | NA | NA |"), std::string::npos) << md.str();
  WriteMetricsCsv(csv, m);
  EXPECT_NE(csv.str().find("\ntreeBig,690,0,0,NA,NA\n"), std::string::npos) << csv.str();
}

TEST(MetricsTest, FromLabels) {
  const std::vector<TerrainClass> actual = {kGrass, kGrass, kBramble, kBush, kBush};
  const std::vector<TerrainClass> predicted = {kGrass, kBramble, kBramble, kBush, kTree};
  const ConfusionMatrix m = MakeConfusionMatrix(actual, predicted);
  EXPECT_EQ(m.At(kGrass, kGrass), 1);
  EXPECT_EQ(m.At(kBramble, kGrass), 1);
  EXPECT_EQ(m.At(kTree, kBush), 1);
  EXPECT_EQ(m.Total(), 5);
  const Metrics mm = ComputeMetrics(m);
  EXPECT_EQ(mm.classes.size(), 3u);
  EXPECT_DOUBLE_EQ(Get(mm, kGrass).recall, 0.5);
  EXPECT_DOUBLE_EQ(*Get(mm, kBramble).precision, 0.5);
  // Column-normalised: grass column halves; bramble row = 0.5 (grass) + 1 (bramble).
  EXPECT_DOUBLE_EQ(*Get(mm, kBramble).normalised_precision, 1 / 1.5);
  const std::vector<TerrainClass> one = {kGrass};
  EXPECT_THROW(MakeConfusionMatrix(one, predicted), std::invalid_argument);
}

TEST(MetricsTest, ColumnNormalised) {
  const auto n = kTable5_7.ColumnNormalised();
  double grass = 0, bramble = 0;
  for (int r = 0; r < triallog::kNumClasses; ++r) {
    grass += n[r][0];
    bramble += n[r][4];
    EXPECT_EQ(n[r][1], 0.0);  // absent column
  }
  EXPECT_DOUBLE_EQ(grass, 1.0);
  EXPECT_DOUBLE_EQ(bramble, 1.0);
}

TEST(MetricsTest, Errors) {
  EXPECT_THROW(ComputeMetrics(ConfusionMatrix{}), std::invalid_argument);
  const std::vector<TerrainClass> absent = {kPavement};
  EXPECT_THROW(ComputeMetrics(kTable5_7, absent), std::invalid_argument);
  EXPECT_THROW(ComputeMetrics(kTable5_7, std::span<const TerrainClass>{}), std::invalid_argument);
  ConfusionMatrix m;
  EXPECT_THROW(m.Add(kGrass, kGrass, -1), std::invalid_argument);
  ConfusionMatrix::Counts bad{};
  bad[0][0] = -2;
  EXPECT_THROW(ConfusionMatrix{bad}, std::invalid_argument);
  EXPECT_THROW(MeanOfRounded(std::vector<double>{}), std::invalid_argument);
}

TEST(MetricsTest, RoundTo) {
  EXPECT_EQ(RoundTo(0.885, 2), 0.89);
  EXPECT_EQ(RoundTo(0.8849, 2), 0.88);
  EXPECT_EQ(RoundTo(46.0 / 127, 2), 0.36);
  EXPECT_EQ(RoundTo(-0.125, 2), -0.13);
  EXPECT_EQ(RoundTo(0.0, 2), 0.0);
}

TEST(MetricsTest, Writers) {
  std::ostringstream csv;
  WriteConfusionCsv(csv, kTable5_7);
  EXPECT_EQ(csv.str(),
            "predicted/actual,grass,grass-leaves,pavement,vegSoft,bramble,bush,treeBig\n"
            "grass,46,0,0,0,0,0,0\n"
            "grass-leaves,16,0,0,0,0,0,0\n"
            "pavement,25,0,0,0,0,0,0\n"
            "vegSoft,29,0,0,0,15,0,0\n"
            "bramble,10,0,0,0,24,0,0\n"
            "bush,0,0,0,0,3,0,0\n"
            "treeBig,1,0,0,0,0,0,0\n");
  std::ostringstream md;
  WriteConfusionMarkdown(md, kTable5_10);
  EXPECT_EQ(md.str(),
            "| predicted \\ actual | grass | grass-leaves | pavement | vegSoft | bramble | bush | "
            "treeBig |\n"
            "|---|---:|---:|---:|---:|---:|---:|---:|\n"
            "| grass | 112 | 0 | 0 | 0 | 0 | 0 | 0 |\n"
            "| grass-leaves | 1 | 0 | 0 | 0 | 0 | 0 | 0 |\n"
            "| pavement | 1 | 0 | 0 | 0 | 0 | 0 | 0 |\n"
            "| vegSoft | 2 | 0 | 0 | 0 | 2 | 0 | 0 |\n"
            "| bramble | 11 | 0 | 0 | 0 | 40 | 0 | 0 |\n"
            "| bush | 0 | 0 | 0 | 0 | 0 | 0 | 0 |\n"
            "| treeBig | 0 | 0 | 0 | 0 | 0 | 0 | 0 |\n");
  std::ostringstream mt;
  WriteMetricsMarkdown(mt, ComputeMetrics(kTable5_7));
  EXPECT_EQ(mt.str(),
            "| class | recall | precision | normalized precision |\n"
            "|---|---:|---:|---:|\n"
            "| grass | 0.36 | 1.00 | 1.00 |\n"
            "| bramble | 0.57 | 0.71 | 0.88 |\n"
            "| average | 0.47 | 0.85 | 0.94 |\n"
            "\n"
            "min of min: 0.36\n");
  std::ostringstream mc;
  WriteMetricsCsv(mc, ComputeMetrics(kTable5_10));
  const std::string s = mc.str();
  EXPECT_EQ(s.substr(0, s.find('\n')),
            "class,actual_count,predicted_count,recall,precision,normalised_precision");
  EXPECT_NE(s.find("\ngrass,127,112,0.88188976377952755,1,1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("\nmin_of_min,,,0.88188976377952755,,\n"), std::string::npos) << s;
}

}  // namespace
}  // namespace lagr::perception
