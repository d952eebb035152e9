// Benchmark: one whole trial with every sensor, writing included (bramble1-1 by default), against
// the trial's own duration measured in the same run: the real-time factor of the whole trial and
// the per-stage table of where its wall-clock time goes (pipeline::SimulateToLog's profile), with
// the peak resident memory of the process.
// Usage: lagrsim_bench_trial [SCENARIO.yaml] [--threads N]
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "pipeline/simulate.h"

int main(int argc, char** argv) {
  std::string file = std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  int threads = 2;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      file = argv[i];
  }
  try {
    lagr::scenarios::SuiteSpec suite;
    const auto sc = lagr::scenarios::LoadScenario(file, &suite);
    const auto dir =
        std::filesystem::temp_directory_path() / ("lagr_bench_trial_" + std::to_string(::getpid()));
    const auto r = lagr::pipeline::SimulateToLog(sc, sc.suite.empty() ? nullptr : &suite,
                                                 dir.string(), true, nullptr, threads);
    std::filesystem::remove_all(dir);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    std::printf("whole trial %s, every sensor, writing included, %d threads:\n%s", sc.name.c_str(),
                threads, r.profile.Table(r.wall_s, r.summary.duration_s).c_str());
    std::printf(
        "benchmark: whole trial %.1f s of trial in %.2f s wall, %.1fx real time (target 20x); "
        "peak memory %.0f MB\n",
        r.summary.duration_s, r.wall_s, r.RealTimeFactor(), ru.ru_maxrss / 1024.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lagrsim_bench_trial: %s\n", e.what());
    return 1;
  }
  return 0;
}
