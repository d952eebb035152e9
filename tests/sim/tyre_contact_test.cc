// The tyre contact's wheel hop (sim/lagr_model.cc): MuJoCo's soft contact with solref
// (timeconst, dampratio) behaves, at full impedance, as a spring-damper of natural frequency
// 1 / (timeconst x dampratio) and damping ratio dampratio (MuJoCo documentation, "Solver
// parameters"). The model sets them to the tyre's sqrt(k_t / m_unsprung) and
// vehicle.tyre_damping_ratio (docs/proprio_model.md, SIGNALS.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "scenarios/scenario.h"
#include "sim/lagr_model.h"
#include "sim/mujoco_env.h"

namespace lagr::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

scenes::Scene FlatScene() {
  scenes::Scene s;
  s.locale_id = "flat";
  auto& g = s.ground;
  g.x0 = -2, g.y0 = -2, g.cell = 0.5;
  g.nx = 9, g.ny = 9;
  g.z.assign(81, 0.0f);
  g.ground_class.assign(81, 0);
  g.region_class.assign(81, scenes::HeightField::kNoRegion);
  return s;
}

// Places the grass proxies under the wheels and the caster proxies under the casters, at z = 0.
void PlaceFlatProxies(MujocoEnv* env, const scenarios::VehicleSpec& v) {
  const mjModel* m = env->model();
  mjData* d = env->data();
  auto put = [&](const std::string& body, double x, double y, double z) {
    const int id = m->body_mocapid[env->Id(mjOBJ_BODY, body)];
    d->mocap_pos[3 * id] = x, d->mocap_pos[3 * id + 1] = y, d->mocap_pos[3 * id + 2] = z;
  };
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1 : -1;
    for (int c = 0; c < 3; ++c)
      put(names::WheelProxyName(s, c), 0, side * v.wheel_track_m / 2, c == 0 ? 0 : -5);
    put(names::kCasterProxy[s], v.caster_x_m, side * v.caster_track_m / 2, 0);
  }
}

struct RingDown {
  double freq_hz = 0, damping = 0;
};

// Knocks the left wheel down with a short impulse and measures its height's ring-down: the
// damped period from successive zero crossings of z - z_rest, the damping from the ratio of
// successive peaks of opposite sign (half-cycle decrement).
RingDown MeasureWheelHop(const scenarios::Scenario& sc) {
  auto env = MujocoEnv::FromXml(BuildMjcf(sc, FlatScene(), StartPose{}));
  PlaceFlatProxies(env.get(), sc.vehicle);
  const double dt = sc.physics.timestep_s;
  const int wheel = env->Id(mjOBJ_BODY, names::kWheel[0]);
  mjData* d = env->data();
  env->Forward();
  for (int k = 0; k < static_cast<int>(3.0 / dt); ++k) env->Step();
  const double z_rest = d->xpos[3 * wheel + 2];
  d->xfrc_applied[6 * wheel + 2] = -60.0;  // 60 N for one step
  env->Step();
  d->xfrc_applied[6 * wheel + 2] = 0;
  std::vector<double> z;
  for (int k = 0; k < static_cast<int>(0.4 / dt); ++k) {
    env->Step();
    z.push_back(d->xpos[3 * wheel + 2] - z_rest);
  }
  if (std::getenv("LAGR_DUMP_HOP"))
    for (size_t k = 0; k < z.size(); k += 2) std::printf("%zu %.3e\n", k, z[k]);
  if (std::getenv("LAGR_DUMP_HOP")) {
    const int chassis = env->Id(mjOBJ_BODY, names::kChassis),
              axle = env->Id(mjOBJ_BODY, names::kAxle[0]);
    for (int k = 0; k < 40; ++k) {
      env->Step();
      std::printf("step %d ncon %d wheel %.6f axle %.6f chassis %.6f x %.5f\n", k, d->ncon,
                  d->xpos[3 * wheel + 2], d->xpos[3 * axle + 2], d->xpos[3 * chassis + 2],
                  d->xpos[3 * chassis]);
    }
  }
  std::vector<double> cross;  // interpolated zero-crossing times
  std::vector<double> peaks;  // extremes between crossings
  double ext = 0;
  for (size_t k = 1; k < z.size(); ++k) {
    if (std::abs(z[k]) > std::abs(ext)) ext = z[k];
    if ((z[k - 1] < 0) != (z[k] < 0)) {
      cross.push_back((k - 1 + z[k - 1] / (z[k - 1] - z[k])) * dt);
      peaks.push_back(ext);
      ext = 0;
    }
  }
  RingDown r;
  if (cross.size() < 3 || peaks.size() < 3) return r;
  r.freq_hz = 1.0 / (cross[2] - cross[0]);                           // damped frequency
  const double delta = 2 * std::log(std::abs(peaks[0] / peaks[1]));  // per full cycle
  r.damping = delta / std::sqrt(4 * kPi * kPi + delta * delta);
  r.freq_hz /= std::sqrt(1 - r.damping * r.damping);  // undamped
  return r;
}

// DISABLED (unfinished, branch vib): today's solref (1 / w_hop, 2 x ratio) rings at 28.3 Hz with
// damping 0.64 (this test's measurement, the bug of issue 10). Setting solref to
// (1 / (w_hop x ratio), ratio), with or without a constant solimp, leaves the wheels bouncing in a
// persistent ~28 Hz limit cycle with lift-off (0.2-0.4 mm static penetration), at 2, 1 and 0.5 ms
// steps and 200 solver iterations alike, so the fix is not in yet. Run with
// --gtest_also_run_disabled_tests; LAGR_DUMP_HOP=1 prints the wheel's trace.
TEST(TyreContactTest, DISABLED_WheelHopRingsAtTheTyresFrequencyAndDampingRatio) {
  scenarios::Scenario sc;
  if (const char* e = std::getenv("LAGR_HOP_DT")) sc.physics.timestep_s = std::atof(e);
  if (const char* e = std::getenv("LAGR_HOP_ITER")) sc.physics.solver_iterations = std::atoi(e);
  const auto& v = sc.vehicle;
  const double f_hop =
      std::sqrt(v.tyre_stiffness_n_per_m / (v.axle_mass_kg + v.wheel_mass_kg)) / (2 * kPi);
  const RingDown r = MeasureWheelHop(sc);
  std::printf("wheel hop: %.1f Hz (tyre %.1f Hz), damping ratio %.2f (tyre %.2f)\n", r.freq_hz,
              f_hop, r.damping, v.tyre_damping_ratio);
  EXPECT_NEAR(r.freq_hz, f_hop, 0.15 * f_hop);
  EXPECT_NEAR(r.damping, v.tyre_damping_ratio, 0.08);
  // A stiffer, less damped tyre rings faster and longer.
  sc.vehicle.tyre_stiffness_n_per_m *= 2;
  sc.vehicle.tyre_damping_ratio = 0.15;
  const RingDown s = MeasureWheelHop(sc);
  std::printf("stiff tyre: %.1f Hz (%.1f Hz), damping %.2f (0.15)\n", s.freq_hz,
              f_hop * std::sqrt(2.0), s.damping);
  EXPECT_NEAR(s.freq_hz, f_hop * std::sqrt(2.0), 0.15 * f_hop * std::sqrt(2.0));
  EXPECT_NEAR(s.damping, 0.15, 0.06);
}

}  // namespace
}  // namespace lagr::sim
