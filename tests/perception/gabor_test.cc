// perception/gabor.h: the 144-D Gabor bank and gabor_rgb; the MakePatchFeatures factory.
#include "perception/gabor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace lagr::perception {
namespace {

// A unit-contrast grating with wave vector at angle `phi` (image axes) and wavelength `lambda`.
cv::Mat Grating(double phi, double lambda, int side = 120) {
  cv::Mat img(side, side, CV_8UC3);
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      const double v = 0.5 + 0.5 * std::cos(2 * std::numbers::pi *
                                            (x * std::cos(phi) + y * std::sin(phi)) / lambda);
      const auto b = static_cast<uint8_t>(std::lround(255 * v));
      img.at<cv::Vec3b>(y, x) = {b, b, b};
    }
  return img;
}

TEST(Gabor, DimensionsAndNames) {
  const auto g = MakePatchFeatures("gabor");
  const auto gr = MakePatchFeatures("gabor_rgb");
  EXPECT_EQ(g->Name(), "gabor");
  EXPECT_EQ(g->Dim(), 144);
  EXPECT_EQ(gr->Name(), "gabor_rgb");
  EXPECT_EQ(gr->Dim(), 147);
  EXPECT_EQ(g->PatchSize(), 28);
  EXPECT_EQ(MakePatchFeatures("gabor", {54, ""})->PatchSize(), 54);
  EXPECT_EQ(MakePatchFeatures("rgb")->Dim(), 3);
  const std::vector<cv::Point> c = {{60, 60}, {20, 30}};
  const auto rows = gr->Compute(Grating(0.3, 6), c, 2);
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) EXPECT_EQ(r.size(), 147u);
}

TEST(Gabor, GratingPeaksAtItsOrientationAndScale) {
  const auto g = MakeGabor();
  for (int k : {0, 2, 5, 7, 10}) {
    const double phi = GaborOrientation(k);
    const std::vector<cv::Point> c = {{60, 60}};
    const auto row = g->Compute(Grating(phi, GaborWavelength(2)), c, 1)[0];
    int best = -1;
    double best_v = -1;
    for (int s = 0; s < kGaborScales; ++s)
      for (int o = 0; o < kGaborOrientations; ++o) {
        const double v = row[2 * (s * kGaborOrientations + o)];
        if (v > best_v) best_v = v, best = s * kGaborOrientations + o;
      }
    EXPECT_EQ(best % kGaborOrientations, k) << "grating at orientation " << k;
    EXPECT_EQ(best / kGaborOrientations, 2) << "grating at orientation " << k;
    // The documented matched-grating response: half the amplitude (here 0.5).
    EXPECT_NEAR(best_v, 0.25, 0.03);
    // A grating is uniform: the magnitude hardly varies over the patch.
    EXPECT_LT(row[2 * best + 1], 0.05 * best_v);
  }
}

TEST(Gabor, FlatPatchRespondsZeroAndRgbPartIsTheMean) {
  cv::Mat img(60, 60, CV_8UC3, cv::Scalar(30, 90, 200));
  const std::vector<cv::Point> c = {{30, 30}};
  const auto row = MakeGabor(28, true)->Compute(img, c, 1)[0];
  for (int i = 0; i < 144; ++i) EXPECT_NEAR(row[i], 0.0, 1e-5) << i;
  const auto rgb = MakeMeanRgb(28)->Compute(img, c, 1)[0];
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(row[144 + k], rgb[k]);
}

TEST(Gabor, IdenticalAtAnyThreadCountAndGaborRgbExtendsGabor) {
  cv::Mat img(100, 140, CV_8UC3);
  cv::randu(img, 0, 255);
  const std::vector<cv::Point> c = {{14, 14}, {70, 50}, {125, 85}};
  const auto a = MakeGabor()->Compute(img, c, 1);
  EXPECT_EQ(MakeGabor()->Compute(img, c, 2), a);
  const auto b = MakeGabor(28, true)->Compute(img, c, 2);
  for (size_t i = 0; i < c.size(); ++i)
    EXPECT_EQ(std::vector<double>(b[i].begin(), b[i].begin() + 144), a[i]);
}

TEST(PatchFeatureFactory, UnknownNameListsTheValidOnes) {
  try {
    MakePatchFeatures("sift");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'sift'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rgb, gabor, gabor_rgb, vae"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(MakePatchFeatures("vae"), std::invalid_argument);  // no model file
  EXPECT_THROW(MakePatchFeatures("gabor")->Compute(cv::Mat(10, 10, CV_8UC1), {}, 1),
               std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
