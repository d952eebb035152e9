#include "sim/trial_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/geometry.h"

namespace lagr::sim {
namespace {

// `a` wrapped into [-pi, pi] by whole turns (not core::WrapPi: the steering has always wrapped
// this way, and a different rounding would change the trajectory).
double WrapAngle(double a) {
  while (a > core::kPi) a -= 2 * core::kPi;
  while (a < -core::kPi) a += 2 * core::kPi;
  return a;
}

}  // namespace

TrialController::TrialController(const scenarios::TrialSpec& trial, std::vector<double> waypoints_x,
                                 double dt)
    : tr_(trial), wps_(std::move(waypoints_x)), dt_(dt) {}

void TrialController::AddEvent(Timeline* tl, double t, const char* kind, const std::string& detail,
                               const std::array<double, 3>& pos, double value) {
  tl->events.push_back({t, kind, detail, pos[0], pos[1], pos[2], value});
}

void TrialController::StartMove(double t, int to, Timeline* tl) {
  in_move_ = true;
  cur_move_ = MovingInterval{};
  cur_move_.index = static_cast<int>(tl->moves.size());
  cur_move_.to_waypoint = to;
  cur_move_.t_start = t;
  stall_since_ = -1;  // each leg judges its own stall
}

void TrialController::EndMove(double t, Timeline* tl) {
  if (!in_move_) return;
  cur_move_.t_end = t;
  tl->moves.push_back(cur_move_);
  in_move_ = false;
}

ControllerCommand TrialController::Command(const ControllerInput& in, Timeline* tl) {
  const int nwp = static_cast<int>(wps_.size());
  ControllerCommand cmd;
  switch (phase_) {
    case Phase::kIdle:
      cmd.brake = true;
      if (in.t >= tr_.start_idle_s) {
        phase_ = nwp > 0 ? Phase::kMoving : Phase::kFinalDrive;
        phase_t0_ = in.t;
        v_cmd_ = 0;
        AddEvent(tl, in.t, "start", "", in.true_pos, 0);
        StartMove(in.t, nwp > 0 ? 0 : -1, tl);
        if (nwp == 0)
          final_start_x_ = in.true_pos[0], final_est_start_ = in.est_x, final_started_ = true;
      }
      break;
    case Phase::kMoving:
    case Phase::kFinalDrive:
      cmd = Drive(in, tl);
      break;
    case Phase::kStopped:
      cmd.brake = true;
      Stopped(in, tl);
      break;
    case Phase::kBraking:
      cmd.brake = true;
      if (std::abs(in.est_speed) < tr_.rest_speed_mps &&
          std::abs(in.true_v_forward) < tr_.rest_speed_mps)
        phase_ = Phase::kDone;
      break;
    case Phase::kDone:
      cmd.brake = true;
      break;
  }
  cmd.v_cmd = v_cmd_;
  return cmd;
}

ControllerCommand TrialController::Drive(const ControllerInput& in, Timeline* tl) {
  ControllerCommand cmd;
  const double t = in.t;
  const double target = phase_ == Phase::kMoving ? wps_[wp_] : final_est_start_ + tr_.final_drive_m;
  const double remaining = target - in.est_x;
  // Trapezoid: accelerate to the cruise speed, brake at accel_mps2 to stop on the target.
  double vc = std::min({tr_.speed_mps, v_cmd_ + tr_.accel_mps2 * dt_,
                        std::sqrt(2 * tr_.accel_mps2 * std::max(0.0, remaining))});
  if (remaining <= tr_.arrive_tolerance_m) vc = 0;
  v_cmd_ = std::max(0.0, vc);
  // Steer back onto the line y = 0 of the estimate frame.
  const double psi_d = -std::atan(tr_.lateral_kp * in.est_y);
  cmd.w_cmd = std::clamp(tr_.heading_kp * WrapAngle(psi_d - in.est_yaw), -tr_.max_yaw_rate_rps,
                         tr_.max_yaw_rate_rps) *
              std::min(1.0, v_cmd_ / tr_.speed_mps);
  if (v_cmd_ == 0) {
    cmd.brake = true;
    if (phase_ == Phase::kMoving) {
      phase_ = Phase::kStopped;
      phase_t0_ = t;
      rest_since_ = -1;
    } else {
      phase_ = Phase::kDone;
      tl->end_reason = "distance";
      AddEvent(tl, t, "final_distance", "", in.true_pos, 0);
    }
  }
  if (phase_ != Phase::kFinalDrive && phase_ != Phase::kMoving) return cmd;
  // Stall: commanded forward but the robot's speed output stays near zero — in the final drive
  // (pushing into the class ahead) or on the way to a waypoint (held by growth on the strip: the
  // operator stops the trial there, as on the real robot, rather than wait for ever).
  if (t - phase_t0_ > tr_.stall_grace_s && in.est_speed < tr_.stall_speed_mps) {
    if (stall_since_ < 0) stall_since_ = t;
    if (t - stall_since_ >= tr_.stall_time_s) {
      phase_ = Phase::kDone;
      tl->end_reason = "stall";
      AddEvent(tl, t, "stall", "", in.true_pos, in.est_speed);
      cmd.brake = true;
    }
  } else {
    stall_since_ = -1;
  }
  if (phase_ == Phase::kFinalDrive &&
      t - phase_t0_ > tr_.final_drive_m / tr_.speed_mps + tr_.timeout_slack_s) {
    phase_ = Phase::kDone;
    tl->end_reason = "timeout";
    AddEvent(tl, t, "timeout", "", in.true_pos, 0);
    cmd.brake = true;
  }
  return cmd;
}

void TrialController::Stopped(const ControllerInput& in, Timeline* tl) {
  const double t = in.t;
  if (rest_since_ < 0 && std::abs(in.est_speed) < tr_.rest_speed_mps) {
    rest_since_ = t;
    EndMove(t, tl);
    AddEvent(tl, t, "arrive", std::to_string(wp_), in.true_pos, in.est_x);
  }
  if (rest_since_ >= 0 && t - rest_since_ >= tr_.stop_duration_s) {
    tl->stops.push_back({wp_, rest_since_, t});
    ++wp_;
    v_cmd_ = 0;
    phase_t0_ = t;
    if (wp_ < static_cast<int>(wps_.size())) {
      phase_ = Phase::kMoving;
      StartMove(t, wp_, tl);
    } else {
      phase_ = Phase::kFinalDrive;
      final_start_x_ = in.true_pos[0];
      final_started_ = true;
      final_est_start_ = in.est_x;
      StartMove(t, -1, tl);
    }
  }
}

void TrialController::OnBumper(double t, double bumper_force_n, const std::array<double, 3>& pos,
                               Timeline* tl) {
  if (phase_ == Phase::kFinalDrive && bumper_force_n > tr_.bumper_threshold_n) {
    phase_ = Phase::kBraking;
    tl->end_reason = "bumper";
    AddEvent(tl, t, "bumper_hit", "", pos, bumper_force_n);
  }
}

bool TrialController::Finished(double t, double est_speed, double true_v_forward,
                               const std::array<double, 3>& pos, Timeline* tl) {
  if (phase_ != Phase::kDone) return false;
  if (done_since_ < 0 && std::abs(est_speed) < tr_.rest_speed_mps &&
      std::abs(true_v_forward) < tr_.rest_speed_mps) {
    done_since_ = t;
    tl->t_rest = t;
    EndMove(t, tl);
    // 0 when the trial ended before its final drive (a stall on the way to a waypoint).
    tl->final_drive_m = final_started_ ? pos[0] - final_start_x_ : 0;
    AddEvent(tl, t, "end", tl->end_reason, pos, tl->final_drive_m);
  }
  return done_since_ >= 0 && t - done_since_ >= tr_.end_idle_s;
}

}  // namespace lagr::sim
