#include "perception/gabor.h"

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "core/parallel.h"

namespace lagr::perception {

double GaborWavelength(int s) { return 3.0 * std::pow(std::sqrt(2.0), s); }
double GaborOrientation(int k) { return k * std::numbers::pi / kGaborOrientations; }

namespace {

constexpr double kSigmaPerLambda = 0.56, kGamma = 0.5;
constexpr int kFilters = kGaborScales * kGaborOrientations;

struct Kernel {
  cv::Mat even, odd;  // CV_32F
};

Kernel MakeKernel(int s, int k) {
  const double lambda = GaborWavelength(s), sigma = kSigmaPerLambda * lambda;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  const cv::Size size(2 * r + 1, 2 * r + 1);
  const double theta = GaborOrientation(k);
  Kernel g{cv::getGaborKernel(size, sigma, theta, lambda, kGamma, 0, CV_64F),
           cv::getGaborKernel(size, sigma, theta, lambda, kGamma, std::numbers::pi / 2, CV_64F)};
  // The envelope alone (psi such that cos = 1 everywhere is not available): a zero-frequency
  // kernel with an infinite wavelength has the same Gaussian.
  const cv::Mat env = cv::getGaborKernel(size, sigma, theta, 1e12, kGamma, 0, CV_64F);
  const double norm = cv::sum(env)[0];
  // Zero-mean even part: the DC response of a cosine kernel is removed with the envelope's shape.
  g.even -= env * (cv::sum(g.even)[0] / norm);
  g.even /= norm;
  g.odd /= norm;
  g.even.convertTo(g.even, CV_32F);
  g.odd.convertTo(g.odd, CV_32F);
  return g;
}

class GaborBank final : public PatchFeatures {
 public:
  GaborBank(int size, bool rgb) : size_(size), rgb_(rgb), rgb_part_(MakeMeanRgb(size)) {
    if (size < 2) throw std::invalid_argument("gabor features: patch size must be >= 2");
    for (int s = 0; s < kGaborScales; ++s)
      for (int k = 0; k < kGaborOrientations; ++k) kernels_.push_back(MakeKernel(s, k));
  }
  std::string Name() const override { return rgb_ ? "gabor_rgb" : "gabor"; }
  int Dim() const override { return 2 * kFilters + (rgb_ ? 3 : 0); }
  int PatchSize() const override { return size_; }
  std::vector<std::vector<double>> Compute(const cv::Mat& image, std::span<const cv::Point> centres,
                                           int threads) const override;

 private:
  int size_;
  bool rgb_;
  std::unique_ptr<PatchFeatures> rgb_part_;
  std::vector<Kernel> kernels_;
};

std::vector<std::vector<double>> GaborBank::Compute(const cv::Mat& image,
                                                    std::span<const cv::Point> centres,
                                                    int threads) const {
  CheckPatches(image, centres, size_);
  std::vector<std::vector<double>> rows(centres.size(), std::vector<double>(Dim()));
  if (centres.empty()) return rows;
  cv::Mat gray;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(gray, CV_32F, 1.0 / 255);
  const double n = double(size_) * size_;
  core::ParallelFor(kFilters, threads, [&](int64_t f, int) {
    cv::Mat re, im, mag, sum, sqsum;
    cv::filter2D(gray, re, CV_32F, kernels_[f].even, {-1, -1}, 0, cv::BORDER_REFLECT_101);
    cv::filter2D(gray, im, CV_32F, kernels_[f].odd, {-1, -1}, 0, cv::BORDER_REFLECT_101);
    cv::magnitude(re, im, mag);
    cv::integral(mag, sum, sqsum, CV_64F, CV_64F);
    for (size_t i = 0; i < centres.size(); ++i) {
      const cv::Rect r = PatchRect(centres[i], size_);
      auto box = [&](const cv::Mat& m) {
        return m.at<double>(r.y + r.height, r.x + r.width) - m.at<double>(r.y, r.x + r.width) -
               m.at<double>(r.y + r.height, r.x) + m.at<double>(r.y, r.x);
      };
      const double mean = box(sum) / n;
      rows[i][2 * f] = mean;
      rows[i][2 * f + 1] = std::sqrt(std::max(0.0, box(sqsum) / n - mean * mean));
    }
  });
  if (rgb_) {
    const auto c = rgb_part_->Compute(image, centres, threads);
    for (size_t i = 0; i < centres.size(); ++i)
      for (int k = 0; k < 3; ++k) rows[i][2 * kFilters + k] = c[i][k];
  }
  return rows;
}

}  // namespace

std::unique_ptr<PatchFeatures> MakeGabor(int patch_px, bool with_rgb) {
  return std::make_unique<GaborBank>(patch_px, with_rgb);
}

}  // namespace lagr::perception
