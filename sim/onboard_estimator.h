#pragma once
// The interface between the trial and the robot's own pose estimate: header only, so the sensor
// models (sensors/odometry.h implements it) need neither MuJoCo nor the trial's physics.
#include <cstdint>

namespace lagr::sim {

/// The robot's own pose estimate, fed every physics step with what its gyro and wheel encoders
/// would see. Implemented in sensors/ (odometry with drift); the controller drives on it.
class OnboardEstimator {
 public:
  virtual ~OnboardEstimator() = default;
  /// Called once before the first step, with the true start heading.
  virtual void Reset(double true_yaw_rad) = 0;
  /// Called every physics step `step` (t = step * dt) with the true body yaw rate (rad/s) and
  /// the true wheel joint angles (rad, left and right).
  virtual void Update(int64_t step, double true_yaw_rate, const double wheel_angle[2]) = 0;
  virtual double x() const = 0;
  virtual double y() const = 0;
  virtual double yaw() const = 0;
  /// The low-level controller's speed output, m/s.
  virtual double speed() const = 0;
};

}  // namespace lagr::sim
