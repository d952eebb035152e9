#pragma once
// The local pool of `lagrsim sweep`: runs the given points of a sweep, each in its own child
// process (`EXE sweep-point SPEC --out OUT --index I`, output in OUT/logs/<id>.txt), at most
// `jobs` at a time, with progress on the terminal. A child that exits non-zero or dies by a
// signal (SIGKILL, a file-size limit) is reported by its point id; its point has no marker.
#include <string>
#include <vector>

#include "sweep/merge.h"
#include "sweep/spec.h"

namespace lagr::sweep {

/// How a batch of child processes went.
struct PoolResult {
  std::vector<NotDone> failed;  ///< point order
  double wall_s = 0;
};

/// Where and how to start a point's process.
struct Launch {
  std::string exe;        ///< the lagrsim binary (absolute)
  std::string spec_file;  ///< absolute
  std::string out_dir;    ///< absolute
};

/// Runs `todo` (indices into spec.points) through child processes.
PoolResult RunPool(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                   int jobs, bool verbose = true);

/// "exit 1", "killed by signal 9 (Killed)" for a waitpid status.
std::string DescribeStatus(int status);

}  // namespace lagr::sweep
