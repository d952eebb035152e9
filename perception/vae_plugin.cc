// The host side of the VAE plugin (perception/vae_plugin.h): finding and loading
// lagr_vae_torch, and VaeNet (perception/vae_net.h) as calls through its C ABI. No torch here.
#include "perception/vae_plugin.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include "perception/vae_net.h"

namespace lagr::perception {

namespace {

namespace fs = std::filesystem;

constexpr const char* kPluginFile = "liblagr_vae_torch.so";

struct Loaded {
  const LagrVaeApi* api = nullptr;
  std::string error;
};

fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& p : v) s += (s.empty() ? "" : ", ") + p;
  return s;
}

// Opens `path` (RTLD_GLOBAL: libtorch and its BLAS join the global scope as when the
// executables linked them, so the plugin's lookup of openblas_set_num_threads finds it).
Loaded Open(const std::string& path) {
  const std::string head = "VAE features need the libtorch plugin: " + path;
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (!h) return {nullptr, head + ": cannot be loaded (" + std::string(dlerror()) + ")"};
  auto entry = reinterpret_cast<LagrVaePluginEntry>(dlsym(h, LAGR_VAE_PLUGIN_ENTRY));
  if (!entry) return {nullptr, head + ": incompatible (no " LAGR_VAE_PLUGIN_ENTRY " symbol)"};
  const LagrVaeApi* api = entry(LAGR_VAE_ABI_VERSION);
  if (!api || api->abi_version != LAGR_VAE_ABI_VERSION || api->struct_size != sizeof(LagrVaeApi))
    return {nullptr, head + ": incompatible (this lagrsim needs plugin ABI version " +
                         std::to_string(LAGR_VAE_ABI_VERSION) + ")"};
  return {api, ""};  // never unloaded: libtorch keeps threads and static state
}

Loaded Load() {
  const std::vector<std::string> paths = VaePluginCandidates();
  for (const auto& p : paths) {
    std::error_code ec;
    if (fs::exists(p, ec)) return Open(p);
  }
  return {nullptr, "VAE features need the libtorch plugin: " + Join(paths) +
                       " not found (build the lagr_vae_torch target, or set LAGRSIM_VAE_PLUGIN "
                       "to the plugin's path)"};
}

}  // namespace

std::vector<std::string> VaePluginCandidates() {
  const char* env = std::getenv("LAGRSIM_VAE_PLUGIN");
  if (env && *env) return {env};
  std::vector<std::string> paths;
#ifdef LAGR_VAE_PLUGIN_BUILD_PATH
  paths.push_back(LAGR_VAE_PLUGIN_BUILD_PATH);
#endif
  const fs::path dir = ExecutableDir();
  if (!dir.empty()) {
    paths.push_back((dir / kPluginFile).string());
    paths.push_back((dir.parent_path() / "lib" / kPluginFile).string());
  }
  return paths;
}

const LagrVaeApi& VaePlugin() {
  static const Loaded loaded = Load();
  if (!loaded.api) throw std::runtime_error(loaded.error);
  return *loaded.api;
}

// ---- VaeNet through the plugin ----

namespace {

// Throws the exception a status stands for, freeing the plugin's message.
void Check(const LagrVaeApi& api, int status, char* error) {
  if (status == LAGR_VAE_OK) return;
  const std::string msg = error ? error : "vae plugin: unknown error";
  if (error) api.free_error(error);
  if (status == LAGR_VAE_INVALID_ARGUMENT) throw std::invalid_argument(msg);
  throw std::runtime_error(msg);
}

// Runs f(&error), a call into the plugin returning a status, and throws on failure.
template <class F>
void Call(const LagrVaeApi& api, F&& f) {
  char* error = nullptr;
  const int status = f(&error);
  Check(api, status, error);
}

LagrVaePatches View(const PatchBytes& p) { return {p.n, p.data.data(), p.data.size()}; }

std::string Take(const LagrVaeApi& api, LagrVaeBuffer& b) {
  std::string s(b.data, b.size);
  api.free_buffer(&b);
  return s;
}

struct BatchContext {
  const std::function<void(int64_t, int64_t, double)>* fn;
  std::exception_ptr error;
};

int OnBatch(void* ctx, int64_t done, int64_t total, double loss) {
  auto* c = static_cast<BatchContext*>(ctx);
  try {
    (*c->fn)(done, total, loss);
    return 0;
  } catch (...) {
    c->error = std::current_exception();
    return 1;
  }
}

}  // namespace

struct VaeNet::Impl {
  const LagrVaeApi* api = nullptr;
  LagrVaeNet* net = nullptr;
  VaeConfig config;
  ~Impl() {
    if (net) api->destroy(net);
  }
};

VaeNet::VaeNet(const VaeConfig& config, uint64_t seed) : impl_(std::make_unique<Impl>()) {
  impl_->api = &VaePlugin();
  impl_->config = config;
  const LagrVaeConfig c{config.patch_px, config.channels, config.latent};
  Call(*impl_->api, [&](char** e) { return impl_->api->create(&c, seed, &impl_->net, e); });
}
VaeNet::~VaeNet() = default;
VaeNet::VaeNet(VaeNet&&) noexcept = default;
VaeNet& VaeNet::operator=(VaeNet&&) noexcept = default;

const VaeConfig& VaeNet::config() const { return impl_->config; }

std::vector<double> VaeNet::Train(const PatchBytes& patches, const VaeTrainOptions& opt) {
  BatchContext ctx{&opt.on_batch, nullptr};
  const LagrVaeTrainOptions o{opt.epochs,
                              opt.batch,
                              opt.grad_chunks,
                              opt.channels_last,
                              opt.chunked,
                              opt.threads,
                              opt.learning_rate,
                              opt.seed,
                              opt.on_batch ? OnBatch : nullptr,
                              &ctx};
  std::vector<double> loss(static_cast<size_t>(std::max(0, opt.epochs)));
  const LagrVaePatches p = View(patches);
  char* error = nullptr;
  const int status = impl_->api->train(impl_->net, &p, &o, loss.data(), &error);
  if (status == LAGR_VAE_CALLBACK_FAILED && ctx.error) {
    if (error) impl_->api->free_error(error);
    std::rethrow_exception(ctx.error);
  }
  Check(*impl_->api, status, error);
  return loss;
}

std::vector<float> VaeNet::Encode(const PatchBytes& patches, int threads) const {
  std::vector<float> out(
      static_cast<size_t>(std::max<int64_t>(0, patches.n) * impl_->config.latent));
  const LagrVaePatches p = View(patches);
  Call(*impl_->api,
       [&](char** e) { return impl_->api->encode(impl_->net, &p, threads, out.data(), e); });
  return out;
}

PatchBytes VaeNet::Reconstruct(const PatchBytes& patches, int threads) const {
  PatchBytes r{patches.n, std::vector<uint8_t>(patches.data.size())};
  const LagrVaePatches p = View(patches);
  Call(*impl_->api, [&](char** e) {
    return impl_->api->reconstruct(impl_->net, &p, threads, r.data.data(), e);
  });
  return r;
}

double VaeNet::Loss(const PatchBytes& patches, uint64_t seed, int threads) const {
  const LagrVaePatches p = View(patches);
  double out = 0;
  Call(*impl_->api,
       [&](char** e) { return impl_->api->loss(impl_->net, &p, seed, threads, &out, e); });
  return out;
}

std::string VaeNet::SerializeParameters() const {
  LagrVaeBuffer b{nullptr, 0};
  Call(*impl_->api, [&](char** e) { return impl_->api->serialize(impl_->net, &b, e); });
  return Take(*impl_->api, b);
}

void VaeNet::DeserializeParameters(const std::string& bytes) {
  Call(*impl_->api, [&](char** e) {
    return impl_->api->deserialize(impl_->net, bytes.data(), bytes.size(), e);
  });
}

std::string VaeNet::ParameterBytes() const {
  LagrVaeBuffer b{nullptr, 0};
  Call(*impl_->api, [&](char** e) { return impl_->api->parameter_bytes(impl_->net, &b, e); });
  return Take(*impl_->api, b);
}

double VaeNet::TrainFlopsPerPatch() const { return impl_->api->train_flops_per_patch(impl_->net); }

double VaeNet::EncodeFlopsPerPatch() const {
  return impl_->api->encode_flops_per_patch(impl_->net);
}

double DecoderFormsMaxDifference(uint64_t seed) {
  const LagrVaeApi& api = VaePlugin();
  double out = 0;
  Call(api, [&](char** e) { return api.decoder_forms_max_difference(seed, &out, e); });
  return out;
}

double MeasureGemmGflops(int n, int threads, double min_seconds) {
  const LagrVaeApi& api = VaePlugin();
  double out = 0;
  Call(api, [&](char** e) { return api.measure_gemm_gflops(n, threads, min_seconds, &out, e); });
  return out;
}

}  // namespace lagr::perception
