#pragma once
// The VAE patch features of thesis §6.1 (SPEC.md §8): training data from the logs, the model
// file, the feature extractor ("vae": the latent mean, 50-D) and the reconstruction figure.
// The network itself is perception/vae_net.h (libtorch).
//
// Model file (one file, written atomically): a YAML header (VaeModelInfo: format, version,
// architecture, seed, epochs, patches, ..., the size and FNV-1a hash of the weights), a line
// "...", then the torch::save archive of the parameters. Loading checks all of it and throws
// std::runtime_error "<file>: error: ..." for a missing, foreign, truncated or corrupt file.
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "core/config_io.h"
#include "perception/patch_features.h"
#include "perception/vae_net.h"
#include "triallog/trial_log.h"

namespace lagr::perception {

/// Where the training patches come from (thesis §6.1: 60,000 random patches from the left image
/// of 5 stops of each of the six non-test locales).
struct VaeDataOptions {
  /// Patches in all, spread evenly over the images. The thesis: 60,000; our default is reduced
  /// (docs/vae.md) so that training takes minutes.
  int64_t patches = 12000;
  int stops_per_locale = 5;     ///< stops drawn at random (seeded) from those with an image
  std::string camera = "left";  ///< the thesis: left only
  int patch_px = 28;
  uint64_t seed = 1;
};

/// One image the patches came from.
struct VaeImageSource {
  std::string locale, log_dir;
  int stop = 0;
  int64_t patches = 0;
};

struct VaeTrainingData {
  PatchBytes patches;  ///< RGB bytes, in image order then draw order
  std::vector<VaeImageSource> images;
};

/// Samples the training patches from `logs` (name, log) in the order given. Patch centres are
/// uniform over the positions where the patch lies wholly inside the image. Throws
/// std::runtime_error naming the logs when none has an image of `camera`.
VaeTrainingData SampleVaePatches(
    const std::vector<std::pair<std::string, triallog::TrialLog>>& logs, const VaeDataOptions& opt);

/// The RGB bytes of the patches of `image` (CV_8UC3, BGR) centred on `centres`.
PatchBytes ExtractPatchBytes(const cv::Mat& image, std::span<const cv::Point> centres, int size);

/// Header of a model file.
struct VaeModelInfo {
  std::string format = "lagrsim-vae";
  int version = 1;
  int patch_px = 28, channels = 3, latent = 50;
  std::vector<int> conv_filters = {32, 64};  ///< inference net (the generative one mirrors it)
  int kernel = 3, stride = 2, dense = 32;
  uint64_t seed = 1;
  int epochs = 0, batch = 100, grad_chunks = 2;
  double learning_rate = 1e-4;
  uint64_t patches = 0;            ///< training patches
  std::vector<double> epoch_loss;  ///< mean loss of each epoch
  uint64_t weights_bytes = 0;      ///< size of the archive after the header
  std::string weights_fnv1a;       ///< its 64-bit FNV-1a hash, hex
  template <class V>
  void Visit(V& v) {
    v.Field("format", format, {"lagrsim-vae", "", {}, true});
    v.Field("version", version, {"format version (1)", "", {}, true});
    v.Field("patch_px", patch_px, {"patch side", "px", core::Between(4, 1024)});
    v.Field("channels", channels, {"patch channels (3: RGB)", "", core::Between(3, 3)});
    v.Field("latent", latent, {"latent dimension", "", core::Between(1, 4096)});
    v.Field("conv_filters", conv_filters, {"filters of the two conv layers"});
    v.Field("kernel", kernel, {"conv kernel side", "px", core::Between(3, 3)});
    v.Field("stride", stride, {"conv stride", "", core::Between(2, 2)});
    v.Field("dense", dense, {"channels of the generative net's first map", ""});
    v.Field("seed", seed, {"seed of the weights, the patches and the training"});
    v.Field("epochs", epochs, {"training epochs"});
    v.Field("batch", batch, {"batch size"});
    v.Field("grad_chunks", grad_chunks, {"fixed gradient chunks per batch"});
    v.Field("learning_rate", learning_rate, {"Adam learning rate"});
    v.Field("patches", patches, {"training patches"});
    v.Field("epoch_loss", epoch_loss, {"mean loss of each epoch"});
    v.Field("weights_bytes", weights_bytes, {"bytes of the weights archive", "", {}, true});
    v.Field("weights_fnv1a", weights_fnv1a, {"FNV-1a hash of the weights archive", "", {}, true});
    v.Require(format == "lagrsim-vae", "format", "must be lagrsim-vae; got '" + format + "'");
    v.Require(version == 1, "version", "must be 1");
    v.Require(conv_filters == std::vector<int>{32, 64}, "conv_filters", "must be [32, 64]");
    v.Require(dense == 32, "dense", "must be 32");
  }
};

/// Writes `net` with `info` (its architecture and weight fields filled in here) to `path`.
void SaveVaeModel(const std::string& path, const VaeNet& net, VaeModelInfo info);
/// Reads a model file (see above).
std::pair<VaeNet, VaeModelInfo> LoadVaeModel(const std::string& path);

/// The "vae" extractor of a trained net: the latent mean (float, widened to double).
std::unique_ptr<PatchFeatures> MakeVaeFeatures(std::shared_ptr<const VaeNet> net);
/// The same, reading the model file.
std::unique_ptr<PatchFeatures> MakeVaeFeatures(const std::string& model_path);

/// Inputs (top row) above their reconstructions from the latent mean (bottom row), each patch
/// magnified `scale` times with a 2 px gap; BGR for cv::imencode.
cv::Mat ReconstructionFigure(const VaeNet& net, const PatchBytes& patches, int threads,
                             int scale = 4);

}  // namespace lagr::perception
