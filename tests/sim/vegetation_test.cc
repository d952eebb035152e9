// The vegetation compliance model (sim/vegetation.h) on hand-placed stems and bushes.
#include "sim/vegetation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace lagr::sim {
namespace {

using scenarios::TerrainClass;

// A flat 12 m x 6 m world, no vegetation yet.
scenes::Scene FlatScene() {
  scenes::Scene s;
  auto& g = s.ground;
  g.x0 = -2, g.y0 = -3, g.cell = 0.1;
  g.nx = 121, g.ny = 61;
  g.z.assign(static_cast<size_t>(g.nx) * g.ny, 0.0f);
  g.ground_class.assign(g.z.size(), 0);
  g.region_class.assign(g.z.size(), scenes::HeightField::kNoRegion);
  return s;
}

// The radius at which a class's stems have its stiffness_n_per_m: E[r^4]^(1/4) for radii
// uniform in [r_min, r_max] (the class's value is its mean stem stiffness).
double RefRadius(TerrainClass cls) {
  const auto params = scenarios::ClassParams();  // a value: Stems() refers into it
  const auto& sp = params.Stems(cls);
  const double a = sp.radius_m[0], b = sp.radius_m[1];
  const double r = std::pow((std::pow(b, 5) - std::pow(a, 5)) / (5 * (b - a)), 0.25);
  EXPECT_NEAR(StemReferenceRadius(sp), r, 1e-12);
  return r;
}

// A vertical stem of height 1 m at x on the centre line (of the class's reference radius).
scenes::Stem VerticalStem(TerrainClass cls, double x, double radius = -1) {
  return {cls, {x, 0, 0}, {x, 0, 1.0}, radius > 0 ? radius : RefRadius(cls)};
}

// Drives the vehicle forward along x in steps of `dx` from x0 to x1 (V at (x, 0), heading +x).
struct Drive {
  const scenarios::Scenario& sc;
  VegetationModel model;
  std::vector<Event> events;
  double travelled = 0;
  Drive(const scenarios::Scenario& s, const scenes::Scene& scene) : sc(s), model(s, scene) {}
  VegetationForce At(double x, double speed = 0.5) {
    travelled = x;
    return model.Update(0, PlanarPose{x, 0, 0}, travelled, speed, &events);
  }
  int Count(const std::string& kind) const {
    int n = 0;
    for (const auto& e : events) n += e.kind == kind;
    return n;
  }
};

// Where V must be for the bumper face to have pushed a vertical stem at xs back by defl.
double XForDeflection(const scenarios::VehicleSpec& v, double xs, double defl) {
  return xs - v.bumper_front_x_m + defl;
}

TEST(VegetationTest, BendingForceGrowsLinearlyWithDeflection) {
  scenarios::Scenario sc;
  scenes::Scene scene = FlatScene();
  scene.stems.push_back(VerticalStem(TerrainClass::kVegSoft, 3.0));
  const auto& sp = sc.classes.Stems(TerrainClass::kVegSoft);
  Drive d(sc, scene);
  // Not yet touching: no force, no event.
  EXPECT_EQ(d.At(XForDeflection(sc.vehicle, 3.0, -0.01)).bumper_push_n, 0.0);
  EXPECT_EQ(d.Count("stem_contact"), 0);
  // Touching: contact event, then force = stiffness * deflection on the bumper, along -x.
  double prev = -1;
  for (double defl : {0.0, 0.025, 0.05, 0.075, 0.1}) {
    const VegetationForce f = d.At(XForDeflection(sc.vehicle, 3.0, defl));
    EXPECT_NEAR(f.bumper_push_n, sp.stiffness_n_per_m * defl, 1e-9) << defl;
    EXPECT_NEAR(f.force_v[0], -f.bumper_push_n, 1e-12);
    EXPECT_EQ(f.force_v[1], 0.0);
    EXPECT_GE(f.bumper_push_n, prev);
    prev = f.bumper_push_n;
    if (defl > 0) {
      EXPECT_EQ(f.bent, 1);
      EXPECT_EQ(f.cls, static_cast<int>(TerrainClass::kVegSoft));
      EXPECT_DOUBLE_EQ(f.point_v[0], sc.vehicle.bumper_front_x_m);
    }
  }
  EXPECT_EQ(d.Count("stem_contact"), 1);
}

// The bending force at 5 cm deflection of one bramble stem.
double BrambleForceAt5Cm(const scenarios::Scenario& sc, const scenes::Stem& stem) {
  scenes::Scene scene = FlatScene();
  scene.stems.push_back(stem);
  Drive d(sc, scene);
  d.At(XForDeflection(sc.vehicle, 3.0, -0.01));
  d.At(XForDeflection(sc.vehicle, 3.0, 0.0));
  return d.At(XForDeflection(sc.vehicle, 3.0, 0.05)).bumper_push_n;
}

TEST(VegetationTest, StemStiffnessIsACantileversRadiusToTheFourthOverLeverCubed) {
  // A stem clamped at its base and pushed at lever L: k = 3 E I / L^3, I = pi r^4 / 4
  // (Euler-Bernoulli). The class's stiffness holds at its reference radius, vertical.
  scenarios::Scenario sc;
  const auto& sp = sc.classes.bramble;
  const double r0 = RefRadius(TerrainClass::kBramble);
  const double f0 = BrambleForceAt5Cm(sc, VerticalStem(TerrainClass::kBramble, 3.0));
  EXPECT_NEAR(f0, sp.stiffness_n_per_m * 0.05, 1e-9);
  // Twice the radius: 16 times the force.
  const double f2 = BrambleForceAt5Cm(sc, VerticalStem(TerrainClass::kBramble, 3.0, 2 * r0));
  EXPECT_NEAR(f2 / f0, 16.0, 1e-9);
  // Leaning sideways by atan(0.5): the lever to the bumper contact grows by 1 / cos, the force
  // falls by cos^3.
  scenes::Stem lean = VerticalStem(TerrainClass::kBramble, 3.0);
  lean.tip = {3.0, 0.5, 1.0};
  const double cos3 = std::pow(1.0 / std::hypot(1.0, 0.5), 3);
  EXPECT_NEAR(BrambleForceAt5Cm(sc, lean) / f0, cos3, 1e-9);
  // A stiffer class pushes back harder at the same deflection.
  sc.classes.bramble.stiffness_n_per_m *= 2;
  EXPECT_NEAR(BrambleForceAt5Cm(sc, VerticalStem(TerrainClass::kBramble, 3.0)), 2 * f0, 1e-9);
}

TEST(VegetationTest, StemSlipsUnderThenScrapesTheUndersideUntilItIsBehind) {
  scenarios::Scenario sc;
  scenes::Scene scene = FlatScene();
  scene.stems.push_back(VerticalStem(TerrainClass::kVegSoft, 3.0));
  const auto& sp = sc.classes.Stems(TerrainClass::kVegSoft);
  ASSERT_EQ(sp.entangle_probability, 0.0);
  Drive d(sc, scene);
  d.At(XForDeflection(sc.vehicle, 3.0, 0.0));
  // Past the override deflection: it slips under the bumper (event, no bumper force).
  const VegetationForce over =
      d.At(XForDeflection(sc.vehicle, 3.0, sp.override_deflection_m + 0.01));
  EXPECT_EQ(d.Count("stem_override"), 1);
  EXPECT_EQ(over.bent, 0);
  EXPECT_EQ(over.bumper_push_n, 0.0);
  // Then it drags along the underside: a fraction of its peak force, not on the bumper.
  const double peak = sp.stiffness_n_per_m * sp.override_deflection_m;
  const VegetationForce scrape = d.At(XForDeflection(sc.vehicle, 3.0, 0.5));
  EXPECT_EQ(scrape.scraping, 1);
  EXPECT_NEAR(scrape.force_v[0], -sp.scrape_drag_ratio * peak, 1e-9);
  EXPECT_EQ(scrape.bumper_push_n, 0.0);
  // At rest the drag fades out (it is friction, proportional to speed below 5 mm/s).
  const VegetationForce slow = d.At(XForDeflection(sc.vehicle, 3.0, 0.5), 0.0025);
  EXPECT_NEAR(slow.force_v[0], -0.5 * sp.scrape_drag_ratio * peak, 1e-9);
  // Behind the chassis it is gone.
  const double x_behind = 3.0 - sc.vehicle.chassis_rear_x_m + 0.3;
  const VegetationForce gone = d.At(x_behind);
  EXPECT_EQ(gone.scraping, 0);
  EXPECT_EQ(gone.force_v[0], 0.0);
  EXPECT_EQ(d.At(x_behind + 0.1).cls, kNoClass);
}

TEST(VegetationTest, HookedStemPullsBackElasticallyUntilItSnaps) {
  scenarios::Scenario sc;
  auto& bp = sc.classes.bramble;
  bp.entangle_probability = 1.0;
  bp.entangle_stiffness_n_per_m = 100.0;
  bp.entangle_break_n = 30.0;
  scenes::Scene scene = FlatScene();
  scene.stems.push_back(VerticalStem(TerrainClass::kBramble, 3.0));
  Drive d(sc, scene);
  d.At(XForDeflection(sc.vehicle, 3.0, 0.0));
  const double x_hook = XForDeflection(sc.vehicle, 3.0, bp.override_deflection_m + 0.01);
  d.At(x_hook);
  ASSERT_EQ(d.Count("stem_entangle"), 1);
  // Pull = entangle stiffness * distance travelled since it hooked.
  const VegetationForce f1 = d.At(x_hook + 0.1);
  EXPECT_EQ(f1.entangled, 1);
  EXPECT_NEAR(f1.force_v[0], -10.0, 1e-9);
  const VegetationForce f2 = d.At(x_hook + 0.2);
  EXPECT_NEAR(f2.force_v[0], -20.0, 1e-9);
  EXPECT_EQ(d.Count("stem_snap"), 0);
  // Beyond the break force it snaps: an event with the pull, and the force is gone.
  const VegetationForce f3 = d.At(x_hook + 0.35);
  EXPECT_EQ(d.Count("stem_snap"), 1);
  EXPECT_EQ(f3.entangled, 0);
  EXPECT_EQ(f3.force_v[0], 0.0);
  EXPECT_NEAR(d.events.back().value, 35.0, 1e-9);
  EXPECT_EQ(d.At(x_hook + 0.5).force_v[0], 0.0);
}

TEST(VegetationTest, HookedStemSnapsOnceDrawnOutByItsOwnLength) {
  // A cane cannot be pulled out further than its length (1 m here): even with an unbreakable
  // pull-back it snaps once taut, not after break_n / stiffness (3 m for the defaults).
  scenarios::Scenario sc;
  auto& bp = sc.classes.bramble;
  bp.entangle_probability = 1.0;
  bp.entangle_stiffness_n_per_m = 30.0;
  bp.entangle_break_n = 0;  // never by force
  scenes::Scene scene = FlatScene();
  scene.stems.push_back(VerticalStem(TerrainClass::kBramble, 3.0));
  Drive d(sc, scene);
  d.At(XForDeflection(sc.vehicle, 3.0, 0.0));
  const double x_hook = XForDeflection(sc.vehicle, 3.0, bp.override_deflection_m + 0.01);
  d.At(x_hook);
  ASSERT_EQ(d.Count("stem_entangle"), 1);
  EXPECT_EQ(d.At(x_hook + 0.95).entangled, 1);
  EXPECT_EQ(d.Count("stem_snap"), 0);
  EXPECT_EQ(d.At(x_hook + 1.05).entangled, 0);
  EXPECT_EQ(d.Count("stem_snap"), 1);
  EXPECT_NEAR(d.events.back().value, 30.0 * 1.05, 1e-9);
}

TEST(VegetationTest, BushForceActsOnTheRenderedOutlineAtBumperHeight) {
  // A bush of radius 0.8 m whose only foliage lobe is 0.6 m wide at the bumper's height: the
  // bumper meets the foliage 0.2 m later than the old 0.8 m cylinder, and the woody core (0.3 m)
  // after 0.3 m of foliage.
  scenarios::Scenario sc;
  const auto& v = sc.vehicle;
  const auto& bp = sc.classes.bush;
  const double zb = 0.5 * (v.bumper_z_m[0] + v.bumper_z_m[1]);
  scenes::Scene scene = FlatScene();
  scenes::Bush b;
  b.base = {4.0, 0, 0};
  b.radius = 0.8;
  b.height = 1.2;
  b.core_radius = 0.3;
  b.lobes.push_back({{4.0, 0, zb}, {0.6, 0.6, 0.5}});
  scene.bushes.push_back(b);
  auto force = [&](double pen_cylinder) {  // static, pen into the 0.8 m cylinder
    Drive d(sc, scene);
    const double x = 4.0 - 0.8 - v.bumper_front_x_m + pen_cylinder;
    d.At(x);
    return d.At(x).bumper_push_n;
  };
  EXPECT_EQ(force(0.1), 0.0);
  EXPECT_EQ(force(0.19), 0.0);
  EXPECT_NEAR(force(0.3), bp.foliage_stiffness_n_per_m * 0.1, 1e-6);
  EXPECT_NEAR(force(0.52), bp.foliage_stiffness_n_per_m * 0.3 + bp.core_stiffness_n_per_m * 0.02,
              1e-6);
}

TEST(VegetationTest, StemOutsideTheBumperWidthOrTooShortIsNotTouched) {
  scenarios::Scenario sc;
  scenes::Scene scene = FlatScene();
  const double hw = sc.vehicle.bumper_width_m / 2;
  scene.stems.push_back(
      {TerrainClass::kVegSoft, {3.0, hw + 0.05, 0}, {3.0, hw + 0.05, 1.0}, 0.004});
  scene.stems.push_back({TerrainClass::kVegSoft, {3.0, 0, 0}, {3.0, 0, 0.05}, 0.004});  // short
  Drive d(sc, scene);
  for (double defl = -0.02; defl < 0.1; defl += 0.01)
    EXPECT_EQ(d.At(XForDeflection(sc.vehicle, 3.0, defl)).bumper_push_n, 0.0);
  EXPECT_EQ(d.Count("stem_contact"), 0);
}

// A bush of radius 0.8 m and core 0.5 m on the centre line at x = 4.
scenes::Scene BushScene() {
  scenes::Scene scene = FlatScene();
  scenes::Bush b;
  b.base = {4.0, 0, 0};
  b.radius = 0.8;
  b.height = 1.2;
  b.core_radius = 0.5;
  scene.bushes.push_back(b);
  return scene;
}

// The bush's static force (no compression rate) with the bumper `pen` into its outline.
double BushStaticForce(const scenarios::Scenario& sc, double pen) {
  const scenes::Scene scene = BushScene();
  Drive d(sc, scene);
  const double x = 4.0 - 0.8 - sc.vehicle.bumper_front_x_m + pen;
  d.At(x);
  return d.At(x).bumper_push_n;  // the same pose again: no compression rate
}

TEST(VegetationTest, BushShellYieldsSoftlyAndTheCoreStopsTheBumper) {
  scenarios::Scenario sc;
  const auto& bp = sc.classes.bush;
  const double shell = 0.3;
  EXPECT_EQ(BushStaticForce(sc, -0.01), 0.0);
  EXPECT_NEAR(BushStaticForce(sc, 0.1), bp.foliage_stiffness_n_per_m * 0.1, 1e-6);
  EXPECT_NEAR(BushStaticForce(sc, 0.2), bp.foliage_stiffness_n_per_m * 0.2, 1e-6);
  // In the core: the shell fully compressed plus the core's much stiffer spring.
  const double in_core = BushStaticForce(sc, shell + 0.02);
  EXPECT_NEAR(in_core, bp.foliage_stiffness_n_per_m * shell + bp.core_stiffness_n_per_m * 0.02,
              1e-6);
  // 2 cm into the core pushes back harder than the whole shell.
  EXPECT_GT(in_core, 2 * bp.foliage_stiffness_n_per_m * shell);
}

TEST(VegetationTest, BushDampingResistsCompressionMoreInTheCore) {
  scenarios::Scenario sc;
  const auto& bp = sc.classes.bush;
  const double dt = sc.physics.timestep_s, step = 0.001;
  auto damping = [&](double pen) {
    const scenes::Scene scene = BushScene();
    Drive d(sc, scene);
    const double x = 4.0 - 0.8 - sc.vehicle.bumper_front_x_m + pen;
    d.At(x - step);
    return d.At(x).bumper_push_n - BushStaticForce(sc, pen);
  };
  EXPECT_NEAR(damping(0.1), bp.damping_ns_per_m * step / dt * 0.2, 1e-6);
  EXPECT_NEAR(damping(0.35), bp.damping_ns_per_m * step / dt, 1e-6);
  // One contact event per bush, classed as bush.
  const scenes::Scene scene = BushScene();
  Drive d(sc, scene);
  const double x = 4.0 - 0.8 - sc.vehicle.bumper_front_x_m;
  for (int k = 1; k <= 5; ++k)
    EXPECT_EQ(d.At(x + 0.01 * k).cls, static_cast<int>(TerrainClass::kBush));
  EXPECT_EQ(d.Count("stem_contact"), 1);
  EXPECT_EQ(d.events[0].detail, scenarios::ClassName(TerrainClass::kBush));
}

}  // namespace
}  // namespace lagr::sim
