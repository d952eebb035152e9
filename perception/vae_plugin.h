#pragma once
// The libtorch VAE as a plugin (docs/vae.md): perception/vae_net.cc is built as the shared module
// lagr_vae_torch (the only code of ours that links libtorch) and the host, lagr_perception,
// loads it with dlopen the first time a VaeNet is made, so a lagrsim process that uses no VAE
// never maps libtorch. The two sides talk through the versioned C ABI below; no C++ exception
// crosses it (each call returns a status and an error string the host turns back into the
// exception the VaeNet API documents). The plugin carries its own copy of the stateless parts of
// lagr_core it uses (ParallelFor, Rng); nothing stateful is shared.
//
// Where the plugin is looked for: $LAGRSIM_VAE_PLUGIN when set (only there); otherwise the
// build tree's lagr_vae_torch (a compile definition), then liblagr_vae_torch.so next to the
// executable, then in ../lib of the executable's folder.
#include <stddef.h>
#include <stdint.h>

#include <string>
#include <vector>

extern "C" {

/// Bumped on every change of the structs or of the function table.
#define LAGR_VAE_ABI_VERSION 1u
/// The one exported symbol of the plugin: a LagrVaePluginEntry.
#define LAGR_VAE_PLUGIN_ENTRY "lagr_vae_plugin_api"

/// Status of every call that can fail; on failure *error is a message from the plugin
/// (free it with free_error).
enum LagrVaeStatus {
  LAGR_VAE_OK = 0,
  LAGR_VAE_INVALID_ARGUMENT = 1,  ///< the host throws std::invalid_argument
  LAGR_VAE_RUNTIME_ERROR = 2,     ///< the host throws std::runtime_error
  LAGR_VAE_CALLBACK_FAILED = 3,   ///< on_batch returned non-zero: the host rethrows its error
};

typedef struct LagrVaeNet LagrVaeNet;  ///< one network, owned by the plugin

typedef struct {
  int32_t patch_px, channels, latent;
} LagrVaeConfig;

/// Patches as in perception/vae_net.h's PatchBytes: n patches, `size` bytes in all.
typedef struct {
  int64_t n;
  const uint8_t* data;
  size_t size;
} LagrVaePatches;

/// perception::VaeTrainOptions; on_batch may be null; a non-zero return stops the training.
typedef struct {
  int32_t epochs, batch, grad_chunks, channels_last, chunked, threads;
  double learning_rate;
  uint64_t seed;
  int (*on_batch)(void* ctx, int64_t done, int64_t total, double loss);
  void* on_batch_ctx;
} LagrVaeTrainOptions;

/// Bytes allocated by the plugin (free with free_buffer).
typedef struct {
  char* data;
  size_t size;
} LagrVaeBuffer;

typedef struct {
  uint32_t abi_version;  ///< LAGR_VAE_ABI_VERSION of the plugin
  uint32_t struct_size;  ///< sizeof(LagrVaeApi) of the plugin
  void (*free_error)(char* error);
  void (*free_buffer)(LagrVaeBuffer* buffer);
  int (*create)(const LagrVaeConfig* config, uint64_t seed, LagrVaeNet** out, char** error);
  void (*destroy)(LagrVaeNet* net);
  /// epoch_loss: room for opt->epochs values.
  int (*train)(LagrVaeNet* net, const LagrVaePatches* patches, const LagrVaeTrainOptions* opt,
               double* epoch_loss, char** error);
  /// out: room for n x latent floats.
  int (*encode)(const LagrVaeNet* net, const LagrVaePatches* patches, int threads, float* out,
                char** error);
  /// out: room for patches->size bytes.
  int (*reconstruct)(const LagrVaeNet* net, const LagrVaePatches* patches, int threads,
                     uint8_t* out, char** error);
  int (*loss)(const LagrVaeNet* net, const LagrVaePatches* patches, uint64_t seed, int threads,
              double* out, char** error);
  int (*serialize)(const LagrVaeNet* net, LagrVaeBuffer* out, char** error);
  int (*deserialize)(LagrVaeNet* net, const char* bytes, size_t size, char** error);
  int (*parameter_bytes)(const LagrVaeNet* net, LagrVaeBuffer* out, char** error);
  double (*train_flops_per_patch)(const LagrVaeNet* net);
  double (*encode_flops_per_patch)(const LagrVaeNet* net);
  int (*decoder_forms_max_difference)(uint64_t seed, double* out, char** error);
  int (*measure_gemm_gflops)(int n, int threads, double min_seconds, double* out, char** error);
} LagrVaeApi;

/// The plugin's table for a host of `host_abi_version`, or null when it does not speak it.
typedef const LagrVaeApi* (*LagrVaePluginEntry)(uint32_t host_abi_version);

}  // extern "C"

namespace lagr::perception {

/// The plugin's function table, loaded on the first call (thread-safe). Throws
/// std::runtime_error naming the paths tried when it is missing or incompatible ("VAE features
/// need the libtorch plugin: ... not found"); later calls throw the same.
const LagrVaeApi& VaePlugin();

/// The paths VaePlugin() tries, in order.
std::vector<std::string> VaePluginCandidates();

}  // namespace lagr::perception
