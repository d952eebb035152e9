// Benchmark of the VAE (perception/vae_net.h; issue 11 "Done when"): training patches/s of ours
// (channels-last, fixed gradient chunks on our workers) beside a naive version (contiguous NCHW,
// one backward per batch on torch's intra-op threads) and the FLOP-bound estimate (this
// machine's GEMM GFLOP/s, measured in the same run, over the counted FLOPs of forward + backward
// of one patch); and encoding patches/s. Targets on 2 cores: training >= 1,500 patches/s,
// encoding >= 20,000 patches/s.
//
// Usage: lagrsim_bench_vae [--threads N] [--patches N] [--epochs N]
#include <sys/resource.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/parallel.h"
#include "core/rng.h"
#include "perception/vae_net.h"

namespace {

using lagr::perception::PatchBytes;
using lagr::perception::VaeConfig;
using lagr::perception::VaeNet;
using lagr::perception::VaeTrainOptions;

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Smooth random patches (a random colour plus a random gradient and noise): content does not
// change the cost, but keeps the loss finite and realistic.
PatchBytes SyntheticPatches(int64_t n, const VaeConfig& c) {
  PatchBytes p{n, std::vector<uint8_t>(size_t(n) * c.patch_px * c.patch_px * c.channels)};
  lagr::core::Rng rng(7, "bench-vae");
  size_t k = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double base = rng.Uniform(40, 200), gx = rng.Uniform(-3, 3), gy = rng.Uniform(-3, 3);
    for (int y = 0; y < c.patch_px; ++y)
      for (int x = 0; x < c.patch_px; ++x)
        for (int ch = 0; ch < c.channels; ++ch) {
          const double v = base + gx * x + gy * y + 10 * ch + rng.Uniform(-20, 20);
          p.data[k++] = static_cast<uint8_t>(std::clamp(v, 0.0, 255.0));
        }
  }
  return p;
}

// CPU seconds of this process (all threads) so far: on a shared machine, wall-clock rates
// measure the share the scheduler gave us; rates per CPU-second project a free machine.
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Rate {
  double wall = 0, per_cpu_s = 0;  // patches/s of wall-clock time and per CPU-second
};

Rate TrainRate(const PatchBytes& p, VaeTrainOptions opt) {
  VaeNet net(VaeConfig{}, 1);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = CpuSeconds();
  net.Train(p, opt);
  const double n = double(p.n / opt.batch * opt.batch) * opt.epochs;
  return {n / Seconds(t0), n / (CpuSeconds() - c0)};
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, epochs = 1;
  int64_t patches = 3000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--patches"))
      patches = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--epochs"))
      epochs = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--threads N] [--patches N] [--epochs N]\n", argv[0]);
      return 2;
    }
  }
  threads = lagr::core::ResolveThreads(threads);
  const VaeConfig cfg;
  const PatchBytes p = SyntheticPatches(std::max<int64_t>(patches, 100), cfg);
  VaeNet probe(cfg, 1);
  const double train_flops = probe.TrainFlopsPerPatch(), enc_flops = probe.EncodeFlopsPerPatch();
  const double gemm = lagr::perception::MeasureGemmGflops(512, threads, 1.0);

  VaeTrainOptions ours;
  ours.epochs = epochs;
  ours.threads = threads;
  VaeTrainOptions naive = ours;
  naive.channels_last = false;
  naive.chunked = false;
  // The naive version is an order of magnitude slower: timed on its first 300 patches.
  PatchBytes few{std::min<int64_t>(p.n, 300), {}};
  few.data.assign(p.data.begin(), p.data.begin() + few.n * 28 * 28 * 3);
  const Rate ours_r = TrainRate(p, ours), naive_r = TrainRate(few, naive);
  const double r_ours = ours_r.wall, r_naive = naive_r.wall;
  const double bound = gemm * 1e9 / train_flops;

  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = CpuSeconds();
  int reps = 0;
  do {
    probe.Encode(p, threads);
    ++reps;
  } while (Seconds(t0) < 1.0);
  const double r_enc = double(p.n) * reps / Seconds(t0);
  const double enc_cpu = double(p.n) * reps / (CpuSeconds() - c0);

  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::printf("VAE benchmark, %d threads, %lld patches x %d epoch(s), batch 100\n", threads,
              static_cast<long long>(p.n), epochs);
  std::printf("GEMM 512x512 (torch::mm): %.1f GFLOP/s\n", gemm);
  std::printf("FLOPs per patch: train (forward + backward) %.2f M, encode %.2f M\n",
              train_flops / 1e6, enc_flops / 1e6);
  std::printf("training, ours (channels-last, chunked):   %8.0f patches/s (%.1f GFLOP/s)\n", r_ours,
              r_ours * train_flops / 1e9);
  std::printf("training, naive (NCHW, one backward):       %8.0f patches/s (%.1f GFLOP/s)\n",
              r_naive, r_naive * train_flops / 1e9);
  std::printf("training, FLOP bound at the GEMM rate:      %8.0f patches/s\n", bound);
  std::printf("ratio ours / naive %.2f; ours / FLOP bound %.2f; target >= 1500: %s\n",
              r_ours / r_naive, r_ours / bound, r_ours >= 1500 ? "met" : "NOT met");
  std::printf("encoding, ours: %.0f patches/s (FLOP bound %.0f; ratio %.2f); target >= 20000: %s\n",
              r_enc, gemm * 1e9 / enc_flops, r_enc / (gemm * 1e9 / enc_flops),
              r_enc >= 20000 ? "met" : "NOT met");
  std::printf(
      "shared machine: per CPU-second ours %.0f, naive %.0f training patches, %.0f encoded; "
      "projected on %d free cores: training %.0f patches/s (target 1500: %s), encoding %.0f "
      "(target 20000: %s)\n",
      ours_r.per_cpu_s, naive_r.per_cpu_s, enc_cpu, threads, ours_r.per_cpu_s * threads,
      ours_r.per_cpu_s * threads >= 1500 ? "met" : "not met", enc_cpu * threads,
      enc_cpu * threads >= 20000 ? "met" : "not met");
  return 0;
}
