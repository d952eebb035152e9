// perception/patch_features.h: patch geometry and the mean-RGB baseline.
#include "perception/patch_features.h"

#include <gtest/gtest.h>

namespace lagr::perception {
namespace {

TEST(PatchFeatures, RectIsCentredWithTheExtraPixelBefore) {
  EXPECT_EQ(PatchRect({14, 14}, 28), cv::Rect(0, 0, 28, 28));
  EXPECT_EQ(PatchRect({10, 20}, 3), cv::Rect(9, 19, 3, 3));
  EXPECT_TRUE(PatchInside({28, 28}, {14, 14}, 28));
  EXPECT_FALSE(PatchInside({28, 28}, {15, 14}, 28));
  EXPECT_FALSE(PatchInside({28, 28}, {13, 14}, 28));
}

TEST(PatchFeatures, MeanRgbIsTheMeanOfEachChannelInRgbOrder) {
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  // Left half B=255, right half R=51: a 4x4 patch centred on (5, 5) spans columns 3..6.
  img(cv::Rect(0, 0, 5, 10)).setTo(cv::Scalar(255, 0, 0));
  img(cv::Rect(5, 0, 5, 10)).setTo(cv::Scalar(0, 0, 51));
  const auto f = MakeMeanRgb(4);
  EXPECT_EQ(f->Dim(), 3);
  const std::vector<cv::Point> c = {{5, 5}, {2, 2}};
  const auto rows = f->Compute(img, c, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(rows[0][0], 0.5 * 51 / 255.0);  // R
  EXPECT_DOUBLE_EQ(rows[0][1], 0.0);               // G
  EXPECT_DOUBLE_EQ(rows[0][2], 0.5);               // B
  EXPECT_DOUBLE_EQ(rows[1][2], 1.0);
  EXPECT_EQ(f->Compute(img, c, 1), rows);
}

TEST(PatchFeatures, RejectsPatchesOutsideAndOtherImageTypes) {
  cv::Mat img(10, 10, CV_8UC3, cv::Scalar(0));
  const auto f = MakeMeanRgb(4);
  const std::vector<cv::Point> c = {{5, 5}, {9, 5}};
  try {
    f->Compute(img, c, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "patch features: patch 1 centred on (9, 5) is not wholly inside the 10x10 image");
  }
  EXPECT_THROW(f->Compute(cv::Mat(10, 10, CV_8UC1), std::vector<cv::Point>{{5, 5}}, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
