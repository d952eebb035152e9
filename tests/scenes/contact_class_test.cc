// The class under every wheel contact that the proprioceptive synthesis uses equals the scene's
// class map at that point, over a whole simulated trial: the rolling texture feels the same
// ground the cameras, the lidar and the masks see (inclusions included).
//
// The point is computed here independently of the simulator's proxies: the wheel centre from the
// pose of V interpolated at each master sample (front axle centre, +-wheel_track/2 across),
// projected on the ground. Tolerance (the cell-boundary tolerance): the class map is read at its
// nearest cell, and the wheel centre moves with the body's roll and by up to one physics step
// between the proxy's placement and the sample, so a used class that differs from the class at
// that point must appear in the class map within one cell (cell_m, 5 cm) of it; at least 99 % of
// the samples must match exactly.
//
// Built twice: contact_class_test (a short locale with dense inclusions and brush) and, with
// LAGR_SLOW_CONTACT_TEST, contact_class_slow_test (every thesis locale at its seed and 2 more).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sensors/proprio_excitation.h"
#include "sim/labels.h"
#include "sim/trial.h"

namespace lagr::scenes {
namespace {

using scenarios::TerrainClass;

struct Tally {
  size_t samples = 0, exact = 0, tolerated = 0, bad = 0;
  size_t off_strip = 0;  // samples on a patch of another class than the strip's
  std::vector<sim::LabelInterval> labels;
};

bool NearbyHas(const HeightField& g, double x, double y, TerrainClass cls) {
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di)
      if (g.GroundAt(x + di * g.cell, y + dj * g.cell) == cls) return true;
  return false;
}

Tally Check(const scenarios::Scenario& sc) {
  const Scene scene = BuildScene(sc);
  sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                      sc.physics.timestep_s, sc.seed);
  const sim::Timeline tl = sim::RunTrial(sc, scene, est);
  const double fm = sc.proprio.master_rate_hz;
  const size_t B = 4096;
  sensors::proprio::Excitation src(sc, tl, fm, 0.0, B);
  std::vector<size_t> lo(B), near(B);
  std::vector<double> frac(B), t_block(B);
  const sensors::proprio::BlockTimeline bt{tl, lo, near, frac};
  const double last = static_cast<double>(tl.samples.size() - 1);
  const int64_t n_master = static_cast<int64_t>(tl.samples.back().t * fm);
  const double half_track = sc.vehicle.wheel_track_m / 2;
  Tally t;
  t.labels = sim::MakeHumanLabels(tl, scene, sc.labels);
  for (int64_t j0 = 0; j0 < n_master; j0 += static_cast<int64_t>(B)) {
    const size_t n = static_cast<size_t>(std::min<int64_t>(B, n_master - j0));
    for (size_t i = 0; i < n; ++i) {
      t_block[i] = (j0 + static_cast<int64_t>(i)) / fm;
      const double p = std::clamp(t_block[i] / tl.dt, 0.0, last);
      lo[i] = static_cast<size_t>(p);
      frac[i] = p - lo[i];
      near[i] = static_cast<size_t>(std::lround(p));
    }
    src.Block(bt, t_block, j0, n);
    for (size_t i = 0; i < n; ++i) {
      const double x = bt.Lerp(i, [](const sim::StateSample& s) { return s.x; });
      const double y = bt.Lerp(i, [](const sim::StateSample& s) { return s.y; });
      const double yaw = bt.Lerp(i, [](const sim::StateSample& s) { return s.yaw; });
      for (int w = 0; w < 2; ++w) {
        const double side = w == 0 ? half_track : -half_track;
        const double wx = x - std::sin(yaw) * side, wy = y + std::cos(yaw) * side;
        const auto used = static_cast<TerrainClass>(src.WheelClasses(w)[i]);
        const TerrainClass map = scene.ground.GroundAt(wx, wy);
        ++t.samples;
        t.off_strip += used != scene.ground.StripAt(wx, wy);
        if (used == map) {
          ++t.exact;
        } else if (NearbyHas(scene.ground, wx, wy, used)) {
          ++t.tolerated;
        } else {
          ++t.bad;
        }
      }
    }
  }
  return t;
}

void Expect(const Tally& t, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GT(t.samples, 100000u);
  EXPECT_EQ(t.bad, 0u) << "of " << t.samples << " wheel samples";
  EXPECT_GE(static_cast<double>(t.exact) / t.samples, 0.99)
      << t.exact << " exact, " << t.tolerated << " within one cell";
  std::printf(
      "%s: %zu wheel samples, %zu exact, %zu within one cell, %zu on another class "
      "than the strip's\n",
      what.c_str(), t.samples, t.exact, t.tolerated, t.off_strip);
}

#ifndef LAGR_SLOW_CONTACT_TEST
// A short trial (6 m) on grass with dense pavement patches and soft brush: the patches are felt.
TEST(ContactClassTest, ShortLocaleWithDenseInclusions) {
  scenarios::Scenario sc;
  sc.seed = 7;
  sc.locale.id = "short";
  sc.locale.path_length_m = 6;
  sc.locale.ground = {{TerrainClass::kGrass, 0}};
  sc.locale.above_ground.cls = TerrainClass::kBush;
  sc.locale.above_ground.depth_m = 2.5;
  sc.locale.terrain.behind_m = 2;
  sc.locale.terrain.half_width_m = 6;
  sc.locale.inclusions = {{TerrainClass::kPavement, TerrainClass::kGrass, 0.3, 0.8}};
  scenarios::BrushSpec b;
  b.cls = TerrainClass::kVegSoft;
  b.within = TerrainClass::kGrass;
  b.fraction = 0.1;
  sc.locale.brush = {b};
  sc.proprio.master_rate_hz = 8000;
  const Tally t = Check(sc);
  Expect(t, "short");
  EXPECT_GT(t.off_strip, t.samples / 20) << "the wheels must roll over the pavement patches";
  // The person labels the strip: every moving interval is grass in spite of the patches, and the
  // interaction is one whole interval of the above-ground class.
  ASSERT_GE(t.labels.size(), 3u);
  for (size_t i = 0; i + 1 < t.labels.size(); ++i) EXPECT_EQ(t.labels[i].cls, TerrainClass::kGrass);
  EXPECT_EQ(t.labels.back().cls, TerrainClass::kBush);
}
#else
TEST(ContactClassSlowTest, EveryThesisLocaleAndTwoMoreSeeds) {
  for (const char* id :
       {"sea2-11", "wood1-7", "wood1-8", "bush4-1", "tree2-1", "veg2-1", "bramble1-1"}) {
    auto sc = scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                      ".yaml");
    sc.proprio.master_rate_hz = 8000;
    const uint64_t seed0 = sc.seed;
    for (uint64_t k = 0; k < 3; ++k) {
      sc.seed = seed0 + k;
      Expect(Check(sc), std::string(id) + " seed " + std::to_string(sc.seed));
    }
  }
}
#endif

}  // namespace
}  // namespace lagr::scenes
