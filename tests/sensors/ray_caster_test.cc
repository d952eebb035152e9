// The ray casters (sensors/ray_caster.h): Embree against the brute-force caster on the same
// triangles, and against MuJoCo's own mj_ray on the scene's primitives; continuing past a hit;
// thread-count independence; refusal of meshes Embree would mishandle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/rng.h"
#include "scenes/mesh.h"
#include "sensors/brute_caster.h"
#include "sensors/embree_caster.h"
#include "sim/mujoco_env.h"

namespace lagr::sensors {
namespace {

using scenes::Mesh;
using scenes::MeshOptions;
using scenes::Part;
using scenes::Scene;

EmbreeCasterOptions Threads(int threads, const std::string& device_config = "") {
  EmbreeCasterOptions o;
  o.threads = threads;
  o.device_config = device_config;
  return o;
}

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

// A 3 x 3 m piece of a locale: ground, stems, a bush or a tree.
struct Piece {
  Scene scene;
  std::array<double, 4> box;
  Mesh mesh;
};
Piece MakePiece(const std::string& locale, double x_from_front, double y,
                const MeshOptions& base = {}) {
  Piece p{scenes::BuildScene(Locale(locale)), {}, {}};
  const double x = p.scene.path.region_front_x + x_from_front;
  p.box = {x - 1.5, x + 1.5, y - 1.5, y + 1.5};
  MeshOptions o = base;
  o.crop_xy = p.box;
  p.mesh = scenes::TriangulateScene(p.scene, o);
  return p;
}

// Random rays from inside the piece, 0.3-2.5 m above the ground, in directions uniform on the
// sphere, kept only when, going down, they reach the ground inside the piece (so that the
// piece's open ground edge never decides a hit).
std::vector<Ray> RandomRays(const Piece& p, size_t n, uint64_t seed, double margin = 0.3) {
  core::Rng r(seed, "test.rays");
  std::vector<Ray> rays;
  const auto& b = p.box;
  while (rays.size() < n) {
    const double x = r.Uniform(b[0] + margin, b[1] - margin),
                 y = r.Uniform(b[2] + margin, b[3] - margin);
    const double z = p.scene.ground.Height(x, y) + r.Uniform(0.3, 2.5);
    double d[3] = {r.Normal(), r.Normal(), r.Normal()};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (double& c : d) c /= len;
    if (d[2] < 0) {
      const double t = (z + 0.5) / -d[2];  // below the lowest ground of any locale
      const double gx = x + t * d[0], gy = y + t * d[1];
      if (gx < b[0] + margin || gx > b[1] - margin || gy < b[2] + margin || gy > b[3] - margin)
        continue;
    }
    Ray ray;
    ray.org = {float(x), float(y), float(z)};
    ray.dir = {float(d[0]), float(d[1]), float(d[2])};
    ray.tmin = 0;
    ray.tmax = 60;
    rays.push_back(ray);
  }
  return rays;
}

// Distance along `r` to triangle `tri` in double precision (Moller-Trumbore), -1 when missed;
// `slack` widens the barycentric test (to recognise hits on a shared edge).
double TriangleT(const Mesh& m, uint32_t tri, const Ray& r, double slack = 0) {
  const auto& T = m.triangles[tri];
  double A[3], e1[3], e2[3], o[3], d[3];
  for (int k = 0; k < 3; ++k) {
    A[k] = m.vertices[T[0]][k];
    e1[k] = double(m.vertices[T[1]][k]) - A[k];
    e2[k] = double(m.vertices[T[2]][k]) - A[k];
    o[k] = r.org[k], d[k] = r.dir[k];
  }
  auto cross = [](const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1], c[1] = a[2] * b[0] - a[0] * b[2],
    c[2] = a[0] * b[1] - a[1] * b[0];
  };
  auto dot = [](const double* a, const double* b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  double p[3], q[3], s[3] = {o[0] - A[0], o[1] - A[1], o[2] - A[2]};
  cross(d, e2, p);
  const double det = dot(e1, p);
  if (std::abs(det) < 1e-30) return -1;
  const double u = dot(s, p) / det;
  cross(s, e1, q);
  const double v = dot(d, q) / det;
  if (u < -slack || v < -slack || u + v > 1 + slack) return -1;
  return dot(e2, q) / det;
}

struct Agreement {
  size_t rays = 0, hit_miss = 0, same_tri = 0, edge_ties = 0, other = 0;
  double max_dt = 0;
};

Agreement Compare(const Mesh& m, const std::vector<Ray>& rays, const std::vector<Hit>& a,
                  const std::vector<Hit>& b) {
  Agreement g;
  g.rays = rays.size();
  for (size_t i = 0; i < rays.size(); ++i) {
    if (a[i].hit() != b[i].hit()) {
      ++g.hit_miss;
      continue;
    }
    if (!a[i].hit()) continue;
    g.max_dt = std::max(g.max_dt, double(std::abs(a[i].t - b[i].t)));
    if (a[i].tri == b[i].tri) {
      ++g.same_tri;
    } else if (TriangleT(m, a[i].tri, rays[i], 1e-5) >= 0 &&
               TriangleT(m, b[i].tri, rays[i], 1e-5) >= 0 && std::abs(a[i].t - b[i].t) < 1e-4) {
      ++g.edge_ties;  // the ray meets an edge or vertex shared by both triangles
    } else {
      ++g.other;
    }
  }
  return g;
}

TEST(RayCasterTest, EmbreeAgreesWithBruteForceOnRandomRays) {
  for (auto [locale, dx] :
       {std::pair{"wood1-7", 1.0}, std::pair{"bush4-1", 0.6}, std::pair{"tree2-1", 0.3}}) {
    SCOPED_TRACE(locale);
    const Piece p = MakePiece(locale, dx, 0.0);
    const EmbreeCaster embree(p.mesh, Threads(2));
    const BruteCaster brute(p.mesh, 0.2);
    const auto rays = RandomRays(p, 100000, 7);
    std::vector<Hit> he(rays.size()), hb(rays.size());
    embree.Cast(rays, he);
    brute.Cast(rays, hb);
    const Agreement g = Compare(p.mesh, rays, he, hb);
    size_t hits = 0;
    for (const auto& h : hb) hits += h.hit();
    std::printf(
        "%s: %zu triangles, %zu rays, %zu hits; hit/miss differ %zu, same triangle %zu, "
        "edge ties %zu, other %zu, max |dt| %.3g m\n",
        locale, p.mesh.TriangleCount(), g.rays, hits, g.hit_miss, g.same_tri, g.edge_ties, g.other,
        g.max_dt);
    // Enough hits (2000 of 20000) for the agreement and the distances to mean something; the
    // piece of wood1-7 with its seeded clumps and gaps of stems has about 16 %.
    EXPECT_GT(hits, rays.size() / 10);
    EXPECT_EQ(g.hit_miss, 0u);
    EXPECT_EQ(g.other, 0u);
    EXPECT_LE(g.edge_ties, rays.size() / 10000);
    EXPECT_LT(g.max_dt, 2e-5);
    const auto normals = RayCaster::TriangleNormals(p.mesh);
    for (size_t i = 0; i < rays.size(); ++i) {
      if (he[i].hit()) {
        ASSERT_EQ(he[i].ng, normals[he[i].tri]);
      }
      if (hb[i].hit()) {
        ASSERT_EQ(hb[i].ng, normals[hb[i].tri]);
      }
    }
  }
}

TEST(RayCasterTest, HitsLieWithinTheRayInterval) {
  const Piece p = MakePiece("wood1-7", 1.0, 0.0);
  const EmbreeCaster embree(p.mesh, Threads(1));
  const BruteCaster brute(p.mesh);
  auto rays = RandomRays(p, 5000, 11);
  std::vector<Hit> full(rays.size());
  embree.Cast(rays, full);
  // Cut every ray's interval just before and just after its hit.
  std::vector<Ray> before = rays, after = rays;
  for (size_t i = 0; i < rays.size(); ++i)
    if (full[i].hit()) before[i].tmax = full[i].t - 1e-3f, after[i].tmin = full[i].t - 1e-3f;
  for (const RayCaster* c : std::initializer_list<const RayCaster*>{&embree, &brute}) {
    std::vector<Hit> hb(rays.size()), ha(rays.size());
    c->Cast(before, hb);
    c->Cast(after, ha);
    for (size_t i = 0; i < rays.size(); ++i) {
      if (!full[i].hit() || full[i].t < 2e-3f) continue;
      EXPECT_FALSE(hb[i].hit() && hb[i].t < before[i].tmin);
      if (hb[i].hit()) {
        EXPECT_LE(hb[i].t, before[i].tmax);
      }
      ASSERT_TRUE(ha[i].hit());
      EXPECT_NEAR(ha[i].t, full[i].t, 2e-5);
    }
  }
}

TEST(RayCasterTest, CastPastGoesThroughAStemToTheGround) {
  Piece p = MakePiece("wood1-7", 1.0, 0.0);
  // A ray through a stem at 20 cm above its base, a stem that stands inside the piece and is
  // taller than the ray's path over it (not a short brush stem).
  const scenes::Stem* stem = nullptr;
  for (const auto& s : p.scene.stems)
    if (s.base[0] > p.box[0] + 1 && s.base[0] < p.box[1] - 1 && s.base[1] > p.box[2] + 1 &&
        s.base[1] < p.box[3] - 1 && s.radius > 0.004 && s.tip[2] - s.base[2] > 0.4)
      stem = &s;
  ASSERT_NE(stem, nullptr);
  const double h = 0.2 / (stem->tip[2] - stem->base[2]);
  const double cx = stem->base[0] + h * (stem->tip[0] - stem->base[0]);
  const double cy = stem->base[1] + h * (stem->tip[1] - stem->base[1]);
  Ray r;
  // From 0.5 m before the stem, descending 0.2 m per 0.5 m: through the stem at 20 cm, then the
  // ground about 0.5 m behind it.
  r.org = {float(cx - 0.5), float(cy + 0.0004), float(stem->base[2] + 0.2 + 0.2)};
  const double d[3] = {0.5, -0.0004, -0.2};
  const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  r.dir = {float(d[0] / len), float(d[1] / len), float(d[2] / len)};
  r.tmax = 10;
  const EmbreeCaster embree(p.mesh, Threads(1));
  const BruteCaster brute(p.mesh);
  for (const RayCaster* c : std::initializer_list<const RayCaster*>{&embree, &brute}) {
    std::vector<Ray> rays{r};
    std::vector<Hit> h0(1), h1(1), h2(1);
    c->Cast(rays, h0);
    ASSERT_TRUE(h0[0].hit());
    const auto& m = c->mesh();
    // Possibly another stem first; follow the ray until it has passed through some stem.
    std::vector<Hit> cur = h0;
    int guard = 0;
    while (m.tri_part[cur[0].tri] == Part::kStem && ++guard < 20) {
      // Entering: the ray runs against the outward normal; leaving: along it.
      const auto& n = cur[0].ng;
      const float along = n[0] * r.dir[0] + n[1] * r.dir[1] + n[2] * r.dir[2];
      c->CastPast(rays, cur, h1);
      ASSERT_TRUE(h1[0].hit());
      EXPECT_GT(h1[0].t, cur[0].t);
      if (along < 0) {
        // The exit of the same stem comes next.
        EXPECT_EQ(m.tri_part[h1[0].tri], Part::kStem);
        EXPECT_EQ(m.tri_object[h1[0].tri], m.tri_object[cur[0].tri]);
        const auto& n1 = h1[0].ng;
        EXPECT_GT(n1[0] * r.dir[0] + n1[1] * r.dir[1] + n1[2] * r.dir[2], 0);
      }
      cur = h1;
    }
    EXPECT_EQ(m.tri_part[cur[0].tri], Part::kGround);
    EXPECT_GE(guard, 2);  // at least the stem's entry and exit
    // A miss stays a miss.
    std::vector<Hit> miss(1);
    c->CastPast(rays, miss, h2);
    EXPECT_FALSE(h2[0].hit());
  }
}

TEST(RayCasterTest, ResultsDoNotDependOnThreadsOrBatching) {
  const Scene s = scenes::BuildScene(Locale("bramble1-1"));
  const Mesh m = scenes::TriangulateScene(s);
  const EmbreeCaster one(m, Threads(1, "threads=1"));
  const EmbreeCaster two(m, Threads(2, "threads=2"));
  core::Rng r(3, "test.rays");
  std::vector<Ray> rays(200000);
  for (auto& ray : rays) {
    ray.org = {float(r.Uniform(0, 18)), float(r.Uniform(-3, 3)), float(r.Uniform(0.5, 2))};
    const double th = r.Uniform(0, 6.283), el = r.Uniform(-1.2, 0.3);
    ray.dir = {float(std::cos(el) * std::cos(th)), float(std::cos(el) * std::sin(th)),
               float(std::sin(el))};
    ray.tmax = 50;
  }
  std::vector<Hit> a(rays.size()), b(rays.size()), c(rays.size());
  one.Cast(rays, a);
  two.Cast(rays, b);
  // In pieces of odd sizes, so packets and blocks split differently.
  for (size_t i0 = 0; i0 < rays.size();) {
    const size_t n = std::min<size_t>(rays.size() - i0, 1 + (i0 * 7919) % 3001);
    two.Cast(std::span<const Ray>(rays).subspan(i0, n), std::span<Hit>(c).subspan(i0, n));
    i0 += n;
  }
  size_t diff_ab = 0, diff_ac = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    diff_ab += a[i].tri != b[i].tri || a[i].t != b[i].t;
    diff_ac += a[i].tri != c[i].tri || a[i].t != c[i].t;
  }
  EXPECT_EQ(diff_ab, 0u);
  EXPECT_EQ(diff_ac, 0u);
}

TEST(RayCasterTest, RefusesMeshesEmbreeWouldMishandle) {
  Mesh m;
  EXPECT_THROW(EmbreeCaster{m}, EmbreeError);
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.triangles = {{0, 1, 3}};
  m.tri_class = {0};
  m.tri_part = {Part::kGround};
  m.tri_object = {0};
  try {
    EmbreeCaster c(m);
    FAIL() << "an index out of range was accepted";
  } catch (const EmbreeError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 3 of 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BruteCaster{m}, std::invalid_argument);
  m.triangles = {{0, 1, 2}};
  m.vertices[1][0] = NAN;
  EXPECT_THROW(EmbreeCaster{m}, EmbreeError);
  EXPECT_THROW(BruteCaster{m}, std::invalid_argument);
  m.vertices[1][0] = 1;
  // Embree's own errors come out as EmbreeError with its message.
  try {
    EmbreeCaster c(m, Threads(0, "threads=x"));
    FAIL() << "a bad device configuration was accepted";
  } catch (const EmbreeError& e) {
    EXPECT_NE(std::string(e.what()).find("rtcNewDevice"), std::string::npos) << e.what();
  }
  const EmbreeCaster ok(m);
  std::vector<Ray> rays(2);
  std::vector<Hit> hits(1);
  EXPECT_THROW(ok.Cast(rays, hits), std::invalid_argument);
  // The one triangle is hit from above and below.
  rays[0].org = {0.2f, 0.2f, 1}, rays[0].dir = {0, 0, -1};
  rays[1].org = {0.2f, 0.2f, -1}, rays[1].dir = {0, 0, 1};
  hits.resize(2);
  ok.Cast(rays, hits);
  EXPECT_TRUE(hits[0].hit());
  EXPECT_TRUE(hits[1].hit());
  EXPECT_FLOAT_EQ(hits[0].t, 1);
  EXPECT_EQ(hits[0].ng, (std::array<float, 3>{0, 0, 1}));
}

// MuJoCo's mj_ray on the scene's primitives (height field, capsules, ellipsoids, cylinders) and
// Embree on their triangulation agree: the same hit or miss for at least 99.9 % of the rays and
// a median distance difference of at most 1 mm. The mesh is fine here (the default 8-sided stems
// differ from a true circle by up to 8 % of their radius).
TEST(RayCasterTest, EmbreeAgreesWithMuJoCoRayOnTheSceneItself) {
  MeshOptions fine;
  fine.capsule_sides = 48;
  fine.ellipsoid_stacks = 48;
  fine.ellipsoid_slices = 96;
  for (auto [locale, dx] :
       {std::pair{"wood1-7", 1.0}, std::pair{"bush4-1", 0.6}, std::pair{"tree2-1", 0.3}}) {
    SCOPED_TRACE(locale);
    const Piece p = MakePiece(locale, dx, 0.0, fine);
    const EmbreeCaster embree(p.mesh, Threads(2));
    const MjcfModel model = SceneMjcf(p.scene, p.box);
    auto env = sim::MujocoEnv::FromXml(model.xml, model.assets);
    env->Forward();
    const auto rays = RandomRays(p, 20000, 5);
    std::vector<Hit> he(rays.size());
    embree.Cast(rays, he);
    std::vector<double> pnt(3 * rays.size()), vec(3 * rays.size()), dist(rays.size());
    std::vector<int> geom(rays.size());
    for (size_t i = 0; i < rays.size(); ++i)
      for (int k = 0; k < 3; ++k) pnt[3 * i + k] = rays[i].org[k], vec[3 * i + k] = rays[i].dir[k];
    env->RayCastMuJoCo(pnt.data(), vec.data(), rays.size(), dist.data(), geom.data());
    size_t agree = 0, hits = 0;
    std::vector<double> dd;
    for (size_t i = 0; i < rays.size(); ++i) {
      const bool mj_hit = dist[i] >= 0 && dist[i] <= rays[i].tmax;
      agree += mj_hit == he[i].hit();
      if (mj_hit && he[i].hit()) dd.push_back(std::abs(dist[i] - he[i].t));
      hits += mj_hit;
    }
    std::sort(dd.begin(), dd.end());
    const double median = dd.empty() ? 1e9 : dd[dd.size() / 2];
    std::printf(
        "%s: %zu rays, %zu MuJoCo hits, hit/miss agree %.4f %%, median |dd| %.3g mm, "
        "95th percentile %.3g mm\n",
        locale, rays.size(), hits, 100.0 * agree / rays.size(), median * 1e3,
        dd.empty() ? 0 : dd[dd.size() * 95 / 100] * 1e3);
    // Enough hits (2000 of 20000) for the agreement and the distances to mean something; the
    // piece of wood1-7 with its seeded clumps and gaps of stems has about 16 %.
    EXPECT_GT(hits, rays.size() / 10);
    EXPECT_GE(agree, rays.size() * 999 / 1000);
    EXPECT_LE(median, 1e-3);
  }
}

// mj_ray on the very triangles Embree casts (MuJoCo mesh geoms): the same hits to float
// precision (MuJoCo moves each mesh into its inertial frame, so vertices shift by ~1e-7 m).
TEST(RayCasterTest, EmbreeAgreesWithMuJoCoRayOnTheSameTriangles) {
  for (auto [locale, dx] : {std::pair{"wood1-7", 1.0}, std::pair{"bush4-1", 0.6}}) {
    SCOPED_TRACE(locale);
    const Piece p = MakePiece(locale, dx, 0.0);
    const EmbreeCaster embree(p.mesh, Threads(2));
    const MjcfModel model = MeshMjcf(p.mesh);
    auto env = sim::MujocoEnv::FromXml(model.xml, model.assets);
    env->Forward();
    const auto rays = RandomRays(p, 4000, 9);
    std::vector<Hit> he(rays.size());
    embree.Cast(rays, he);
    std::vector<double> pnt(3 * rays.size()), vec(3 * rays.size()), dist(rays.size());
    std::vector<int> geom(rays.size());
    for (size_t i = 0; i < rays.size(); ++i)
      for (int k = 0; k < 3; ++k) pnt[3 * i + k] = rays[i].org[k], vec[3 * i + k] = rays[i].dir[k];
    env->RayCastMuJoCo(pnt.data(), vec.data(), rays.size(), dist.data(), geom.data());
    size_t agree = 0, hits = 0, same_part = 0;
    double worst = 0;
    const int ground_geom = env->Id(mjOBJ_GEOM, "ground");
    for (size_t i = 0; i < rays.size(); ++i) {
      const bool mj_hit = dist[i] >= 0 && dist[i] <= rays[i].tmax;
      agree += mj_hit == he[i].hit();
      hits += mj_hit;
      if (mj_hit && he[i].hit()) {
        worst = std::max(worst, std::abs(dist[i] - he[i].t));
        same_part += (geom[i] == ground_geom) == (p.mesh.tri_part[he[i].tri] == Part::kGround);
      }
    }
    std::printf("%s: %zu rays, %zu hits, hit/miss agree %zu, same part %zu, max |dd| %.3g mm\n",
                locale, rays.size(), hits, agree, same_part, worst * 1e3);
    // Enough hits (2000 of 20000) for the agreement and the distances to mean something; the
    // piece of wood1-7 with its seeded clumps and gaps of stems has about 16 %.
    EXPECT_GT(hits, rays.size() / 10);
    EXPECT_GE(agree, rays.size() - 2);
    EXPECT_GE(same_part, hits - 2);
    EXPECT_LT(worst, 1e-4);
  }
}

}  // namespace
}  // namespace lagr::sensors
