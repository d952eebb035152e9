#pragma once
// `lagrsim sweep SPEC --out DIR [--jobs N] [--slurm [--partition P] [--dry-run]]`
// (docs/sweeps.md): loads the sweep spec (any error is reported and nothing runs), skips the
// points whose completion marker is valid, reports by name and redoes the others, runs them in a
// local pool of child processes or as a Slurm job array, merges DIR/results.csv and results.md,
// prints the time per point, and returns 1 when a point failed. The hidden `sweep-point` and
// `sweep-merge` are what the pool's children and the Slurm jobs run.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace lagr::tools {

struct SweepArgs {
  std::string spec, out_dir;
  int jobs = 0;  ///< 0: all cores
  bool slurm = false, dry_run = false;
  std::string partition;
  size_t index = 0;  ///< sweep-point
  int threads = 1;   ///< sweep-point: signal-synthesis workers
};

/// The three subcommands, registered on `app`; Dispatch runs the one that was given (returns -1
/// when none of them was).
struct SweepCommands {
  CLI::App *sweep = nullptr, *point = nullptr, *merge = nullptr;
  std::shared_ptr<SweepArgs> args;
};
SweepCommands AddSweepCommands(CLI::App& app);
int DispatchSweep(const SweepCommands& c);

}  // namespace lagr::tools
