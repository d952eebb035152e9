#pragma once
// The one description of a locale's world (DESIGN.md boundary 2): the ground height field with
// its class map, and every above-ground object. MuJoCo collides with it (sim/), Embree raycasts
// and OSMesa renders its triangulation (mesh.h), so a contact, a lidar point and a pixel agree
// about where a bramble stem is. All coordinates in the locale frame W (scenarios/scenario.h).
#include <array>
#include <cstdint>
#include <vector>

#include "scenarios/scenario.h"

namespace lagr::scenes {

using scenarios::TerrainClass;
using Vec3 = std::array<double, 3>;

/// Regular grid of ground heights and classes. Cell (i, j) is the point (x0 + i*cell,
/// y0 + j*cell); storage index j * nx + i.
struct HeightField {
  double x0 = 0, y0 = 0, cell = 0.05;
  int nx = 0, ny = 0;
  std::vector<float> z;               ///< ground height, m
  std::vector<uint8_t> ground_class;  ///< TerrainClass of the ground surface
  std::vector<uint8_t> region_class;  ///< above-ground class over the cell, or kNoRegion
  /// Ground class of the strip the cell lies in, before patches and inclusions: what a person
  /// labelling the site calls the ground there. Empty = ground_class.
  std::vector<uint8_t> strip_class;
  static constexpr uint8_t kNoRegion = 255;

  double x1() const { return x0 + (nx - 1) * cell; }
  double y1() const { return y0 + (ny - 1) * cell; }
  bool Contains(double x, double y) const;
  /// Bilinear height at (x, y), clamped to the grid. m.
  double Height(double x, double y) const;
  /// Unit upward surface normal of the bilinear surface at (x, y).
  Vec3 Normal(double x, double y) const;
  /// Ground class of the nearest cell.
  TerrainClass GroundAt(double x, double y) const;
  /// Strip class of the nearest cell (strip_class, or ground_class when that is empty).
  TerrainClass StripAt(double x, double y) const;
  /// Above-ground class over the nearest cell, if any (returns false when none).
  bool RegionAt(double x, double y, TerrainClass* cls) const;
};

/// A stem of vegSoft or bramble: a straight leaning capsule from base to tip. The stems of the
/// above-ground regions and the short growth on the ground strips (LocaleSpec::brush) alike.
struct Stem {
  TerrainClass cls;
  Vec3 base;
  Vec3 tip;
  double radius;
};

/// An ellipsoid (bush foliage lobe or tree canopy), axis-aligned in W.
struct Ellipsoid {
  Vec3 center;
  Vec3 radii;
};

/// A bush: foliage lobes around a woody core of radius core_radius (a vertical cylinder).
struct Bush {
  Vec3 base;  ///< ground point under the centre
  double radius;
  double height;
  double core_radius;
  std::vector<Ellipsoid> lobes;
};

/// A big tree: a rigid vertical trunk and a canopy.
struct Tree {
  Vec3 base;
  double trunk_radius;
  double trunk_height;
  Ellipsoid canopy;
};

/// The straight trial path of SPEC.md §3 in W.
struct TrialPath {
  double length_m = 0;              ///< start (0, 0) to the final waypoint (length_m, 0)
  std::vector<double> waypoints_x;  ///< in driving order; the last is the final waypoint
  double region_front_x = 0;        ///< front of the above-ground class on the centre line
  /// Strip boundary x positions where they cross the path's centre line, in order.
  std::vector<double> boundaries_x;
};

/// The generated world.
struct Scene {
  std::string locale_id;
  HeightField ground;
  std::vector<Stem> stems;
  /// Stems from this index on are the short growth of LocaleSpec::brush (placed last).
  static constexpr size_t kNoBrush = static_cast<size_t>(-1);
  size_t first_brush_stem = kNoBrush;
  std::vector<Bush> bushes;
  std::vector<Tree> trees;
  TrialPath path;
  TerrainClass above_ground = TerrainClass::kBramble;
};

/// Generates the world of `scenario` from its seed. Throws std::runtime_error when the layout
/// cannot hold the procedure (e.g. a ground strip too short for a whole moving interval).
Scene BuildScene(const scenarios::Scenario& scenario);

/// Display colour of each class (BGR), shared by every figure and the painted label masks: the
/// documented scenarios::ClassColorBgr.
using scenarios::ClassColorBgr;

}  // namespace lagr::scenes
