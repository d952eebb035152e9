#pragma once
// Per-class geometry and mechanics of the scenario language (scenario.h's `classes:`): ground,
// stem vegetation, bushes and trees. Defaults are documented per class in
// docs/scenario_reference.md.
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "scenarios/config_io.h"
#include "scenarios/terrain_class.h"

namespace lagr::scenarios {

/// Geometry and mechanics of a ground class.
struct GroundClassParams {
  double roughness_gd_n0_cm3 = 256.0;
  double roughness_w = 2.0;
  double friction = 0.8;
  double rolling_resistance = 0.05;
  template <class V>
  void Visit(V& v) {
    v.Field("rolling_resistance", rolling_resistance,
            {"rolling-resistance coefficient: resisting wheel torque = coefficient x normal load x "
             "wheel radius (pneumatic tyres: asphalt ~0.015, grass 0.05-0.15; Wong, Theory of "
             "Ground Vehicles)",
             "", Between(0, 0.5)});
    v.Field("roughness_gd_n0_cm3", roughness_gd_n0_cm3,
            {"ISO 8608 displacement PSD level Gd(n0) at n0 = 0.1 cycles/m (1 cm^3 = 1e-6 m^3; "
             "class A 16, B 64, C 256, D 1024)",
             "cm^3", Between(0.1, 100000)});
    v.Field("roughness_w", roughness_w, {"ISO 8608 PSD exponent w", "", Between(0.5, 4)});
    v.Field("friction", friction,
            {"tyre-ground Coulomb friction coefficient", "", Between(0.05, 2)});
  }
};

/// Stem vegetation (vegSoft, bramble): geometry and compliance.
struct StemClassParams {
  double density_per_m2 = 40.0;
  double density_gain_per_m2_per_m = 0.0;
  Vec2 height_m = {0.5, 1.0};
  Vec2 radius_m = {0.003, 0.006};
  double lean_deg = 20.0;
  double stiffness_n_per_m = 20.0;
  double override_deflection_m = 0.15;
  double scrape_drag_ratio = 0.3;
  double entangle_probability = 0.0;
  double entangle_stiffness_n_per_m = 0.0;
  double entangle_break_n = 0.0;
  template <class V>
  void Visit(V& v) {
    v.Field("density_per_m2", density_per_m2,
            {"stem density at the region's front", "1/m^2", Between(0, 2000)});
    v.Field(
        "density_gain_per_m2_per_m", density_gain_per_m2_per_m,
        {"increase of stem density per metre of depth into the region", "1/m^3", Between(0, 2000)});
    v.Field("height_m", height_m, {"[min, max] stem height", "m", Positive()});
    v.Field("radius_m", radius_m, {"[min, max] stem radius", "m", Positive()});
    v.Field("lean_deg", lean_deg, {"maximum lean of a stem from vertical", "deg", Between(0, 80)});
    v.Field("stiffness_n_per_m", stiffness_n_per_m,
            {"mean bending stiffness of the class's stems against the bumper (vertical, pushed at "
             "the bumper's mid height); each stem's scales as a cantilever's r^4 / L^3 (L: base to "
             "contact) about the radius with r^4 = E[r^4]",
             "N/m", NonNegative()});
    v.Field("override_deflection_m", override_deflection_m,
            {"deflection at which a stem slips under the vehicle", "m", Positive()});
    v.Field("scrape_drag_ratio", scrape_drag_ratio,
            {"drag of an overridden stem scraping the underside, as a fraction of its peak force",
             "", Between(0, 1)});
    v.Field("entangle_probability", entangle_probability,
            {"probability that an overridden stem hooks onto the vehicle", "", Between(0, 1)});
    v.Field("entangle_stiffness_n_per_m", entangle_stiffness_n_per_m,
            {"stiffness of a hooked stem's pull-back", "N/m", NonNegative()});
    v.Field("entangle_break_n", entangle_break_n,
            {"pull at which a hooked stem snaps (0 = only when taut: drawn out by its own length)",
             "N", NonNegative()});
    v.Require(height_m[0] <= height_m[1], "height_m", "min must be <= max");
    v.Require(radius_m[0] <= radius_m[1], "radius_m", "min must be <= max");
  }
};

/// Bushes: compact foliage around a stiff woody core.
struct BushParams {
  Vec2 radius_m = {0.55, 0.9};
  Vec2 height_m = {0.9, 1.5};
  double foliage_depth_m = 0.12;
  double foliage_stiffness_n_per_m = 400.0;
  double core_stiffness_n_per_m = 30000.0;
  double damping_ns_per_m = 1500.0;
  int lobes = 5;
  template <class V>
  void Visit(V& v) {
    v.Field("radius_m", radius_m, {"[min, max] horizontal radius", "m", Positive()});
    v.Field("height_m", height_m, {"[min, max] height", "m", Positive()});
    v.Field("foliage_depth_m", foliage_depth_m,
            {"depth of the soft leafy shell before the woody core", "m", Between(0, 1)});
    v.Field("foliage_stiffness_n_per_m", foliage_stiffness_n_per_m,
            {"stiffness of the leafy shell", "N/m", NonNegative()});
    v.Field("core_stiffness_n_per_m", core_stiffness_n_per_m,
            {"stiffness of the woody core", "N/m", Positive()});
    v.Field("damping_ns_per_m", damping_ns_per_m, {"compression damping", "N s/m", NonNegative()});
    v.Field("lobes", lobes, {"foliage ellipsoids per bush", "", Between(1, 20)});
    v.Require(radius_m[0] <= radius_m[1], "radius_m", "min must be <= max");
    v.Require(height_m[0] <= height_m[1], "height_m", "min must be <= max");
  }
};

/// Big trees: a rigid trunk with a canopy.
struct TreeParams {
  Vec2 trunk_radius_m = {0.18, 0.35};
  Vec2 trunk_height_m = {2.5, 4.0};
  Vec2 canopy_radius_m = {1.8, 3.2};
  Vec2 canopy_height_m = {2.0, 3.5};
  double spacing_m = 4.0;
  template <class V>
  void Visit(V& v) {
    v.Field("trunk_radius_m", trunk_radius_m, {"[min, max] trunk radius", "m", Positive()});
    v.Field("trunk_height_m", trunk_height_m,
            {"[min, max] height of the canopy base", "m", Positive()});
    v.Field("canopy_radius_m", canopy_radius_m, {"[min, max] canopy radius", "m", Positive()});
    v.Field("canopy_height_m", canopy_height_m,
            {"[min, max] canopy vertical extent", "m", Positive()});
    v.Field("spacing_m", spacing_m,
            {"mean spacing of trees across a tree-line region", "m", Between(1, 50)});
    v.Require(trunk_radius_m[0] <= trunk_radius_m[1], "trunk_radius_m", "min must be <= max");
    v.Require(trunk_height_m[0] <= trunk_height_m[1], "trunk_height_m", "min must be <= max");
    v.Require(canopy_radius_m[0] <= canopy_radius_m[1], "canopy_radius_m", "min must be <= max");
    v.Require(canopy_height_m[0] <= canopy_height_m[1], "canopy_height_m", "min must be <= max");
  }
};

/// Per-class geometry and mechanics. Defaults documented per class in docs/scenario_reference.md.
struct ClassParams {
  GroundClassParams grass{400.0, 2.0, 0.75, 0.08};
  GroundClassParams grass_leaves{450.0, 2.0, 0.65, 0.10};
  GroundClassParams pavement{32.0, 2.0, 0.9, 0.015};
  StemClassParams veg_soft{60.0, 0.0, {0.5, 1.1}, {0.002, 0.004}, 25.0, 6.0, 0.12, 0.25,
                           0.0,  0.0, 0.0};
  StemClassParams bramble{12.0, 8.0, {0.6, 1.4}, {0.003, 0.007}, 35.0, 60.0,
                          0.22, 0.5, 0.25,       30.0,           90.0};
  BushParams bush;
  TreeParams tree_big;
  template <class V>
  void Visit(V& v) {
    v.Field("grass", grass, {"grass"});
    v.Field("grass-leaves", grass_leaves, {"dead leaves on grass"});
    v.Field("pavement", pavement, {"asphalt or concrete"});
    v.Field("vegSoft", veg_soft, {"soft vegetation the robot drives through"});
    v.Field("bramble", bramble, {"bramble: thorny stems, denser with depth"});
    v.Field("bush", bush, {"bushes"});
    v.Field("treeBig", tree_big, {"big trees"});
  }
  const GroundClassParams& Ground(TerrainClass c) const;
  const StemClassParams& Stems(TerrainClass c) const;
};

}  // namespace lagr::scenarios
