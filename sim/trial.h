#pragma once
// The data-collection trial of SPEC.md §3 in MuJoCo: a straight line, stops every 2 m back from
// the boundary with the above-ground class, constant speed between stops, then up to 4 m into
// the above-ground class, braking on a bumper hit and giving up on a stall. The procedure's
// decisions are the pure state machine of sim/trial_controller.h; RunTrial steps MuJoCo and
// feeds it.
#include <functional>
#include <memory>

#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/onboard_estimator.h"
#include "sim/timeline.h"

namespace lagr::sim {

/// Progress callback: simulated time and the trial's expected length, s.
using ProgressFn = std::function<void(double t, double t_expected)>;

/// Runs the trial in `scene` and returns its timeline. Throws MujocoError on a MuJoCo error or
/// warning, std::runtime_error when the trial exceeds trial.max_duration_s.
Timeline RunTrial(const scenarios::Scenario& scenario, const scenes::Scene& scene,
                  OnboardEstimator& estimator, const ProgressFn& progress = nullptr);

/// The expected duration of the procedure (no obstacles), s; for progress display.
double ExpectedDuration(const scenarios::Scenario& scenario, const scenes::Scene& scene);

}  // namespace lagr::sim
