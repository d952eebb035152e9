#pragma once
// The local pool of `lagrsim sweep`: runs the given points of a sweep, each in its own child
// process (`EXE sweep-point SPEC --out OUT --index I`, output in OUT/logs/<id>.txt), at most
// `jobs` at a time, with progress on the terminal. A child that exits non-zero or dies by a
// signal (SIGKILL, a file-size limit) is reported by its point id; its point has no marker.
#include <functional>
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

/// One child process of a pool: `argv[0]` the binary (absolute), stdout and stderr to `log`.
struct Child {
  std::string id;  ///< reported on failure
  std::vector<std::string> argv;
  std::string log;
};

/// How RunChildren reports: progress "`what` <n> `unit`s", failures "`tag`: `unit` ID failed: ...".
struct ChildrenReport {
  std::string what, unit, tag;
  bool verbose = true;
};

/// Runs `children` at most `jobs` at a time with progress on the terminal. A child counts as
/// failed when it exits non-zero, dies by a signal, or `check(i)` (called when child i ended; may
/// be empty) returns a reason; failures are reported as they happen and returned in child order.
/// The generic engine of RunPool, also used by `lagrsim evaluate`.
std::vector<NotDone> RunChildren(const std::vector<Child>& children, int jobs,
                                 const ChildrenReport& how,
                                 const std::function<std::string(size_t)>& check);

/// Runs `todo` (indices into spec.points) through child processes.
PoolResult RunPool(const SweepSpec& spec, const std::vector<size_t>& todo, const Launch& l,
                   int jobs, bool verbose = true);

/// "exit 1", "killed by signal 9 (Killed)" for a waitpid status.
std::string DescribeStatus(int status);

}  // namespace lagr::sweep
