// The trial controller as a pure state machine, driven by scripted inputs (no MuJoCo).
#include "sim/trial_controller.h"

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

namespace lagr::sim {
namespace {

constexpr double kDt = 0.01;

scenarios::TrialSpec FastTrial() {
  scenarios::TrialSpec tr;
  tr.start_idle_s = 1.0;
  tr.stop_duration_s = 3.0;
  tr.final_drive_m = 1.0;
  tr.end_idle_s = 0.5;
  tr.stall_time_s = 1.5;
  return tr;
}

// An ideal robot: its own speed output is the commanded speed at once, its estimate moves
// along x; its true position is the estimate shifted by `offset_x` (so the true final-drive
// distance can be told from the estimated one). Hooks script deviations from the ideal.
struct Harness {
  explicit Harness(const scenarios::TrialSpec& tr, std::vector<double> wps = {1.0, 2.0})
      : ctl(tr, std::move(wps), kDt) {}
  TrialController ctl;
  Timeline tl;
  double x = 0, speed = 0, offset_x = 10;
  int64_t step = 0;
  bool finished = false;
  // Replaces the robot's own speed output for this step (the plant "moves" by it).
  std::function<double(double t, const TrialController&, double speed)> speed_hook;
  std::function<double(double t)> bumper;  // bumper force, N
  ControllerCommand last;

  std::array<double, 3> Pos() const { return {x + offset_x, 0.5, 0.0}; }
  double t() const { return step * kDt; }
  // One control step; returns the command.
  ControllerCommand Step() {
    const double t = this->t();
    ControllerInput in;
    in.t = t;
    in.est_x = x;
    in.est_speed = speed;
    in.true_v_forward = speed;
    in.true_pos = Pos();
    last = ctl.Command(in, &tl);
    speed = last.brake ? 0.0 : last.v_cmd;
    if (speed_hook) speed = speed_hook(t, ctl, speed);
    x += speed * kDt;
    ctl.OnBumper(t, bumper ? bumper(t) : 0.0, Pos(), &tl);
    finished = ctl.Finished(t, speed, speed, Pos(), &tl);
    ++step;
    return last;
  }
  // Steps until `pred` holds (true) or the step limit; returns whether it held.
  bool RunUntil(const std::function<bool()>& pred, int max_steps = 100000) {
    for (int k = 0; k < max_steps && !finished; ++k) {
      if (pred()) return true;
      Step();
    }
    return pred();
  }
  const Event* Find(const std::string& kind) const {
    for (const auto& e : tl.events)
      if (e.kind == kind) return &e;
    return nullptr;
  }
  int Count(const std::string& kind) const {
    int n = 0;
    for (const auto& e : tl.events) n += e.kind == kind;
    return n;
  }
};

TEST(TrialControllerTest, IdlesWithBrakesUntilTheStartTime) {
  Harness h(FastTrial());
  while (h.t() < 1.0 - 1e-9) {
    const auto cmd = h.Step();
    EXPECT_TRUE(cmd.brake);
    EXPECT_EQ(cmd.v_cmd, 0.0);
    EXPECT_EQ(h.ctl.phase(), Phase::kIdle);
  }
  EXPECT_EQ(h.Find("start"), nullptr);
  h.Step();
  EXPECT_EQ(h.ctl.phase(), Phase::kMoving);
  ASSERT_NE(h.Find("start"), nullptr);
  EXPECT_NEAR(h.Find("start")->t, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(h.Find("start")->x, 10.0);
}

TEST(TrialControllerTest, SpeedProfileAcceleratesCruisesAndBrakesOntoTheWaypoint) {
  const auto tr = FastTrial();
  Harness h(tr, {2.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kMoving; }));
  double peak = 0, prev = 0;
  while (h.ctl.phase() == Phase::kMoving) {
    const auto cmd = h.Step();
    if (h.ctl.phase() != Phase::kMoving) break;
    EXPECT_FALSE(cmd.brake);
    EXPECT_LE(cmd.v_cmd - prev, tr.accel_mps2 * kDt + 1e-12);  // never faster than accel
    EXPECT_LE(cmd.v_cmd, tr.speed_mps);
    peak = std::max(peak, cmd.v_cmd);
    prev = cmd.v_cmd;
  }
  EXPECT_DOUBLE_EQ(peak, tr.speed_mps);
  EXPECT_EQ(h.ctl.phase(), Phase::kStopped);
  EXPECT_TRUE(h.last.brake);
  EXPECT_NEAR(h.x, 2.0, 0.01);  // within the arrival tolerance plus one step
}

TEST(TrialControllerTest, StopIsDeclaredOnlyAtRestAndLeftAfterTheStopDuration) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0, 2.0});
  // The robot keeps rolling for 0.8 s after the brakes engaged: no arrival yet.
  double t_braked = -1;
  h.speed_hook = [&](double t, const TrialController& c, double v) {
    if (c.phase() == Phase::kStopped && t_braked < 0) t_braked = t;
    return t_braked >= 0 && t < t_braked + 0.8 ? 0.05 : v;
  };
  ASSERT_TRUE(h.RunUntil([&] { return t_braked >= 0 && h.t() >= t_braked + 0.8 - 1e-9; }));
  EXPECT_EQ(h.Find("arrive"), nullptr);
  EXPECT_TRUE(h.tl.moves.empty());
  ASSERT_TRUE(h.RunUntil([&] { return h.Find("arrive") != nullptr; }));
  const Event& arrive = *h.Find("arrive");
  EXPECT_EQ(arrive.detail, "0");
  const double t_rest = arrive.t;
  EXPECT_GT(t_rest, t_braked + 0.8);
  ASSERT_EQ(h.tl.moves.size(), 1u);
  EXPECT_EQ(h.tl.moves[0].to_waypoint, 0);
  EXPECT_DOUBLE_EQ(h.tl.moves[0].t_end, t_rest);
  // Still stopped just before the stop duration has passed, moving to waypoint 1 after it.
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.waypoint() == 1; }));
  EXPECT_EQ(h.ctl.phase(), Phase::kMoving);
  ASSERT_EQ(h.tl.stops.size(), 1u);
  EXPECT_EQ(h.tl.stops[0].waypoint, 0);
  EXPECT_DOUBLE_EQ(h.tl.stops[0].t_start, t_rest);
  EXPECT_GE(h.tl.stops[0].t_end - t_rest, tr.stop_duration_s);
  EXPECT_LT(h.tl.stops[0].t_end - t_rest, tr.stop_duration_s + kDt + 1e-9);
}

TEST(TrialControllerTest, DistanceEndThenEndIdle) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kFinalDrive; }));
  const double x_final_start = h.x;
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kDone; }));
  EXPECT_EQ(h.tl.end_reason, "distance");
  ASSERT_NE(h.Find("final_distance"), nullptr);
  EXPECT_NEAR(h.x - x_final_start, tr.final_drive_m, 0.01);
  // Rest is immediate for the ideal robot: the end event, then end_idle_s of recording.
  ASSERT_TRUE(h.RunUntil([&] { return h.Find("end") != nullptr; }));
  const double t_rest = h.tl.t_rest;
  EXPECT_EQ(h.Find("end")->detail, "distance");
  EXPECT_NEAR(h.tl.final_drive_m, h.x - x_final_start, 1e-12);  // from the true position
  EXPECT_FALSE(h.finished);
  ASSERT_TRUE(h.RunUntil([&] { return h.finished; }));
  EXPECT_GE(h.t() - kDt - t_rest, tr.end_idle_s - 1e-9);
  EXPECT_LT(h.t() - kDt - t_rest, tr.end_idle_s + kDt);
  // Two moving intervals: to waypoint 0 and the final drive (-1), in order.
  ASSERT_EQ(h.tl.moves.size(), 2u);
  EXPECT_EQ(h.tl.moves[1].to_waypoint, -1);
  EXPECT_EQ(h.tl.moves[1].index, 1);
  EXPECT_DOUBLE_EQ(h.tl.moves[1].t_end, t_rest);
}

TEST(TrialControllerTest, BumperHitBrakesOnlyDuringTheFinalDrive) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0});
  double t_final = -1;
  // A big force while moving to the waypoint is ignored (the path is clear by construction),
  // a force at the threshold is no hit, one above it is.
  h.bumper = [&](double t) {
    if (h.ctl.phase() == Phase::kMoving) return 500.0;
    if (t_final < 0) return 0.0;
    return t < t_final + 0.5 ? tr.bumper_threshold_n : tr.bumper_threshold_n + 1;
  };
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kFinalDrive; }));
  EXPECT_EQ(h.Find("bumper_hit"), nullptr);
  t_final = h.t();
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kBraking; }));
  ASSERT_NE(h.Find("bumper_hit"), nullptr);
  EXPECT_GE(h.Find("bumper_hit")->t, t_final + 0.5 - 1e-9);
  EXPECT_EQ(h.Find("bumper_hit")->value, tr.bumper_threshold_n + 1);
  EXPECT_EQ(h.tl.end_reason, "bumper");
  // Braking: the brakes hold; done once both the own and the true speed are below 1 cm/s.
  h.speed_hook = [](double, const TrialController&, double) { return 0.02; };
  for (int k = 0; k < 20; ++k) EXPECT_TRUE(h.Step().brake);
  EXPECT_EQ(h.ctl.phase(), Phase::kBraking);
  h.speed_hook = nullptr;
  ASSERT_TRUE(h.RunUntil([&] { return h.finished; }));
  EXPECT_EQ(h.Find("end")->detail, "bumper");
  EXPECT_EQ(h.Count("bumper_hit"), 1);
}

TEST(TrialControllerTest, StallAfterStallTimeOfNoProgressUnderCommand) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kFinalDrive; }));
  const double t0 = h.t() - kDt;  // the step the final drive started
  // Entangled: commanded forward, but the own speed output stays at zero from the start.
  h.speed_hook = [](double, const TrialController&, double) { return 0.0; };
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() != Phase::kFinalDrive; }));
  EXPECT_EQ(h.ctl.phase(), Phase::kDone);
  EXPECT_EQ(h.tl.end_reason, "stall");
  const Event* stall = h.Find("stall");
  ASSERT_NE(stall, nullptr);
  // The detector waits 1 s after the start of the final drive, then stall_time_s.
  EXPECT_GE(stall->t - t0, 1.0 + tr.stall_time_s - 1e-9);
  EXPECT_LT(stall->t - t0, 1.0 + tr.stall_time_s + 2 * kDt);
  EXPECT_TRUE(h.last.brake);
}

TEST(TrialControllerTest, StallTimerRestartsWhenTheRobotMovesAgain) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kFinalDrive; }));
  const double t0 = h.t() - kDt;
  // Stalled for 1 s at a time, then one step of motion, again and again.
  const int64_t step0 = h.step;
  h.speed_hook = [&](double, const TrialController&, double) {
    return (h.step - step0) % 100 == 0 ? 0.3 : 0.0;
  };
  ASSERT_TRUE(h.RunUntil([&] { return h.t() > t0 + 6.0; }));
  EXPECT_EQ(h.Find("stall"), nullptr);
  EXPECT_EQ(h.ctl.phase(), Phase::kFinalDrive);
}

TEST(TrialControllerTest, TimeoutWhenTheFinalDriveNeverArrives) {
  const auto tr = FastTrial();
  Harness h(tr, {1.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() == Phase::kFinalDrive; }));
  const double t0 = h.t() - kDt;
  // The own speed says moving (no stall) but the estimate never advances: e.g. slipping.
  h.speed_hook = [&](double, const TrialController&, double) {
    h.x -= 0.2 * kDt;  // cancels the advance below
    return 0.2;
  };
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() != Phase::kFinalDrive; }));
  EXPECT_EQ(h.tl.end_reason, "timeout");
  ASSERT_NE(h.Find("timeout"), nullptr);
  const double limit = tr.final_drive_m / tr.speed_mps + 15.0;
  EXPECT_GT(h.Find("timeout")->t - t0, limit);
  EXPECT_LT(h.Find("timeout")->t - t0, limit + 2 * kDt);
}

TEST(TrialControllerTest, NoWaypointsGoesStraightToTheFinalDrive) {
  Harness h(FastTrial(), {});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.phase() != Phase::kIdle; }));
  EXPECT_EQ(h.ctl.phase(), Phase::kFinalDrive);
  ASSERT_TRUE(h.RunUntil([&] { return h.finished; }));
  EXPECT_EQ(h.tl.end_reason, "distance");
  EXPECT_TRUE(h.tl.stops.empty());
  ASSERT_EQ(h.tl.moves.size(), 1u);
  EXPECT_EQ(h.tl.moves[0].to_waypoint, -1);
}

TEST(TrialControllerTest, SteersTowardsThePathLine) {
  Harness h(FastTrial(), {3.0});
  ASSERT_TRUE(h.RunUntil([&] { return h.ctl.v_cmd() >= 0.5; }));
  ControllerInput in;
  in.t = h.t();
  in.est_x = h.x;
  in.est_speed = 0.5;
  in.est_y = 0.2;  // left of the line: turn right (negative yaw rate)
  const auto right = h.ctl.Command(in, &h.tl);
  EXPECT_LT(right.w_cmd, 0);
  EXPECT_GE(right.w_cmd, -0.5);
  in.est_y = 0;
  in.est_yaw = -0.3;  // heading right of the line: turn left
  EXPECT_GT(h.ctl.Command(in, &h.tl).w_cmd, 0);
}

}  // namespace
}  // namespace lagr::sim
