#pragma once
// The metrics a regression suite can bound (regress/suite.h), measured on a TrialLog through
// the triallog/ readers:
//   trial facts   stops, end_reason, stall (1 when end_reason is stall), duration_s,
//                 final_drive_m (the simulator's true final drive when the case was simulated;
//                 for a given log, the pose estimate's distance from the last stop to the end),
//                 classes_labelled (distinct classes in labels/intervals.csv), labelled.<class>
//                 (1 when the class is labelled)
//   signal facts  signal.<name>.rms, .peak (full-scale units, |v| <= 1) and .clip_fraction (the
//                 fraction of samples at full scale) of proprio/<name>.wav; .band_<lo>_<hi>_hz
//                 the RMS in a band (BandRms)
//   extero facts  extero_stops, lidar.points_per_stop_min / _mean (points of the stops' PLYs),
//                 camera.images_present (fraction of extero stops whose left and right images
//                 read), camera.projection_agreement (of the lidar points the left camera sees
//                 clearly — in the image, not hidden from it, on a surface, 3 px or more from a
//                 class boundary — the fraction whose painted pixel shows their true class, over
//                 every stop: `lagrsim project --check`; simulated logs only, reads truth/)
#include <map>
#include <optional>
#include <stdexcept>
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
  /// A measured number, a measured text, or why the metric could not be measured.
  static Measured Number(double v) { return {true, false, v, "", ""}; }
  static Measured Text(const std::string& s) { return {true, true, 0, s, ""}; }
  static Measured Error(const std::string& why) { return {false, false, 0, "", why}; }
};

/// What the simulator knows about a simulated trial beyond its log.
struct SimFacts {
  double final_drive_m = 0;
};

/// "band_<lo>_<hi>_hz" (whole hertz, 0 <= lo < hi) -> the band; false when malformed.
bool ParseBand(const std::string& what, double* lo_hz, double* hi_hz);

/// RMS (full-scale units) of `x` sampled at `rate_hz` in the band [lo, hi]: through a 4th-order
/// Butterworth high-pass at lo (none when lo is 0) and a 4th-order Butterworth low-pass at hi,
/// started from the steady state of the first sample held, the first 0.1 s left out. Throws
/// std::invalid_argument when hi is not below the Nyquist frequency or the signal is shorter than
/// 0.2 s.
double BandRms(const std::vector<float>& x, double rate_hz, double lo_hz, double hi_hz);

/// Measures `metrics` (names accepted by KnownMetric) on the TrialLog in `dir`. A metric that
/// cannot be measured (a missing signal, a log without lidar) is !ok with the reason; a log that
/// cannot be read at all throws.
std::map<std::string, Measured> MeasureLog(const std::string& dir,
                                           const std::vector<std::string>& metrics,
                                           const std::optional<SimFacts>& sim);

}  // namespace lagr::regress
