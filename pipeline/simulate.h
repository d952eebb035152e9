#pragma once
// One scenario, end to end: world, trial in MuJoCo, onboard estimate, labels, TrialLog.
#include <algorithm>
#include <string>

#include "core/profile.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "sim/trial.h"
#include "sim/trial_summary.h"

namespace lagr::pipeline {

struct SimulationResult {
  sim::TrialSummary summary;
  double wall_s = 0;           ///< wall-clock time of the whole run
  core::StageProfile profile;  ///< where that time went, stage by stage
  /// Simulated trial time per wall-clock second of the whole run (writing included).
  double RealTimeFactor() const { return summary.duration_s / std::max(1e-9, wall_s); }
};

/// Simulates `scenario` and writes its TrialLog to `out_dir` (atomically; refuses to replace an
/// existing folder unless `overwrite`). Throws on any error, leaving `out_dir` untouched.
/// `suite` null: no proprioceptive signals. `threads`: synthesis workers (0 = all cores).
/// `overlap`: the sensors overlapped across threads (TrialProducts::overlap; the same bytes).
SimulationResult SimulateToLog(const scenarios::Scenario& scenario,
                               const scenarios::SuiteSpec* suite, const std::string& out_dir,
                               bool overwrite, const sim::ProgressFn& progress = nullptr,
                               int threads = 0, bool overlap = true);

}  // namespace lagr::pipeline
