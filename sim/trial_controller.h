#pragma once
// The robot's low-level trial software (SPEC.md §3) as a pure state machine: no MuJoCo, no
// clock of its own. Every physics step the caller feeds it the time, the robot's own pose and
// speed estimate and the few true quantities the procedure records (position for the events,
// forward speed for "at rest"), and applies the command it returns (speed and yaw rate, or the
// brakes). It writes what happens into a Timeline: events, stops, moving intervals, the end.
//
// Per step, in this order (RunTrial in trial.cc):
//   1. Command(in, tl)         before physics: phase transitions, speed profile, steering;
//   2. OnBumper(...)           after physics: a bumper hit during the final drive brakes;
//   3. Finished(...)           after the estimator update: rest after the end, then end idle.
//
// Phases: idle (start_idle_s) -> moving to waypoint k (trapezoid profile to speed_mps, braking at
// accel_mps2 onto the waypoint) -> stopped (declared at rest when the own speed drops below
// 1 cm/s; leaves stop_duration_s later) -> ... -> final drive of final_drive_m past the last
// waypoint, ended by the distance, a bumper hit (braking, then done at rest), a stall (own speed
// below stall_speed_mps for stall_time_s after the first second) or a timeout -> done; the trial
// ends end_idle_s after the robot is at rest.
#include <array>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/timeline.h"

namespace lagr::sim {

/// What the controller sees at one step.
struct ControllerInput {
  double t = 0;                              ///< trial time, s
  double est_x = 0, est_y = 0, est_yaw = 0;  ///< the robot's own pose estimate (path frame)
  double est_speed = 0;                      ///< the robot's own speed output, m/s
  double true_v_forward = 0;                 ///< true forward speed of V, m/s (rest detection)
  std::array<double, 3> true_pos{0, 0, 0};   ///< true position of V in W (events), m
};

/// What the controller commands for one step.
struct ControllerCommand {
  bool brake = false;  ///< hold the wheels with the brakes
  double v_cmd = 0;    ///< forward speed, m/s (0 when braking)
  double w_cmd = 0;    ///< yaw rate, rad/s
};

class TrialController {
 public:
  /// `waypoints_x`: the stops along the path (estimate frame), in driving order; `dt`: the
  /// control (physics) step, s.
  TrialController(const scenarios::TrialSpec& trial, std::vector<double> waypoints_x, double dt);

  /// Step 1: this step's command. Appends start, arrive, final_distance, stall and timeout
  /// events, stops and moving intervals to `tl`, and sets tl->end_reason.
  ControllerCommand Command(const ControllerInput& in, Timeline* tl);
  /// Step 2: the bumper force this step (N, along -x of V) at true position `pos`; above
  /// trial.bumper_threshold_n during the final drive it brakes (end reason "bumper").
  void OnBumper(double t, double bumper_force_n, const std::array<double, 3>& pos, Timeline* tl);
  /// Step 3: after the estimator update, with its speed output and the true forward speed.
  /// Once done and at rest: the "end" event, tl->t_rest and tl->final_drive_m. True when the
  /// trial is over (end_idle_s after that).
  bool Finished(double t, double est_speed, double true_v_forward, const std::array<double, 3>& pos,
                Timeline* tl);

  Phase phase() const { return phase_; }
  /// Index of the waypoint being driven to or stopped at (== number of waypoints after them).
  int waypoint() const { return wp_; }
  /// The commanded forward speed of the last Command, m/s.
  double v_cmd() const { return v_cmd_; }

 private:
  // The moving and final-drive phases of Command.
  ControllerCommand Drive(const ControllerInput& in, Timeline* tl);
  // The stopped phase of Command.
  void Stopped(const ControllerInput& in, Timeline* tl);
  void StartMove(double t, int to, Timeline* tl);
  void EndMove(double t, Timeline* tl);
  void AddEvent(Timeline* tl, double t, const char* kind, const std::string& detail,
                const std::array<double, 3>& pos, double value);

  scenarios::TrialSpec tr_;
  std::vector<double> wps_;
  double dt_;
  Phase phase_ = Phase::kIdle;
  int wp_ = 0;  // waypoint being driven to
  double v_cmd_ = 0, phase_t0_ = 0, rest_since_ = -1, final_start_x_ = 0, final_est_start_ = 0;
  bool final_started_ = false;
  double stall_since_ = -1, done_since_ = -1;
  MovingInterval cur_move_;
  bool in_move_ = false;
};

}  // namespace lagr::sim
