#pragma once
// One scenario, end to end: world, trial in MuJoCo, onboard estimate, labels, TrialLog.
#include <string>

#include "scenarios/scenario.h"
#include "sim/trial.h"
#include "sim/trial_summary.h"

namespace lagr::sensors {

struct SimulationResult {
  sim::TrialSummary summary;
  double wall_s = 0;     ///< wall-clock time of the whole run
  double physics_s = 0;  ///< wall-clock time of the physics and controller alone
};

/// Simulates `scenario` and writes its TrialLog to `out_dir` (atomically; refuses to replace an
/// existing folder unless `overwrite`). Throws on any error, leaving `out_dir` untouched.
SimulationResult SimulateToLog(const scenarios::Scenario& scenario, const std::string& out_dir,
                               bool overwrite, const sim::ProgressFn& progress = nullptr);

}  // namespace lagr::sensors
