// scenes/appearance.h: what the header promises about a locale's textures (formats, sizes,
// tileable tiles, linear colours in range), determinism in (spec, seed), and that locales and
// seeds differ.
#include "scenes/appearance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "scenarios/scenario.h"

namespace lagr::scenes {
namespace {

using scenarios::TerrainClass;

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

// A small tile keeps the tests fast; the generator's code paths are the same at every size.
scenarios::AppearanceSpec Small(scenarios::AppearanceSpec a) {
  a.texture_px = 128;
  return a;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         std::equal(a.datastart, a.dataend, b.datastart, b.dataend);
}

// Mean absolute difference (all four channels) between column c0 and column c1 of an RGBA tile.
double ColumnDiff(const cv::Mat& m, int c0, int c1) {
  double sum = 0;
  for (int j = 0; j < m.rows; ++j)
    for (int ch = 0; ch < 4; ++ch)
      sum += std::abs(m.at<cv::Vec4b>(j, c0)[ch] - m.at<cv::Vec4b>(j, c1)[ch]);
  return sum / (4.0 * m.rows);
}

// The same for rows.
double RowDiff(const cv::Mat& m, int r0, int r1) {
  double sum = 0;
  for (int i = 0; i < m.cols; ++i)
    for (int ch = 0; ch < 4; ++ch)
      sum += std::abs(m.at<cv::Vec4b>(r0, i)[ch] - m.at<cv::Vec4b>(r1, i)[ch]);
  return sum / (4.0 * m.cols);
}

// A tile is tileable when the step across its wrap-around seam is no larger than a typical step
// between neighbouring interior columns (rows). A tile cut from a larger picture fails this: its
// seam joins two unrelated edges.
void ExpectTileable(const cv::Mat& m, const std::string& what) {
  const int n = m.cols;
  double cols = 0, rows = 0;
  for (int i = 0; i + 1 < n; ++i) cols += ColumnDiff(m, i, i + 1);
  for (int j = 0; j + 1 < m.rows; ++j) rows += RowDiff(m, j, j + 1);
  cols /= n - 1;
  rows /= m.rows - 1;
  EXPECT_GT(cols, 0) << what << ": a flat tile";
  EXPECT_LT(ColumnDiff(m, n - 1, 0), 2.5 * cols + 1) << what << ": left/right seam";
  EXPECT_LT(RowDiff(m, m.rows - 1, 0), 2.5 * rows + 1) << what << ": top/bottom seam";
}

TEST(AppearanceTest, TexturesHaveThePromisedFormats) {
  const auto sc = Locale("tree2-1");
  const auto spec = Small(sc.cameras.appearance);
  const LocaleTextures t = GenerateTextures(spec, sc.seed);
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE(c);
    EXPECT_EQ(t.ground[c].type(), CV_8UC4);
    EXPECT_EQ(t.ground[c].rows, spec.texture_px);
    EXPECT_EQ(t.ground[c].cols, spec.texture_px);
    EXPECT_GT(t.ground_tile_m[c], 0);
    ExpectTileable(t.ground[c], "ground " + std::to_string(c));
    EXPECT_EQ(t.objects[c].type(), CV_8UC4);
    EXPECT_EQ(t.objects[c].rows, spec.texture_px / 2);
    EXPECT_EQ(t.objects[c].cols, spec.texture_px / 2);
    EXPECT_GT(t.object_tile_m[c], 0);
  }
  // Foliage tiles are mapped by world position and repeat: tileable too.
  ExpectTileable(t.objects[0], "bush foliage");
  ExpectTileable(t.objects[1], "canopy foliage");
  // noise_px^3 RGBA texels, every channel used.
  ASSERT_EQ(t.noise3d.size(), static_cast<size_t>(t.noise_px) * t.noise_px * t.noise_px * 4);
  for (int ch = 0; ch < 4; ++ch) {
    uint8_t lo = 255, hi = 0;
    for (size_t i = ch; i < t.noise3d.size(); i += 4) {
      lo = std::min(lo, t.noise3d[i]);
      hi = std::max(hi, t.noise3d[i]);
    }
    EXPECT_GT(hi - lo, 64) << "noise channel " << ch;
  }
  // Linear-RGB albedos in [0, 1], not all black; positive element sizes.
  for (size_t c = 0; c < t.looks.size(); ++c) {
    SCOPED_TRACE(c);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(t.looks[c].base[k], 0);
      EXPECT_LE(t.looks[c].base[k], 1);
      EXPECT_GE(t.looks[c].alt[k], 0);
      EXPECT_LE(t.looks[c].alt[k], 1);
    }
    EXPECT_GT(t.looks[c].base[0] + t.looks[c].base[1] + t.looks[c].base[2], 0);
    EXPECT_GT(t.looks[c].feature_m, 0);
  }
}

TEST(AppearanceTest, ObjectTilesHaveAMinimumSize) {
  auto spec = Locale("bush4-1").cameras.appearance;
  spec.texture_px = 64;
  const LocaleTextures t = GenerateTextures(spec, 3);
  for (const cv::Mat& m : t.objects) EXPECT_EQ(m.cols, 64);
}

TEST(AppearanceTest, SameSpecAndSeedSameBytesOtherSeedOther) {
  const auto sc = Locale("bramble1-1");
  const auto spec = Small(sc.cameras.appearance);
  const LocaleTextures a = GenerateTextures(spec, sc.seed), b = GenerateTextures(spec, sc.seed);
  const LocaleTextures c = GenerateTextures(spec, sc.seed + 1);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    EXPECT_TRUE(SameBytes(a.ground[k], b.ground[k]));
    EXPECT_TRUE(SameBytes(a.objects[k], b.objects[k]));
    EXPECT_FALSE(SameBytes(a.ground[k], c.ground[k]));
    EXPECT_FALSE(SameBytes(a.objects[k], c.objects[k]));
  }
  EXPECT_EQ(a.noise3d, b.noise3d);
  EXPECT_NE(a.noise3d, c.noise3d);
  // The colours follow the spec alone.
  for (size_t k = 0; k < a.looks.size(); ++k) {
    EXPECT_EQ(a.looks[k].base, c.looks[k].base) << k;
    EXPECT_EQ(a.looks[k].alt, c.looks[k].alt) << k;
  }
}

TEST(AppearanceTest, LocalesLookDifferent) {
  const auto a = Locale("sea2-11"), b = Locale("wood1-7");
  // The same seed for both: only the locale's appearance differs.
  const LocaleTextures ta = GenerateTextures(Small(a.cameras.appearance), 7);
  const LocaleTextures tb = GenerateTextures(Small(b.cameras.appearance), 7);
  const int grass = static_cast<int>(TerrainClass::kGrass);
  EXPECT_NE(ta.looks[grass].base, tb.looks[grass].base);
  EXPECT_FALSE(SameBytes(ta.ground[grass], tb.ground[grass]));
  // Mean grass colour differs visibly (at least 2 of 255 in some channel).
  const cv::Scalar ma = cv::mean(ta.ground[grass]), mb = cv::mean(tb.ground[grass]);
  double most = 0;
  for (int ch = 0; ch < 3; ++ch) most = std::max(most, std::abs(ma[ch] - mb[ch]));
  EXPECT_GT(most, 2.0);
}

TEST(AppearanceTest, HsvToLinearDecodesSrgb) {
  auto near = [](const std::array<float, 3>& got, const std::array<double, 3>& want) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 1e-5) << k;
  };
  near(HsvToLinear({0, 0, 1}), {1, 1, 1});
  near(HsvToLinear({0, 0, 0}), {0, 0, 0});
  near(HsvToLinear({0, 1, 1}), {1, 0, 0});
  near(HsvToLinear({120, 1, 1}), {0, 1, 0});
  near(HsvToLinear({240, 1, 1}), {0, 0, 1});
  // sRGB 0.5 is linear ((0.5 + 0.055) / 1.055)^2.4.
  const double half = std::pow((0.5 + 0.055) / 1.055, 2.4);
  near(HsvToLinear({30, 0, 0.5}), {half, half, half});
}

TEST(AppearanceTest, GroundVariationCoversTheFieldAndMarksThickets) {
  // wood1-7 ends in bramble (a stem thicket); bush4-1 has neither bramble nor vegSoft.
  const auto with = Locale("wood1-7"), without = Locale("bush4-1");
  const Scene sw = BuildScene(with), so = BuildScene(without);
  const GroundVariation v = MakeGroundVariation(sw.ground, with.seed);
  ASSERT_EQ(v.rgba.type(), CV_8UC4);
  EXPECT_DOUBLE_EQ(v.x0, sw.ground.x0 - sw.ground.cell / 2);
  EXPECT_DOUBLE_EQ(v.y0, sw.ground.y0 - sw.ground.cell / 2);
  EXPECT_GE(v.rgba.cols * v.cell_m, sw.ground.nx * sw.ground.cell - 1e-9);
  EXPECT_GE(v.rgba.rows * v.cell_m, sw.ground.ny * sw.ground.cell - 1e-9);
  std::vector<cv::Mat> ch;
  cv::split(v.rgba, ch);
  double lo = 0, hi = 0;
  cv::minMaxLoc(ch[2], &lo, &hi);
  EXPECT_GT(hi, 200) << "no thicket under the bramble";
  EXPECT_EQ(lo, 0) << "thicket everywhere";
  const GroundVariation vo = MakeGroundVariation(so.ground, without.seed);
  std::vector<cv::Mat> cho;
  cv::split(vo.rgba, cho);
  EXPECT_EQ(cv::countNonZero(cho[2]), 0) << "a thicket without stems";
  // Brightness varies; the same field and seed give the same bytes, another seed other bytes.
  cv::minMaxLoc(ch[0], &lo, &hi);
  EXPECT_GT(hi - lo, 20);
  EXPECT_TRUE(SameBytes(v.rgba, MakeGroundVariation(sw.ground, with.seed).rgba));
  EXPECT_FALSE(SameBytes(v.rgba, MakeGroundVariation(sw.ground, with.seed + 1).rgba));
}

}  // namespace
}  // namespace lagr::scenes
