// Benchmark: training time of the sensor-selection classifier (SPEC.md §7, thesis §5.6.1): a
// 7-class RBF Decision DAG on 18-D data ("gianna and shape" of two sensors), ~300 points per
// class, grid search on a holdout of half the data. Sensor selection trains 380 such models and
// should take under 5 minutes on 2 cores (0.79 s per model with both cores busy).
//
// Compared in the same run with a named reference: the same search where libsvm evaluates the
// RBF kernel itself (kernel_matrix_max_points = 0) instead of reading a kernel matrix computed
// once per node and gamma.
//
// Usage: lagrsim_bench_classifier [points_per_class (300)] [repeats (3)] [centre spread (0.3)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "core/rng.h"
#include "perception/classifier.h"
#include "perception/metrics.h"

namespace {

using lagr::core::Rng;
using lagr::perception::DagClassifier;
using lagr::perception::LabelledPoints;
using lagr::perception::TrainOptions;
using lagr::triallog::TerrainClass;

constexpr int kDim = 18;
// Spread of the sub-cluster centres against the within-cluster noise 0.5: classes overlap.
double kSpread = 0.3;

// Each class: a mixture of two Gaussian sub-clusters with random centres, overlapping its
// neighbours; then the same random affine map for all (features of very different scales).
struct Synth {
  std::vector<std::vector<std::vector<double>>> centres;  // [class][sub][dim]
  std::vector<std::vector<double>> mix;                   // kDim x kDim
  std::vector<double> scale, offset;
  explicit Synth(uint64_t seed) {
    Rng rng(seed, "bench.classifier.model");
    centres.resize(7);
    for (auto& c : centres)
      for (int s = 0; s < 2; ++s) {
        std::vector<double> m(kDim);
        for (double& v : m) v = kSpread * rng.Normal();
        c.push_back(m);
      }
    mix.assign(kDim, std::vector<double>(kDim));
    for (int i = 0; i < kDim; ++i)
      for (int j = 0; j < kDim; ++j) mix[i][j] = (i == j ? 1.0 : 0.0) + 0.3 * rng.Normal();
    for (int i = 0; i < kDim; ++i) {
      scale.push_back(std::pow(10.0, rng.Uniform(-3, 3)));
      offset.push_back(rng.Uniform(-100, 100));
    }
  }
  LabelledPoints Draw(int per_class, uint64_t seed, const char* stream) const {
    Rng rng(seed, stream);
    LabelledPoints d;
    for (int i = 0; i < per_class; ++i)
      for (int c = 0; c < 7; ++c) {
        const auto& m = centres[c][rng.Below(2)];
        std::vector<double> u(kDim), x(kDim, 0.0);
        for (int j = 0; j < kDim; ++j) u[j] = m[j] + 0.5 * rng.Normal();
        for (int a = 0; a < kDim; ++a) {
          for (int b = 0; b < kDim; ++b) x[a] += mix[a][b] * u[b];
          x[a] = offset[a] + scale[a] * x[a];
        }
        d.Add(std::move(x), static_cast<TerrainClass>(c));
      }
    return d;
  }
};

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// CPU time of the process (all threads), s: robust on a machine shared with other jobs.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

struct Timing {
  double median_s = 0;      // wall
  double median_cpu_s = 0;  // CPU, all threads
  double mean_recall = 0;
  std::string yaml;
};

Timing Time(const LabelledPoints& train, const LabelledPoints& test, const TrainOptions& o,
            int repeats) {
  std::vector<double> t, cpu;
  Timing r;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = CpuSeconds();
    const DagClassifier dag = lagr::perception::TrainDag(train, o);
    t.push_back(Seconds(t0));
    cpu.push_back(CpuSeconds() - c0);
    if (i == 0) {
      const auto p = dag.Predict(test.x, o.threads);
      const auto m =
          lagr::perception::ComputeMetrics(lagr::perception::MakeConfusionMatrix(test.y, p));
      r.mean_recall = m.mean_recall;
      r.yaml = dag.ToYaml();
    }
  }
  std::sort(t.begin(), t.end());
  std::sort(cpu.begin(), cpu.end());
  r.median_s = t[t.size() / 2];
  r.median_cpu_s = cpu[cpu.size() / 2];
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int per_class = argc > 1 ? std::atoi(argv[1]) : 300;
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  if (argc > 3) kSpread = std::atof(argv[3]);
  const Synth synth(1);
  const LabelledPoints train = synth.Draw(per_class, 2, "bench.classifier.train");
  const LabelledPoints test = synth.Draw(200, 3, "bench.classifier.test");

  TrainOptions o;  // the default RBF grid
  o.holdout_fraction = 0.5;
  o.threads = 2;
  const Timing ours2 = Time(train, test, o, repeats);
  o.threads = 1;
  const Timing ours1 = Time(train, test, o, repeats);
  TrainOptions ref = o;
  ref.kernel_matrix_max_points = 0;
  const Timing ref1 = Time(train, test, ref, repeats);

  std::printf(
      "bench classifier: 7-class RBF DAG, %d-D, %d points per class, %zu C x %zu gamma, "
      "holdout 0.5; test mean recall %.3f (reference %.3f)\n",
      kDim, per_class, o.c_grid.size(), o.gamma_grid.size(), ours1.mean_recall, ref1.mean_recall);
  std::printf(
      "bench classifier: one training on 1 thread: %.3f s CPU (%.3f s wall); on 2 threads: "
      "%.3f s wall (speed-up %.2fx); models identical: %s\n",
      ours1.median_cpu_s, ours1.median_s, ours2.median_s, ours1.median_s / ours2.median_s,
      ours1.yaml == ours2.yaml ? "yes" : "NO");
  std::printf(
      "bench classifier: reference (libsvm evaluates the kernel itself): %.3f s CPU => ours "
      "is %.2fx faster\n",
      ref1.median_cpu_s, ref1.median_cpu_s / ours1.median_cpu_s);
  // Sensor selection: 380 independent trainings, one per core on 2 cores.
  const double total_s = 380 * ours1.median_cpu_s / 2;
  std::printf(
      "bench classifier: 380 trainings on 2 dedicated cores (one model per core): %.0f s = "
      "%.2f of the 300 s budget\n",
      total_s, total_s / 300);
  return 0;
}
