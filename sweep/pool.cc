#include "sweep/pool.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "core/progress.h"
#include "sweep/point.h"

namespace lagr::sweep {
namespace fs = std::filesystem;
namespace {

// Starts one child; its stdout and stderr go to `log`.
pid_t Spawn(const Launch& l, size_t index, const std::string& log) {
  const std::string idx = std::to_string(index);
  std::vector<std::string> args{l.exe,     "sweep-point", l.spec_file, "--out",
                                l.out_dir, "--index",     idx};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(l.exe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

}  // namespace

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "status " + std::to_string(status);
}

PoolResult RunPool(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                   int jobs, bool verbose) {
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(fs::path(l.out_dir) / "logs");
  core::Progress prog("sweep " + spec.name, "points", 10);
  std::map<pid_t, size_t> running;
  std::vector<std::pair<size_t, std::string>> failed;
  size_t next = 0, finished = 0;
  jobs = std::max(1, jobs);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const size_t i = todo[next++];
      const std::string log =
          (fs::path(l.out_dir) / "logs" / (spec.points[i].id + ".txt")).string();
      running[Spawn(l, i, log)] = i;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t i = it->second;
    running.erase(it);
    ++finished;
    const Point& p = spec.points[i];
    const PointStatus st = CheckPoint(p, l.out_dir);
    if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) || st.state != PointState::kDone) {
      std::string why = DescribeStatus(status);
      const std::string err = PointError(p, l.out_dir);
      if (!err.empty()) why += ": " + err;
      failed.push_back({i, why});
      if (verbose)
        std::fprintf(stderr, "\nsweep: point %s failed: %s\n", p.id.c_str(), why.c_str());
    }
    if (verbose) prog.Update(static_cast<double>(finished), static_cast<double>(todo.size()));
  }
  if (verbose && !todo.empty()) prog.Done();
  std::sort(failed.begin(), failed.end());
  PoolResult r;
  for (const auto& [i, why] : failed) r.failed.push_back({spec.points[i].id, why});
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace lagr::sweep
