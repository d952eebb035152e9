#pragma once
// Features of square image patches (thesis §6.1, SPEC.md §8): the exteroceptive side of the
// classifier. A patch is `PatchSize()` px square, centred on an integer pixel c: its top-left
// pixel is c - PatchSize() / 2 in both axes (an even size has one more pixel before the centre
// than after it). Every extractor maps one patch to one fixed-length row; rows are in the order
// of the centres given and do not depend on the thread count.
//
// Extractors, all reached through MakePatchFeatures: "rgb" (mean R, G, B in [0, 1], 3-D; here),
// "gabor" (144-D) and "gabor_rgb" (147-D) of perception/gabor.h, "vae" (the latent mean, 50-D)
// of perception/vae.h.
#include <memory>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lagr::perception {

class PatchFeatures {
 public:
  virtual ~PatchFeatures() = default;
  /// The name it is selected by ("rgb", ...).
  virtual std::string Name() const = 0;
  /// Length of every row.
  virtual int Dim() const = 0;
  /// Side of the patches, px.
  virtual int PatchSize() const = 0;
  /// One row of Dim() values per centre, for the patches of `image` (CV_8UC3, BGR) centred on
  /// `centres`. Throws std::invalid_argument for another image type or a patch that is not
  /// wholly inside the image (see PatchInside).
  virtual std::vector<std::vector<double>> Compute(const cv::Mat& image,
                                                   std::span<const cv::Point> centres,
                                                   int threads) const = 0;
};

/// True when the `size` px patch centred on `c` lies wholly inside an image of `image_size`.
bool PatchInside(cv::Size image_size, cv::Point c, int size);
/// The patch's rectangle (top-left c - size / 2).
cv::Rect PatchRect(cv::Point c, int size);
/// Throws std::invalid_argument naming the first offending centre when `image` is not CV_8UC3
/// or a patch is not wholly inside it.
void CheckPatches(const cv::Mat& image, std::span<const cv::Point> centres, int size);

/// Mean of R, G and B over the patch, each in [0, 1] (the thesis's colour baseline).
std::unique_ptr<PatchFeatures> MakeMeanRgb(int patch_px = 28);

struct PatchFeatureOptions {
  int patch_px = 28;      ///< patch side (rgb, gabor, gabor_rgb; the VAE's is its model's)
  std::string vae_model;  ///< "vae": the model file (lagrsim train-vae)
};

/// The names MakePatchFeatures accepts: rgb, gabor, gabor_rgb, vae.
const std::vector<std::string>& PatchFeatureNames();
/// The extractor called `name`. Throws std::invalid_argument listing the valid names for an
/// unknown one, or for "vae" without opt.vae_model or with a patch_px other than the model's;
/// a model file that cannot be read throws as LoadVaeModel does.
std::unique_ptr<PatchFeatures> MakePatchFeatures(const std::string& name,
                                                 const PatchFeatureOptions& opt = {});

}  // namespace lagr::perception
