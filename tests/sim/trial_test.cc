#include "sim/trial.h"

#include <gtest/gtest.h>

#include <cmath>

#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sim/labels.h"
#include "sim/trial_summary.h"

namespace lagr::sim {
namespace {

using scenarios::TerrainClass;

// A short trial (6 m, three stops) ending in `above` on grass.
scenarios::Scenario Short(TerrainClass above) {
  scenarios::Scenario sc;
  sc.seed = 7;
  sc.locale.id = "short";
  sc.locale.path_length_m = 6;
  sc.locale.ground = {{TerrainClass::kGrass, 0}};
  sc.locale.above_ground.cls = above;
  sc.locale.above_ground.depth_m = above == TerrainClass::kBush ? 2.5 : 6;
  sc.locale.terrain.behind_m = 2;
  sc.locale.terrain.half_width_m = 6;
  return sc;
}

struct TrialRun {
  scenes::Scene scene;
  Timeline tl;
  std::vector<LabelInterval> labels;
  TrialSummary sum;
};

TrialRun Simulate(const scenarios::Scenario& sc) {
  TrialRun r;
  r.scene = scenes::BuildScene(sc);
  sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                      sc.physics.timestep_s, sc.seed);
  r.tl = RunTrial(sc, r.scene, est);
  r.labels = MakeHumanLabels(r.tl, r.scene, sc.labels);
  r.sum = Summarize(r.tl, r.scene, r.labels);
  return r;
}

void ExpectProcedure(const TrialRun& r) {
  EXPECT_EQ(r.sum.stops, 3);
  EXPECT_NEAR(r.sum.spacing_min_m, 2.0, 0.05);
  EXPECT_NEAR(r.sum.spacing_max_m, 2.0, 0.05);
  EXPECT_GE(r.sum.stop_duration_min_s, 3.0);
  EXPECT_GT(r.sum.cv_time_s, 3.0);
  EXPECT_NEAR(r.sum.cv_window_speed_min, 0.5, 0.02);
  EXPECT_NEAR(r.sum.cv_window_speed_max, 0.5, 0.02);
}

TEST(TrialTest, TreeTrunkStopsTheRobotAtOnceWithABumperHit) {
  const TrialRun r = Simulate(Short(TerrainClass::kTreeBig));
  ExpectProcedure(r);
  EXPECT_EQ(r.sum.end_reason, "bumper");
  EXPECT_LT(r.sum.contact_to_rest_m, 0.03);
  EXPECT_GT(r.sum.peak_bumper_n, 80);
  ASSERT_FALSE(r.labels.empty());
  EXPECT_EQ(r.labels.back().cls, TerrainClass::kTreeBig);
}

TEST(TrialTest, BushStopsTheRobotWithinCentimetres) {
  const TrialRun r = Simulate(Short(TerrainClass::kBush));
  ExpectProcedure(r);
  EXPECT_EQ(r.sum.end_reason, "bumper");
  EXPECT_GT(r.sum.contact_to_rest_m, 0.005);
  EXPECT_LT(r.sum.contact_to_rest_m, 0.10);
}

TEST(TrialTest, RobotDrivesTheFullDistanceThroughSoftVegetation) {
  const TrialRun r = Simulate(Short(TerrainClass::kVegSoft));
  ExpectProcedure(r);
  EXPECT_EQ(r.sum.end_reason, "distance");
  EXPECT_NEAR(r.sum.final_drive_m, 4.0, 0.1);
  ASSERT_FALSE(r.labels.empty());
  EXPECT_EQ(r.labels.back().cls, TerrainClass::kVegSoft);
}

TEST(TrialTest, BrambleSlowsAndStopsTheRobotWithinAFewMetres) {
  const TrialRun r = Simulate(Short(TerrainClass::kBramble));
  ExpectProcedure(r);
  EXPECT_TRUE(r.sum.end_reason == "stall" || r.sum.end_reason == "bumper") << r.sum.end_reason;
  EXPECT_GT(r.sum.final_drive_m, 0.5);
  EXPECT_LT(r.sum.final_drive_m, 3.9);
  // It slowed down inside the bramble before stopping.
  const double t_contact = r.tl.t_first_contact;
  ASSERT_GE(t_contact, 0);
  double v_after = 1;
  for (const auto& s : r.tl.samples)
    if (s.t > t_contact + 1.0 && s.phase == Phase::kFinalDrive)
      v_after = std::min<double>(v_after, s.v_forward);
  std::printf("bramble: end %s, final drive %.2f m, min speed 1 s after contact %.2f m/s\n",
              r.sum.end_reason.c_str(), r.sum.final_drive_m, v_after);
  // A stall comes after slowing down; since stem stiffness scales as r^4 a thick cane can push
  // the bumper past its hit threshold first (seed 7: a bumper end at 0.95 m).
  if (r.sum.end_reason == "stall") {
    EXPECT_LT(v_after, 0.3);
  }
}

// Mean wheel torque and normal force over the constant-velocity parts of the moves.
void CruiseLoad(const Timeline& tl, double* torque, double* normal) {
  double t = 0, n = 0;
  int k = 0;
  for (const auto& mv : tl.moves) {
    if (mv.to_waypoint < 0) continue;
    for (const auto& s : tl.samples) {
      if (s.t < mv.t_cv_start || s.t > mv.t_cv_end) continue;
      t += 0.5 * (s.torque[0] + s.torque[1]);
      n += 0.5 * (s.contact[0].normal_n + s.contact[1].normal_n);
      ++k;
    }
  }
  *torque = t / std::max(1, k);
  *normal = n / std::max(1, k);
}

TEST(TrialTest, RollingResistanceOfTheGroundLoadsTheMotors) {
  // At constant speed each wheel's motor supplies the rolling resistance c_rr N r on top of the
  // rest: grass (0.08) against pavement (0.015) adds (0.08 - 0.015) N r per wheel. Measured as
  // the difference of that difference with the resistance on and off (the two grounds differ in
  // roughness too).
  auto run = [](TerrainClass ground, bool resist, double* torque, double* normal) {
    scenarios::Scenario sc = Short(TerrainClass::kVegSoft);
    sc.locale.ground = {{ground, 0}};
    if (!resist)
      for (auto* g : {&sc.classes.grass, &sc.classes.grass_leaves, &sc.classes.pavement})
        g->rolling_resistance = 0;
    const TrialRun r = Simulate(sc);
    CruiseLoad(r.tl, torque, normal);
  };
  double tg, ng, tp, np, tg0, ng0, tp0, np0;
  run(TerrainClass::kGrass, true, &tg, &ng);
  run(TerrainClass::kPavement, true, &tp, &np);
  run(TerrainClass::kGrass, false, &tg0, &ng0);
  run(TerrainClass::kPavement, false, &tp0, &np0);
  const scenarios::ClassParams cp;
  const double r = scenarios::VehicleSpec().wheel_radius_m;
  const double expect =
      (cp.grass.rolling_resistance * ng - cp.pavement.rolling_resistance * np) * r;
  std::printf(
      "cruise torque per wheel: grass %.2f, pavement %.2f N m (without rolling resistance "
      "%.2f, %.2f); extra %.2f N m, model %.2f (N %.0f, %.0f N)\n",
      tg, tp, tg0, tp0, (tg - tp) - (tg0 - tp0), expect, ng, np);
  EXPECT_NEAR((tg - tp) - (tg0 - tp0), expect, 0.25 * expect);
}

// The ground of `sc` tilted up along the path by `grade_deg` (trees and stems keep their bases;
// the test below ends or is judged before the robot reaches them).
TrialRun SimulateOnSlope(const scenarios::Scenario& sc, double grade_deg) {
  TrialRun r;
  r.scene = scenes::BuildScene(sc);
  auto& g = r.scene.ground;
  const double rise = std::tan(grade_deg * 3.14159265358979323846 / 180);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      g.z[static_cast<size_t>(j) * g.nx + i] += static_cast<float>((g.x0 + i * g.cell) * rise);
  sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                      sc.physics.timestep_s, sc.seed);
  r.tl = RunTrial(sc, r.scene, est);
  r.labels = MakeHumanLabels(r.tl, r.scene, sc.labels);
  r.sum = Summarize(r.tl, r.scene, r.labels);
  return r;
}

// The steepest grade the drivetrain climbs on `ground`: the motors' force at the ground
// 2 T_max / r against the grade m g sin(a) plus the rolling resistance c_rr N_front cos(a), with
// N_front the front wheels' load on the flat (measured, as the rolling resistance acts on the
// driven wheels only; the casters are ideal). Degrees.
double StallGradeDeg(const scenarios::Scenario& sc, double n_front_flat) {
  const auto& v = sc.vehicle;
  const double g = 9.81;
  const double m = v.chassis_mass_kg + 2 * (v.axle_mass_kg + v.wheel_mass_kg);
  const double f_motor = 2 * v.motor_max_torque_nm / v.wheel_radius_m;
  const double f_roll =
      sc.classes.Ground(sc.locale.ground[0].cls).rolling_resistance * n_front_flat;
  // m g sin(a) + f_roll cos(a) = f_motor: with tan(p) = f_roll / (m g),
  // sin(a + p) = f_motor / hypot(m g, f_roll).
  const double p = std::atan2(f_roll, m * g);
  return (std::asin(f_motor / std::hypot(m * g, f_roll)) - p) * 180 / 3.14159265358979323846;
}

TEST(TrialTest, RollingResistanceOfTheGroundSetsTheStallGradeOfASlope) {
  // Grass (c_rr 0.08) against pavement (0.015): each climbs below its own stall grade and stalls
  // above it; a grade between the two stalls the robot on grass and not on pavement.
  auto on = [](TerrainClass ground) {
    scenarios::Scenario sc = Short(TerrainClass::kTreeBig);
    sc.locale.ground = {{ground, 0}};
    return sc;
  };
  double grade[2], torque, normal;
  const TerrainClass grounds[2] = {TerrainClass::kGrass, TerrainClass::kPavement};
  for (int k = 0; k < 2; ++k) {
    CruiseLoad(Simulate(on(grounds[k])).tl, &torque, &normal);
    grade[k] = StallGradeDeg(on(grounds[k]), 2 * normal);
  }
  std::printf("stall grade: grass %.2f deg, pavement %.2f deg\n", grade[0], grade[1]);
  ASSERT_GT(grade[1], grade[0] + 1.5);
  auto climbs = [](const TrialRun& r) { return r.sum.stops == 3 && r.sum.end_reason != "stall"; };
  auto stalls = [](const TrialRun& r) { return r.sum.stops == 0 && r.sum.end_reason == "stall"; };
  for (int k = 0; k < 2; ++k) {
    const TrialRun below = SimulateOnSlope(on(grounds[k]), 0.8 * grade[k]);
    const TrialRun above = SimulateOnSlope(on(grounds[k]), 1.2 * grade[k]);
    std::printf("%s: at %.2f deg %s after %d stops, at %.2f deg %s after %d stops\n",
                k == 0 ? "grass" : "pavement", 0.8 * grade[k], below.sum.end_reason.c_str(),
                below.sum.stops, 1.2 * grade[k], above.sum.end_reason.c_str(), above.sum.stops);
    EXPECT_TRUE(climbs(below)) << below.sum.end_reason << " after " << below.sum.stops;
    EXPECT_TRUE(stalls(above)) << above.sum.end_reason << " after " << above.sum.stops;
  }
  const double between = 0.5 * (grade[0] + grade[1]);
  EXPECT_TRUE(stalls(SimulateOnSlope(on(grounds[0]), between)));
  EXPECT_TRUE(climbs(SimulateOnSlope(on(grounds[1]), between)));
}

TEST(TrialTest, SameSeedGivesTheSameTimeline) {
  const auto sc = Short(TerrainClass::kBramble);
  const TrialRun a = Simulate(sc), b = Simulate(sc);
  ASSERT_EQ(a.tl.samples.size(), b.tl.samples.size());
  for (size_t i = 0; i < a.tl.samples.size(); i += 97) {
    EXPECT_EQ(a.tl.samples[i].x, b.tl.samples[i].x);
    EXPECT_EQ(a.tl.samples[i].est_yaw, b.tl.samples[i].est_yaw);
  }
  EXPECT_EQ(a.tl.events.size(), b.tl.events.size());
}

TEST(TrialTest, PoseEstimateDriftsButStaysClose) {
  auto sc = Short(TerrainClass::kTreeBig);
  const TrialRun r = Simulate(sc);
  EXPECT_GT(r.sum.final_pose_error_m, 1e-4);
  EXPECT_LT(r.sum.final_pose_error_m, 0.3);
  // A larger gyro bias drifts more.
  sc.pose_estimate.gyro_bias_dps = 0.5;
  const TrialRun worse = Simulate(sc);
  EXPECT_GT(worse.sum.final_pose_error_m, 3 * r.sum.final_pose_error_m);
}

TEST(TrialTest, LabelsCoverGroundIntervalsAndTheFinalInteraction) {
  const TrialRun r = Simulate(Short(TerrainClass::kVegSoft));
  ASSERT_GE(r.labels.size(), 2u);
  for (size_t i = 0; i + 1 < r.labels.size(); ++i) {
    EXPECT_EQ(r.labels[i].cls, TerrainClass::kGrass);
    EXPECT_LE(r.labels[i].t_end, r.labels[i + 1].t_start);
  }
  EXPECT_NEAR(r.labels.back().t_start, r.tl.t_first_contact, 1e-9);
}

}  // namespace
}  // namespace lagr::sim
