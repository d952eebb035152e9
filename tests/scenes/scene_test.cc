#include "scenes/scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace lagr::scenes {
namespace {

using scenarios::TerrainClass;

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

// Classes under the whole vehicle footprint along the path, before the above-ground region.
std::set<TerrainClass> PathGroundClasses(const Scene& s, double half_width) {
  std::set<TerrainClass> out;
  for (double x = -1.0; x <= s.path.length_m; x += 0.05)
    for (double y = -half_width; y <= half_width; y += 0.05) out.insert(s.ground.GroundAt(x, y));
  return out;
}

TEST(SceneTest, SameSeedSameWorldOtherSeedOtherLayout) {
  auto sc = Locale("bramble1-1");
  const Scene a = BuildScene(sc), b = BuildScene(sc);
  ASSERT_EQ(a.stems.size(), b.stems.size());
  EXPECT_EQ(a.ground.z, b.ground.z);
  EXPECT_EQ(a.ground.ground_class, b.ground.ground_class);
  for (size_t i = 0; i < a.stems.size(); ++i) EXPECT_EQ(a.stems[i].base, b.stems[i].base);
  sc.seed += 1;
  const Scene c = BuildScene(sc);
  EXPECT_NE(a.ground.z, c.ground.z);
  EXPECT_NE(a.stems.size(), c.stems.size());
  ASSERT_EQ(a.trees.size(), c.trees.size());
  EXPECT_NE(a.trees[0].base, c.trees[0].base);
}

TEST(SceneTest, EveryThesisLocaleHasItsClassesWhereTheyBelong) {
  struct Case {
    const char* id;
    std::set<TerrainClass> ground;
    TerrainClass above;
  };
  const std::vector<Case> cases = {
      {"sea2-11", {TerrainClass::kGrass}, TerrainClass::kVegSoft},
      {"wood1-7", {TerrainClass::kGrass}, TerrainClass::kBramble},
      {"wood1-8", {TerrainClass::kGrass}, TerrainClass::kBramble},
      {"bush4-1", {TerrainClass::kGrass}, TerrainClass::kBush},
      {"tree2-1", {TerrainClass::kPavement, TerrainClass::kGrassLeaves}, TerrainClass::kTreeBig},
      {"veg2-1", {TerrainClass::kGrass}, TerrainClass::kBramble},
      {"bramble1-1", {TerrainClass::kPavement, TerrainClass::kGrassLeaves}, TerrainClass::kBramble},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.id);
    const auto sc = Locale(c.id);
    const Scene s = BuildScene(sc);
    EXPECT_EQ(PathGroundClasses(s, sc.vehicle.wheel_track_m / 2), c.ground);
    EXPECT_EQ(s.above_ground, c.above);
    // The above-ground class starts just beyond the final waypoint, on the centre line.
    TerrainClass reg;
    const double front = s.path.region_front_x;
    EXPECT_NEAR(
        front, sc.locale.path_length_m + sc.vehicle.bumper_front_x_m + sc.locale.above_ground.gap_m,
        1e-9);
    // Before it only the short growth of locale.brush may stand.
    if (s.ground.RegionAt(front - 0.2, 0, &reg)) {
      ASSERT_FALSE(sc.locale.brush.empty());
      EXPECT_EQ(reg, sc.locale.brush[0].cls);
    }
    const double probe = c.above == TerrainClass::kTreeBig ? front + 0.1 : front + 0.3;
    ASSERT_TRUE(s.ground.RegionAt(probe, 0, &reg));
    EXPECT_EQ(reg, c.above);
    // Waypoints every 2 m back from the final one.
    ASSERT_FALSE(s.path.waypoints_x.empty());
    EXPECT_DOUBLE_EQ(s.path.waypoints_x.back(), sc.locale.path_length_m);
    for (size_t i = 1; i < s.path.waypoints_x.size(); ++i)
      EXPECT_NEAR(s.path.waypoints_x[i] - s.path.waypoints_x[i - 1], 2.0, 1e-9);
  }
}

// Inclusions are cells of another ground class inside the strips of `within`, on the path as well
// as off it, covering about `fraction` of those strips; the strip map keeps the strip's class.
TEST(SceneTest, InclusionsArePatchesOfAnotherGroundClassInsideTheStrips) {
  auto sc = Locale("bramble1-1");
  sc.locale.inclusions = {{TerrainClass::kGrassLeaves, TerrainClass::kPavement, 0.3, 1.0}};
  sc.locale.brush.clear();
  const Scene s = BuildScene(sc);
  const auto& g = s.ground;
  size_t strip_cells = 0, included = 0, on_path = 0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = static_cast<size_t>(j) * g.nx + i;
      if (g.strip_class[c] != static_cast<uint8_t>(TerrainClass::kPavement)) {
        EXPECT_NE(g.ground_class[c], static_cast<uint8_t>(TerrainClass::kPavement));
        continue;
      }
      ++strip_cells;
      if (g.ground_class[c] == static_cast<uint8_t>(TerrainClass::kGrassLeaves)) {
        ++included;
        on_path += std::abs(g.y0 + j * g.cell) < 0.5;
      }
    }
  ASSERT_GT(strip_cells, 1000u);
  const double frac = static_cast<double>(included) / strip_cells;
  EXPECT_GT(frac, 0.15);
  EXPECT_LT(frac, 0.45);
  EXPECT_GT(on_path, 20u);
  // None at all with the inclusions off; the strips are the same.
  sc.locale.inclusions.clear();
  const Scene plain = BuildScene(sc);
  EXPECT_EQ(plain.ground.strip_class, g.strip_class);
  EXPECT_EQ(plain.ground.strip_class, plain.ground.ground_class);
}

// Brush is short stems of its class on the strips of `within`, in patches marked in the class
// map, outside the above-ground region; deterministic per seed.
TEST(SceneTest, BrushIsShortStemsInPatchesOnTheStrips) {
  auto sc = Locale("veg2-1");
  scenarios::BrushSpec b;
  b.cls = TerrainClass::kVegSoft;
  b.within = TerrainClass::kGrass;
  b.fraction = 0.2;
  b.density_per_m2 = 10;
  b.height_m = {0.2, 0.3};
  sc.locale.brush = {b};
  const Scene s = BuildScene(sc), again = BuildScene(sc);
  size_t brush = 0, on_path = 0;
  for (const auto& st : s.stems) {
    if (st.cls != TerrainClass::kVegSoft) continue;
    ++brush;
    const double h =
        std::hypot(st.tip[0] - st.base[0], st.tip[1] - st.base[1], st.tip[2] - st.base[2]);
    EXPECT_GE(h, 0.2 - 1e-9);
    EXPECT_LE(h, 0.3 + 1e-9);
    EXPECT_EQ(s.ground.StripAt(st.base[0], st.base[1]), TerrainClass::kGrass);
    TerrainClass reg;
    ASSERT_TRUE(s.ground.RegionAt(st.base[0], st.base[1], &reg));
    EXPECT_EQ(reg, TerrainClass::kVegSoft);
    on_path += std::abs(st.base[1]) < 0.4 && st.base[0] > 0 && st.base[0] < s.path.length_m;
  }
  EXPECT_GT(brush, 100u);
  EXPECT_GT(on_path, 0u);
  ASSERT_EQ(again.stems.size(), s.stems.size());
  for (size_t i = 0; i < s.stems.size(); ++i) EXPECT_EQ(again.stems[i].tip, s.stems[i].tip);
}

TEST(SceneTest, Bramble11TreesStandOffThePathOnly) {
  const auto sc = Locale("bramble1-1");
  const Scene s = BuildScene(sc);
  ASSERT_EQ(s.trees.size(), 4u);
  for (const auto& t : s.trees) {
    EXPECT_GT(std::abs(t.base[1]) - t.trunk_radius, sc.vehicle.wheel_track_m / 2 + 3.0 - 1e-9);
    EXPECT_NE(s.ground.GroundAt(t.base[0], t.base[1]), TerrainClass::kPavement);
  }
}

TEST(SceneTest, BrambleGetsDenserWithDepth) {
  const Scene s = BuildScene(Locale("wood1-7"));
  const double f = s.path.region_front_x;
  int near = 0, far = 0;
  for (const auto& st : s.stems) {
    if (std::abs(st.base[1]) > 3) continue;
    if (st.base[0] > f && st.base[0] < f + 2) ++near;
    if (st.base[0] > f + 4 && st.base[0] < f + 6) ++far;
  }
  EXPECT_GT(far, 1.5 * near);
}

TEST(SceneTest, RoughnessFollowsTheClassPsdLevel) {
  // Pavement (ISO class A-B) must be much smoother than grass (C-D): compare the rms of the
  // height difference between neighbouring cells.
  auto sc = Locale("tree2-1");
  sc.locale.terrain.undulation_m = 0;
  const Scene s = BuildScene(sc);
  const auto& g = s.ground;
  double sum[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const size_t k = static_cast<size_t>(j) * g.nx + i;
      if (g.ground_class[k] != g.ground_class[k + 1]) continue;
      const int c = g.ground_class[k];
      const double d = g.z[k + 1] - g.z[k];
      sum[c] += d * d, ++n[c];
    }
  const double pav = std::sqrt(sum[2] / n[2]), leaves = std::sqrt(sum[1] / n[1]);
  EXPECT_GT(leaves, 2.5 * pav);
}

TEST(SceneTest, HeightFieldInterpolatesItsSamples) {
  const Scene s = BuildScene(Locale("sea2-11"));
  const auto& g = s.ground;
  for (int k = 0; k < 50; ++k) {
    const int i = 7 * k % g.nx, j = 13 * k % g.ny;
    EXPECT_NEAR(g.Height(g.x0 + i * g.cell, g.y0 + j * g.cell),
                g.z[static_cast<size_t>(j) * g.nx + i], 1e-6);
  }
  EXPECT_NEAR(g.Height(0, 0), 0.0, 1e-6);
  const auto n = g.Normal(1.0, 0.5);
  EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-12);
  EXPECT_GT(n[2], 0.9);
}

TEST(SceneTest, StripTooShortForAMovingIntervalIsAClearError) {
  auto sc = Locale("tree2-1");
  sc.locale.ground[0].length_m = 1.0;
  try {
    BuildScene(sc);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(
        std::string(e.what()).find("ground strip 0 (pavement) cannot hold a whole moving interval"),
        std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lagr::scenes
