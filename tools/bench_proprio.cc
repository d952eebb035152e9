// Benchmark: real-time factor of synthesising all signals of the default suite for a 20 m trial,
// against the trial's own duration measured in the same run, and the peak memory of a 10 m and a
// 20 m trial (each in its own process): streaming keeps it from growing with the trial's length.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "pipeline/proprio_sinks.h"
#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sensors/proprio_synth.h"
#include "sim/trial.h"

namespace {

struct Result {
  double trial_s, synth_s, rss_before_mb, rss_after_mb;
};

Result Run(const std::string& file, double path_m, int threads) {
  lagr::scenarios::SuiteSpec suite;
  auto sc = lagr::scenarios::LoadScenario(file, &suite);
  sc.locale.path_length_m = path_m;
  const auto scene = lagr::scenes::BuildScene(sc);
  lagr::sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                            sc.physics.timestep_s, sc.seed);
  const auto tl = lagr::sim::RunTrial(sc, scene, est);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double before = ru.ru_maxrss / 1024.0;
  const auto dir =
      std::filesystem::temp_directory_path() / ("lagr_bench_proprio_" + std::to_string(::getpid()));
  const auto t0 = std::chrono::steady_clock::now();
  lagr::sensors::SynthesizeProprio(sc, suite, tl, lagr::pipeline::WavSinks(dir.string()), threads);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  getrusage(RUSAGE_SELF, &ru);
  std::filesystem::remove_all(dir);
  return {tl.samples.back().t, wall, before, ru.ru_maxrss / 1024.0};
}

// Runs in a child process so that each measurement has its own peak RSS.
Result InChild(const std::string& file, double path_m, int threads) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Result r = Run(file, path_m, threads);
    if (write(fd[1], &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r))) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Result r{};
  if (read(fd[0], &r, sizeof(r)) != static_cast<ssize_t>(sizeof(r)))
    std::fprintf(stderr, "child failed\n");
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  const Result a = InChild(file, 20, 2);
  const Result b = InChild(file, 14, 2);
  std::printf(
      "bench proprio: 19 signals of a 20 m trial (%.1f s) synthesised in %.2f s on 2 threads "
      "=> real-time factor %.1fx (target >= 20x)\n",
      a.trial_s, a.synth_s, a.trial_s / a.synth_s);
  std::printf(
      "bench proprio: peak RSS during synthesis grew by %.0f MB for the 20 m trial and %.0f MB "
      "for the 14 m trial (%.1f s): ratio %.2f (streaming: ~1, output goes straight to disk)\n",
      a.rss_after_mb - a.rss_before_mb, b.rss_after_mb - b.rss_before_mb, b.trial_s,
      (a.rss_after_mb - a.rss_before_mb) / std::max(1.0, b.rss_after_mb - b.rss_before_mb));
  return 0;
}
