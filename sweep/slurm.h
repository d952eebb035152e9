#pragma once
// Sweeps through Slurm: a job array with one task per point to run (each task
// `EXE sweep-point SPEC --out OUT --index $SLURM_ARRAY_TASK_ID`) and a merge job
// (`EXE sweep-merge SPEC --out OUT`) that depends on it (afterok), written to OUT/slurm/array.sh
// and OUT/slurm/merge.sh and submitted with `sbatch --parsable`. The caller waits by polling
// `squeue -t all`: once no task of the array is left, a merge job whose dependency can never be
// satisfied (a task failed) is cancelled, and the points' markers on disk say what is done.
#include <string>
#include <vector>

#include "sweep/merge.h"
#include "sweep/pool.h"
#include "sweep/spec.h"

namespace lagr::sweep {

struct SlurmOptions {
  std::string partition;  ///< empty: the cluster's default
  double poll_s = 0.5;
};

/// "0-3,5,7-8" for sorted indices.
std::string ArrayRanges(const std::vector<size_t>& indices);

/// The job-array script for `todo` (indices into spec.points).
std::string ArrayScript(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                        const SlurmOptions& o);
/// The merge script; `array_job` is the array's job id (or a placeholder for --dry-run).
std::string MergeScript(const SweepSpec& spec, const Launch& l, const SlurmOptions& o,
                        const std::string& array_job);

struct SlurmResult {
  std::string array_job, merge_job;
  std::vector<std::string> failed_tasks;  ///< "p003 (task 3): FAILED" from squeue
  bool merge_cancelled = false;
  double wall_s = 0;
};

/// Writes the scripts, submits them, and waits until the array and the merge are finished.
/// Throws std::runtime_error when sbatch fails (its message included).
SlurmResult RunSlurm(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                     const SlurmOptions& o, bool verbose = true);

}  // namespace lagr::sweep
