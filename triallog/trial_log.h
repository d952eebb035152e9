#pragma once
// The TrialLog (docs/triallog.md), the only input of the perception core: its format name and
// version, the schema of trial.yaml, pose.csv and labels/intervals.csv, and their reader. It
// depends on nothing of the simulator: a TrialLog written by hand from real robot data reads
// the same way. Ground truth under truth/ is not read here. The writer is triallog/writer.h.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "triallog/terrain_class.h"

namespace lagr::triallog {

/// trial.yaml's `format:`.
inline constexpr const char* kTrialLogFormat = "lagrsim-triallog";
/// The newest version; the reader reads kTrialLogOldestVersion .. kTrialLogVersion. The writer
/// writes the oldest version that holds the log (docs/triallog.md "Versions"): 2 unless the log
/// uses a version-3 key (a class vocabulary, synchronised boards, a fractional board rate).
inline constexpr int kTrialLogVersion = 3;
inline constexpr int kTrialLogOldestVersion = 1;

/// A problem in a TrialLog; what() is "file:line: error: message" (line omitted when unknown).
class TrialLogError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PoseSample {
  double t, x, y, yaw, speed;  ///< s, m, m, rad, m/s; in the local frame L
};
struct Stop {
  int index, waypoint;
  double t_start, t_end;
  double x, y, yaw;  ///< pose estimate at the midpoint
};
struct MovingInterval {
  int index, to_waypoint;  ///< -1: the final drive into the above-ground class
  double t_start, t_end, t_cv_start, t_cv_end;
};
struct TimeLabel {
  double t_start, t_end;
  TerrainClass cls;
};

/// One stop's exteroceptive products (trial.yaml `extero:`, version 2). Files are relative to
/// the log; "" when the log has no lidar (or no cameras).
struct ExteroStop {
  int stop = 0;
  double t_image = 0;                         ///< robot time of the image pair, s
  double t_lidar_start = 0, t_lidar_end = 0;  ///< the lidar window, s
  uint64_t lidar_points = 0;
  std::string lidar, lidar_truth;
  std::string left, right, left_label, right_label;
};

struct TrialLog {
  std::string dir;
  int version = 0;
  std::string locale_id, locale_role;
  std::string scenario;  ///< optional: the scenario that produced the log ("" for real logs)
  uint64_t seed = 0;     ///< optional: its seed
  double wheel_track_m = 0, wheel_radius_m = 0, bumper_front_x_m = 0;
  double speed_mps = 0, waypoint_spacing_m = 0;
  double stop_duration_s = 0, final_drive_m = 0;  ///< optional procedure entries (0: not given)
  double duration_s = 0;
  std::string end_reason;
  double t_rest_s = 0;  ///< optional `end.t_rest`
  std::vector<Stop> stops;
  std::vector<MovingInterval> moves;
  std::vector<ExteroStop> extero;  ///< optional `extero:` list (empty: no lidar, no cameras)
  std::vector<PoseSample> pose;
  std::vector<TimeLabel> labels;
  /// Optional `classes:` (version 3): the log's class vocabulary. Empty: the thesis's seven
  /// classes (terrain_class.h names). Otherwise the names labels/intervals.csv uses, at most
  /// kNumClasses of them; label i of the list is carried as TerrainClass value i, so perception
  /// (which works on class values) runs unchanged and only names differ.
  std::vector<std::string> classes;
};

/// The name of class `c` in `classes` (a log's vocabulary; empty: the thesis's names), or
/// "class N" when the vocabulary has no entry N.
std::string ClassLabel(const std::vector<std::string>& classes, TerrainClass c);

/// Reads and checks a TrialLog directory. Throws TrialLogError naming the file and line.
TrialLog ReadTrialLog(const std::string& dir);

/// One sample of the simulator's true pose (truth/pose.csv of a simulated log): the vehicle
/// frame V in the locale frame W.
struct TruthPoseSample {
  double t, x, y, z, roll, pitch, yaw, v_forward;  ///< s, m, m, m, rad, rad, rad, m/s
};

/// Reads `dir`/truth/pose.csv (evaluation of simulated logs only: perception never calls it).
/// Throws TrialLogError naming the file and line for a missing file, a bad header or field,
/// times that do not increase, or no samples.
std::vector<TruthPoseSample> ReadTruthPose(const std::string& dir);

}  // namespace lagr::triallog
