#pragma once
// The metrics a regression suite can bound (regress/suite.h), measured on a TrialLog through
// the triallog/ readers:
//   trial facts   stops, end_reason, stall (1 when end_reason is stall), duration_s,
//                 final_drive_m (the simulator's true final drive when the case was simulated;
//                 for a given log, the pose estimate's distance from the last stop to the end),
//                 classes_labelled (distinct classes in labels/intervals.csv), labelled.<class>
//                 (1 when the class is labelled)
//   signal facts  signal.<name>.rms, .peak (full-scale units, |v| <= 1) and .clip_fraction (the
//                 fraction of samples at full scale) of proprio/<name>.wav
//   extero facts  extero_stops, lidar.points_per_stop_min / _mean (points of the stops' PLYs),
//                 camera.images_present (fraction of extero stops whose left and right images
//                 read)
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lagr::regress {

/// One measured value, or why it could not be measured.
struct Measured {
  bool ok = false;
  bool text = false;
  double value = 0;
  std::string str;    ///< the value of a text metric
  std::string error;  ///< when !ok
  /// The value as printed in tables ("9", "0.0123", "stall", "error: ...").
  std::string Show() const;
};

/// What the simulator knows about a simulated trial beyond its log.
struct SimFacts {
  double final_drive_m = 0;
};

/// Measures `metrics` (names accepted by KnownMetric) on the TrialLog in `dir`. A metric that
/// cannot be measured (a missing signal, a log without lidar) is !ok with the reason; a log that
/// cannot be read at all throws.
std::map<std::string, Measured> MeasureLog(const std::string& dir,
                                           const std::vector<std::string>& metrics,
                                           const std::optional<SimFacts>& sim);

}  // namespace lagr::regress
