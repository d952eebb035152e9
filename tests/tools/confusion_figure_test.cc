#include "report/confusion_figure.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace lagr::report {
namespace {

namespace fs = std::filesystem;
using perception::ConfusionMatrix;

// Thesis Table 5.10: validation veg2-1, (vt500-bumper, adxl-axle-up), 0.2 s; rows = predicted.
const ConfusionMatrix kTable5_10(ConfusionMatrix::Counts{{
    {112, 0, 0, 0, 0, 0, 0},
    {1, 0, 0, 0, 0, 0, 0},
    {1, 0, 0, 0, 0, 0, 0},
    {2, 0, 0, 0, 2, 0, 0},
    {11, 0, 0, 0, 40, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
}});

// Mean colour of a small patch (B + G + R, 0 to 765) at the centre of cell (row r, column a),
// a bit left of the printed numbers.
double Brightness(const cv::Mat& img, const cv::Rect& cells, int r, int a) {
  const int cw = cells.width / 7, ch = cells.height / 7;
  const cv::Rect patch(cells.x + a * cw + 6, cells.y + r * ch + ch / 2 - 3, 7, 7);
  const cv::Scalar s = cv::mean(img(patch));
  return s[0] + s[1] + s[2];
}

TEST(ConfusionFigureTest, ShadesCellsByTheColumnNormalisedValue) {
  cv::Rect cells;
  const cv::Mat img =
      RenderConfusion(kTable5_10, "veg2-1: vt500-bumper + adxl-axle-up, 0.2 s", &cells);
  ASSERT_EQ(img.type(), CV_8UC3);
  ASSERT_TRUE((cv::Rect(0, 0, img.cols, img.rows) & cells) == cells);
  EXPECT_GT(cells.width, 600);
  // The size does not depend on the data.
  cv::Rect empty_cells;
  const cv::Mat empty = RenderConfusion(ConfusionMatrix{}, "empty", &empty_cells);
  EXPECT_EQ(empty.size(), img.size());
  EXPECT_EQ(empty_cells, cells);
  // (grass, grass) = 112 / 127 = 0.88 dark; (bramble, bramble) = 40 / 42 = 0.95 darker;
  // (bramble predicted, grass actual) = 11 / 127 = 0.09 light; (pavement, grass) = 1 / 127 almost
  // white; absent columns (grass-leaves, treeBig) uniform grey.
  const double gg = Brightness(img, cells, 0, 0), bb = Brightness(img, cells, 4, 4);
  const double bg = Brightness(img, cells, 4, 0), pg = Brightness(img, cells, 2, 0);
  EXPECT_LT(bb, gg);
  EXPECT_LT(gg, 300);
  EXPECT_LT(gg, bg);
  EXPECT_LT(bg, pg);
  EXPECT_GT(pg, 750);
  const double absent = Brightness(img, cells, 3, 1);
  EXPECT_EQ(absent, Brightness(img, cells, 6, 6));
  EXPECT_LT(absent, 700);
  EXPECT_GT(absent, 600);
}

TEST(ConfusionFigureTest, WritesAPngAtomically) {
  const fs::path dir =
      fs::temp_directory_path() / ("lagr_confusion_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "table5_10.png").string();
  DrawConfusionPng(kTable5_10, "Table 5.10", path);
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(back.empty());
  const cv::Mat img = RenderConfusion(kTable5_10, "Table 5.10");
  EXPECT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0);  // PNG is lossless
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++files, (void)e;
  EXPECT_EQ(files, 1);  // no temporary file left behind
  EXPECT_THROW(DrawConfusionPng(kTable5_10, "x", (dir / "table.jpg").string()), std::runtime_error);
  EXPECT_THROW(DrawConfusionPng(kTable5_10, "x", (dir / "missing" / "t.png").string()),
               std::runtime_error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lagr::report
