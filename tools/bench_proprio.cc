// Benchmark: real-time factor of synthesising all signals of the default suite for a 20 m trial
// of bramble1-1, against the trial's own duration measured in the same run, for the reference
// (per-sample) path and the fast path (sensors/proprio_synth.h SynthesisOptions::Path), with the
// fast path's per-stage table; and the peak memory of a 20 m and a 14 m trial (each in its own
// process): streaming keeps it from growing with the trial's length.
// Usage: lagrsim_bench_proprio [SCENARIO.yaml] [--threads N] [--repeats N]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "pipeline/proprio_sinks.h"
#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sensors/proprio_synth.h"
#include "sim/trial.h"

namespace {

using lagr::sensors::SynthesisOptions;
constexpr double kTarget = 40;

struct Trial {
  lagr::scenarios::Scenario sc;
  lagr::scenarios::SuiteSpec suite;
  lagr::sim::Timeline tl;
};

Trial Simulate(const std::string& file, double path_m) {
  Trial t;
  t.sc = lagr::scenarios::LoadScenario(file, &t.suite);
  t.sc.locale.path_length_m = path_m;
  const auto scene = lagr::scenes::BuildScene(t.sc);
  lagr::sensors::PointAndShootEstimator est(t.sc.pose_estimate, t.sc.vehicle.wheel_radius_m,
                                            t.sc.physics.timestep_s, t.sc.seed);
  t.tl = lagr::sim::RunTrial(t.sc, scene, est);
  return t;
}

double ProcessCpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// Wall-clock seconds of one synthesis of `t` into a scratch folder; its CPU seconds (all
// threads) into *cpu.
double Synthesize(const Trial& t, const SynthesisOptions& o, double* cpu = nullptr,
                  lagr::sensors::ProprioResult* res = nullptr) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("lagr_bench_proprio_" + std::to_string(::getpid()));
  const double c0 = ProcessCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  auto r = lagr::sensors::SynthesizeProprio(t.sc, t.suite, t.tl,
                                            lagr::pipeline::WavSinks(dir.string()), o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cpu) *cpu = ProcessCpuSeconds() - c0;
  std::filesystem::remove_all(dir);
  if (res) *res = std::move(r);
  return wall;
}

struct Memory {
  double trial_s, rss_before_mb, rss_after_mb;
};

// Peak RSS growth during the synthesis, in a child process so that each has its own peak.
Memory InChild(const std::string& file, double path_m, int threads) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Trial t = Simulate(file, path_m);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    Memory m{t.tl.samples.back().t, ru.ru_maxrss / 1024.0, 0};
    SynthesisOptions o;
    o.threads = threads;
    Synthesize(t, o);
    getrusage(RUSAGE_SELF, &ru);
    m.rss_after_mb = ru.ru_maxrss / 1024.0;
    if (write(fd[1], &m, sizeof(m)) != static_cast<ssize_t>(sizeof(m))) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Memory m{};
  if (read(fd[0], &m, sizeof(m)) != static_cast<ssize_t>(sizeof(m)))
    std::fprintf(stderr, "child failed\n");
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return m;
}

// The fast path's stages: CPU seconds summed over the workers, with each one's share of their
// sum, and how much of the workers' wall-clock time they fill.
void PrintStages(const lagr::core::StageProfile& prof, double wall, int threads) {
  double cpu = 0;
  for (const auto& s : prof.Stages()) cpu += s.seconds;
  std::printf("| stage (fast path) | CPU s | share |\n|---|---|---|\n");
  for (const auto& s : prof.Stages())
    std::printf("| %s | %.3f | %.1f %% |\n", s.name.c_str(), s.seconds,
                cpu > 0 ? 100 * s.seconds / cpu : 0.0);
  std::printf("| **all stages** | %.3f | 100 %% |\n\n", cpu);
  std::printf("the stages fill %.0f %% of %d workers x %.3f s wall\n", 100 * cpu / (threads * wall),
              threads, wall);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  int threads = 2, repeats = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc)
      repeats = std::max(1, std::atoi(argv[++i]));
    else
      file = argv[i];
  }
  const Trial t = Simulate(file, 20);
  const double trial_s = t.tl.samples.back().t;
  // Alternating runs, the best of each path: the machine's other load affects both alike.
  double ref = 1e30, fast = 1e30, ref_cpu = 1e30, fast_cpu = 1e30, cpu = 0;
  lagr::core::StageProfile prof;
  for (int k = 0; k < repeats; ++k) {
    SynthesisOptions o;
    o.threads = threads;
    o.path = SynthesisOptions::Path::kReference;
    ref = std::min(ref, Synthesize(t, o, &cpu));
    ref_cpu = std::min(ref_cpu, cpu);
    o.path = SynthesisOptions::Path::kFast;
    lagr::core::StageProfile p;
    o.profile = &p;
    const double w = Synthesize(t, o, &cpu);
    if (w < fast) fast = w, prof = p;
    fast_cpu = std::min(fast_cpu, cpu);
  }
  std::printf(
      "bench proprio: %s, 19 signals of a 20 m trial (%.1f s of trial), %d threads, "
      "best of %d:\n",
      t.sc.name.c_str(), trial_s, threads, repeats);
  PrintStages(prof, fast, threads);
  std::printf(
      "bench proprio: reference path %.2f s => %.1fx real time; fast path %.2f s => %.1fx real "
      "time (target >= %.0fx); speed-up %.2fx\n",
      ref, trial_s / ref, fast, trial_s / fast, kTarget, ref / fast);
  // On a machine shared with other work the wall clock measures the others too; the CPU time
  // (all threads) is the work itself.
  std::printf(
      "bench proprio: CPU time (all threads): reference %.2f s, fast %.2f s (%.2fx less); trial "
      "time / (CPU time / %d threads): reference %.1fx, fast %.1fx\n",
      ref_cpu, fast_cpu, ref_cpu / fast_cpu, threads, trial_s * threads / ref_cpu,
      trial_s * threads / fast_cpu);
  const Memory a = InChild(file, 20, threads);
  const Memory b = InChild(file, 14, threads);
  std::printf(
      "bench proprio: peak RSS during synthesis grew by %.0f MB for the 20 m trial and %.0f MB "
      "for the 14 m trial (%.1f s): ratio %.2f (streaming: ~1, output goes straight to disk)\n",
      a.rss_after_mb - a.rss_before_mb, b.rss_after_mb - b.rss_before_mb, b.trial_s,
      (a.rss_after_mb - a.rss_before_mb) / std::max(1.0, b.rss_after_mb - b.rss_before_mb));
  return 0;
}
