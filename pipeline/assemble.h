#pragma once
// A simulated trial into a TrialLog (docs/triallog.md): the signal synthesis, the per-stop lidar
// and camera products and the simulator's ground truth, written through the one TrialLog writer
// (triallog/writer.h), atomically: the log appears only when complete.
#include <functional>
#include <string>
#include <vector>

#include "core/profile.h"
#include "pipeline/extero.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "scenes/scene.h"
#include "sim/labels.h"
#include "sim/timeline.h"

namespace lagr::pipeline {

/// What a simulated trial produced.
struct TrialProducts {
  const scenarios::Scenario* scenario;
  const scenes::Scene* scene;
  const sim::Timeline* timeline;
  const std::vector<sim::LabelInterval>* labels;
  const scenarios::SuiteSpec* suite = nullptr;   ///< proprioceptive sensors; none when null
  int threads = 0;                               ///< synthesis workers (0 = all cores)
  std::function<void(double, double)> progress;  ///< synthesis progress (done, total), s
  core::StageProfile* profile = nullptr;         ///< per-stage wall-clock time (optional)
  /// The proprioceptive synthesis in a thread of its own while the exteroceptive stops are
  /// scanned, rendered and written (and each stop's files are written while the next one is
  /// scanned and rendered). false: one after the other, the former path (kept for benchmarks).
  /// The log's bytes are the same either way.
  bool overlap = true;
  /// Overlapped: the exteroceptive sensors already being built in their own thread (started
  /// with the same profile, within kOverlapStage); null: started here.
  ExteroThread* extero = nullptr;
};

/// The profile stage of the overlapped part of a trial (TrialProducts::overlap): the physics and
/// then the proprio synthesis on one thread, the extero sensors (built while the physics runs)
/// and the truth files on another. Its parts overlap, so their times add up to more than it.
inline constexpr const char* kOverlapStage =
    "overlapped: physics, proprio || extero thread (parts overlap)";

/// Writes the TrialLog of `p` into `dir`. Refuses an existing `dir` unless `overwrite`.
/// Throws std::runtime_error naming the path on any I/O failure; `dir` is then untouched.
void WriteTrialLog(const TrialProducts& p, const std::string& dir, bool overwrite);

}  // namespace lagr::pipeline
