#pragma once
// The merged results of a sweep: OUT/results.csv and OUT/results.md, one row per point in point
// order (point id, the override values as written in the spec, the seed, every metric), built
// only from the points' result files, so the bytes depend on the spec alone, never on --jobs or
// on the pool or Slurm having run the points.
#include <string>
#include <vector>

#include "sweep/spec.h"

namespace lagr::sweep {

/// A point that is not done, and why.
struct NotDone {
  std::string id, reason;
};

/// The points of `spec` not done in `out_dir` (point order).
std::vector<NotDone> PointsNotDone(const SweepSpec& spec, const std::string& out_dir);

/// results.csv / results.md of the done points (throws when a point's result cannot be read).
std::string ResultsCsv(const SweepSpec& spec, const std::string& out_dir);
std::string ResultsMarkdown(const SweepSpec& spec, const std::string& out_dir);

/// Writes OUT/results.csv and OUT/results.md (atomically, the CSV last) when every point is done
/// and returns an empty list; otherwise removes any earlier results and returns the points not
/// done.
std::vector<NotDone> MergeResults(const SweepSpec& spec, const std::string& out_dir);

/// Removes OUT/results.csv and OUT/results.md (before points are rerun).
void RemoveResults(const std::string& out_dir);

}  // namespace lagr::sweep
