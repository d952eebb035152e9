#pragma once
// The LAGR's own 2-D point-and-shoot pose estimate (thesis §4.1): heading from the integrated
// gyro, distance from the wheel encoders, planar assumption. Its errors (gyro bias and noise,
// encoder quantisation and scale error, and the physical wheel slip the encoders cannot see)
// make it drift from the truth; registration has to survive that drift.
#include <cstdint>
#include <vector>

#include "core/rng.h"
#include "scenarios/scenario.h"
#include "sim/onboard_estimator.h"

namespace lagr::sensors {

class PointAndShootEstimator : public sim::OnboardEstimator {
 public:
  /// `seed` keys the gyro noise and the error signs; `dt` is the physics step, s. Throws
  /// std::invalid_argument when the gyro rate does not divide the physics rate.
  PointAndShootEstimator(const scenarios::PoseEstimateSpec& spec, double wheel_radius_m, double dt,
                         uint64_t seed);
  void Reset(double true_yaw_rad) override;
  void Update(int64_t step, double true_yaw_rate, const double wheel_angle[2]) override;
  double x() const override { return x_; }
  double y() const override { return y_; }
  double yaw() const override { return yaw_; }
  double speed() const override { return speed_; }

 private:
  scenarios::PoseEstimateSpec spec_;
  double r_, dt_;
  int period_;
  core::Rng rng_;
  double bias_, scale_[2];
  double x_ = 0, y_ = 0, yaw_ = 0, speed_ = 0;
  int64_t last_ticks_[2] = {0, 0};
  bool have_ticks_ = false;
  double rate_acc_ = 0;
  int rate_n_ = 0;
  std::vector<double> recent_;  // distance increments of the last speed window
  size_t recent_pos_ = 0;
};

}  // namespace lagr::sensors
