#pragma once
// One sweep point, run by its own process (`lagrsim sweep-point`, from the local pool or a Slurm
// array task) into OUT/points/<id>/:
//   scenario.yaml  the point's scenario (the base with its overrides and seed), written first
//   log/           its TrialLog (atomic; removed after measuring unless keep_logs)
//   result.txt     the metrics, "name<TAB>value" per line in spec order (atomic)
//   timing.txt     the point's wall time (informative; not part of the results)
//   done.json      the completion marker, written last: the point's id, the hash of its spec and
//                  the hash of result.txt
//   error.txt      why the point failed (no done.json then)
// A point counts as done only when done.json is exactly the marker of the current spec hash and
// the current result.txt, so a killed, half-written or corrupted point is redone.
//
// Fault injection for the fault tests (docs/sweeps.md): LAGRSIM_SWEEP_FAULT holds comma-separated
// faults, each for one point id: fail:ID (the point throws before simulating), kill:ID (the point
// raises SIGKILL half way through its simulation), fsize:ID:BYTES (the point's files are limited
// to BYTES with RLIMIT_FSIZE, as a disk that fills up mid-write).
#include <string>
#include <vector>

#include "sweep/spec.h"

namespace lagr::sweep {

enum class PointState { kDone, kNew, kIncomplete, kCorrupt, kStale, kFailed };

struct PointStatus {
  PointState state = PointState::kNew;
  std::string reason;  ///< why it is not done ("" when done or new)
};

/// OUT/points/<id>.
std::string PointDir(const std::string& out_dir, const Point& p);

/// Whether point `p` of `spec` is done in `out_dir`, and if not, why.
PointStatus CheckPoint(const Point& p, const std::string& out_dir);

/// Runs point `index` (simulates, measures, writes the result and then the marker). On failure
/// writes error.txt and rethrows. `threads`: signal-synthesis workers.
void RunPoint(const SweepSpec& spec, size_t index, const std::string& out_dir, int threads);

/// The measured values of a done point, in spec metric order (Measured::Show text).
std::vector<std::string> ReadPointResult(const SweepSpec& spec, const Point& p,
                                         const std::string& out_dir);

/// The point's wall time from timing.txt (seconds; 0 when absent).
double PointWallSeconds(const Point& p, const std::string& out_dir);

/// The first line of the point's error.txt ("" when absent).
std::string PointError(const Point& p, const std::string& out_dir);

}  // namespace lagr::sweep
