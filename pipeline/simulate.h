#pragma once
// One scenario, end to end: world, trial in MuJoCo, onboard estimate, labels, TrialLog.
#include <string>

#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "sim/trial.h"
#include "sim/trial_summary.h"

namespace lagr::pipeline {

struct SimulationResult {
  sim::TrialSummary summary;
  double wall_s = 0;     ///< wall-clock time of the whole run
  double physics_s = 0;  ///< wall-clock time of the physics and controller alone
  double proprio_s = 0;  ///< wall-clock time of writing the log incl. the signal synthesis
};

/// Simulates `scenario` and writes its TrialLog to `out_dir` (atomically; refuses to replace an
/// existing folder unless `overwrite`). Throws on any error, leaving `out_dir` untouched.
/// `suite` null: no proprioceptive signals. `threads`: synthesis workers (0 = all cores).
SimulationResult SimulateToLog(const scenarios::Scenario& scenario, const scenarios::SuiteSpec* suite,
                               const std::string& out_dir, bool overwrite,
                               const sim::ProgressFn& progress = nullptr, int threads = 0);

}  // namespace lagr::pipeline
