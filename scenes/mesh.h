#pragma once
// The triangulation of a Scene (scene.h): the one triangle description of the world that the
// lidar's ray caster (Embree) and the cameras (OSMesa) both use, built from the same Scene that
// MuJoCo collides with (DESIGN.md boundary 2). Coordinates in the locale frame W, metres.
//
// Ground: the height field's grid points are the vertices (every `ground_stride`-th one), each
// grid cell two triangles. Above-ground objects: stems and trunks as capped cylinders
// (capsules), bush lobes and tree canopies as ellipsoids, bush cores as capped cylinders.
// Triangles wind counter-clockwise seen from outside (above, for the ground).
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "scenes/scene.h"

namespace lagr::scenes {

/// What a triangle belongs to.
enum class Part : uint8_t {
  kGround,       ///< height-field surface; tri_object = storage index of its grid cell (j*nx+i)
  kStem,         ///< a Stem; tri_object = index in Scene::stems
  kBushFoliage,  ///< a bush lobe; tri_object = index in Scene::bushes
  kBushCore,     ///< a bush's woody core; tri_object = index in Scene::bushes
  kTrunk,        ///< a tree trunk; tri_object = index in Scene::trees
  kCanopy,       ///< a tree canopy; tri_object = index in Scene::trees
};
const char* PartName(Part p);

struct MeshOptions {
  int ground_stride = 1;      ///< use every n-th grid point of the height field (1 = all)
  int capsule_sides = 8;      ///< sides of the cylinder of a stem, trunk or bush core
  int ellipsoid_stacks = 8;   ///< latitude bands of a lobe or canopy
  int ellipsoid_slices = 12;  ///< longitude segments of a lobe or canopy
  /// Keep only geometry whose bounding box meets [x0, x1] x [y0, y1] (W); none: everything.
  std::optional<std::array<double, 4>> crop_xy;
};

struct Mesh {
  std::vector<std::array<float, 3>> vertices;      ///< positions in W, m
  std::vector<std::array<float, 3>> normals;       ///< unit per-vertex normals, outward/upward
  std::vector<std::array<uint32_t, 3>> triangles;  ///< vertex indices, CCW from outside
  std::vector<uint8_t> tri_class;                  ///< TerrainClass of each triangle
  std::vector<Part> tri_part;                      ///< what each triangle belongs to
  std::vector<uint32_t> tri_object;                ///< see Part

  size_t TriangleCount() const { return triangles.size(); }
  size_t VertexCount() const { return vertices.size(); }
};

/// Triangulates `scene`. Ground triangle classes: the ground class of the cell's lower-left grid
/// point. Deterministic: the same scene and options give the same mesh. Throws
/// std::invalid_argument for bad options (stride < 1, sides < 3, stacks < 2, slices < 3, an
/// empty crop box).
Mesh TriangulateScene(const Scene& scene, const MeshOptions& opt = {});

/// Bottom and top (z in W, m) of the vertical cylinder that stands for a bush's woody core
/// (radius Bush::core_radius), as triangulated; the Scene itself gives no core height.
std::array<double, 2> BushCoreZ(const Bush& bush);

}  // namespace lagr::scenes
