#include "sweep/slurm.h"

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/atomic_file.h"
#include "core/progress.h"

namespace lagr::sweep {
namespace fs = std::filesystem;
namespace {

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs a shell command; returns its exit code and stdout (stderr joined to it).
int Run(const std::string& cmd, std::string& out) {
  out.clear();
  FILE* f = popen((cmd + " 2>&1").c_str(), "r");
  if (!f) return -1;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), f)) > 0) out.append(buf.data(), n);
  const int st = pclose(f);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string Header(const SlurmOptions& o, const std::string& job) {
  std::string s = "#!/bin/bash\n#SBATCH --job-name=" + job + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  return s;
}

std::string Submit(const std::string& script) {
  std::string out;
  const int rc = Run("sbatch --parsable " + Quote(script), out);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (rc != 0)
    throw std::runtime_error("sbatch " + script + " failed (exit " + std::to_string(rc) +
                             "): " + out);
  const size_t nl = out.rfind('\n');
  std::string id = nl == std::string::npos ? out : out.substr(nl + 1);
  id = id.substr(0, id.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch " + script + ": unexpected output '" + out + "'");
  return id;
}

bool Active(const std::string& state) {
  return state == "PENDING" || state == "RUNNING" || state == "CONFIGURING" ||
         state == "COMPLETING" || state == "SUSPENDED" || state == "REQUEUED" ||
         state == "RESIZING";
}

// One poll of squeue: the array's active tasks and its failed ones, and the merge's state and
// reason ("" when gone).
struct Poll {
  bool ok = true;  ///< false: squeue failed (retried)
  int array_active = 0, array_done = 0;
  std::vector<std::string> failed;
  std::string merge_state, merge_reason;
};

Poll PollJobs(const std::string& array, const std::string& merge) {
  std::string out;
  const int rc = Run("squeue -h -t all -j " + array + "," + merge + " -o '%i|%T|%r'", out);
  Poll p;
  // Jobs purged from the controller's memory are finished ("Invalid job id specified").
  if (rc != 0 && out.find("Invalid job id") == std::string::npos) p.ok = false;
  std::stringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const size_t a = line.find('|'), b = line.find('|', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    const std::string id = line.substr(0, a), state = line.substr(a + 1, b - a - 1);
    if (id == merge) {
      p.merge_state = state;
      p.merge_reason = line.substr(b + 1);
    } else if (id.rfind(array, 0) == 0) {
      if (Active(state))
        ++p.array_active;
      else
        ++p.array_done;
      if (!Active(state) && state != "COMPLETED") p.failed.push_back(id + ": " + state);
    }
  }
  return p;
}

}  // namespace

std::string ArrayRanges(const std::vector<size_t>& v) {
  std::string s;
  for (size_t i = 0; i < v.size();) {
    size_t j = i;
    while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(v[i]);
    if (j > i) {
      s += '-';
      s += std::to_string(v[j]);
    }
    i = j + 1;
  }
  return s;
}

std::string ArrayScript(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                        const SlurmOptions& o) {
  const std::string logs = (fs::path(l.out_dir) / "slurm" / "task_%a.out").string();
  return Header(o, "lagrsim-sweep-" + spec.name) + "#SBATCH --array=" + ArrayRanges(todo) +
         "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output=" + logs +
         "\n# One sweep point per array task (docs/sweeps.md).\nexec " + Quote(l.exe) +
         " sweep-point " + Quote(l.spec_file) + " --out " + Quote(l.out_dir) +
         " --index \"$SLURM_ARRAY_TASK_ID\"\n";
}

std::string MergeScript(const SweepSpec& spec, const Launch& l, const SlurmOptions& o,
                        const std::string& array_job) {
  const std::string log = (fs::path(l.out_dir) / "slurm" / "merge.out").string();
  return Header(o, "lagrsim-sweep-" + spec.name + "-merge") +
         "#SBATCH --dependency=afterok:" + array_job +
         "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --output=" + log +
         "\n# Merges the points into results.csv and results.md once every task succeeded.\nexec " +
         Quote(l.exe) + " sweep-merge " + Quote(l.spec_file) + " --out " + Quote(l.out_dir) + "\n";
}

SlurmResult RunSlurm(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                     const SlurmOptions& o, bool verbose) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = fs::path(l.out_dir) / "slurm";
  fs::create_directories(dir);
  SlurmResult r;
  const fs::path array_sh = dir / "array.sh", merge_sh = dir / "merge.sh";
  core::WriteFileAtomic(array_sh, ArrayScript(spec, todo, l, o));
  r.array_job = Submit(array_sh.string());
  core::WriteFileAtomic(merge_sh, MergeScript(spec, l, o, r.array_job));
  r.merge_job = Submit(merge_sh.string());
  if (verbose)
    std::fprintf(stderr, "sweep: submitted array job %s (%zu tasks) and merge job %s\n",
                 r.array_job.c_str(), todo.size(), r.merge_job.c_str());
  core::Progress prog("sweep " + spec.name + " (slurm)", "tasks", 10);
  for (int bad_polls = 0;;) {
    const Poll p = PollJobs(r.array_job, r.merge_job);
    if (!p.ok) {
      if (++bad_polls > 120) throw std::runtime_error("squeue keeps failing; is slurmctld up?");
      std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
      continue;
    }
    bad_polls = 0;
    if (verbose) prog.Update(static_cast<double>(p.array_done), static_cast<double>(todo.size()));
    if (p.array_active == 0 && !Active(p.merge_state)) {
      r.failed_tasks = p.failed;
      break;
    }
    if (p.array_active == 0 && p.merge_state == "PENDING" &&
        p.merge_reason.find("DependencyNeverSatisfied") != std::string::npos) {
      std::string out;
      Run("scancel " + r.merge_job, out);
      r.merge_cancelled = true;
      r.failed_tasks = p.failed;
      break;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_s));
  }
  if (verbose) prog.Done();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace lagr::sweep
