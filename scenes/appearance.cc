#include "scenes/appearance.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "core/rng.h"

namespace lagr::scenes {
namespace {

using core::Rng;
using scenarios::AppearanceSpec;
using scenarios::ClassLookSpec;
using scenarios::TerrainClass;
using Hsv = std::array<double, 3>;

// Object tiles hold about eight leaves or furrows across.
double FoliageTileM(const ClassLookSpec& l) { return 8 * l.feature_m; }
double BarkTileM(const ClassLookSpec& l) { return 12 * l.feature_m; }

constexpr double kPi = 3.14159265358979323846;
constexpr int kShift = 4;  // sub-pixel bits of OpenCV's drawing functions
constexpr double kSub = 1 << kShift;

double Clamp01(double x) { return std::min(1.0, std::max(0.0, x)); }

// sRGB-encoded HSV -> sRGB-encoded RGB in [0, 1].
std::array<double, 3> HsvToSrgb(const Hsv& hsv) {
  double h = std::fmod(hsv[0], 360.0);
  if (h < 0) h += 360;
  const double s = Clamp01(hsv[1]), v = Clamp01(hsv[2]);
  const double c = v * s, hp = h / 60, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = v - c;
  return {r + m, g + m, b + m};
}

double SrgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Colour for OpenCV drawing into an RGB image.
cv::Scalar Rgb8(const Hsv& hsv) {
  const auto c = HsvToSrgb(hsv);
  return cv::Scalar(std::round(255 * c[0]), std::round(255 * c[1]), std::round(255 * c[2]));
}

// A colour drawn around `hsv` with the look's spread.
Hsv Jitter(Rng& r, const Hsv& hsv, const std::array<double, 3>& jit) {
  return {hsv[0] + jit[0] * r.Normal(), Clamp01(hsv[1] * (1 + jit[1] * r.Normal())),
          Clamp01(hsv[2] * (1 + jit[2] * r.Normal()))};
}

Hsv Scaled(Hsv c, double value_mul) {
  c[2] = Clamp01(c[2] * value_mul);
  return c;
}

// Live vegetation colour after the locale's shifts (+ shift = towards yellow = lower hue).
Hsv Live(const Hsv& c, const AppearanceSpec& a) {
  return {c[0] - a.vegetation_hue_shift_deg, Clamp01(c[1] * a.vegetation_saturation), c[2]};
}

// Calls draw(dx, dy) for every copy of a primitive near (x, y) with reach `r` px that shows in
// an n x n tile with wrap-around.
void Wrapped(int n, double x, double y, double r, const std::function<void(double, double)>& draw) {
  for (int oy = -1; oy <= 1; ++oy)
    for (int ox = -1; ox <= 1; ++ox) {
      const double cx = x + ox * n, cy = y + oy * n;
      if (cx + r < 0 || cx - r > n || cy + r < 0 || cy - r > n) continue;
      draw(ox * n, oy * n);
    }
}

cv::Point P(double x, double y) {
  return cv::Point(static_cast<int>(std::lround(x * kSub)),
                   static_cast<int>(std::lround(y * kSub)));
}

// Periodic value noise over an n x n tile with `cells` (`cells_y` down) lattice cells across,
// in [-1, 1].
cv::Mat TileNoise(int n, int cells, Rng& r, int cells_y = 0) {
  const int cx = cells, cy = cells_y > 0 ? cells_y : cells;
  std::vector<double> lat(static_cast<size_t>(cx) * cy);
  for (auto& v : lat) v = r.Uniform(-1, 1);
  cv::Mat out(n, n, CV_32F);
  for (int y = 0; y < n; ++y) {
    const double fy = static_cast<double>(y) * cy / n;
    const int j = static_cast<int>(fy);
    double v = fy - j;
    v = v * v * (3 - 2 * v);
    for (int x = 0; x < n; ++x) {
      const double fx = static_cast<double>(x) * cx / n;
      const int i = static_cast<int>(fx);
      double u = fx - i;
      u = u * u * (3 - 2 * u);
      auto L = [&](int a, int b) { return lat[static_cast<size_t>(b % cy) * cx + a % cx]; };
      const double top = (1 - u) * L(i, j) + u * L(i + 1, j);
      const double bot = (1 - u) * L(i, j + 1) + u * L(i + 1, j + 1);
      out.at<float>(y, x) = static_cast<float>((1 - v) * top + v * bot);
    }
  }
  return out;
}

// Multiplies the image's brightness by (1 + amount * noise).
void Modulate(cv::Mat& img, const cv::Mat& noise, double amount) {
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double m = 1 + amount * noise.at<float>(y, x);
      auto& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(p[c] * m);
    }
}

// Grass seen from above: soil and thatch under three layers of blades, the lower ones in the
// shade of the upper ones. `cover` scales the number of blades.
void DrawBlades(cv::Mat& img, Rng& r, double px_per_m, const Hsv& live, const Hsv& dead,
                double dead_fraction, const std::array<double, 3>& jit, double length_m,
                double cover) {
  const int n = img.rows;
  img.setTo(Rgb8({35, 0.45, 0.14}));
  Modulate(img, TileNoise(n, 16, r), 0.35);
  const double len_px = std::max(3.0, length_m * px_per_m);
  const double width_px = std::max(1.0, 0.0025 * px_per_m);
  const int thick = std::max(1, static_cast<int>(std::lround(width_px)));
  const double total = cover * 2.4 * n * n / (len_px * width_px * 1.3);
  const double layer_value[3] = {0.45, 0.72, 1.0};
  const double layer_share[3] = {0.35, 0.35, 0.30};
  for (int layer = 0; layer < 3; ++layer) {
    const int count = static_cast<int>(total * layer_share[layer]);
    for (int k = 0; k < count; ++k) {
      const double x = r.Uniform(0, n), y = r.Uniform(0, n);
      const double th = r.Uniform(0, 2 * kPi);
      const double len = len_px * r.Uniform(0.6, 1.3);
      const bool is_dead = r.Uniform() < dead_fraction;
      const Hsv c = Jitter(r, is_dead ? dead : live, jit);
      const cv::Scalar base = Rgb8(Scaled(c, 0.78 * layer_value[layer]));
      const cv::Scalar tip = Rgb8(Scaled(c, 1.12 * layer_value[layer]));
      const double dx = std::cos(th) * len, dy = std::sin(th) * len;
      Wrapped(n, x, y, len, [&](double ox, double oy) {
        const cv::Point p0 = P(x + ox, y + oy), p1 = P(x + ox + dx / 2, y + oy + dy / 2);
        const cv::Point p2 = P(x + ox + dx, y + oy + dy);
        cv::line(img, p0, p1, base, thick + 1, cv::LINE_AA, kShift);
        cv::line(img, p1, p2, tip, thick, cv::LINE_AA, kShift);
      });
    }
  }
}

// Leaves: ellipses with a darker rim and midrib and a lit half. `density` is the fraction of
// the tile they cover (leaf litter), or with `layers` > 1 the cover of each of that many layers
// drawn bottom-up, the lower ones darker (foliage). `decayed` leaves (a fifth) are brown.
void DrawLeaves(cv::Mat& img, Rng& r, double px_per_m, const Hsv& leaf,
                const std::array<double, 3>& jit, double length_m, double density,
                bool decayed_too = true, int layers = 1) {
  const int n = img.rows;
  const double a_px = std::max(2.0, length_m * px_per_m / 2);
  const double area = kPi * a_px * a_px * 0.45;
  const double d = std::min(0.97, std::max(0.0, density));
  const int per_layer = static_cast<int>(-std::log(1 - d) * n * n / area);
  const Hsv decayed = {24, 0.45, 0.26};
  for (int k = 0; k < per_layer * layers; ++k) {
    const double layer_value = layers == 1 ? 1.0 : 0.45 + 0.55 * (k / per_layer) / (layers - 1.0);
    const double x = r.Uniform(0, n), y = r.Uniform(0, n);
    const double ang = r.Uniform(0, 360);
    const double a = a_px * r.Uniform(0.65, 1.35), b = a * r.Uniform(0.35, 0.6);
    const Hsv c =
        Scaled(Jitter(r, decayed_too && r.Uniform() < 0.2 ? decayed : leaf, jit), layer_value);
    const cv::Scalar fill = Rgb8(c), rim = Rgb8(Scaled(c, 0.6)), rib = Rgb8(Scaled(c, 0.72));
    const cv::Scalar lit = Rgb8(Scaled(c, 1.15));
    const double ca = std::cos(ang * kPi / 180), sa = std::sin(ang * kPi / 180);
    Wrapped(n, x, y, a + 2, [&](double ox, double oy) {
      const double cx = x + ox, cy = y + oy;
      const cv::Size axes(static_cast<int>(std::lround(a * kSub)),
                          static_cast<int>(std::lround(b * kSub)));
      cv::ellipse(img, P(cx, cy), axes, ang, 0, 360, fill, -1, cv::LINE_AA, kShift);
      const cv::Size half(static_cast<int>(std::lround(a * 0.8 * kSub)),
                          static_cast<int>(std::lround(b * 0.45 * kSub)));
      cv::ellipse(img, P(cx - sa * b * 0.35, cy + ca * b * 0.35), half, ang, 0, 360, lit, -1,
                  cv::LINE_AA, kShift);
      cv::ellipse(img, P(cx, cy), axes, ang, 0, 360, rim, 1, cv::LINE_AA, kShift);
      cv::line(img, P(cx - ca * a * 1.1, cy - sa * a * 1.1),
               P(cx + ca * a * 0.9, cy + sa * a * 0.9), rib, 1, cv::LINE_AA, kShift);
    });
  }
}

// Asphalt: binder and aggregate grain, stains, repair patches, cracks (all growing with age),
// and hay strewn in drifts.
void DrawAsphalt(cv::Mat& img, Rng& r, double px_per_m, const ClassLookSpec& look, double age,
                 double hay) {
  const int n = img.rows;
  const Hsv binder = {look.color_hsv[0], look.color_hsv[1] * (1 - 0.5 * age),
                      look.color_hsv[2] + age * (0.45 - look.color_hsv[2])};
  const auto base = HsvToSrgb(binder);
  // Grain: white noise blurred to the aggregate size.
  cv::Mat grain(n, n, CV_32F);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) grain.at<float>(y, x) = static_cast<float>(r.Normal());
  const double grain_px = std::max(0.5, look.feature_m * px_per_m / 2);
  {  // periodic blur: pad by wrapping, blur, crop
    const int pad = static_cast<int>(std::ceil(4 * grain_px)) + 1;
    cv::Mat big;
    cv::copyMakeBorder(grain, big, pad, pad, pad, pad, cv::BORDER_WRAP);
    cv::GaussianBlur(big, big, cv::Size(0, 0), grain_px, grain_px, cv::BORDER_REPLICATE);
    grain = big(cv::Rect(pad, pad, n, n)).clone();
  }
  cv::Scalar mean, sd;
  cv::meanStdDev(grain, mean, sd);
  grain = (grain - mean[0]) / std::max(1e-9, sd[0]);
  const cv::Mat stains = TileNoise(n, 6, r), blotch = TileNoise(n, 24, r);
  const double grain_amp = look.jitter_hsv[2] * (0.6 + 2.4 * age);
  img.create(n, n, CV_8UC3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double m = 1 + grain_amp * grain.at<float>(y, x) + 0.12 * stains.at<float>(y, x) +
                       0.05 * blotch.at<float>(y, x);
      auto& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(255 * base[c] * m);
    }
  // Exposed stones, more on old asphalt.
  const int stones = static_cast<int>((0.2 + age) * n * n / 400.0);
  for (int k = 0; k < stones; ++k) {
    const double x = r.Uniform(0, n), y = r.Uniform(0, n), rad = r.Uniform(0.6, 1.6) * grain_px;
    const Hsv c = {binder[0] + r.Normal(0, 10), binder[1] * 0.6,
                   Clamp01(binder[2] * r.Uniform(0.6, 1.9))};
    Wrapped(n, x, y, rad + 1, [&](double ox, double oy) {
      cv::circle(img, P(x + ox, y + oy), static_cast<int>(std::lround(rad * kSub)), Rgb8(c), -1,
                 cv::LINE_AA, kShift);
    });
  }
  // Repair patches of newer, darker asphalt.
  const int patches = static_cast<int>(std::floor(age * 2.5 * r.Uniform(0.5, 1.5)));
  for (int k = 0; k < patches; ++k) {
    const double x = r.Uniform(0, n), y = r.Uniform(0, n);
    const double w = r.Uniform(0.25, 0.7) * px_per_m, h = r.Uniform(0.2, 0.5) * px_per_m;
    const double ang = r.Uniform(0, 180);
    const Hsv c = {look.color_hsv[0], look.color_hsv[1], look.color_hsv[2] * r.Uniform(0.8, 1.1)};
    Wrapped(n, x, y, std::hypot(w, h), [&](double ox, double oy) {
      cv::RotatedRect rr(cv::Point2f(static_cast<float>(x + ox), static_cast<float>(y + oy)),
                         cv::Size2f(static_cast<float>(w), static_cast<float>(h)),
                         static_cast<float>(ang));
      cv::Point2f v[4];
      rr.points(v);
      std::vector<cv::Point> poly;
      for (auto& q : v) poly.push_back(P(q.x, q.y));
      // Translucent, so the grain shows through the newer asphalt.
      cv::Mat over = img.clone();
      cv::fillConvexPoly(over, poly, Rgb8(c), cv::LINE_AA, kShift);
      cv::addWeighted(img, 0.5, over, 0.5, 0, img);
      cv::polylines(img, poly, true, Rgb8(Scaled(binder, 0.45)), 1, cv::LINE_AA, kShift);
    });
  }
  // Cracks: wandering branching lines; some sealed with tar (wider, black).
  const double tile_m = n / px_per_m;
  const int cracks =
      static_cast<int>(std::lround(age * age * 7 * tile_m * tile_m / 9 * r.Uniform(0.7, 1.3)));
  for (int k = 0; k < cracks; ++k) {
    double x = r.Uniform(0, n), y = r.Uniform(0, n), th = r.Uniform(0, 2 * kPi);
    const double len = r.Uniform(0.3, 1.4) * px_per_m;
    const bool sealed = r.Uniform() < 0.3;
    const int thick = sealed ? std::max(2, static_cast<int>(0.008 * px_per_m)) : 1;
    const cv::Scalar c = Rgb8(sealed ? Hsv{binder[0], 0.2, 0.05} : Scaled(binder, 0.35));
    const double step = std::max(2.0, 0.02 * px_per_m);
    for (double s = 0; s < len; s += step) {
      const double nx = x + std::cos(th) * step, ny = y + std::sin(th) * step;
      Wrapped(n, x, y, step + 2, [&](double ox, double oy) {
        cv::line(img, P(x + ox, y + oy), P(nx + ox, ny + oy), c, thick, cv::LINE_AA, kShift);
      });
      x = std::fmod(nx + n, n), y = std::fmod(ny + n, n);
      th += r.Normal(0, 0.35);
    }
  }
  // Hay: thin golden stalks, in drifts.
  if (hay > 0) {
    const cv::Mat drift = TileNoise(n, 5, r);
    const double len_px = std::max(4.0, 0.09 * px_per_m);
    const double d = std::min(0.97, hay);
    const int count = static_cast<int>(-std::log(1 - d) * n * n / (len_px * 1.2) * 2);
    for (int k = 0; k < count; ++k) {
      const double x = r.Uniform(0, n), y = r.Uniform(0, n);
      const double keep =
          0.5 + 0.9 * drift.at<float>(static_cast<int>(y) % n, static_cast<int>(x) % n);
      const double u = r.Uniform();
      const double th = r.Uniform(0, 2 * kPi), len = len_px * r.Uniform(0.4, 1.6);
      const Hsv c = Jitter(r, look.alt_hsv, look.jitter_hsv);
      if (u > keep) continue;
      const double dx = std::cos(th) * len, dy = std::sin(th) * len;
      Wrapped(n, x, y, len, [&](double ox, double oy) {
        cv::line(img, P(x + ox, y + oy), P(x + ox + dx, y + oy + dy), Rgb8(c), 1, cv::LINE_AA,
                 kShift);
      });
    }
  }
}

// Foliage seen from outside: dark gaps (alt) under three layers of leaves (color).
cv::Mat FoliageTile(const ClassLookSpec& look, const AppearanceSpec& a, Rng& r, int n) {
  cv::Mat img(n, n, CV_8UC3);
  const double px_per_m = n / FoliageTileM(look);
  img.setTo(Rgb8(look.alt_hsv));
  Modulate(img, TileNoise(n, 12, r), 0.5);
  DrawLeaves(img, r, px_per_m, Live(look.color_hsv, a), look.jitter_hsv, look.feature_m, 0.55,
             false, 3);
  cv::Mat rgba;
  cv::cvtColor(img, rgba, cv::COLOR_RGB2RGBA);
  return rgba;
}

// Bark: plates between wavy vertical furrows (x across, y along the trunk), lichen (alt).
cv::Mat BarkTile(const ClassLookSpec& look, Rng& r, int n) {
  cv::Mat img(n, n, CV_8UC3);
  const double px_per_m = n / BarkTileM(look);
  const auto base = HsvToSrgb(look.color_hsv);
  const cv::Mat plates = TileNoise(n, 24, r, 6), grain = TileNoise(n, 96, r, 12),
                tone = TileNoise(n, 5, r, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double m = 1 + 0.35 * plates.at<float>(y, x) + 0.15 * grain.at<float>(y, x) +
                       0.15 * tone.at<float>(y, x);
      auto& p = img.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(255 * base[c] * m);
    }
  const double spacing_px = std::max(3.0, look.feature_m * px_per_m);
  const int furrows = static_cast<int>(2.0 * n / spacing_px);
  const cv::Scalar dark = Rgb8(Scaled(look.color_hsv, 0.3)),
                   mid = Rgb8(Scaled(look.color_hsv, 0.55));
  for (int k = 0; k < furrows; ++k) {
    double x = r.Uniform(0, n), y = r.Uniform(0, n);
    const double len = r.Uniform(0.2, 0.8) * n;
    const int thick = r.Uniform() < 0.4 ? 3 : 2;
    const double step = 4;
    for (double s = 0; s < len; s += step) {
      const double nx = x + r.Normal(0, 0.9), ny = y + step;
      Wrapped(n, x, y, step + 4, [&](double ox, double oy) {
        cv::line(img, P(x + ox, y + oy), P(nx + ox, ny + oy), dark, thick, cv::LINE_AA, kShift);
        cv::line(img, P(x + ox + thick, y + oy), P(nx + ox + thick, ny + oy), mid, 1, cv::LINE_AA,
                 kShift);
      });
      x = std::fmod(nx + n, n), y = std::fmod(ny + n, n);
    }
  }
  const cv::Mat clump = TileNoise(n, 4, r);
  const int spots = static_cast<int>(n * n / 300.0);
  for (int k = 0; k < spots; ++k) {
    const double x = r.Uniform(0, n), y = r.Uniform(0, n), rad = r.Uniform(0.004, 0.015) * px_per_m;
    const double u = r.Uniform();
    const Hsv c = Jitter(r, look.alt_hsv, look.jitter_hsv);
    if (u > clump.at<float>(static_cast<int>(y) % n, static_cast<int>(x) % n) - 0.1) continue;
    Wrapped(n, x, y, rad + 1, [&](double ox, double oy) {
      cv::circle(img, P(x + ox, y + oy), static_cast<int>(std::lround(rad * kSub)), Rgb8(c), -1,
                 cv::LINE_AA, kShift);
    });
  }
  cv::Mat rgba;
  cv::cvtColor(img, rgba, cv::COLOR_RGB2RGBA);
  return rgba;
}

// The ground tile of one class look.
cv::Mat GroundTile(const ClassLookSpec& look, const AppearanceSpec& a, Rng& r, int n) {
  cv::Mat img(n, n, CV_8UC3);
  const double px_per_m = n / look.tile_m;
  const auto& grass = a.classes.grass;
  if (look.texture == "asphalt") {
    DrawAsphalt(img, r, px_per_m, look, a.pavement_age, a.hay_on_pavement);
  } else if (look.texture == "leaf-litter") {
    // Thin, half-dead grass under the leaves (alt_hsv), then the leaves (color_hsv).
    DrawBlades(img, r, px_per_m, Live(look.alt_hsv, a), grass.alt_hsv,
               std::min(1.0, a.dead_grass + 0.35), grass.jitter_hsv, grass.feature_m, 0.7);
    DrawLeaves(img, r, px_per_m, look.color_hsv, look.jitter_hsv, look.feature_m, a.leaf_density);
  } else {
    DrawBlades(img, r, px_per_m, Live(look.color_hsv, a), look.alt_hsv, a.dead_grass,
               look.jitter_hsv, look.feature_m, 1.0);
  }
  cv::Mat rgba;
  cv::cvtColor(img, rgba, cv::COLOR_RGB2RGBA);
  return rgba;
}

// Tileable value noise volume, n^3 texels, 4 channels with 4, 8, 16, 32 lattice cells across.
std::vector<uint8_t> Noise3d(int n, Rng& r) {
  std::vector<uint8_t> out(static_cast<size_t>(n) * n * n * 4);
  for (int ch = 0; ch < 4; ++ch) {
    const int cells = 4 << ch;
    std::vector<double> lat(static_cast<size_t>(cells) * cells * cells);
    for (auto& v : lat) v = r.Uniform();
    auto L = [&](int i, int j, int k) {
      return lat[(static_cast<size_t>(k % cells) * cells + j % cells) * cells + i % cells];
    };
    auto smooth = [](double t) { return t * t * (3 - 2 * t); };
    for (int z = 0; z < n; ++z) {
      const double fz = static_cast<double>(z) * cells / n;
      const int k = static_cast<int>(fz);
      const double w = smooth(fz - k);
      for (int y = 0; y < n; ++y) {
        const double fy = static_cast<double>(y) * cells / n;
        const int j = static_cast<int>(fy);
        const double v = smooth(fy - j);
        for (int x = 0; x < n; ++x) {
          const double fx = static_cast<double>(x) * cells / n;
          const int i = static_cast<int>(fx);
          const double u = smooth(fx - i);
          auto bil = [&](int kk) {
            return (1 - v) * ((1 - u) * L(i, j, kk) + u * L(i + 1, j, kk)) +
                   v * ((1 - u) * L(i, j + 1, kk) + u * L(i + 1, j + 1, kk));
          };
          const double val = (1 - w) * bil(k) + w * bil(k + 1);
          out[((static_cast<size_t>(z) * n + y) * n + x) * 4 + ch] =
              static_cast<uint8_t>(std::lround(255 * Clamp01(val)));
        }
      }
    }
  }
  return out;
}

LookColors Colors(const ClassLookSpec& l, bool live, const AppearanceSpec& a) {
  LookColors c;
  c.base = HsvToLinear(live ? Live(l.color_hsv, a) : l.color_hsv);
  c.alt = HsvToLinear(l.alt_hsv);
  for (int k = 0; k < 3; ++k) c.jitter[k] = static_cast<float>(l.jitter_hsv[k]);
  c.feature_m = static_cast<float>(l.feature_m);
  return c;
}

}  // namespace

std::array<float, 3> HsvToLinear(const std::array<double, 3>& hsv) {
  const auto s = HsvToSrgb(hsv);
  return {static_cast<float>(SrgbToLinear(s[0])), static_cast<float>(SrgbToLinear(s[1])),
          static_cast<float>(SrgbToLinear(s[2]))};
}

GroundVariation MakeGroundVariation(const HeightField& g, uint64_t seed) {
  GroundVariation v;
  v.x0 = g.x0 - g.cell / 2;
  v.y0 = g.y0 - g.cell / 2;
  const double w = g.nx * g.cell, h = g.ny * g.cell;
  const int cols = std::max(2, static_cast<int>(std::ceil(w / v.cell_m)));
  const int rows = std::max(2, static_cast<int>(std::ceil(h / v.cell_m)));
  // Smooth noise: periodic value noise on a square tile covering the field, octaves summed.
  const int n = std::max(cols, rows);
  Rng r(seed, "scenes.appearance.variation");
  auto octaves = [&](std::initializer_list<std::pair<double, double>> scales) {
    cv::Mat acc = cv::Mat::zeros(n, n, CV_32F);
    for (const auto& [cell_m, amp] : scales) {
      const int cells = std::max(2, static_cast<int>(std::lround(n * v.cell_m / cell_m)));
      acc += amp * TileNoise(n, cells, r);
    }
    return acc;
  };
  const cv::Mat bright = octaves({{6.0, 0.6}, {2.0, 0.3}, {0.7, 0.15}});
  const cv::Mat blend = octaves({{3.0, 1.0}, {1.0, 0.4}});
  const cv::Mat dry = octaves({{4.0, 0.8}, {1.5, 0.4}});
  // Stem thickets: the region map, averaged over each variation cell and blurred a little.
  cv::Mat thicket = cv::Mat::zeros(rows, cols, CV_32F), count = cv::Mat::zeros(rows, cols, CV_32F);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int c = std::min(cols - 1, static_cast<int>((i * g.cell + g.cell / 2) / v.cell_m));
      const int rr = std::min(rows - 1, static_cast<int>((j * g.cell + g.cell / 2) / v.cell_m));
      const uint8_t rc = g.region_class[static_cast<size_t>(j) * g.nx + i];
      const bool stems = rc == static_cast<uint8_t>(TerrainClass::kVegSoft) ||
                         rc == static_cast<uint8_t>(TerrainClass::kBramble);
      thicket.at<float>(rr, c) += stems ? 1.0f : 0.0f;
      count.at<float>(rr, c) += 1.0f;
    }
  thicket /= cv::max(count, 1.0f);
  cv::GaussianBlur(thicket, thicket, cv::Size(0, 0), 1.0, 1.0, cv::BORDER_REPLICATE);
  v.rgba.create(rows, cols, CV_8UC4);
  auto u8 = [](double x) { return static_cast<uint8_t>(std::lround(255 * Clamp01(x))); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      auto& p = v.rgba.at<cv::Vec4b>(j, i);
      p[0] = u8(0.5 + 0.5 * bright.at<float>(j, i));
      p[1] = u8(0.5 + 0.5 * blend.at<float>(j, i));
      p[2] = u8(std::min(1.0f, 1.3f * thicket.at<float>(j, i)));
      p[3] = u8(1.5 * dry.at<float>(j, i) - 0.2);
    }
  return v;
}

LocaleTextures GenerateTextures(const AppearanceSpec& a, uint64_t seed) {
  LocaleTextures t;
  const int n = a.texture_px;
  const ClassLookSpec* ground[3] = {&a.classes.grass, &a.classes.grass_leaves, &a.classes.pavement};
  for (int c = 0; c < 3; ++c) {
    Rng r(seed, "scenes.appearance.ground", static_cast<uint64_t>(c));
    t.ground[c] = GroundTile(*ground[c], a, r, n);
    t.ground_tile_m[c] = static_cast<float>(ground[c]->tile_m);
  }
  const int no = std::max(64, n / 2);
  {
    Rng r(seed, "scenes.appearance.objects", 0);
    t.objects[0] = FoliageTile(a.classes.bush, a, r, no);
    t.objects[1] = FoliageTile(a.classes.canopy, a, r, no);
    t.objects[2] = BarkTile(a.classes.tree_big, r, no);
    t.object_tile_m = {static_cast<float>(FoliageTileM(a.classes.bush)),
                       static_cast<float>(FoliageTileM(a.classes.canopy)),
                       static_cast<float>(BarkTileM(a.classes.tree_big))};
  }
  Rng nr(seed, "scenes.appearance.noise3d");
  t.noise3d = Noise3d(t.noise_px, nr);
  const auto& cl = a.classes;
  t.looks[static_cast<int>(TerrainClass::kGrass)] = Colors(cl.grass, true, a);
  t.looks[static_cast<int>(TerrainClass::kGrassLeaves)] = Colors(cl.grass_leaves, false, a);
  t.looks[static_cast<int>(TerrainClass::kPavement)] = Colors(cl.pavement, false, a);
  t.looks[static_cast<int>(TerrainClass::kVegSoft)] = Colors(cl.veg_soft, true, a);
  t.looks[static_cast<int>(TerrainClass::kBramble)] = Colors(cl.bramble, false, a);
  t.looks[static_cast<int>(TerrainClass::kBush)] = Colors(cl.bush, true, a);
  t.looks[static_cast<int>(TerrainClass::kTreeBig)] = Colors(cl.tree_big, false, a);
  t.looks[scenarios::kNumClasses] = Colors(cl.canopy, true, a);
  // Bramble canes are reddish; their young shoots and leaves (alt) are live green.
  t.looks[static_cast<int>(TerrainClass::kBramble)].alt = HsvToLinear(Live(cl.bramble.alt_hsv, a));
  return t;
}

}  // namespace lagr::scenes
