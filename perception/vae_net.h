#pragma once
// The convolutional VAE of thesis §6.1 (SPEC.md §8) in libtorch, behind a header free of torch:
// only perception/vae_net.cc compiles against libtorch, as the plugin lagr_vae_torch that the
// host side (perception/vae_plugin.cc) loads with dlopen when the first VaeNet is made. Without
// the plugin, VaeNet's constructor, DecoderFormsMaxDifference and MeasureGemmGflops throw
// std::runtime_error ("VAE features need the libtorch plugin: PATH not found").
//
// Network (28 x 28 x 3 patches, values in [0, 1]):
//   inference  conv 32 (3x3, stride 2, pad 1) ReLU -> conv 64 (3x3, stride 2, pad 1) ReLU ->
//              dense to 2 x 50 = mean and log-variance of the latent;
//   generative dense 50 -> 7*7*32 ReLU -> transposed conv 64 (3x3, stride 2) ReLU ->
//              transposed conv 32 (3x3, stride 2) ReLU -> transposed conv 3 (3x3, stride 1) =
//              logits of the 3-channel output.
// Loss: the single-sample ELBO of the TensorFlow tutorial the thesis modified: one z = mean +
// exp(logvar / 2) * eps per patch, -[log p(x|z) + log p(z) - log q(z|x)] with log p(x|z) the
// negative sigmoid cross-entropy summed over the pixels, averaged over the batch. Adam.
//
// Determinism (same data, options and seed -> byte-identical weights at any thread count):
// torch runs single-threaded inside each of our workers (core::ParallelFor). A batch is split
// into `grad_chunks` fixed chunks; each chunk's gradient is computed by one worker
// (torch::autograd::grad, nothing accumulated in place) and the chunks are summed in chunk order
// on the calling thread before the Adam step. Random numbers (eps, batch order) come from
// core::Rng; torch's generator only draws the initial weights (torch::manual_seed(seed)).
// Encoding likewise runs fixed chunks of patches, one worker each.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace lagr::perception {

struct VaeConfig {
  int patch_px = 28;  ///< side of the patches (a multiple of 4)
  int channels = 3;   ///< 3: RGB
  int latent = 50;    ///< latent dimension (= feature length)
  bool operator==(const VaeConfig&) const = default;
};

struct VaeTrainOptions {
  int epochs = 10;
  int batch = 100;
  double learning_rate = 1e-4;  ///< Adam
  /// Fixed chunks of each batch whose gradients are computed in parallel and summed in order;
  /// part of the result (unlike `threads`).
  int grad_chunks = 2;
  /// Memory format of the activations and conv weights: true = channels-last (NHWC, oneDNN's
  /// fast path); false = the naive contiguous NCHW version (benchmark reference).
  bool channels_last = true;
  /// Parallel chunks (false: one backward over the whole batch with torch's own intra-op
  /// threads = `threads`, not deterministic across thread counts; benchmark reference only).
  bool chunked = true;
  int threads = 0;  ///< 0: all cores
  uint64_t seed = 1;
  /// Called on the calling thread after every batch: (batches done, batches in all, loss).
  std::function<void(int64_t, int64_t, double)> on_batch;
};

/// Patches as bytes: n x patch_px x patch_px x channels, row-major, channels in R, G, B order.
struct PatchBytes {
  int64_t n = 0;
  std::vector<uint8_t> data;
};

class VaeNet {
 public:
  /// Fresh weights drawn with torch::manual_seed(seed).
  VaeNet(const VaeConfig& config, uint64_t seed);
  ~VaeNet();
  VaeNet(VaeNet&&) noexcept;
  VaeNet& operator=(VaeNet&&) noexcept;

  const VaeConfig& config() const;
  /// Trains on `patches`; returns the mean loss of every epoch. Throws std::invalid_argument
  /// for patches of another size or fewer patches than one batch.
  std::vector<double> Train(const PatchBytes& patches, const VaeTrainOptions& opt);
  /// Mean of the latent, n x latent, row-major (float).
  std::vector<float> Encode(const PatchBytes& patches, int threads) const;
  /// Decoded latent means as patches (sigmoid of the output logits, rounded to bytes).
  PatchBytes Reconstruct(const PatchBytes& patches, int threads) const;
  /// Mean ELBO loss of `patches` with eps drawn from core::Rng(seed, "vae-eval").
  double Loss(const PatchBytes& patches, uint64_t seed, int threads) const;

  /// The parameters serialised by torch::save (a list of tensors in module order).
  std::string SerializeParameters() const;
  /// Replaces the parameters by those of SerializeParameters(); throws std::runtime_error
  /// when the bytes are no such archive or the tensors do not fit the architecture.
  void DeserializeParameters(const std::string& bytes);
  /// Raw bytes of every parameter in order (for identity checks).
  std::string ParameterBytes() const;

  /// Forward + backward FLOPs of one patch (multiply-adds count 2), from the layer shapes.
  double TrainFlopsPerPatch() const;
  /// Forward FLOPs of the inference network for one patch.
  double EncodeFlopsPerPatch() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// For tests: the largest absolute difference between the decoder's channels-last form (its
/// transposed convolutions computed as ordinary ones) and torch's ConvTranspose2d, on random
/// latents through a fresh net of `seed`.
double DecoderFormsMaxDifference(uint64_t seed);

/// Measured GEMM rate of this machine through torch (float matrix product of n x n, `threads`
/// intra-op threads), GFLOP/s.
double MeasureGemmGflops(int n, int threads, double min_seconds);

}  // namespace lagr::perception
