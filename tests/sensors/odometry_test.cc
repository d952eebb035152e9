// The robot's own point-and-shoot pose estimate (sensors/odometry.h) on scripted wheel angles and
// yaw rates.
#include "sensors/odometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace lagr::sensors {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.001;  // physics step, s (gyro at 100 Hz: every 10th step)
constexpr double kR = 0.2;     // wheel radius, m

// An error-free estimate: no bias, noise or scale error.
scenarios::PoseEstimateSpec Ideal() {
  scenarios::PoseEstimateSpec s;
  s.gyro_bias_dps = 0;
  s.gyro_noise_dps = 0;
  s.encoder_scale_error = 0;
  s.initial_yaw_error_deg = 0;
  return s;
}

// Feeds `steps` physics steps of constant wheel speed `omega` (rad/s, both wheels) and yaw rate
// `rate` (rad/s), starting at step `*step`; the wheel angles continue from `angle`.
void Feed(PointAndShootEstimator& est, int steps, double omega, double rate, int64_t* step,
          double angle[2]) {
  for (int k = 0; k < steps; ++k, ++*step) {
    est.Update(*step, rate, angle);
    angle[0] += omega * kDt, angle[1] += omega * kDt;
  }
}

TEST(OdometryTest, EncoderTicksQuantiseTheDistance) {
  auto spec = Ideal();
  spec.encoder_ticks_per_rev = 16;
  PointAndShootEstimator est(spec, kR, kDt, 1);
  est.Reset(0);
  const double tick = 2 * kPi / 16;
  double a[2] = {0.25 * tick, 0.25 * tick};  // encoder zero lies inside tick 0
  est.Update(0, 0, a);                       // the first gyro sample sets the encoder zero
  // Up to just below the next tick boundary: nothing measured.
  a[0] = a[1] = 0.99 * tick;
  est.Update(10, 0, a);
  EXPECT_EQ(est.x(), 0.0);
  // Past it: exactly one tick of distance, however far past.
  a[0] = a[1] = 1.7 * tick;
  est.Update(20, 0, a);
  EXPECT_NEAR(est.x(), tick * kR, 1e-12);
  a[0] = a[1] = 3.01 * tick;
  est.Update(30, 0, a);
  EXPECT_NEAR(est.x(), 3 * tick * kR, 1e-12);
  EXPECT_NEAR(est.y(), 0.0, 1e-15);
  // Steps between gyro samples do not read the encoders.
  a[0] = a[1] = 9.5 * tick;
  est.Update(31, 0, a);
  EXPECT_NEAR(est.x(), 3 * tick * kR, 1e-12);
}

TEST(OdometryTest, ScaleErrorPerWheelWithSignsFromTheSeed) {
  auto spec = Ideal();
  spec.encoder_scale_error = 0.1;
  spec.encoder_ticks_per_rev = 1000000;
  std::set<long> ratios;
  for (uint64_t seed = 1; seed <= 16; ++seed) {
    PointAndShootEstimator est(spec, kR, kDt, seed);
    est.Reset(0);
    int64_t step = 0;
    double a[2] = {0, 0};
    Feed(est, 2001, 2.0, 0, &step, a);  // 2 s at 2 rad/s: 0.8 m
    const double ideal = 2000 * kDt * 2.0 * kR;
    const double ratio = est.x() / ideal;
    // The mean of two wheels, each 1 +- 0.1: 0.9, 1.0 or 1.1 (to the tick resolution).
    const long r = std::lround(ratio * 10);
    EXPECT_NEAR(ratio, r / 10.0, 1e-4) << seed;
    EXPECT_TRUE(r >= 9 && r <= 11) << seed;
    ratios.insert(r);
    // The gyro, not the encoders, gives the heading: unequal wheels do not turn the estimate.
    EXPECT_EQ(est.yaw(), 0.0) << seed;
    EXPECT_EQ(est.y(), 0.0) << seed;
  }
  EXPECT_GE(ratios.size(), 2u);  // the signs vary with the seed
}

TEST(OdometryTest, GyroBiasMakesTheHeadingDriftLinearly) {
  auto spec = Ideal();
  spec.gyro_bias_dps = 0.5;
  PointAndShootEstimator est(spec, kR, kDt, 3);
  est.Reset(0.25);
  EXPECT_DOUBLE_EQ(est.yaw(), 0.25);
  int64_t step = 0;
  double a[2] = {0, 0};
  Feed(est, 10001, 0.0, 0.0, &step, a);  // 10 s at rest: samples at steps 10 .. 10000 integrate
  const double drift = est.yaw() - 0.25;
  EXPECT_NEAR(std::abs(drift), 0.5 * kPi / 180 * 10.0, 1e-9);
  Feed(est, 10000, 0.0, 0.0, &step, a);
  EXPECT_NEAR(est.yaw() - 0.25, 2 * drift, 1e-9);
  EXPECT_EQ(est.x(), 0.0);
}

TEST(OdometryTest, HeadingIntegratesTheAveragedTrueRate) {
  PointAndShootEstimator est(Ideal(), kR, kDt, 3);
  est.Reset(0);
  int64_t step = 0;
  double a[2] = {0, 0};
  Feed(est, 1, 0.0, 0.0, &step, a);
  Feed(est, 1000, 0.0, 0.3, &step, a);  // 1 s at 0.3 rad/s
  EXPECT_NEAR(est.yaw(), 0.3, 1e-9);
  // Driving along the new heading: the position follows it.
  Feed(est, 3000, 2.5, 0.0, &step, a);
  EXPECT_NEAR(std::atan2(est.y(), est.x()), 0.3, 1e-3);
  EXPECT_NEAR(est.speed(), 2.5 * kR, 0.01);
}

TEST(OdometryTest, InitialYawErrorOffsetsTheTrueStartHeading) {
  auto spec = Ideal();
  spec.initial_yaw_error_deg = 2.0;
  PointAndShootEstimator est(spec, kR, kDt, 1);
  est.Reset(0.1);
  EXPECT_NEAR(est.yaw(), 0.1 + 2.0 * kPi / 180, 1e-15);
}

TEST(OdometryTest, GyroRateMustDivideThePhysicsRate) {
  auto spec = Ideal();
  spec.gyro_rate_hz = 300;  // 1000 / 300 steps per sample
  try {
    PointAndShootEstimator est(spec, kR, kDt, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("pose_estimate.gyro_rate_hz = 300"), std::string::npos) << msg;
    EXPECT_NE(msg.find("does not divide the physics rate 1/timestep_s = 1000"), std::string::npos)
        << msg;
  }
  spec.gyro_rate_hz = 2000;  // faster than the physics
  EXPECT_THROW(PointAndShootEstimator(spec, kR, kDt, 1), std::invalid_argument);
  spec.gyro_rate_hz = 250;  // every 4th step
  EXPECT_NO_THROW(PointAndShootEstimator(spec, kR, kDt, 1));
}

std::vector<double> NoisyHeadings(uint64_t seed) {
  scenarios::PoseEstimateSpec spec;  // the default errors, noise included
  PointAndShootEstimator est(spec, kR, kDt, seed);
  est.Reset(0);
  std::vector<double> out;
  int64_t step = 0;
  double a[2] = {0, 0};
  for (int k = 0; k < 50; ++k) {
    Feed(est, 100, 1.0, 0.05, &step, a);
    out.push_back(est.yaw());
    out.push_back(est.x());
  }
  return out;
}

TEST(OdometryTest, SameSeedSameEstimateOtherSeedOtherNoise) {
  const auto a = NoisyHeadings(11), b = NoisyHeadings(11), c = NoisyHeadings(12);
  EXPECT_EQ(a, b);
  ASSERT_EQ(a.size(), c.size());
  int differ = 0;
  for (size_t i = 0; i < a.size(); i += 2) differ += a[i] != c[i];
  EXPECT_GT(differ, 45);
  // Noise, not a different model: both stay close to the true heading (0.05 rad/s for 5 s).
  EXPECT_NEAR(a[a.size() - 2], 0.25, 0.01);
  EXPECT_NEAR(c[c.size() - 2], 0.25, 0.01);
}

}  // namespace
}  // namespace lagr::sensors
