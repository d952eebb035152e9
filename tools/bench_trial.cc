// Benchmark: one whole trial with every sensor, writing included (bramble1-1 by default), against
// the trial's own duration measured in the same run: the real-time factor of the whole trial and
// the per-stage table of where its wall-clock time goes (pipeline::SimulateToLog's profile), for
// the former path (the sensors one after the other) and the current one (the proprio synthesis in
// its own thread while the stops are cast, rendered and written, each stop written while the next
// is cast) in the same run, checking that both logs have the same bytes; and the peak resident
// memory of a whole trial on a 20 m and a 200 m straight path (scenarios/bench/straight.yaml, its
// path 10x longer set here), each in a process of its own (target: within 1.2x).
// Usage: lagrsim_bench_trial [SCENARIO.yaml] [--threads N] [--new-only] [--no-memory]
//        [--memory-only] [--memory-detail]
// --memory-detail also measures both trials without lidar and cameras.
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/atomic_file.h"
#include "pipeline/simulate.h"

namespace {

namespace fs = std::filesystem;
using lagr::pipeline::SimulationResult;

struct Run {
  SimulationResult r;
  std::string name;
  double cpu_s = 0;  ///< process CPU time of the run, every thread
};

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

// `path_length_m` > 0: the scenario's path that long; `extero` false: without lidar and cameras.
Run Simulate(const std::string& file, const fs::path& dir, int threads, bool overlap,
             double path_length_m = 0, bool extero = true) {
  lagr::scenarios::SuiteSpec suite;
  auto sc = lagr::scenarios::LoadScenario(file, &suite);
  if (path_length_m > 0) sc.locale.path_length_m = path_length_m;
  if (!extero) sc.lidar.enabled = sc.cameras.enabled = false;
  const double cpu0 = CpuSeconds();
  Run run{lagr::pipeline::SimulateToLog(sc, sc.suite.empty() ? nullptr : &suite, dir.string(), true,
                                        nullptr, threads, overlap),
          sc.name};
  run.cpu_s = CpuSeconds() - cpu0;
  return run;
}

// The number of files of `a` that differ from (or are missing in) `b`, and the files compared.
int Differences(const fs::path& a, const fs::path& b, int* files) {
  int bad = 0;
  *files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++*files;
    const fs::path rel = fs::relative(e.path(), a);
    if (!fs::exists(b / rel) ||
        lagr::core::ReadFileBytes(e.path()) != lagr::core::ReadFileBytes(b / rel)) {
      std::printf("  differs: %s\n", rel.string().c_str());
      ++bad;
    }
  }
  return bad;
}

void Print(const char* what, const Run& run, int threads) {
  std::printf("whole trial %s, every sensor, writing included, %d threads, %s:\n%s",
              run.name.c_str(), threads, what,
              run.r.profile.Table(run.r.wall_s, run.r.summary.duration_s).c_str());
  // On a shared machine the wall time depends on the others' load; the CPU time does not.
  std::printf("CPU time %.2f s, every thread (%.1fx real time if %d idle cores were all busy)\n",
              run.cpu_s, run.r.summary.duration_s / std::max(1e-9, run.cpu_s / threads), threads);
}

// Peak resident memory (MB) of a whole trial of `file` in a child process; < 0 on failure.
double PeakMemoryMb(const std::string& file, double path_length_m, bool extero, const fs::path& dir,
                    int threads, double* trial_s) {
  int pipefd[2];
  if (::pipe(pipefd) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(pipefd[0]);
    double d = -1;
    try {
      d = Simulate(file, dir, threads, true, path_length_m, extero).r.summary.duration_s;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "lagrsim_bench_trial: %s: %s\n", file.c_str(), e.what());
    }
    if (::write(pipefd[1], &d, sizeof d) != static_cast<ssize_t>(sizeof d)) d = -1;
    ::_exit(d < 0 ? 1 : 0);
  }
  ::close(pipefd[1]);
  if (pid < 0 ||
      ::read(pipefd[0], trial_s, sizeof *trial_s) != static_cast<ssize_t>(sizeof *trial_s))
    *trial_s = -1;
  ::close(pipefd[0]);
  int status = 0;
  rusage ru{};
  if (pid < 0 || ::wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) ||
      WEXITSTATUS(status) != 0)
    return -1;
  fs::remove_all(dir);
  return ru.ru_maxrss / 1024.0;
}

// `detail`: also without lidar and cameras (what the timeline, physics and synthesis hold).
int MemoryBenchmark(const fs::path& tmp, int threads, bool detail) {
  const std::string file = std::string(LAGR_SOURCE_DIR) + "/scenarios/bench/straight.yaml";
  for (const bool extero : {true, false}) {
    if (!extero && !detail) break;
    double t20 = 0, t200 = 0;
    const double m20 = PeakMemoryMb(file, 20, extero, tmp / "m20", threads, &t20);
    const double m200 = PeakMemoryMb(file, 200, extero, tmp / "m200", threads, &t200);
    if (m20 < 0 || m200 < 0) {
      std::fprintf(stderr, "lagrsim_bench_trial: the memory trials failed\n");
      return 1;
    }
    std::printf(
        "benchmark: peak memory of a whole trial%s, 20 m straight path (%.1f s of trial) %.0f MB, "
        "200 m (%.1f s) %.0f MB: ratio %.2fx (target <= 1.2x)\n",
        extero ? "" : " without lidar and cameras", t20, m20, t200, m200, m200 / m20);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file = std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  int threads = 2;
  bool old_path = true, memory = true, trial = true, detail = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--new-only"))
      old_path = false;
    else if (!std::strcmp(argv[i], "--no-memory"))
      memory = false;
    else if (!std::strcmp(argv[i], "--memory-only"))
      trial = false;
    else if (!std::strcmp(argv[i], "--memory-detail"))
      detail = true;
    else
      file = argv[i];
  }
  const fs::path tmp =
      fs::temp_directory_path() / ("lagr_bench_trial_" + std::to_string(::getpid()));
  try {
    // The memory trials first, while this process has no threads to fork with.
    if (memory && MemoryBenchmark(tmp, threads, detail) != 0) return 1;
    if (!trial) return 0;
    Run before;
    if (old_path) before = Simulate(file, tmp / "before", threads, false);
    const Run after = Simulate(file, tmp / "after", threads, true);
    if (old_path) Print("the sensors one after the other (before)", before, threads);
    Print("the sensors overlapped (after)", after, threads);
    const auto& r = after.r;
    if (old_path) {
      int files = 0;
      const int bad = Differences(tmp / "before", tmp / "after", &files);
      std::printf(
          "benchmark: whole trial before %.2f s wall, %.1fx real time; after %.2f s, %.1fx: "
          "%.2fx faster; %d of %d files differ\n",
          before.r.wall_s, before.r.RealTimeFactor(), r.wall_s, r.RealTimeFactor(),
          before.r.wall_s / r.wall_s, bad, files);
      if (bad) return 1;
    }
    fs::remove_all(tmp);
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    double load[1] = {0};
    if (getloadavg(load, 1) != 1) load[0] = -1;
    std::printf(
        "benchmark: whole trial %.1f s of trial in %.2f s wall, %.1fx real time (target 20x); "
        "peak memory %.0f MB; load average %.1f\n",
        r.summary.duration_s, r.wall_s, r.RealTimeFactor(), ru.ru_maxrss / 1024.0, load[0]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lagrsim_bench_trial: %s\n", e.what());
    fs::remove_all(tmp);
    return 1;
  }
  return 0;
}
