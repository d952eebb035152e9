#include "sensors/odometry.h"

#include <cmath>
#include <stdexcept>

namespace lagr::sensors {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kSpeedWindowS = 0.1;
}  // namespace

PointAndShootEstimator::PointAndShootEstimator(const scenarios::PoseEstimateSpec& spec,
                                               double wheel_radius_m, double dt, uint64_t seed)
    : spec_(spec), r_(wheel_radius_m), dt_(dt), rng_(seed, "sensors.odometry.gyro_noise") {
  const double ratio = 1.0 / (spec.gyro_rate_hz * dt);
  period_ = static_cast<int>(std::lround(ratio));
  if (period_ < 1 || std::abs(ratio - period_) > 1e-6)
    throw std::invalid_argument(
        "pose_estimate.gyro_rate_hz = " + std::to_string(spec.gyro_rate_hz) +
        " Hz does not divide the physics rate 1/timestep_s = " + std::to_string(1.0 / dt) + " Hz");
  core::Rng signs(seed, "sensors.odometry.error_signs");
  bias_ = (signs.Uniform() < 0.5 ? -1 : 1) * spec.gyro_bias_dps * kPi / 180;
  for (double& s : scale_) s = 1.0 + (signs.Uniform() < 0.5 ? -1 : 1) * spec.encoder_scale_error;
  recent_.assign(static_cast<size_t>(std::lround(kSpeedWindowS * spec.gyro_rate_hz)), 0.0);
}

void PointAndShootEstimator::Reset(double true_yaw_rad) {
  x_ = y_ = speed_ = 0;
  yaw_ = true_yaw_rad + spec_.initial_yaw_error_deg * kPi / 180;
  have_ticks_ = false;
  rate_acc_ = 0;
  rate_n_ = 0;
  std::fill(recent_.begin(), recent_.end(), 0.0);
}

void PointAndShootEstimator::Update(int64_t step, double true_yaw_rate,
                                    const double wheel_angle[2]) {
  // The gyro averages the rate over its sample period (its internal low-pass).
  rate_acc_ += true_yaw_rate;
  ++rate_n_;
  if (step % period_ != 0) return;
  const double period_s = period_ * dt_;
  const double rate =
      rate_acc_ / rate_n_ + bias_ + rng_.Normal() * spec_.gyro_noise_dps * kPi / 180;
  rate_acc_ = 0;
  rate_n_ = 0;
  int64_t ticks[2];
  for (int s = 0; s < 2; ++s)
    ticks[s] =
        static_cast<int64_t>(std::floor(wheel_angle[s] / (2 * kPi) * spec_.encoder_ticks_per_rev));
  if (!have_ticks_) {
    last_ticks_[0] = ticks[0], last_ticks_[1] = ticks[1];
    have_ticks_ = true;
    return;
  }
  double dist[2];
  for (int s = 0; s < 2; ++s) {
    dist[s] = (ticks[s] - last_ticks_[s]) * 2 * kPi / spec_.encoder_ticks_per_rev * r_ * scale_[s];
    last_ticks_[s] = ticks[s];
  }
  const double ds = 0.5 * (dist[0] + dist[1]);
  const double yaw_mid = yaw_ + 0.5 * rate * period_s;
  x_ += ds * std::cos(yaw_mid);
  y_ += ds * std::sin(yaw_mid);
  yaw_ += rate * period_s;
  recent_[recent_pos_] = ds;
  recent_pos_ = (recent_pos_ + 1) % recent_.size();
  double sum = 0;
  for (double v : recent_) sum += v;
  speed_ = sum / (recent_.size() * period_s);
}

}  // namespace lagr::sensors
