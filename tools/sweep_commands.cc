#include "tools/sweep_commands.h"

#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/config_io.h"
#include "core/executable.h"
#include "core/format.h"
#include "sweep/merge.h"
#include "sweep/point.h"
#include "sweep/pool.h"
#include "sweep/slurm.h"

namespace lagr::tools {
namespace fs = std::filesystem;
namespace {

sweep::Launch MakeLaunch(const SweepArgs& a) {
  return {core::ExecutablePath(), fs::absolute(a.spec).lexically_normal().string(),
          fs::absolute(a.out_dir).lexically_normal().string()};
}

// The points to run, each redone one reported by name.
std::vector<size_t> Todo(const sweep::SweepSpec& spec, const std::string& out, bool verbose) {
  std::vector<size_t> todo;
  for (size_t i = 0; i < spec.points.size(); ++i) {
    const sweep::PointStatus s = sweep::CheckPoint(spec.points[i], out);
    if (s.state == sweep::PointState::kDone) continue;
    todo.push_back(i);
    if (verbose && s.state != sweep::PointState::kNew)
      std::fprintf(stderr, "sweep: redoing %s: %s\n", spec.points[i].id.c_str(), s.reason.c_str());
  }
  return todo;
}

// Time per point: wall x slots minus the points' own work, over the points run.
void PrintTiming(const char* how, const sweep::SweepSpec& spec, const std::vector<size_t>& todo,
                 const std::string& out, double wall, int slots) {
  if (todo.empty()) return;
  double work = 0;
  for (size_t i : todo) work += sweep::PointWallSeconds(spec.points[i], out);
  const double n = static_cast<double>(todo.size());
  std::printf(
      "%s: %zu points in %s s on %d slots: %s s wall per point, point work %s s mean, "
      "overhead %s s per point\n",
      how, todo.size(), core::Fixed(wall, 2).c_str(), slots, core::Fixed(wall / n, 3).c_str(),
      core::Fixed(work / n, 3).c_str(), core::Fixed((wall * slots - work) / n, 3).c_str());
}

int Report(const std::vector<sweep::NotDone>& missing, const sweep::SweepSpec& spec,
           const std::string& out) {
  if (missing.empty()) {
    std::printf("sweep %s: %zu points; wrote %s/results.csv and %s/results.md\n", spec.name.c_str(),
                spec.points.size(), out.c_str(), out.c_str());
    return 0;
  }
  for (const auto& m : missing)
    std::fprintf(stderr, "sweep: point %s not done: %s\n", m.id.c_str(), m.reason.c_str());
  std::fprintf(stderr,
               "sweep %s: %zu of %zu points not done; no results written (rerun to redo them)\n",
               spec.name.c_str(), missing.size(), spec.points.size());
  return 1;
}

int Sweep(const SweepArgs& a) {
  const sweep::SweepSpec spec = sweep::LoadSweepSpec(a.spec);
  const sweep::Launch l = MakeLaunch(a);
  sweep::SlurmOptions so;
  so.partition = a.partition;
  if (a.dry_run) {
    const std::vector<size_t> todo = Todo(spec, l.out_dir, false);
    if (todo.empty()) {
      std::printf("# all %zu points of %s are done: nothing to submit\n", spec.points.size(),
                  l.out_dir.c_str());
      return 0;
    }
    std::printf("# %s/slurm/array.sh\n%s\n# %s/slurm/merge.sh\n%s", l.out_dir.c_str(),
                sweep::ArrayScript(spec, todo, l, so).c_str(), l.out_dir.c_str(),
                sweep::MergeScript(spec, l, so, "<arrayjob>").c_str());
    return 0;
  }
  const std::vector<size_t> todo = Todo(spec, l.out_dir, true);
  std::fprintf(stderr, "sweep %s: %zu points, %zu done, %zu to run\n", spec.name.c_str(),
               spec.points.size(), spec.points.size() - todo.size(), todo.size());
  fs::create_directories(l.out_dir);
  if (!todo.empty()) sweep::RemoveResults(l.out_dir);
  const int jobs =
      a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (a.slurm && !todo.empty()) {
    const sweep::SlurmResult r = sweep::RunSlurm(spec, todo, l, so);
    for (const auto& t : r.failed_tasks) std::fprintf(stderr, "sweep: slurm task %s\n", t.c_str());
    PrintTiming("slurm", spec, todo, l.out_dir, r.wall_s, jobs);
    if (!fs::exists(fs::path(l.out_dir) / "results.csv"))
      return Report(sweep::MergeResults(spec, l.out_dir), spec, l.out_dir);
    return Report(sweep::PointsNotDone(spec, l.out_dir), spec, l.out_dir);
  }
  const sweep::PoolResult r = sweep::RunPool(spec, todo, l, jobs);
  PrintTiming("pool", spec, todo, l.out_dir, r.wall_s, jobs);
  return Report(sweep::MergeResults(spec, l.out_dir), spec, l.out_dir);
}

}  // namespace

SweepCommands AddSweepCommands(CLI::App& app) {
  SweepCommands c;
  c.args = std::make_shared<SweepArgs>();
  SweepArgs& a = *c.args;
  c.sweep = app.add_subcommand(
      "sweep",
      "run a sweep spec (docs/sweeps.md): every point in a local pool of processes or a Slurm job "
      "array, resumable; DIR/results.csv and results.md");
  c.sweep->add_option("spec", a.spec, "sweep spec YAML")->required();
  c.sweep->add_option("--out", a.out_dir, "output folder")->required();
  c.sweep->add_option("--jobs", a.jobs, "points run at once (default: all cores)");
  auto* slurm = c.sweep->add_flag("--slurm", a.slurm,
                                  "submit a Slurm job array and a merge job, and wait for them");
  c.sweep->add_option("--partition", a.partition, "Slurm partition (default: the cluster's)")
      ->needs(slurm);
  c.sweep->add_flag("--dry-run", a.dry_run, "print the Slurm scripts only")->needs(slurm);
  c.point = app.add_subcommand("sweep-point",
                               "run one point of a sweep (the pool's children, Slurm tasks)")
                ->group("");
  c.point->add_option("spec", a.spec, "sweep spec YAML")->required();
  c.point->add_option("--out", a.out_dir, "output folder")->required();
  c.point->add_option("--index", a.index, "point index")->required();
  c.point->add_option("--threads", a.threads, "signal-synthesis workers");
  c.merge =
      app.add_subcommand("sweep-merge", "merge a sweep's points into results.csv and results.md")
          ->group("");
  c.merge->add_option("spec", a.spec, "sweep spec YAML")->required();
  c.merge->add_option("--out", a.out_dir, "output folder")->required();
  return c;
}

int DispatchSweep(const SweepCommands& c) {
  const SweepArgs& a = *c.args;
  if (*c.sweep) return Sweep(a);
  if (*c.point) {
    sweep::RunPoint(sweep::LoadSweepSpec(a.spec, a.index), a.index, a.out_dir, a.threads);
    return 0;
  }
  if (*c.merge) {
    const sweep::SweepSpec spec = sweep::LoadSweepSpec(a.spec);
    return Report(sweep::MergeResults(spec, a.out_dir), spec, a.out_dir);
  }
  return -1;
}

}  // namespace lagr::tools
