#pragma once
// The state timeline of a trial: everything the simulator knows, sampled at every physics step.
// Sensors (sensors/) synthesise their signals from it; the TrialLog keeps its truth in truth/.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace lagr::sim {

/// Phase of the trial controller.
enum class Phase : uint8_t { kIdle, kMoving, kStopped, kFinalDrive, kBraking, kDone };
const char* PhaseName(Phase p);

inline constexpr uint8_t kNoClass = 255;

/// Contact of one wheel (0 left, 1 right) or caster (2 left, 3 right) with the ground.
struct GroundContact {
  uint8_t cls = kNoClass;  ///< ground TerrainClass under it
  float normal_n = 0;      ///< normal force, N
  float slip_mps = 0;      ///< longitudinal slip speed (wheel surface vs ground), m/s
  float x = 0, y = 0;      ///< contact point in W, m
};

/// One physics step. Poses and velocities of the vehicle frame V in W unless noted.
struct StateSample {
  double t = 0;
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  float v_forward = 0;         ///< velocity of V's origin along V's x, m/s
  float v_lateral = 0;         ///< along V's y, m/s
  float yaw_rate = 0;          ///< about W's z, rad/s
  float gyro_z = 0;            ///< true body angular rate about V's z, rad/s
  float acc_v[3] = {0, 0, 0};  ///< chassis acceleration at V's origin in V (kinematic), m/s^2
  float acc_axle[2][3] = {{0, 0, 0}, {0, 0, 0}};  ///< axle accelerations in V, m/s^2
  float omega_v[3] = {0, 0, 0};                   ///< chassis angular velocity in V, rad/s
  float alpha_v[3] = {0, 0, 0};    ///< chassis angular acceleration in V (over the step), rad/s^2
  double wheel_angle[2] = {0, 0};  ///< rad
  float wheel_omega[2] = {0, 0};   ///< rad/s
  float suspension[2] = {0, 0};    ///< slide position, m (+ = axle up)
  float torque[2] = {0, 0};        ///< applied wheel torque, N m
  GroundContact contact[4];
  float bumper_force_n = 0;        ///< push-back on the bumper along -x of V, N
  float veg_force[3] = {0, 0, 0};  ///< vegetation force on the vehicle in V, N
  uint8_t veg_class = kNoClass;    ///< above-ground class in contact, if any
  uint16_t stems_bent = 0, stems_scraping = 0, stems_entangled = 0;
  Phase phase = Phase::kIdle;
  float v_cmd = 0;       ///< commanded forward speed, m/s
  int8_t waypoint = -1;  ///< index of the waypoint being driven to or stopped at
  double est_x = 0, est_y = 0, est_yaw = 0;  ///< the robot's own estimate
  float est_speed = 0;                       ///< the robot's own speed output, m/s
};

/// Something that happened, at a time and place (W).
struct Event {
  double t = 0;
  std::string kind;    ///< mallet, start, arrive, first_contact, stem_contact, stem_override,
                       ///< stem_entangle, stem_snap, trunk_impact (value: closing speed, m/s),
                       ///< bumper_hit, stall, final_distance, timeout, end
  std::string detail;  ///< e.g. the class or the mount site
  double x = 0, y = 0, z = 0;
  double value = 0;  ///< e.g. a force in N
  /// mallet: the half-sine's duration (s) and the blow's unit direction in V.
  double width_s = 0;
  std::array<double, 3> direction = {0, 0, 0};
};

/// A stop at a waypoint: from coming to rest to starting to move again (robot's own speed).
struct StopInterval {
  int waypoint = 0;
  double t_start = 0, t_end = 0;
};

/// Driving between stops. The constant-velocity part is the longest run where the controller
/// commands the cruise speed and the robot's own speed output is within tolerance of it.
struct MovingInterval {
  int index = 0;
  int to_waypoint = -1;  ///< -1 for the final drive into the above-ground class
  double t_start = 0, t_end = 0;
  double t_cv_start = 0, t_cv_end = 0;  ///< equal when there is no constant-velocity part
};

/// The whole trial.
struct Timeline {
  double dt = 0.001;
  std::vector<StateSample> samples;
  std::vector<Event> events;
  std::vector<StopInterval> stops;
  std::vector<MovingInterval> moves;
  std::string end_reason;       ///< bumper, stall, distance or timeout
  double t_first_contact = -1;  ///< first contact with the above-ground class, s (-1 if none)
  double t_rest = 0;            ///< the robot at rest after the final drive, s
  double final_drive_m = 0;     ///< true distance driven after the final waypoint, m
};

}  // namespace lagr::sim
