#include "perception/patch_features.h"

#include <stdexcept>

#include "core/parallel.h"
#include "perception/gabor.h"
#include "perception/vae.h"

namespace lagr::perception {

bool PatchInside(cv::Size image_size, cv::Point c, int size) {
  const cv::Rect r = PatchRect(c, size);
  return r.x >= 0 && r.y >= 0 && r.x + r.width <= image_size.width &&
         r.y + r.height <= image_size.height;
}

cv::Rect PatchRect(cv::Point c, int size) { return {c.x - size / 2, c.y - size / 2, size, size}; }

void CheckPatches(const cv::Mat& image, std::span<const cv::Point> centres, int size) {
  if (image.type() != CV_8UC3) throw std::invalid_argument("patch features: image is not CV_8UC3");
  for (size_t i = 0; i < centres.size(); ++i) {
    if (!PatchInside(image.size(), centres[i], size)) {
      throw std::invalid_argument("patch features: patch " + std::to_string(i) + " centred on (" +
                                  std::to_string(centres[i].x) + ", " +
                                  std::to_string(centres[i].y) + ") is not wholly inside the " +
                                  std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                                  " image");
    }
  }
}

namespace {

class MeanRgb final : public PatchFeatures {
 public:
  explicit MeanRgb(int size) : size_(size) {
    if (size < 1) throw std::invalid_argument("rgb features: patch size must be >= 1");
  }
  std::string Name() const override { return "rgb"; }
  int Dim() const override { return 3; }
  int PatchSize() const override { return size_; }
  std::vector<std::vector<double>> Compute(const cv::Mat& image, std::span<const cv::Point> centres,
                                           int threads) const override {
    CheckPatches(image, centres, size_);
    std::vector<std::vector<double>> rows(centres.size());
    core::ParallelFor(static_cast<int64_t>(centres.size()), threads, [&](int64_t i, int) {
      const cv::Rect r = PatchRect(centres[i], size_);
      // Integer sums: exact, so the row does not depend on summation order.
      int64_t s[3] = {0, 0, 0};
      for (int v = r.y; v < r.y + r.height; ++v) {
        const cv::Vec3b* p = image.ptr<cv::Vec3b>(v);
        for (int u = r.x; u < r.x + r.width; ++u) {
          for (int k = 0; k < 3; ++k) s[k] += p[u][k];
        }
      }
      const double n = 255.0 * r.area();
      rows[i] = {s[2] / n, s[1] / n, s[0] / n};  // R, G, B
    });
    return rows;
  }

 private:
  int size_;
};

}  // namespace

std::unique_ptr<PatchFeatures> MakeMeanRgb(int patch_px) {
  return std::make_unique<MeanRgb>(patch_px);
}

const std::vector<std::string>& PatchFeatureNames() {
  static const std::vector<std::string> names = {"rgb", "gabor", "gabor_rgb", "vae"};
  return names;
}

std::unique_ptr<PatchFeatures> MakePatchFeatures(const std::string& name,
                                                 const PatchFeatureOptions& opt) {
  if (name == "rgb") return MakeMeanRgb(opt.patch_px);
  if (name == "gabor" || name == "gabor_rgb") return MakeGabor(opt.patch_px, name == "gabor_rgb");
  if (name == "vae") {
    if (opt.vae_model.empty())
      throw std::invalid_argument("patch features 'vae': no model file given (lagrsim train-vae)");
    auto f = MakeVaeFeatures(opt.vae_model);
    if (f->PatchSize() != opt.patch_px)
      throw std::invalid_argument(opt.vae_model + ": error: the VAE takes " +
                                  std::to_string(f->PatchSize()) + " px patches, not " +
                                  std::to_string(opt.patch_px));
    return f;
  }
  std::string valid;
  for (const auto& n : PatchFeatureNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown patch features '" + name + "'; valid: " + valid);
}

}  // namespace lagr::perception
