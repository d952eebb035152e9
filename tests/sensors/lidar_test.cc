// The wobbler lidar (sensors/lidar.h) and its clouds in TrialLog files (triallog/lidar_ply.h,
// read back with triallog/lidar_io.h): ray pattern and timing, geometry against a flat ground,
// range limits, the detection threshold, two returns through a stem, self-occlusion, density and
// uniformity over a revolution on a thesis locale, determinism of the files. The PLY format's
// own checks are in tests/triallog/lidar_io_test.cc.
#include "sensors/lidar.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "scenes/mesh.h"
#include "sensors/brute_caster.h"
#include "sensors/embree_caster.h"
#include "triallog/lidar_io.h"
#include "triallog/lidar_ply.h"

namespace lagr::sensors {
namespace {

namespace fs = std::filesystem;
using scenarios::TerrainClass;
using scenes::Part;
constexpr double kPi = 3.14159265358979323846;

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

EmbreeCasterOptions Threads(int threads) {
  EmbreeCasterOptions o;
  o.threads = threads;
  return o;
}

// A flat world of one ground class, `half` metres around the origin.
scenes::Scene FlatWorld(double half, double cell, TerrainClass cls = TerrainClass::kGrass) {
  scenes::Scene s;
  auto& g = s.ground;
  g.x0 = -half, g.y0 = -half, g.cell = cell;
  g.nx = g.ny = static_cast<int>(std::lround(2 * half / cell)) + 1;
  const size_t n = static_cast<size_t>(g.nx) * g.ny;
  g.z.assign(n, 0.f);
  g.ground_class.assign(n, static_cast<uint8_t>(cls));
  g.region_class.assign(n, scenes::HeightField::kNoRegion);
  return s;
}

std::string ReadBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("lagr_lidar_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static inline int counter = 0;
};

TEST(LidarTest, BeamPatternTimingAndMechanism) {
  const scenarios::Scenario sc;
  const WobblerLidar lidar(sc.lidar, sc.vehicle, 1);
  ASSERT_EQ(lidar.Beams(), 541);
  EXPECT_NEAR(lidar.BeamAngle(0), -135 * kPi / 180, 1e-12);
  EXPECT_NEAR(lidar.BeamAngle(270), 0, 1e-12);
  EXPECT_NEAR(lidar.BeamAngle(540), 135 * kPi / 180, 1e-12);
  // 50 scans per second; a beam every 0.5 / 360 of a scan.
  EXPECT_DOUBLE_EQ(lidar.FireTime(100, 0), 2.0);
  EXPECT_NEAR(lidar.FireTime(100, 540) - lidar.FireTime(100, 0), 0.75 / 50, 1e-12);
  // Roll and pitch: sinusoids 90 deg apart with the period of a revolution.
  const double A = 30 * kPi / 180;
  double r0, p0, r1, p1, r2, p2;
  lidar.MechanismAngles(0.0, &r0, &p0);
  lidar.MechanismAngles(0.75, &r1, &p1);
  lidar.MechanismAngles(3.0, &r2, &p2);
  EXPECT_NEAR(r0, 0, 1e-12);
  EXPECT_NEAR(p0, A, 1e-12);
  EXPECT_NEAR(r1, A, 1e-12);
  EXPECT_NEAR(p1, 0, 1e-12);
  EXPECT_NEAR(r2, r0, 1e-12);
  EXPECT_NEAR(p2, p0, 1e-12);
  // At rest the scan head sits scan_plane_offset_m above the site, its forward beam tilted down
  // by the mount's 15 deg pitch; BeamInV is orthonormal.
  scenarios::LidarSpec still = sc.lidar;
  still.wobbler.roll_amplitude_deg = still.wobbler.pitch_amplitude_deg = 0;
  const WobblerLidar rest(still, sc.vehicle, 1);
  double o[3], d[3];
  rest.BeamInV(1.234, 270, o, d);
  const double pz = 15 * kPi / 180, h = sc.lidar.wobbler.scan_plane_offset_m;
  EXPECT_NEAR(o[0], -0.10 + h * std::sin(pz), 1e-12);
  EXPECT_NEAR(o[1], 0, 1e-12);
  EXPECT_NEAR(o[2], 1.05 + h * std::cos(pz), 1e-12);
  EXPECT_NEAR(d[0], std::cos(pz), 1e-12);
  EXPECT_NEAR(d[1], 0, 1e-12);
  EXPECT_NEAR(d[2], -std::sin(pz), 1e-12);
  rest.BeamInV(1.234, 540, o, d);  // +135 deg: left and back, rising (the mount tilts the back up)
  EXPECT_LT(d[0], 0);
  EXPECT_GT(d[1], 0);
  EXPECT_GT(d[2], 0);
  EXPECT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1, 1e-12);
}

TEST(LidarTest, FlatGroundGeometryIsExact) {
  const scenes::Scene world = FlatWorld(60, 1.0);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  scenarios::Scenario sc;
  sc.lidar.scanner.range_noise_m = 0;
  sc.lidar.scanner.beam_samples = 1;
  const WobblerLidar lidar(sc.lidar, sc.vehicle, 1);
  const Pose6 pose{2.0, -1.0, 0.0, 0.0, 0.0, 0.7};
  const LidarCloud c = lidar.ScanStop(caster, pose, 10.0, 0);
  EXPECT_EQ(c.scans, 150u);
  EXPECT_EQ(c.beams_fired, 150u * 541u);
  ASSERT_GT(c.points.size(), 20000u);
  double worst_z = 0, worst_range = 0, worst_v = 0;
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  for (const auto& p : c.points) {
    double o[3], d[3];
    lidar.BeamInV(p.t, p.beam_index, o, d);
    ASSERT_LT(d[2], 0);
    const double t = o[2] / -d[2];  // V is level at z = 0 on the flat ground
    worst_range = std::max(worst_range, std::abs(p.true_range - t));
    worst_z = std::max(worst_z, double(std::abs(p.true_w[2])));
    // The measured point in V, and the true point in W is the same point moved by the pose.
    worst_v = std::max(worst_v, std::abs(double(p.z)));
    const double xw = pose.x + cy * p.x - sy * p.y, yw = pose.y + sy * p.x + cy * p.y;
    worst_v = std::max({worst_v, std::abs(xw - p.true_w[0]), std::abs(yw - p.true_w[1])});
    EXPECT_EQ(p.range, p.true_range);
    EXPECT_EQ(p.cls, static_cast<uint8_t>(TerrainClass::kGrass));
    EXPECT_EQ(p.part, static_cast<uint8_t>(Part::kGround));
    EXPECT_EQ(p.returns, 1);
  }
  EXPECT_LT(worst_range, 2e-4);
  EXPECT_LT(worst_z, 2e-4);
  EXPECT_LT(worst_v, 5e-4);
}

TEST(LidarTest, NoPointOutsideTheRangeLimitsAndTheWindow) {
  // Flat ground; a post just ahead of the bumper, inside the near limit for the upper beams;
  // big trunks at 45 m (inside the far limit) and at 55 m (beyond it) all around.
  scenes::Scene world = FlatWorld(80, 1.0);
  world.stems.push_back({TerrainClass::kBramble, {0.55, 0.0, -0.02}, {0.55, 0.0, 1.6}, 0.05});
  for (int k = 0; k < 16; ++k) {
    const double r = k % 2 ? 55.0 : 45.0, a = k * kPi / 8;
    world.stems.push_back({TerrainClass::kTreeBig,
                           {r * std::cos(a), r * std::sin(a), -0.1},
                           {r * std::cos(a), r * std::sin(a), 40.0},
                           2.0});
  }
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  for (auto [rmin, rmax] : {std::pair{0.8, 50.0}, std::pair{3.0, 12.0}}) {
    scenarios::Scenario sc;
    sc.lidar.scanner.range_min_m = rmin;
    sc.lidar.scanner.range_max_m = rmax;
    sc.lidar.scanner.detection_range_m = 80;  // the 35 % trunks would fade out at 34 m
    const WobblerLidar lidar(sc.lidar, sc.vehicle, 3);
    const LidarCloud c = lidar.ScanStop(caster, Pose6{}, 5.0, 2);
    ASSERT_FALSE(c.points.empty());
    float lo = 1e9f, hi = 0;
    for (const auto& p : c.points) {
      lo = std::min(lo, p.range), hi = std::max(hi, p.range);
      ASSERT_GE(p.t, c.t_start);
      ASSERT_LT(p.t, c.t_end + 1.0 / 50);
      ASSERT_GE(p.scan * 0.02, c.t_start - 1e-9);
      ASSERT_LT(p.scan * 0.02, c.t_end);
    }
    std::printf("range limits [%g, %g]: %zu points, ranges %.3f .. %.3f m\n", rmin, rmax,
                c.points.size(), lo, hi);
    EXPECT_GE(lo, rmin);
    EXPECT_LE(hi, rmax);
    EXPECT_LT(lo, rmin + 0.1);  // the limits, not the geometry, decide
    EXPECT_GT(hi, rmax == 50.0 ? 44.0 : rmax - 0.1);
  }
}

// The detection threshold: an echo needs the power of a whole spot on a 10 % target at 18 m.
// Flat pavement (reflectivity 0.15) seen at grazing incidence fades out at a range the
// threshold predicts, and a lower threshold sees further.
TEST(LidarTest, IntensityThresholdLimitsTheRangeOnDarkGround) {
  const scenes::Scene world = FlatWorld(70, 1.0, TerrainClass::kPavement);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  auto farthest = [&](double detection_range, size_t* n) {
    scenarios::Scenario sc;
    sc.lidar.scanner.detection_range_m = detection_range;
    const WobblerLidar lidar(sc.lidar, sc.vehicle, 1);
    const LidarCloud c = lidar.ScanStop(caster, Pose6{}, 5.0, 0);
    const double p_min = 0.1 / (detection_range * detection_range);
    float far = 0;
    for (const auto& p : c.points) {
      far = std::max(far, p.range);
      // Every reported echo reaches the threshold (intensity = power * range^2).
      EXPECT_GE(p.intensity / (p.true_range * p.true_range), p_min * 0.999);
      EXPECT_LE(p.intensity, 0.15 + 1e-6);
      // Intensity: reflectivity times the cosine of incidence on flat ground.
      double o[3], d[3];
      lidar.BeamInV(p.t, p.beam_index, o, d);
      EXPECT_NEAR(p.intensity, 0.15 * -d[2], 0.15 * 0.02);
    }
    *n = c.points.size();
    return far;
  };
  size_t n18, n40;
  const float far18 = farthest(18, &n18), far40 = farthest(40, &n40);
  // Where 0.15 * sin(grazing) / r^2 = 0.1 / 18^2 with sin(grazing) ~ h / r, h ~ 1.1 m:
  // r^3 = 0.15 * 1.1 * 324 / 0.1, r ~ 8.1 m.
  std::printf(
      "pavement: farthest %.2f m (%zu points) at 10 %% / 18 m, %.2f m (%zu) at 10 %% / 40 m\n",
      far18, n18, far40, n40);
  EXPECT_GT(far18, 6.5);
  EXPECT_LT(far18, 10.0);
  EXPECT_GT(far40, far18 * 1.4);
  EXPECT_GT(n40, n18);
}

// A stem partly covering a beam's spot: two returns, the stem first and the ground behind it
// last; a trunk covering the whole spot: one return.
TEST(LidarTest, TwoReturnsThroughAStem) {
  scenarios::Scenario sc;
  sc.lidar.scanner.range_noise_m = 0;
  sc.lidar.scanner.beam_samples = 19;
  const WobblerLidar lidar(sc.lidar, sc.vehicle, 1);
  // A beam a little left of forward, part way through the stop, that meets the ground.
  uint32_t scan = 0;
  int beam = -1;
  double o[3], d[3];
  for (uint32_t k = 250; k < 400 && beam < 0; ++k)
    for (int b = 275; b < 330; ++b) {
      lidar.BeamInV(lidar.FireTime(k, b), b, o, d);
      if (d[2] < -0.12 && d[2] > -0.3) {
        scan = k, beam = b;
        break;
      }
    }
  ASSERT_GE(beam, 0);
  const double at = 4.0;
  const double px = o[0] + at * d[0], py = o[1] + at * d[1], pz = o[2] + at * d[2];
  const double ground = o[2] / -d[2];
  const double spot = 0.008 + at * 0.015;  // spot diameter at the stem
  // Sideways (horizontal, across the beam) offset of the stem's axis from the beam axis.
  const double sx = -d[1], sy = d[0], sn = std::hypot(sx, sy);
  auto world_with = [&](double radius, double offset) {
    scenes::Scene w = FlatWorld(30, 0.5);
    const double x = px + offset * sx / sn, y = py + offset * sy / sn;
    w.stems.push_back({TerrainClass::kBramble, {x, y, -0.02}, {x, y, pz + 0.6}, radius});
    return w;
  };
  auto beam_points = [&](const scenes::Scene& w) {
    const scenes::Mesh m = scenes::TriangulateScene(w);
    const EmbreeCaster caster(m, Threads(1));
    const LidarCloud c = lidar.ScanStop(caster, Pose6{}, scan * 0.02, 0);
    std::vector<LidarPoint> out;
    for (const auto& p : c.points)
      if (p.scan == scan && p.beam_index == beam) out.push_back(p);
    return out;
  };
  {
    const auto pts = beam_points(world_with(0.008, 0.35 * spot));
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[0].ret, 1);
    EXPECT_EQ(pts[1].ret, 2);
    EXPECT_EQ(pts[0].returns, 2);
    EXPECT_EQ(pts[0].cls, static_cast<uint8_t>(TerrainClass::kBramble));
    EXPECT_EQ(pts[0].part, static_cast<uint8_t>(Part::kStem));
    EXPECT_NEAR(pts[0].range, at, 0.03);
    EXPECT_EQ(pts[1].cls, static_cast<uint8_t>(TerrainClass::kGrass));
    EXPECT_NEAR(pts[1].range, ground, 0.05);
    // The stem covers part of the spot: weaker than the same stem filling it.
    EXPECT_LT(pts[0].intensity, 0.30 * 0.6);
  }
  {
    const auto pts = beam_points(world_with(0.15, 0.0));
    ASSERT_EQ(pts.size(), 1u);
    EXPECT_EQ(pts[0].part, static_cast<uint8_t>(Part::kStem));
    EXPECT_EQ(pts[0].returns, 1);
    EXPECT_NEAR(pts[0].range, at - 0.15, 0.03);
  }
  {
    // With one return per beam, only the first.
    scenarios::Scenario one = sc;
    one.lidar.scanner.max_returns = 1;
    const WobblerLidar first_only(one.lidar, one.vehicle, 1);
    const scenes::Mesh m = scenes::TriangulateScene(world_with(0.008, 0.35 * spot));
    const EmbreeCaster caster(m, Threads(1));
    const LidarCloud c = first_only.ScanStop(caster, Pose6{}, scan * 0.02, 0);
    for (const auto& p : c.points) EXPECT_EQ(p.ret, 1);
  }
}

// Rays that meet the vehicle first are lost: no point lies behind the body box, bumper, wheels
// or mast as seen from the scan head.
TEST(LidarTest, TheVehicleHidesWhatIsBehindIt) {
  const scenes::Scene world = FlatWorld(40, 0.5);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  scenarios::Scenario sc;
  sc.lidar.rpy_deg = {0, 0, 180};  // facing backward: the body lies under the fan
  const WobblerLidar lidar(sc.lidar, sc.vehicle, 1);
  const LidarCloud c = lidar.ScanStop(caster, Pose6{}, 5.0, 0);
  const auto& v = sc.vehicle;
  const double lo[3] = {v.chassis_rear_x_m, -v.chassis_width_m / 2, v.chassis_z_m[0]};
  const double hi[3] = {v.chassis_front_x_m, v.chassis_width_m / 2, v.chassis_z_m[1]};
  size_t behind_body = 0, below_head_near = 0;
  for (const auto& p : c.points) {
    double o[3], d[3];
    lidar.BeamInV(p.t, p.beam_index, o, d);
    // Does the segment from the head to the point cross the body box?
    double t0 = 0, t1 = p.range;
    bool cross = true;
    for (int k = 0; k < 3 && cross; ++k) {
      double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a), t1 = std::min(t1, b);
      cross = t0 <= t1;
    }
    behind_body += cross;
    below_head_near += std::hypot(p.x + 0.3, p.y) < 0.5;
  }
  EXPECT_EQ(behind_body, 0u);
  EXPECT_EQ(below_head_near, 0u);
  EXPECT_GT(c.points.size(), 5000u);
}

// Directions of all beams of a revolution in the wobbler frame M, binned on an equal-area grid.
struct Coverage {
  double filled = 0;  // fraction of cells of the band |elevation| <= 40 deg holding a beam
  double cv = 0;      // coefficient of variation of the counts over the band
};
Coverage DirectionCoverage(const WobblerLidar& lidar, const scenarios::Scenario& sc) {
  constexpr int kAz = 72, kEl = 24;  // 5 deg in azimuth, equal-area bands in sin(elevation)
  const double band = std::sin(40 * kPi / 180);
  std::vector<int> count(kAz * kEl, 0);
  const auto R = lidar.MountRotation();
  const uint32_t scans =
      static_cast<uint32_t>(sc.lidar.wobbler.period_s * sc.lidar.scanner.scan_rate_hz);
  for (uint32_t k = 0; k < scans; ++k)
    for (int b = 0; b < lidar.Beams(); ++b) {
      double o[3], d[3];
      lidar.BeamInV(lidar.FireTime(k, b), b, o, d);
      const double m[3] = {R[0] * d[0] + R[3] * d[1] + R[6] * d[2],
                           R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
                           R[2] * d[0] + R[5] * d[1] + R[8] * d[2]};  // R_VM^T d
      if (std::abs(m[2]) > band) continue;
      const double az = std::atan2(m[1], m[0]);
      if (std::abs(az) > 125 * kPi / 180) continue;  // inside the fan's width
      const int i = std::min(kAz - 1, static_cast<int>((az + kPi) / (2 * kPi) * kAz));
      const int j = std::min(kEl - 1, static_cast<int>((m[2] + band) / (2 * band) * kEl));
      ++count[j * kAz + i];
    }
  double n = 0, s = 0, s2 = 0, filled = 0;
  for (int j = 0; j < kEl; ++j)
    for (int i = 0; i < kAz; ++i) {
      const double az = -kPi + (i + 0.5) * 2 * kPi / kAz;
      if (std::abs(az) > 120 * kPi / 180) continue;
      const double c = count[j * kAz + i];
      n += 1, s += c, s2 += c * c, filled += c > 0;
    }
  const double mean = s / n;
  return {filled / n, std::sqrt(std::max(0.0, s2 / n - mean * mean)) / mean};
}

// The two-axis wobble spreads one revolution's beams over the whole band of directions, more
// evenly than nodding about one axis with the same amplitude (thesis §3.3: "more uniform
// density").
TEST(LidarTest, OneRevolutionCoversTheDirectionsNearlyUniformly) {
  scenarios::Scenario sc;
  sc.lidar.wobbler.roll_amplitude_deg = sc.lidar.wobbler.pitch_amplitude_deg = 40;
  const Coverage two = DirectionCoverage(WobblerLidar(sc.lidar, sc.vehicle, 1), sc);
  scenarios::Scenario nod = sc;
  nod.lidar.wobbler.roll_amplitude_deg = 0;
  const Coverage one = DirectionCoverage(WobblerLidar(nod.lidar, nod.vehicle, 1), nod);
  std::printf("band coverage: roll + pitch %.3f filled, cv %.2f; pitch only %.3f filled, cv %.2f\n",
              two.filled, two.cv, one.filled, one.cv);
  EXPECT_GE(two.filled, 0.99);
  EXPECT_LT(two.cv, one.cv);
  EXPECT_LT(two.cv, 1.0);
}

// A stop on a thesis locale: about 80,000 points (541 beams x 150 scans, some into the sky,
// some with two returns), the classes of the world, dense ground ahead.
TEST(LidarTest, ThesisLocaleStop) {
  const auto sc = Locale("bramble1-1");
  const scenes::Scene world = scenes::BuildScene(sc);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  const WobblerLidar lidar(sc.lidar, sc.vehicle, sc.seed);
  // At the last waypoint, looking into the bramble.
  const double xw = world.path.waypoints_x.back();
  const Pose6 pose{xw, 0, world.ground.Height(xw, 0), 0, 0, 0};
  const LidarCloud c = lidar.ScanStop(caster, pose, 60.0, 7);
  std::map<int, size_t> by_class;
  size_t two = 0, ahead = 0;
  for (const auto& p : c.points) {
    ++by_class[p.cls];
    two += p.ret == 2;
    ahead += p.x > 0.5 && p.x < 2.5 && std::abs(p.y) < 0.33;
  }
  std::printf(
      "bramble1-1 stop: %zu beams, %zu points (%zu second returns), %zu in the 2 m x 0.66 m "
      "strip ahead; by class:",
      size_t(c.beams_fired), c.points.size(), two, ahead);
  for (auto [cls, n] : by_class)
    std::printf(" %s %zu", std::string(scenarios::ClassName(TerrainClass(cls))).c_str(), n);
  std::printf("\n");
  EXPECT_EQ(c.beams_fired, 81150u);
  EXPECT_GT(c.points.size(), 40000u);
  EXPECT_LT(c.points.size(), 140000u);
  EXPECT_GT(two, 100u);
  EXPECT_GT(by_class[int(TerrainClass::kBramble)], 2000u);
  EXPECT_GT(by_class[int(TerrainClass::kGrassLeaves)], 2000u);
  EXPECT_GT(ahead, 300u);  // the next footprints are well covered
  for (const auto& p : c.points) {
    ASSERT_GE(p.range, sc.lidar.scanner.range_min_m);
    ASSERT_LE(p.range, sc.lidar.scanner.range_max_m);
  }
}

// The same stop gives the same bytes with one or two caster threads; another seed gives other
// noise and other gaps in the foliage.
TEST(LidarTest, DeterministicBytesWhateverTheThreads) {
  const auto sc = Locale("bush4-1");
  const scenes::Scene world = scenes::BuildScene(sc);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster one(mesh, Threads(1)), two(mesh, Threads(2));
  const WobblerLidar lidar(sc.lidar, sc.vehicle, sc.seed);
  const double xw = world.path.waypoints_x.back();
  const Pose6 pose{xw, 0.05, world.ground.Height(xw, 0), 0.01, -0.02, 0.03};
  TempDir a, b, c;
  triallog::WriteStopCloud(a.path.string(), lidar.ScanStop(one, pose, 40.0, 3));
  triallog::WriteStopCloud(b.path.string(), lidar.ScanStop(two, pose, 40.0, 3));
  const WobblerLidar other(sc.lidar, sc.vehicle, sc.seed + 1);
  triallog::WriteStopCloud(c.path.string(), other.ScanStop(two, pose, 40.0, 3));
  for (const char* f : {"lidar/stop_003.ply", "truth/lidar/stop_003.ply"}) {
    const std::string x = ReadBytes(a.path / f), y = ReadBytes(b.path / f),
                      z = ReadBytes(c.path / f);
    EXPECT_GT(x.size(), 100000u) << f;
    EXPECT_TRUE(x == y) << f << " differs between 1 and 2 threads";
    EXPECT_FALSE(x == z) << f << " is the same for another seed";
  }
  for (const auto& e : fs::recursive_directory_iterator(a.path))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(LidarTest, PlyFilesReadBackThroughTheTrialLogReader) {
  const auto sc = Locale("wood1-7");
  const scenes::Scene world = scenes::BuildScene(sc);
  const scenes::Mesh mesh = scenes::TriangulateScene(world);
  const EmbreeCaster caster(mesh, Threads(2));
  const WobblerLidar lidar(sc.lidar, sc.vehicle, sc.seed);
  const LidarCloud c =
      lidar.ScanStop(caster, Pose6{2.0, 0, world.ground.Height(2, 0), 0, 0, 0}, 20.0, 12);
  TempDir dir;
  triallog::WriteStopCloud(dir.path.string(), c);
  const std::string dirs = dir.path.string();
  EXPECT_TRUE(fs::exists(triallog::LidarPlyPath(dirs, 12)));
  const auto pts = triallog::ReadStopCloud(dirs, 12, /*with_truth=*/true).points;
  const auto& truth = pts;
  ASSERT_EQ(pts.size(), c.points.size());
  for (size_t i = 0; i < pts.size(); ++i) {
    const auto& p = c.points[i];
    const auto& q = pts[i];
    ASSERT_EQ(q.x, p.x);
    ASSERT_EQ(q.y, p.y);
    ASSERT_EQ(q.z, p.z);
    ASSERT_EQ(q.t, p.t);
    ASSERT_EQ(q.range, p.range);
    ASSERT_EQ(q.intensity, p.intensity);
    ASSERT_EQ(q.ret, p.ret);
    ASSERT_EQ(q.returns, p.returns);
    ASSERT_EQ(q.roll, p.roll);
    ASSERT_EQ(q.pitch, p.pitch);
    ASSERT_EQ(q.beam, p.beam);
    ASSERT_EQ(q.scan, p.scan);
    ASSERT_EQ(q.beam_index, p.beam_index);
    ASSERT_EQ(truth[i].cls, p.cls);
    ASSERT_EQ(truth[i].part, p.part);
    ASSERT_EQ(truth[i].object, p.object);
    ASSERT_EQ(truth[i].true_range, p.true_range);
    ASSERT_EQ(truth[i].true_w, p.true_w);
  }
}

TEST(LidarTest, PoseAtInterpolatesTheTimeline) {
  sim::Timeline tl;
  sim::StateSample a, b;
  a.t = 1, a.x = 0, a.y = 2, a.yaw = 3.1;
  b.t = 2, b.x = 1, b.y = 2, b.yaw = -3.1;  // across +-pi
  tl.samples = {a, b};
  const Pose6 p = PoseAt(tl, 1.5);
  EXPECT_NEAR(p.x, 0.5, 1e-12);
  EXPECT_NEAR(p.y, 2, 1e-12);
  EXPECT_NEAR(std::abs(p.yaw), kPi, 1e-9);  // the short way round, not through 0
  EXPECT_EQ(PoseAt(tl, 0).x, 0);
  EXPECT_EQ(PoseAt(tl, 5).x, 1);
  EXPECT_THROW(PoseAt(sim::Timeline{}, 0), std::invalid_argument);
}

TEST(LidarTest, HasLidarAndBadSite) {
  scenarios::Scenario sc;
  EXPECT_TRUE(HasLidar(sc));
  sc.lidar.enabled = false;
  EXPECT_FALSE(HasLidar(sc));
  sc.lidar.enabled = true;
  sc.lidar.site = "nowhere";
  EXPECT_FALSE(HasLidar(sc));
  EXPECT_THROW(WobblerLidar(sc.lidar, sc.vehicle, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::sensors
