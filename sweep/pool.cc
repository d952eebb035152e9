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
pid_t Spawn(const Child& c) {
  std::vector<std::string> args = c.argv;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    const int fd = open(c.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(args[0].c_str(), argv.data());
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

std::vector<NotDone> RunChildren(const std::vector<Child>& children, int jobs,
                                 const ChildrenReport& how,
                                 const std::function<std::string(size_t)>& check) {
  const bool verbose = how.verbose;
  core::Progress prog(how.what, how.unit + "s", 10);
  std::map<pid_t, size_t> running;
  std::vector<std::pair<size_t, std::string>> failed;
  size_t next = 0, finished = 0;
  jobs = std::max(1, jobs);
  while (next < children.size() || !running.empty()) {
    while (next < children.size() && static_cast<int>(running.size()) < jobs) {
      running[Spawn(children[next])] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const size_t i = it->second;
    running.erase(it);
    ++finished;
    const bool exited_ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const std::string bad = check ? check(i) : std::string();
    if (!exited_ok || !bad.empty()) {
      std::string why = DescribeStatus(status);
      if (!bad.empty()) why += ": " + bad;
      failed.push_back({i, why});
      if (verbose)
        std::fprintf(stderr, "\n%s: %s %s failed: %s\n", how.tag.c_str(), how.unit.c_str(),
                     children[i].id.c_str(), why.c_str());
    }
    if (verbose) prog.Update(static_cast<double>(finished), static_cast<double>(children.size()));
  }
  if (verbose && !children.empty()) prog.Done();
  std::sort(failed.begin(), failed.end());
  std::vector<NotDone> r;
  for (const auto& [i, why] : failed) r.push_back({children[i].id, why});
  return r;
}

PoolResult RunPool(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                   int jobs, bool verbose) {
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(fs::path(l.out_dir) / "logs");
  std::vector<Child> children;
  for (const size_t i : todo)
    children.push_back(
        {spec.points[i].id,
         {l.exe, "sweep-point", l.spec_file, "--out", l.out_dir, "--index", std::to_string(i)},
         (fs::path(l.out_dir) / "logs" / (spec.points[i].id + ".txt")).string()});
  // A point is done only with its marker; a child that exited 0 without one failed too. The
  // reason is the exit status with the point's error.txt, as before.
  const auto check = [&](size_t k) -> std::string {
    const Point& p = spec.points[todo[k]];
    if (CheckPoint(p, l.out_dir).state == PointState::kDone) return "";
    const std::string err = PointError(p, l.out_dir);
    return err.empty() ? "no completion marker" : err;
  };
  PoolResult r;
  r.failed = RunChildren(children, jobs, {"sweep " + spec.name, "point", "sweep", verbose}, check);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace lagr::sweep
