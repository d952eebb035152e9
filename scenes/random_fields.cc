#include "scenes/random_fields.h"

#include <algorithm>
#include <cmath>

namespace lagr::scenes {
namespace {

constexpr double kPi = 3.14159265358979323846;

// White Gaussian noise on a px x py grid (drawn row by row from `rng`), multiplied in the
// frequency domain by gain(kx, ky) (cycles/m on cells of `cell` m), cropped to nx x ny.
template <class Gain>
cv::Mat FilteredNoise(core::Rng& rng, int nx, int ny, int px, int py, double cell, Gain gain) {
  cv::Mat noise(py, px, CV_64F);
  for (int j = 0; j < py; ++j)
    for (int i = 0; i < px; ++i) noise.at<double>(j, i) = rng.Normal();
  cv::Mat spec;
  cv::dft(noise, spec, cv::DFT_COMPLEX_OUTPUT);
  for (int j = 0; j < py; ++j) {
    const double ky = (j <= py / 2 ? j : j - py) / (py * cell);
    for (int i = 0; i < px; ++i) {
      const double kx = (i <= px / 2 ? i : i - px) / (px * cell);
      const double g = gain(kx, ky);
      auto& c = spec.at<cv::Vec2d>(j, i);
      c[0] *= g;
      c[1] *= g;
    }
  }
  cv::Mat field;
  cv::idft(spec, field, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  return field(cv::Rect(0, 0, nx, ny)).clone();
}

}  // namespace

Wobble::Wobble(core::Rng& rng, double rms, double wavelength) : step_(wavelength / 16) {
  const int sigma = 4, half = 3 * sigma;
  const int n = static_cast<int>(std::ceil(2 * kSpan / step_)) + 1;
  std::vector<double> white(static_cast<size_t>(n + 2 * half));
  for (auto& w : white) w = rng.Normal();
  std::vector<double> kernel(2 * half + 1);
  double energy = 0;
  for (int k = -half; k <= half; ++k) {
    kernel[k + half] = std::exp(-0.5 * k * k / (sigma * sigma));
    energy += kernel[k + half] * kernel[k + half];
  }
  const double gain = rms / std::sqrt(energy);
  v_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    double acc = 0;
    for (int k = 0; k <= 2 * half; ++k) acc += kernel[k] * white[i + k];
    v_[i] = gain * acc;
  }
}

double Wobble::operator()(double u) const {
  const double f = std::clamp((u + kSpan) / step_, 0.0, static_cast<double>(v_.size() - 1));
  const size_t i = std::min(static_cast<size_t>(f), v_.size() - 2);
  const double t = f - i;
  return (1 - t) * v_[i] + t * v_[i + 1];
}

cv::Mat RoughnessField(core::Rng& rng, int nx, int ny, double cell, double w, double n_lo,
                       double n_hi, double rms) {
  const int px = cv::getOptimalDFTSize(nx), py = cv::getOptimalDFTSize(ny);
  cv::Mat field = FilteredNoise(rng, nx, ny, px, py, cell, [&](double kx, double ky) {
    const double k = std::hypot(kx, ky);
    return (k >= n_lo && k <= n_hi) ? std::pow(k, -(w + 1) / 2) : 0.0;
  });
  cv::Scalar mean, sd;
  cv::meanStdDev(field, mean, sd);
  if (sd[0] > 0) field = (field - mean[0]) * (rms / sd[0]);
  return field;
}

cv::Mat BlobField(core::Rng& rng, int nx, int ny, double cell, double length) {
  const int pad = static_cast<int>(std::ceil(2 * length / cell));
  const int px = cv::getOptimalDFTSize(nx + pad), py = cv::getOptimalDFTSize(ny + pad);
  const double sigma = length / 2;
  cv::Mat field = FilteredNoise(rng, nx, ny, px, py, cell, [&](double kx, double ky) {
    return std::exp(-2 * kPi * kPi * sigma * sigma * (kx * kx + ky * ky));
  });
  cv::Scalar mean, sd;
  cv::meanStdDev(field, mean, sd);
  if (sd[0] > 0) field = (field - mean[0]) / sd[0];
  return field;
}

double UpperQuantile(double q) {
  double lo = -9, hi = 9;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace lagr::scenes
