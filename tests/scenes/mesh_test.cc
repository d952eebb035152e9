// The scene triangulation (scenes/mesh.h): closed outward-facing objects, the documented vertex
// and triangle counts, crop, ground heights, determinism, and the size of the thesis locales.
#include "scenes/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <tuple>

namespace lagr::scenes {
namespace {

using scenarios::TerrainClass;
using F3 = std::array<float, 3>;

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

Vec3 D(const F3& a) { return {a[0], a[1], a[2]}; }
Vec3 Sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 GeometricNormal(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3 a = D(m.vertices[tri[0]]), b = D(m.vertices[tri[1]]), c = D(m.vertices[tri[2]]);
  return Cross(Sub(b, a), Sub(c, a));
}
Vec3 Centroid(const Mesh& m, size_t t) {
  const auto& tri = m.triangles[t];
  Vec3 c{0, 0, 0};
  for (int k = 0; k < 3; ++k)
    for (int d = 0; d < 3; ++d) c[d] += m.vertices[tri[k]][d] / 3.0;
  return c;
}
// A small hand-made world: a 9 x 7 height field, one stem, one bush with two lobes, one tree.
Scene SmallScene() {
  Scene s;
  HeightField& g = s.ground;
  g.x0 = -1.0, g.y0 = -0.5, g.cell = 0.25, g.nx = 9, g.ny = 7;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      g.z.push_back(static_cast<float>(0.05 * std::sin(1.3 * i) + 0.03 * std::cos(0.7 * j)));
      g.ground_class.push_back(
          static_cast<uint8_t>(i < 4 ? TerrainClass::kGrass : TerrainClass::kPavement));
      g.region_class.push_back(HeightField::kNoRegion);
    }
  s.stems.push_back({TerrainClass::kBramble, {0.1, 0.0, -0.02}, {0.3, 0.1, 0.9}, 0.005});
  Bush b;
  b.base = {0.5, 0.3, 0.0};
  b.radius = 0.6, b.height = 1.2, b.core_radius = 0.48;
  b.lobes.push_back({{0.6, 0.35, 0.9}, {0.3, 0.3, 0.3}});
  b.lobes.push_back({{0.5, 0.3, 0.54}, {0.6, 0.6, 0.54}});
  s.bushes.push_back(b);
  Tree t;
  t.base = {0.9, -0.2, -0.05};
  t.trunk_radius = 0.25, t.trunk_height = 3.0;
  t.canopy = {{1.0, -0.1, 4.5}, {2.5, 2.2, 1.5}};
  s.trees.push_back(t);
  return s;
}

// Every directed edge of the closed (non-ground) triangles, with vertices merged by position,
// must appear once and its reverse once.
void ExpectClosed(const Mesh& m) {
  std::map<F3, uint32_t> weld;
  auto id = [&](uint32_t v) {
    return weld.emplace(m.vertices[v], static_cast<uint32_t>(weld.size())).first->second;
  };
  std::map<std::pair<uint32_t, uint32_t>, int> edges;
  size_t closed = 0;
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    if (m.tri_part[t] == Part::kGround) continue;
    ++closed;
    const auto& tri = m.triangles[t];
    for (int k = 0; k < 3; ++k) ++edges[{id(tri[k]), id(tri[(k + 1) % 3])}];
  }
  ASSERT_GT(closed, 0u);
  size_t bad = 0;
  for (const auto& [e, n] : edges) {
    auto rev = edges.find({e.second, e.first});
    if (n != 1 || rev == edges.end() || rev->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0u) << "of " << edges.size() << " directed edges";
}

// Outward: every object part is convex, so each triangle's winding normal and each of its
// vertices' normals must point away from the centre of its connected component (vertices merged
// by position, so a core's caps join its side). The ground must face up.
void ExpectOutward(const Mesh& m) {
  const size_t nv = m.VertexCount();
  std::vector<uint32_t> parent(nv);
  for (uint32_t v = 0; v < nv; ++v) parent[v] = v;
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  auto unite = [&](uint32_t a, uint32_t b) { parent[find(a)] = find(b); };
  std::map<F3, uint32_t> first_at;
  for (uint32_t v = 0; v < nv; ++v) {
    auto [it, fresh] = first_at.emplace(m.vertices[v], v);
    if (!fresh) unite(v, it->second);
  }
  for (size_t t = 0; t < m.TriangleCount(); ++t)
    if (m.tri_part[t] != Part::kGround) {
      unite(m.triangles[t][0], m.triangles[t][1]);
      unite(m.triangles[t][0], m.triangles[t][2]);
    }
  std::map<uint32_t, std::pair<Vec3, size_t>> sum;  // component -> (sum of vertices, count)
  std::vector<char> object_vertex(nv, 0);
  for (size_t t = 0; t < m.TriangleCount(); ++t)
    if (m.tri_part[t] != Part::kGround)
      for (uint32_t v : m.triangles[t]) object_vertex[v] = 1;
  for (uint32_t v = 0; v < nv; ++v) {
    if (!object_vertex[v]) continue;
    auto& [s, n] = sum[find(v)];
    for (int d = 0; d < 3; ++d) s[d] += m.vertices[v][d];
    ++n;
  }
  auto center = [&](uint32_t v) {
    const auto& [s, n] = sum.at(find(v));
    return Vec3{s[0] / n, s[1] / n, s[2] / n};
  };
  size_t checked = 0, bad_winding = 0, bad_vertex_normal = 0;
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    const auto& tri = m.triangles[t];
    ++checked;
    if (m.tri_part[t] == Part::kGround) {
      if (GeometricNormal(m, t)[2] <= 0) ++bad_winding;
      for (uint32_t v : tri) bad_vertex_normal += m.normals[v][2] <= 0;
      continue;
    }
    const Vec3 c = center(tri[0]);
    if (Dot(GeometricNormal(m, t), Sub(Centroid(m, t), c)) <= 0) ++bad_winding;
    for (uint32_t v : tri) {
      const Vec3 n = D(m.normals[v]);
      if (Dot(n, Sub(D(m.vertices[v]), c)) <= 0 || std::abs(Dot(n, n) - 1) > 1e-5)
        ++bad_vertex_normal;
    }
  }
  EXPECT_GT(checked, 0u);
  EXPECT_EQ(bad_winding, 0u);
  EXPECT_EQ(bad_vertex_normal, 0u);
}

TEST(MeshTest, SmallSceneIsClosedAndOutward) {
  const Scene s = SmallScene();
  for (int sides : {3, 4, 8, 13}) {
    SCOPED_TRACE(sides);
    MeshOptions o;
    o.capsule_sides = sides;
    o.ellipsoid_stacks = sides / 2 + 2;
    o.ellipsoid_slices = sides + 1;
    const Mesh m = TriangulateScene(s, o);
    ExpectClosed(m);
    ExpectOutward(m);
  }
}

TEST(MeshTest, ThesisLocaleIsClosedAndOutward) {
  for (const char* id : {"bramble1-1", "bush4-1", "tree2-1"}) {
    SCOPED_TRACE(id);
    const Scene s = BuildScene(Locale(id));
    const Mesh m = TriangulateScene(s);
    ExpectClosed(m);
    ExpectOutward(m);
  }
}

TEST(MeshTest, VertexAndTriangleCountsFollowTheFormulas) {
  Scene base = SmallScene();
  for (int stride : {1, 2, 3, 5, 8, 20}) {
    for (int S : {3, 8, 12}) {
      for (auto [St, Sl] : {std::pair{2, 3}, std::pair{8, 12}, std::pair{5, 7}}) {
        SCOPED_TRACE(testing::Message() << "stride " << stride << " sides " << S << " stacks " << St
                                        << " slices " << Sl);
        MeshOptions o;
        o.ground_stride = stride, o.capsule_sides = S, o.ellipsoid_stacks = St,
        o.ellipsoid_slices = Sl;
        const Mesh m = TriangulateScene(base, o);
        const size_t gx = (base.ground.nx - 1 + stride - 1) / stride + 1;
        const size_t gy = (base.ground.ny - 1 + stride - 1) / stride + 1;
        const size_t H = std::max(1, S / 4);
        const size_t cap_v = 2 * H * S + 2, cap_t = 4 * H * S;
        const size_t ell_v = Sl * (St - 1) + 2, ell_t = 2 * Sl * (St - 1);
        const size_t cyl_v = 4 * S + 2, cyl_t = 4 * S;
        // Ground, 1 stem, bush (2 lobes + core), tree (trunk + canopy).
        EXPECT_EQ(m.VertexCount(), gx * gy + 2 * cap_v + 3 * ell_v + cyl_v);
        EXPECT_EQ(m.TriangleCount(), 2 * (gx - 1) * (gy - 1) + 2 * cap_t + 3 * ell_t + cyl_t);
        EXPECT_EQ(m.normals.size(), m.VertexCount());
        EXPECT_EQ(m.tri_class.size(), m.TriangleCount());
        EXPECT_EQ(m.tri_part.size(), m.TriangleCount());
        EXPECT_EQ(m.tri_object.size(), m.TriangleCount());
        for (const auto& t : m.triangles)
          for (uint32_t v : t) ASSERT_LT(v, m.VertexCount());
      }
    }
  }
}

TEST(MeshTest, GroundHeightsAndClassesMatchTheHeightField) {
  const Scene s = BuildScene(Locale("bramble1-1"));
  const HeightField& g = s.ground;
  for (int stride : {1, 4}) {
    MeshOptions o;
    o.ground_stride = stride;
    const Mesh m = TriangulateScene(s, o);
    size_t ground_vertices = 0, ground_tris = 0;
    for (size_t t = 0; t < m.TriangleCount(); ++t) {
      if (m.tri_part[t] != Part::kGround) continue;
      ++ground_tris;
      // The class of the cell's lower-left grid point; it is vertex 0 of both triangles.
      const uint32_t cell = m.tri_object[t];
      ASSERT_LT(cell, g.ground_class.size());
      EXPECT_EQ(m.tri_class[t], g.ground_class[cell]);
      const auto& v0 = m.vertices[m.triangles[t][0]];
      EXPECT_FLOAT_EQ(v0[0], static_cast<float>(g.x0 + (cell % g.nx) * g.cell));
      EXPECT_FLOAT_EQ(v0[1], static_cast<float>(g.y0 + (cell / g.nx) * g.cell));
      EXPECT_GT(GeometricNormal(m, t)[2], 0);  // counter-clockwise seen from above
    }
    const size_t gx = (g.nx - 1 + stride - 1) / stride + 1,
                 gy = (g.ny - 1 + stride - 1) / stride + 1;
    EXPECT_EQ(ground_tris, 2 * (gx - 1) * (gy - 1));
    // Ground vertices come first, row by row: each at a grid point, at the field's height there.
    for (size_t v = 0; v < gx * gy; ++v) {
      const auto& p = m.vertices[v];
      const double fi = (p[0] - g.x0) / g.cell, fj = (p[1] - g.y0) / g.cell;
      const int i = static_cast<int>(std::lround(fi)), j = static_cast<int>(std::lround(fj));
      ASSERT_NEAR(fi, i, 1e-3);
      ASSERT_NEAR(fj, j, 1e-3);
      EXPECT_EQ(p[2], g.z[static_cast<size_t>(j) * g.nx + i]);
      EXPECT_NEAR(p[2], g.Height(g.x0 + i * g.cell, g.y0 + j * g.cell), 1e-6);
      ++ground_vertices;
    }
    EXPECT_EQ(ground_vertices, gx * gy);
    // The mesh covers the whole field, last row and column included.
    float xmax = -1e9f, ymax = -1e9f;
    for (size_t v = 0; v < gx * gy; ++v)
      xmax = std::max(xmax, m.vertices[v][0]), ymax = std::max(ymax, m.vertices[v][1]);
    EXPECT_FLOAT_EQ(xmax, static_cast<float>(g.x1()));
    EXPECT_FLOAT_EQ(ymax, static_cast<float>(g.y1()));
  }
}

TEST(MeshTest, CropKeepsExactlyWhatMeetsTheBox) {
  const Scene s = BuildScene(Locale("bramble1-1"));
  const std::array<double, 4> box = {s.path.region_front_x - 1.0, s.path.region_front_x + 1.5, -1.2,
                                     0.8};
  MeshOptions o;
  o.crop_xy = box;
  const Mesh m = TriangulateScene(s, o);
  const Mesh full = TriangulateScene(s);
  ASSERT_LT(m.TriangleCount(), full.TriangleCount() / 10);

  // Stems: kept exactly when their bounding box meets the box.
  std::set<uint32_t> kept;
  for (size_t t = 0; t < m.TriangleCount(); ++t)
    if (m.tri_part[t] == Part::kStem) kept.insert(m.tri_object[t]);
  size_t expected = 0;
  for (size_t i = 0; i < s.stems.size(); ++i) {
    const Stem& st = s.stems[i];
    const bool meets = std::max(st.base[0], st.tip[0]) + st.radius >= box[0] &&
                       std::min(st.base[0], st.tip[0]) - st.radius <= box[1] &&
                       std::max(st.base[1], st.tip[1]) + st.radius >= box[2] &&
                       std::min(st.base[1], st.tip[1]) - st.radius <= box[3];
    expected += meets;
    EXPECT_EQ(kept.count(static_cast<uint32_t>(i)), meets ? 1u : 0u) << "stem " << i;
  }
  EXPECT_GT(expected, 10u);

  // Ground: every cell that meets the box, and no cell that does not.
  const HeightField& g = s.ground;
  std::set<uint32_t> cells;
  for (size_t t = 0; t < m.TriangleCount(); ++t)
    if (m.tri_part[t] == Part::kGround) cells.insert(m.tri_object[t]);
  size_t expected_cells = 0;
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i) {
      const double x0 = g.x0 + i * g.cell, y0 = g.y0 + j * g.cell;
      const bool meets =
          x0 + g.cell >= box[0] && x0 <= box[1] && y0 + g.cell >= box[2] && y0 <= box[3];
      expected_cells += meets;
      if (meets) {
        EXPECT_TRUE(cells.count(static_cast<uint32_t>(j * g.nx + i)));
      }
    }
  EXPECT_EQ(cells.size(), expected_cells);
  ExpectClosed(m);

  // Triangles of the crop are the full mesh's triangles (same positions and classes).
  std::set<std::tuple<F3, F3, F3, uint8_t>> all;
  for (size_t t = 0; t < full.TriangleCount(); ++t) {
    const auto& tr = full.triangles[t];
    all.insert(
        {full.vertices[tr[0]], full.vertices[tr[1]], full.vertices[tr[2]], full.tri_class[t]});
  }
  for (size_t t = 0; t < m.TriangleCount(); ++t) {
    const auto& tr = m.triangles[t];
    EXPECT_TRUE(
        all.count({m.vertices[tr[0]], m.vertices[tr[1]], m.vertices[tr[2]], m.tri_class[t]}));
  }

  // A box beside the world keeps nothing.
  o.crop_xy = std::array<double, 4>{1000, 1001, 1000, 1001};
  EXPECT_EQ(TriangulateScene(s, o).TriangleCount(), 0u);
}

TEST(MeshTest, IsDeterministic) {
  const auto sc = Locale("wood1-7");
  const Scene a = BuildScene(sc), b = BuildScene(sc);
  const Mesh ma = TriangulateScene(a), mb = TriangulateScene(b);
  EXPECT_EQ(ma.vertices, mb.vertices);
  EXPECT_EQ(ma.normals, mb.normals);
  EXPECT_EQ(ma.triangles, mb.triangles);
  EXPECT_EQ(ma.tri_class, mb.tri_class);
  EXPECT_EQ(ma.tri_part, mb.tri_part);
  EXPECT_EQ(ma.tri_object, mb.tri_object);
}

TEST(MeshTest, RejectsBadOptions) {
  const Scene s = SmallScene();
  auto bad = [&](auto&& edit) {
    MeshOptions o;
    edit(o);
    EXPECT_THROW(TriangulateScene(s, o), std::invalid_argument);
  };
  bad([](MeshOptions& o) { o.ground_stride = 0; });
  bad([](MeshOptions& o) { o.capsule_sides = 2; });
  bad([](MeshOptions& o) { o.ellipsoid_stacks = 1; });
  bad([](MeshOptions& o) { o.ellipsoid_slices = 2; });
  bad([](MeshOptions& o) { o.crop_xy = std::array<double, 4>{1, 1, 0, 1}; });
  bad([](MeshOptions& o) { o.crop_xy = std::array<double, 4>{0, 1, 2, -1}; });
  bad([](MeshOptions& o) { o.crop_xy = std::array<double, 4>{0, NAN, 0, 1}; });
}

TEST(MeshTest, PartNames) {
  EXPECT_STREQ(PartName(Part::kGround), "ground");
  EXPECT_STREQ(PartName(Part::kStem), "stem");
  EXPECT_STREQ(PartName(Part::kBushFoliage), "bushFoliage");
  EXPECT_STREQ(PartName(Part::kBushCore), "bushCore");
  EXPECT_STREQ(PartName(Part::kTrunk), "trunk");
  EXPECT_STREQ(PartName(Part::kCanopy), "canopy");
}

// The size of every thesis locale at full resolution (printed for the record).
TEST(MeshTest, ThesisLocaleSizes) {
  size_t largest = 0;
  for (const char* id :
       {"sea2-11", "wood1-7", "wood1-8", "bush4-1", "tree2-1", "veg2-1", "bramble1-1"}) {
    const Scene s = BuildScene(Locale(id));
    const Mesh m = TriangulateScene(s);
    size_t ground = 0;
    for (auto p : m.tri_part) ground += p == Part::kGround;
    std::printf("%-11s %8zu triangles (%7zu ground, %7zu objects), %8zu vertices\n", id,
                m.TriangleCount(), ground, m.TriangleCount() - ground, m.VertexCount());
    largest = std::max(largest, m.TriangleCount());
  }
  EXPECT_GE(largest, 1000000u);
}

}  // namespace
}  // namespace lagr::scenes
