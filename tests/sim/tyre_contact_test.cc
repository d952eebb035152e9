// The tyre and the wheel hop (sim/lagr_model.cc): the tyre's radial compliance is a slide joint
// between the hub (axle stub and wheel less the tyre) and the tyre, of stiffness
// vehicle.tyre_stiffness_n_per_m and damping 2 zeta sqrt(k_t m_hub) with zeta
// vehicle.tyre_damping_ratio (docs/proprio_model.md, SIGNALS.md §2); the tyre sits on the ground
// through a stiff contact. The hub is knocked down and the modes of its ring-down identified.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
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

// The modes of a free response z[k] (step dt) by linear prediction of order 6 (Prony's method:
// z[k] = sum a_i z[k - i] by least squares, the poles the roots of its polynomial); returns the
// underdamped mode nearest `near_hz` in frequency, printing every one.
RingDown NearestMode(const std::vector<double>& z, double dt, double near_hz) {
  constexpr int P = 6;
  double A[P][P + 1] = {};
  for (size_t k = P; k < z.size(); ++k)
    for (int i = 0; i < P; ++i) {
      for (int j = 0; j < P; ++j) A[i][j] += z[k - 1 - i] * z[k - 1 - j];
      A[i][P] += z[k - 1 - i] * z[k];
    }
  for (int c = 0; c < P; ++c) {  // Gauss-Jordan with partial pivoting
    int piv = c;
    for (int r = c + 1; r < P; ++r)
      if (std::abs(A[r][c]) > std::abs(A[piv][c])) piv = r;
    for (int j = 0; j <= P; ++j) std::swap(A[c][j], A[piv][j]);
    for (int r = 0; r < P; ++r) {
      if (r == c) continue;
      const double q = A[r][c] / A[c][c];
      for (int j = c; j <= P; ++j) A[r][j] -= q * A[c][j];
    }
  }
  // Roots of x^P - a_1 x^(P-1) - ... - a_P (Durand-Kerner).
  std::complex<double> root[P];
  for (int i = 0; i < P; ++i) root[i] = std::pow(std::complex<double>(0.4, 0.9), i);
  for (int it = 0; it < 1000; ++it)
    for (int i = 0; i < P; ++i) {
      std::complex<double> p = 1, q = 1;
      for (int j = 0; j < P; ++j) p = p * root[i] - A[j][P] / A[j][j];
      for (int j = 0; j < P; ++j)
        if (j != i) q *= root[i] - root[j];
      root[i] -= p / q;
    }
  RingDown best;
  std::printf("  modes:");
  for (const auto& x : root) {
    const std::complex<double> s = std::log(x) / dt;
    if (s.imag() <= 0) continue;
    const double w = std::abs(s), f = w / (2 * kPi), zeta = -s.real() / w;
    std::printf(" %.2f Hz (zeta %.3f)", f, zeta);
    if (zeta < 1 && (best.freq_hz == 0 ||
                     std::abs(std::log(f / near_hz)) < std::abs(std::log(best.freq_hz / near_hz))))
      best = {f, zeta};
  }
  std::printf("\n");
  return best;
}

// Knocks the left hub down (60 N for one step) and returns the tyre's deflection (the tyre
// joint's position) over the next 0.4 s.
std::vector<double> HubRingDown(const scenarios::Scenario& sc) {
  const std::string xml = BuildMjcf(sc, FlatScene(), StartPose{});
  if (const char* f = std::getenv("LAGR_DUMP_MJCF")) {
    FILE* o = std::fopen(f, "w");
    std::fputs(xml.c_str(), o);
    std::fclose(o);
  }
  auto env = MujocoEnv::FromXml(xml);
  PlaceFlatProxies(env.get(), sc.vehicle);
  const double dt = sc.physics.timestep_s;
  const mjModel* m = env->model();
  const int hub = env->Id(mjOBJ_BODY, names::kAxle[0]);
  const int q = m->jnt_qposadr[env->Id(mjOBJ_JOINT, names::kTyre[0])];
  mjData* d = env->data();
  env->Forward();
  for (int k = 0; k < static_cast<int>(3.0 / dt); ++k) env->Step();
  const double q_rest = d->qpos[q];
  d->xfrc_applied[6 * hub + 2] = -60.0;
  env->Step();
  d->xfrc_applied[6 * hub + 2] = 0;
  std::vector<double> z;
  for (int k = 0; k < static_cast<int>(0.4 / dt); ++k) {
    env->Step();
    z.push_back(d->qpos[q] - q_rest);
  }
  if (std::getenv("LAGR_DUMP_HOP"))
    for (size_t k = 0; k < z.size(); ++k) std::printf("%zu %.3e\n", k, z[k]);
  return z;
}

double HubMass(const scenarios::VehicleSpec& v) {
  return v.axle_mass_kg + v.wheel_mass_kg - v.tyre_mass_kg;
}

// The tyre alone: the suspension made soft and undamped, so the hub rings on the tyre at
// sqrt(k_t / m_hub) with the tyre's damping ratio.
scenarios::Scenario TyreAlone(double stiffness_scale, double damping_ratio) {
  scenarios::Scenario sc;
  sc.vehicle.suspension_stiffness_n_per_m = 100;
  sc.vehicle.suspension_damping_ns_per_m = 0;
  sc.vehicle.tyre_stiffness_n_per_m *= stiffness_scale;
  sc.vehicle.tyre_damping_ratio = damping_ratio;
  return sc;
}

TEST(TyreContactTest, TyreRingsAtItsFrequencyAndDampingRatio) {
  // A stiffer, less damped tyre rings faster and longer.
  struct Case {
    double scale, zeta, zeta_tolerance;
  };
  for (const auto& [scale, zeta, tol] : {Case{1.0, 0.3, 0.08}, Case{2.0, 0.15, 0.06}}) {
    const scenarios::Scenario sc = TyreAlone(scale, zeta);
    const auto& v = sc.vehicle;
    const double f_tyre = std::sqrt(v.tyre_stiffness_n_per_m / HubMass(v)) / (2 * kPi);
    const RingDown r = NearestMode(HubRingDown(sc), sc.physics.timestep_s, f_tyre);
    std::printf("tyre alone (k_t %.0f N/m): %.2f Hz (model %.2f Hz), damping ratio %.3f (%.2f)\n",
                v.tyre_stiffness_n_per_m, r.freq_hz, f_tyre, r.damping, zeta);
    EXPECT_NEAR(r.freq_hz, f_tyre, 0.15 * f_tyre);
    EXPECT_NEAR(r.damping, zeta, tol);
  }
}

TEST(TyreContactTest, WheelHopOfTheVehicleHasTheTyreAndTheSuspensionInParallel) {
  // The hub between the ground (tyre) and the chassis (suspension): the chassis is ~5 times
  // heavier and its modes ~5 times slower, so the hop mode is that of the hub between two fixed
  // ends, sqrt((k_t + k_s) / m_hub), damped by both dampers.
  const scenarios::Scenario sc;
  const auto& v = sc.vehicle;
  const double k = v.tyre_stiffness_n_per_m + v.suspension_stiffness_n_per_m, m = HubMass(v);
  const double c_t = 2 * v.tyre_damping_ratio * std::sqrt(v.tyre_stiffness_n_per_m * m);
  const double f_hop = std::sqrt(k / m) / (2 * kPi);
  const double zeta = (c_t + v.suspension_damping_ns_per_m) / (2 * std::sqrt(k * m));
  const RingDown r = NearestMode(HubRingDown(sc), sc.physics.timestep_s, f_hop);
  std::printf("wheel hop: %.2f Hz (model %.2f Hz), damping ratio %.3f (model %.3f)\n", r.freq_hz,
              f_hop, r.damping, zeta);
  EXPECT_NEAR(r.freq_hz, f_hop, 0.15 * f_hop);
  EXPECT_NEAR(r.damping, zeta, 0.08);
}

}  // namespace
}  // namespace lagr::sim
