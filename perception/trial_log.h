#pragma once
// Reader of a TrialLog (docs/triallog.md), the only input of the perception core. It depends on
// nothing of the simulator: a TrialLog written by hand from real robot data reads the same way.
// Ground truth under truth/ is not read here.
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/terrain_class.h"

namespace lagr::perception {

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
  scenarios::TerrainClass cls;
};

struct TrialLog {
  std::string dir;
  int version = 0;
  std::string locale_id, locale_role;
  double wheel_track_m = 0, wheel_radius_m = 0, bumper_front_x_m = 0;
  double speed_mps = 0, waypoint_spacing_m = 0;
  double duration_s = 0;
  std::string end_reason;
  std::vector<Stop> stops;
  std::vector<MovingInterval> moves;
  std::vector<PoseSample> pose;
  std::vector<TimeLabel> labels;
};

/// Reads and checks a TrialLog directory. Throws TrialLogError naming the file and line.
TrialLog ReadTrialLog(const std::string& dir);

}  // namespace lagr::perception
