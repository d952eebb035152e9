// The libtorch side of the VAE (perception/vae_net.h), built as the plugin lagr_vae_torch and
// reached only through the C ABI of perception/vae_plugin.h (its entry point at the end).
#include <dlfcn.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/parallel.h"
#include "core/rng.h"
#include "perception/vae_net.h"
#include "perception/vae_plugin.h"

namespace lagr::perception {

namespace {

constexpr int kConv1 = 32, kConv2 = 64, kDense = 32;  // filters of the thesis's layers
constexpr int64_t kEncodeChunk = 128;                 // patches per encoding task

// OpenBLAS (Debian's libblas.so.3 alternative) keeps its own thread pool; set it when present.
void SetBlasThreads(int n) {
  using Fn = void (*)(int);
  static Fn fn = reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (fn) fn(n);
}

// Torch single-threaded in the calling thread (each of our workers calls this first).
void SerialTorch() {
  at::set_num_threads(1);
  at::init_num_threads();
  SetBlasThreads(1);
}

// A 3x3, stride-2, padding-1, output-padding-1 transposed convolution computed as an ordinary
// 2x2 convolution to 4x the channels followed by a pixel shuffle (sub-pixel form): torch 1.13
// runs ConvTranspose2d on a slow im2col path without channels-last, the ordinary convolution
// on oneDNN. Per axis, output 2m = x[m] w[1] and 2m+1 = x[m] w[2] + x[m+1] w[0]: phase 0 has
// taps (w1, 0), phase 1 (w2, w0) over (x[m], x[m+1]). Same weights, same values up to rounding.
torch::Tensor UpConv(const torch::nn::ConvTranspose2dImpl& t, const torch::Tensor& x) {
  const int64_t cin = t.weight.size(0), cout = t.weight.size(1);
  // [cout, cin, 4, 4] with index 3 = zero, then taps (phase, tap) -> kernel index 1, 3 | 2, 0.
  const torch::Tensor w = torch::constant_pad_nd(t.weight.transpose(0, 1), {0, 1, 0, 1});
  const torch::Tensor idx = torch::tensor({1, 3, 2, 0}, torch::kLong);
  // Output channels ordered (py, px, co) so that the shuffle below moves blocks of cout floats.
  const torch::Tensor w4 = w.index_select(2, idx)
                               .index_select(3, idx)
                               .view({cout, cin, 2, 2, 2, 2})  // co, ci, py, a, px, b
                               .permute({2, 4, 0, 1, 3, 5})    // py, px, co, ci, a, b
                               .reshape({4 * cout, cin, 2, 2})
                               .contiguous(torch::MemoryFormat::ChannelsLast);
  // Input padded by one zero row and column after its end: y is [B, 4C, H, W] (padding by
  // hand, not slicing the output: slicing's backward zero-fills a whole gradient).
  const torch::Tensor xp =
      torch::constant_pad_nd(x, {0, 1, 0, 1}).contiguous(torch::MemoryFormat::ChannelsLast);
  const torch::Tensor y = torch::conv2d(xp, w4, t.bias.repeat({4}));
  const int64_t b = x.size(0), h = x.size(2), wd = x.size(3);
  // Channels-last memory: y.permute is [B, H, W, 4C] without a copy; output pixel
  // (2m + py, 2n + px) is input window (m, n), phase (py, px).
  return y.permute({0, 2, 3, 1})
      .view({b, h, wd, 2, 2, cout})
      .permute({0, 1, 3, 2, 4, 5})  // b, m, py, n, px, co
      .contiguous()
      .view({b, 2 * h, 2 * wd, cout})
      .permute({0, 3, 1, 2});
}

// A 3x3, stride-1, padding-1 transposed convolution = the ordinary one with the kernel flipped
// and its in / out channels swapped.
torch::Tensor SameConv(const torch::nn::ConvTranspose2dImpl& t, const torch::Tensor& x) {
  const torch::Tensor w =
      t.weight.flip({2, 3}).transpose(0, 1).contiguous(torch::MemoryFormat::ChannelsLast);
  return torch::conv2d(x, w, t.bias, 1, 1);
}

struct Net : torch::nn::Module {
  torch::nn::Conv2d c1{nullptr}, c2{nullptr};
  torch::nn::Linear enc{nullptr}, dec{nullptr};
  torch::nn::ConvTranspose2d t1{nullptr}, t2{nullptr}, t3{nullptr};
  int q = 7, latent = 50;  // q: side after two stride-2 layers

  explicit Net(const VaeConfig& c) : q(c.patch_px / 4), latent(c.latent) {
    namespace nn = torch::nn;
    c1 = register_module("c1",
                         nn::Conv2d(nn::Conv2dOptions(c.channels, kConv1, 3).stride(2).padding(1)));
    c2 = register_module("c2",
                         nn::Conv2d(nn::Conv2dOptions(kConv1, kConv2, 3).stride(2).padding(1)));
    enc = register_module("enc", nn::Linear(kConv2 * q * q, 2 * latent));
    dec = register_module("dec", nn::Linear(latent, kDense * q * q));
    auto up = [](int in, int out) {
      return nn::ConvTranspose2d(
          nn::ConvTranspose2dOptions(in, out, 3).stride(2).padding(1).output_padding(1));
    };
    t1 = register_module("t1", up(kDense, kConv2));
    t2 = register_module("t2", up(kConv2, kConv1));
    t3 = register_module(
        "t3", nn::ConvTranspose2d(nn::ConvTranspose2dOptions(kConv1, c.channels, 3).padding(1)));
  }
  std::pair<torch::Tensor, torch::Tensor> Encode(const torch::Tensor& x) {
    torch::Tensor h = torch::relu(c2(torch::relu(c1(x))));
    h = enc(h.flatten(1));
    return {h.narrow(1, 0, latent), h.narrow(1, latent, latent)};
  }
  /// `fast`: channels-last with the transposed convolutions as ordinary ones (UpConv, SameConv);
  /// otherwise torch's ConvTranspose2d on contiguous NCHW (the naive reference).
  torch::Tensor Decode(const torch::Tensor& z, bool fast) {
    torch::Tensor h = torch::relu(dec(z)).view({-1, kDense, q, q});
    if (!fast) return t3(torch::relu(t2(torch::relu(t1(h)))));
    h = h.contiguous(torch::MemoryFormat::ChannelsLast);
    return SameConv(*t3, torch::relu(UpConv(*t2, torch::relu(UpConv(*t1, h)))));
  }
};

// Patches [i0, i0 + n) of `p` (or those listed in `idx`) as a float tensor in [0, 1], logical
// NCHW; channels-last memory unless `channels_last` is false.
torch::Tensor ToTensor(const uint8_t* bytes, int64_t n, const VaeConfig& c, bool channels_last) {
  torch::Tensor t = torch::from_blob(const_cast<uint8_t*>(bytes),
                                     {n, c.patch_px, c.patch_px, c.channels}, torch::kUInt8)
                        .to(torch::kFloat)
                        .div_(255.0f)
                        .permute({0, 3, 1, 2});
  return channels_last ? t.contiguous(torch::MemoryFormat::ChannelsLast) : t.contiguous();
}

// Sum over the patches of the single-sample negative ELBO (see vae_net.h).
torch::Tensor SumLoss(Net& net, const torch::Tensor& x, const torch::Tensor& eps, bool cl) {
  auto [mean, logvar] = net.Encode(x);
  const torch::Tensor z = mean + eps * torch::exp(0.5 * logvar);
  const torch::Tensor logits = net.Decode(z, cl);
  const torch::Tensor ce =
      torch::binary_cross_entropy_with_logits(logits, x, {}, {}, at::Reduction::None);
  // log p(z) - log q(z|x), the 2 pi terms cancelling.
  const torch::Tensor kl = 0.5 * (eps * eps + logvar - z * z).sum(1);
  return ce.sum({1, 2, 3}).sum() - kl.sum();
}

torch::Tensor Eps(uint64_t seed, uint64_t index, int64_t n, int latent) {
  core::Rng rng(seed, "vae-eps", index);
  torch::Tensor e = torch::empty({n, latent}, torch::kFloat);
  float* p = e.data_ptr<float>();
  for (int64_t i = 0; i < n * latent; ++i) p[i] = static_cast<float>(rng.Normal());
  return e;
}

void CheckPatchBytes(const LagrVaePatches& p, const VaeConfig& c) {
  const int64_t per = int64_t{c.patch_px} * c.patch_px * c.channels;
  if (p.n < 0 || static_cast<int64_t>(p.size) != p.n * per)
    throw std::invalid_argument("vae: " + std::to_string(p.size) + " bytes are not " +
                                std::to_string(p.n) + " patches of " + std::to_string(c.patch_px) +
                                "x" + std::to_string(c.patch_px) + "x" +
                                std::to_string(c.channels));
}

// The host's on_batch asked to stop (its callback threw; the host rethrows that).
struct Cancelled {};

}  // namespace

}  // namespace lagr::perception

/// One network (the opaque handle of the C ABI).
struct LagrVaeNet {
  lagr::perception::VaeConfig config;
  std::shared_ptr<lagr::perception::Net> net;
  bool channels_last = true;

  void SetMemoryFormat(bool cl) {
    torch::NoGradGuard ng;
    for (auto& p : net->parameters())
      if (p.dim() == 4)
        p.set_data(cl ? p.data().contiguous(torch::MemoryFormat::ChannelsLast)
                      : p.data().contiguous());
    channels_last = cl;
  }
  int64_t PatchLen() const { return int64_t{config.patch_px} * config.patch_px * config.channels; }
};

namespace lagr::perception {

namespace {

std::unique_ptr<LagrVaeNet> Create(const VaeConfig& config, uint64_t seed) {
  if (config.patch_px < 4 || config.patch_px % 4 != 0 || config.channels < 1 || config.latent < 1)
    throw std::invalid_argument("vae: patch side must be a positive multiple of 4 (got " +
                                std::to_string(config.patch_px) + ")");
  auto v = std::make_unique<LagrVaeNet>();
  v->config = config;
  SerialTorch();
  torch::manual_seed(seed);
  v->net = std::make_shared<Net>(config);
  v->SetMemoryFormat(true);
  return v;
}

// Fisher-Yates order of epoch `e` (the remainder past the last full batch is skipped).
std::vector<int64_t> EpochOrder(int64_t n, uint64_t seed, int e) {
  std::vector<int64_t> order(n);
  for (int64_t i = 0; i < n; ++i) order[i] = i;
  core::Rng rng(seed, "vae-order", e);
  for (int64_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(i + 1)]);
  return order;
}

// Sets the parameters' gradients of the mean loss of the batch in `buf` (see vae_net.h: fixed
// chunks, one worker each, summed in chunk order); returns that loss.
double BatchGradients(Net& net, std::vector<torch::Tensor>& params, const uint8_t* buf,
                      const torch::Tensor& eps, const VaeConfig& c, const VaeTrainOptions& opt,
                      int threads) {
  const int k = opt.chunked ? opt.grad_chunks : 1;
  const int64_t len = int64_t{c.patch_px} * c.patch_px * c.channels;
  std::vector<std::vector<torch::Tensor>> grads(k);
  std::vector<double> losses(k);
  core::ParallelFor(k, opt.chunked ? threads : 1, [&](int64_t j, int) {
    if (opt.chunked) SerialTorch();
    const int64_t i0 = j * opt.batch / k, i1 = (j + 1) * opt.batch / k;
    const torch::Tensor x = ToTensor(buf + i0 * len, i1 - i0, c, opt.channels_last);
    const torch::Tensor loss =
        SumLoss(net, x, eps.narrow(0, i0, i1 - i0), opt.channels_last) / opt.batch;
    grads[j] = torch::autograd::grad({loss}, params);
    losses[j] = loss.item<double>();
  });
  torch::NoGradGuard ng;
  for (size_t p = 0; p < params.size(); ++p) {
    torch::Tensor g = grads[0][p];
    for (int j = 1; j < k; ++j) g = g + grads[j][p];
    params[p].mutable_grad() = g;
  }
  double l = 0;
  for (double x : losses) l += x;
  return l;
}

std::vector<double> Train(LagrVaeNet& v, const LagrVaePatches& patches,
                          const VaeTrainOptions& opt) {
  const VaeConfig& c = v.config;
  CheckPatchBytes(patches, c);
  if (opt.batch < 1 || patches.n < opt.batch)
    throw std::invalid_argument("vae: " + std::to_string(patches.n) +
                                " training patches, fewer than one batch of " +
                                std::to_string(opt.batch));
  if (opt.grad_chunks < 1 || opt.grad_chunks > opt.batch)
    throw std::invalid_argument("vae: grad_chunks must be in [1, batch]");
  v.SetMemoryFormat(opt.channels_last);
  const int threads = core::ResolveThreads(opt.threads);
  if (opt.chunked) {
    SerialTorch();
  } else {
    at::set_num_threads(threads);
    SetBlasThreads(threads);
  }
  std::vector<torch::Tensor> params = v.net->parameters();
  torch::optim::Adam adam(params, torch::optim::AdamOptions(opt.learning_rate));
  const int64_t nb = patches.n / opt.batch, len = v.PatchLen();
  std::vector<uint8_t> buf(static_cast<size_t>(opt.batch * len));
  std::vector<double> epoch_loss;
  for (int e = 0; e < opt.epochs; ++e) {
    const std::vector<int64_t> order = EpochOrder(patches.n, opt.seed, e);
    double sum = 0;
    for (int64_t b = 0; b < nb; ++b) {
      for (int i = 0; i < opt.batch; ++i)
        std::memcpy(&buf[i * len], patches.data + order[b * opt.batch + i] * len, len);
      const torch::Tensor eps = Eps(opt.seed, uint64_t(e) * nb + b, opt.batch, c.latent);
      const double l = BatchGradients(*v.net, params, buf.data(), eps, c, opt, threads);
      adam.step();
      sum += l;
      if (opt.on_batch) opt.on_batch(int64_t(e) * nb + b + 1, int64_t(opt.epochs) * nb, l);
    }
    epoch_loss.push_back(sum / nb);
  }
  SerialTorch();
  return epoch_loss;
}

void Encode(const LagrVaeNet& v, const LagrVaePatches& patches, int threads, float* out) {
  const VaeConfig& c = v.config;
  CheckPatchBytes(patches, c);
  const int64_t tasks = (patches.n + kEncodeChunk - 1) / kEncodeChunk, len = v.PatchLen();
  core::ParallelFor(tasks, threads, [&](int64_t t, int) {
    SerialTorch();
    torch::NoGradGuard ng;
    const int64_t i0 = t * kEncodeChunk, n = std::min(kEncodeChunk, patches.n - i0);
    const torch::Tensor x = ToTensor(patches.data + i0 * len, n, c, v.channels_last);
    const torch::Tensor mean = v.net->Encode(x).first.contiguous();
    std::memcpy(&out[i0 * c.latent], mean.data_ptr<float>(), n * c.latent * sizeof(float));
  });
}

void Reconstruct(const LagrVaeNet& v, const LagrVaePatches& patches, int threads, uint8_t* out) {
  const VaeConfig& c = v.config;
  CheckPatchBytes(patches, c);
  std::vector<float> z(static_cast<size_t>(patches.n * c.latent));
  Encode(v, patches, threads, z.data());
  SerialTorch();
  torch::NoGradGuard ng;
  if (patches.n == 0) return;
  const torch::Tensor zt = torch::from_blob(z.data(), {patches.n, c.latent}, torch::kFloat);
  const torch::Tensor img = torch::sigmoid(v.net->Decode(zt, v.channels_last))
                                .mul(255.0f)
                                .round()
                                .permute({0, 2, 3, 1})
                                .contiguous()
                                .to(torch::kUInt8);
  std::memcpy(out, img.data_ptr<uint8_t>(), patches.size);
}

double Loss(const LagrVaeNet& v, const LagrVaePatches& patches, uint64_t seed, int threads) {
  const VaeConfig& c = v.config;
  CheckPatchBytes(patches, c);
  const int64_t tasks = (patches.n + kEncodeChunk - 1) / kEncodeChunk, len = v.PatchLen();
  std::vector<double> sums(tasks);
  core::ParallelFor(tasks, threads, [&](int64_t t, int) {
    SerialTorch();
    torch::NoGradGuard ng;
    const int64_t i0 = t * kEncodeChunk, n = std::min(kEncodeChunk, patches.n - i0);
    const torch::Tensor x = ToTensor(patches.data + i0 * len, n, c, v.channels_last);
    sums[t] = SumLoss(*v.net, x, Eps(seed, t, n, c.latent), v.channels_last).item<double>();
  });
  double s = 0;
  for (double x : sums) s += x;
  return patches.n ? s / patches.n : 0.0;
}

std::string SerializeParameters(const LagrVaeNet& v) {
  std::vector<torch::Tensor> t;
  for (const auto& p : v.net->parameters()) t.push_back(p.detach().contiguous());
  std::ostringstream os;
  torch::save(t, os);
  return os.str();
}

void DeserializeParameters(LagrVaeNet& v, const std::string& bytes) {
  std::vector<torch::Tensor> t;
  try {
    std::istringstream is(bytes);
    torch::load(t, is);
  } catch (const c10::Error& e) {
    throw std::runtime_error(std::string("not a torch parameter archive (") +
                             e.what_without_backtrace() + ")");
  }
  std::vector<torch::Tensor> params = v.net->parameters();
  if (t.size() != params.size())
    throw std::runtime_error("the archive holds " + std::to_string(t.size()) +
                             " tensors; the architecture has " + std::to_string(params.size()));
  torch::NoGradGuard ng;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i].sizes() != params[i].sizes() || t[i].scalar_type() != torch::kFloat)
      throw std::runtime_error("tensor " + std::to_string(i) + " has the wrong shape or type");
    params[i].copy_(t[i]);
  }
}

std::string ParameterBytes(const LagrVaeNet& v) {
  std::string s;
  for (const auto& p : v.net->parameters()) {
    const torch::Tensor c = p.detach().contiguous();
    s.append(static_cast<const char*>(c.data_ptr()), c.numel() * c.element_size());
  }
  return s;
}

double EncodeFlopsPerPatch(const VaeConfig& c) {
  const double h = c.patch_px / 2, q = c.patch_px / 4;
  return 2 * (h * h * kConv1 * 9 * c.channels + q * q * kConv2 * 9 * kConv1 +
              kConv2 * q * q * 2 * c.latent);
}

double TrainFlopsPerPatch(const VaeConfig& c) {
  const double p = c.patch_px, h = p / 2, q = p / 4;
  const double decode = 2 * (c.latent * kDense * q * q + q * q * kDense * kConv2 * 9 +
                             h * h * kConv2 * kConv1 * 9 + p * p * kConv1 * c.channels * 9);
  const double forward = EncodeFlopsPerPatch(c) + decode;
  // Backward: the gradients of the weights and of the inputs, each as costly as the forward
  // product, except the input gradient of the first layer (the patches need none).
  const double conv1 = 2 * h * h * kConv1 * 9 * c.channels;
  return 3 * forward - conv1;
}

double DecoderFormsMaxDifference(uint64_t seed) {
  SerialTorch();
  torch::manual_seed(seed);
  Net net(VaeConfig{});
  torch::NoGradGuard ng;
  const torch::Tensor z = torch::randn({7, 50});
  return (net.Decode(z, true) - net.Decode(z, false)).abs().max().item<double>();
}

double MeasureGemmGflops(int n, int threads, double min_seconds) {
  at::set_num_threads(threads);
  SetBlasThreads(threads);
  torch::NoGradGuard ng;
  torch::manual_seed(0);
  const torch::Tensor a = torch::rand({n, n}), b = torch::rand({n, n});
  torch::Tensor r = torch::mm(a, b);  // warm-up
  const auto t0 = std::chrono::steady_clock::now();
  int reps = 0;
  double s = 0;
  do {
    r = torch::mm(a, b);
    ++reps;
    s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } while (s < min_seconds);
  SerialTorch();
  return 2.0 * n * n * double(n) * reps / s / 1e9;
}

// ---- The C ABI (perception/vae_plugin.h): no exception leaves these functions ----

char* Dup(const char* s) {
  const size_t n = std::strlen(s) + 1;
  char* d = static_cast<char*>(std::malloc(n));
  if (d) std::memcpy(d, s, n);
  return d;
}

// Runs `f`, turning an exception into a status and a message for the host.
template <class F>
int Guard(char** error, F&& f) {
  const char* msg = nullptr;
  int status = LAGR_VAE_RUNTIME_ERROR;
  try {
    f();
    return LAGR_VAE_OK;
  } catch (const Cancelled&) {
    return LAGR_VAE_CALLBACK_FAILED;
  } catch (const std::invalid_argument& e) {
    status = LAGR_VAE_INVALID_ARGUMENT;
    if (error) *error = Dup(e.what());
    return status;
  } catch (const c10::Error& e) {
    if (error) *error = Dup(e.what_without_backtrace());
    return status;
  } catch (const std::exception& e) {
    if (error) *error = Dup(e.what());
    return status;
  } catch (...) {
    msg = "vae plugin: unknown exception";
  }
  if (error) *error = Dup(msg);
  return status;
}

LagrVaeBuffer ToBuffer(const std::string& s) {
  LagrVaeBuffer b{static_cast<char*>(std::malloc(std::max<size_t>(1, s.size()))), s.size()};
  if (!b.data) throw std::bad_alloc();
  std::memcpy(b.data, s.data(), s.size());
  return b;
}

VaeTrainOptions FromAbi(const LagrVaeTrainOptions& o) {
  VaeTrainOptions opt;
  opt.epochs = o.epochs;
  opt.batch = o.batch;
  opt.learning_rate = o.learning_rate;
  opt.grad_chunks = o.grad_chunks;
  opt.channels_last = o.channels_last != 0;
  opt.chunked = o.chunked != 0;
  opt.threads = o.threads;
  opt.seed = o.seed;
  if (o.on_batch)
    opt.on_batch = [fn = o.on_batch, ctx = o.on_batch_ctx](int64_t d, int64_t t, double l) {
      if (fn(ctx, d, t, l) != 0) throw Cancelled{};
    };
  return opt;
}

const LagrVaeApi kApi = {
    LAGR_VAE_ABI_VERSION,
    sizeof(LagrVaeApi),
    [](char* error) { std::free(error); },
    [](LagrVaeBuffer* b) {
      std::free(b->data);
      *b = {nullptr, 0};
    },
    [](const LagrVaeConfig* c, uint64_t seed, LagrVaeNet** out, char** error) {
      return Guard(error, [&] {
        *out = Create(VaeConfig{c->patch_px, c->channels, c->latent}, seed).release();
      });
    },
    [](LagrVaeNet* net) { delete net; },
    [](LagrVaeNet* net, const LagrVaePatches* p, const LagrVaeTrainOptions* o, double* loss,
       char** error) {
      return Guard(error, [&] {
        const std::vector<double> l = Train(*net, *p, FromAbi(*o));
        std::copy(l.begin(), l.end(), loss);
      });
    },
    [](const LagrVaeNet* net, const LagrVaePatches* p, int threads, float* out, char** error) {
      return Guard(error, [&] { Encode(*net, *p, threads, out); });
    },
    [](const LagrVaeNet* net, const LagrVaePatches* p, int threads, uint8_t* out, char** error) {
      return Guard(error, [&] { Reconstruct(*net, *p, threads, out); });
    },
    [](const LagrVaeNet* net, const LagrVaePatches* p, uint64_t seed, int threads, double* out,
       char** error) { return Guard(error, [&] { *out = Loss(*net, *p, seed, threads); }); },
    [](const LagrVaeNet* net, LagrVaeBuffer* out, char** error) {
      return Guard(error, [&] { *out = ToBuffer(SerializeParameters(*net)); });
    },
    [](LagrVaeNet* net, const char* bytes, size_t size, char** error) {
      return Guard(error, [&] { DeserializeParameters(*net, std::string(bytes, size)); });
    },
    [](const LagrVaeNet* net, LagrVaeBuffer* out, char** error) {
      return Guard(error, [&] { *out = ToBuffer(ParameterBytes(*net)); });
    },
    [](const LagrVaeNet* net) { return TrainFlopsPerPatch(net->config); },
    [](const LagrVaeNet* net) { return EncodeFlopsPerPatch(net->config); },
    [](uint64_t seed, double* out, char** error) {
      return Guard(error, [&] { *out = DecoderFormsMaxDifference(seed); });
    },
    [](int n, int threads, double min_seconds, double* out, char** error) {
      return Guard(error, [&] { *out = MeasureGemmGflops(n, threads, min_seconds); });
    },
};

}  // namespace

}  // namespace lagr::perception

extern "C" __attribute__((visibility("default"))) const LagrVaeApi* lagr_vae_plugin_api(
    uint32_t host_abi_version) {
  return host_abi_version == LAGR_VAE_ABI_VERSION ? &lagr::perception::kApi : nullptr;
}
