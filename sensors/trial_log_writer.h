#pragma once
// Writes a TrialLog (docs/triallog.md) atomically: everything goes into a temporary folder
// beside the destination, which is renamed into place only when complete.
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/labels.h"
#include "sim/timeline.h"

namespace lagr::sensors {

inline constexpr const char* kTrialLogFormat = "lagrsim-triallog";
inline constexpr int kTrialLogVersion = 1;

/// What a simulated trial produced.
struct TrialProducts {
  const scenarios::Scenario* scenario;
  const scenes::Scene* scene;
  const sim::Timeline* timeline;
  const std::vector<sim::LabelInterval>* labels;
};

/// Writes the TrialLog of `p` into `dir`. Refuses an existing `dir` unless `overwrite`.
/// Throws std::runtime_error naming the path on any I/O failure; `dir` is then untouched.
void WriteTrialLog(const TrialProducts& p, const std::string& dir, bool overwrite);

}  // namespace lagr::sensors
