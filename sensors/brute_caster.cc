#include "sensors/brute_caster.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

#include "core/parallel.h"

namespace lagr::sensors {

BruteCaster::BruteCaster(const scenes::Mesh& mesh, double cell_m) : mesh_(mesh) {
  if (!(cell_m > 0)) throw std::invalid_argument("BruteCaster: cell_m must be > 0");
  if (mesh.TriangleCount() == 0)
    throw std::invalid_argument("BruteCaster: the mesh has no triangles");
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (const auto& v : mesh.vertices) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      throw std::invalid_argument("BruteCaster: the mesh has a vertex that is not finite");
    for (int k = 0; k < 2; ++k)
      lo[k] = std::min(lo[k], double(v[k])), hi[k] = std::max(hi[k], double(v[k]));
  }
  for (const auto& t : mesh.triangles)
    for (uint32_t v : t)
      if (v >= mesh.VertexCount())
        throw std::invalid_argument("BruteCaster: triangle index " + std::to_string(v) +
                                    " out of range (" + std::to_string(mesh.VertexCount()) +
                                    " vertices)");
  normals_ = TriangleNormals(mesh);
  cell_ = cell_m;
  x0_ = lo[0] - 1e-3, y0_ = lo[1] - 1e-3;
  nx_ = std::clamp(static_cast<int>(std::ceil((hi[0] + 1e-3 - x0_) / cell_)), 1, 8192);
  ny_ = std::clamp(static_cast<int>(std::ceil((hi[1] + 1e-3 - y0_) / cell_)), 1, 8192);
  cell_ = std::max((hi[0] + 1e-3 - x0_) / nx_, (hi[1] + 1e-3 - y0_) / ny_);
  // Two passes: count per cell, then fill (compressed rows).
  auto cells_of = [&](size_t t, int& i0, int& i1, int& j0, int& j1) {
    double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
    for (uint32_t v : mesh.triangles[t]) {
      bx0 = std::min(bx0, double(mesh.vertices[v][0])),
      bx1 = std::max(bx1, double(mesh.vertices[v][0]));
      by0 = std::min(by0, double(mesh.vertices[v][1])),
      by1 = std::max(by1, double(mesh.vertices[v][1]));
    }
    i0 = std::clamp(static_cast<int>(std::floor((bx0 - x0_) / cell_)), 0, nx_ - 1);
    i1 = std::clamp(static_cast<int>(std::floor((bx1 - x0_) / cell_)), 0, nx_ - 1);
    j0 = std::clamp(static_cast<int>(std::floor((by0 - y0_) / cell_)), 0, ny_ - 1);
    j1 = std::clamp(static_cast<int>(std::floor((by1 - y0_) / cell_)), 0, ny_ - 1);
  };
  std::vector<uint32_t> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    int i0, i1, j0, j1;
    cells_of(t, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++count[static_cast<size_t>(j) * nx_ + i + 1];
  }
  for (size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  tris_.resize(count.back());
  for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
    int i0, i1, j0, j1;
    cells_of(t, i0, i1, j0, j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        tris_[count[static_cast<size_t>(j) * nx_ + i]++] = static_cast<uint32_t>(t);
  }
}

Hit BruteCaster::CastOne(const Ray& r, std::vector<uint32_t>& stamp, uint32_t ray_id) const {
  const double o[3] = {r.org[0], r.org[1], r.org[2]}, d[3] = {r.dir[0], r.dir[1], r.dir[2]};
  const double tmin = std::max(0.0f, r.tmin);
  double t0 = tmin, t1 = r.tmax;
  if (!(t0 <= t1)) return Hit{};
  // Clip to the grid's columns.
  const double lo[2] = {x0_, y0_}, hi[2] = {x0_ + nx_ * cell_, y0_ + ny_ * cell_};
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-300) {
      if (o[k] < lo[k] || o[k] > hi[k]) return Hit{};
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a), t1 = std::min(t1, b);
  }
  if (!(t0 <= t1)) return Hit{};
  Hit best;
  double best_t = std::numeric_limits<double>::infinity();
  auto test = [&](uint32_t tri) {
    const auto& T = mesh_.triangles[tri];
    const auto& A = mesh_.vertices[T[0]];
    const auto& B = mesh_.vertices[T[1]];
    const auto& C = mesh_.vertices[T[2]];
    const double e1[3] = {double(B[0]) - A[0], double(B[1]) - A[1], double(B[2]) - A[2]};
    const double e2[3] = {double(C[0]) - A[0], double(C[1]) - A[1], double(C[2]) - A[2]};
    const double p[3] = {d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2],
                         d[0] * e2[1] - d[1] * e2[0]};
    const double det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (std::abs(det) < 1e-30) return;
    const double inv = 1.0 / det;
    const double s[3] = {o[0] - A[0], o[1] - A[1], o[2] - A[2]};
    const double u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;
    if (u < 0 || u > 1) return;
    const double q[3] = {s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2],
                         s[0] * e1[1] - s[1] * e1[0]};
    const double v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) * inv;
    if (v < 0 || u + v > 1) return;
    const double t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv;
    if (t < tmin || t > r.tmax) return;
    if (t < best_t || (t == best_t && tri < best.tri)) {
      best_t = t;
      best.t = static_cast<float>(t);
      best.tri = tri;
      best.ng = normals_[tri];
    }
  };
  // 2-D DDA over the columns from t0 to t1.
  const double px = o[0] + t0 * d[0], py = o[1] + t0 * d[1];
  int i = std::clamp(static_cast<int>(std::floor((px - x0_) / cell_)), 0, nx_ - 1);
  int j = std::clamp(static_cast<int>(std::floor((py - y0_) / cell_)), 0, ny_ - 1);
  const int si = d[0] > 0 ? 1 : -1, sj = d[1] > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dtx = std::abs(d[0]) > 1e-300 ? cell_ / std::abs(d[0]) : inf;
  const double dty = std::abs(d[1]) > 1e-300 ? cell_ / std::abs(d[1]) : inf;
  double tx = std::abs(d[0]) > 1e-300 ? (x0_ + (i + (si > 0 ? 1 : 0)) * cell_ - o[0]) / d[0] : inf;
  double ty = std::abs(d[1]) > 1e-300 ? (y0_ + (j + (sj > 0 ? 1 : 0)) * cell_ - o[1]) / d[1] : inf;
  while (true) {
    const size_t c = static_cast<size_t>(j) * nx_ + i;
    for (uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const uint32_t tri = tris_[k];
      if (stamp[tri] == ray_id) continue;
      stamp[tri] = ray_id;
      test(tri);
    }
    const double t_exit = std::min(tx, ty);
    if (best_t <= t_exit || t_exit > t1) break;
    if (tx < ty) {
      i += si, tx += dtx;
      if (i < 0 || i >= nx_) break;
    } else {
      j += sj, ty += dty;
      if (j < 0 || j >= ny_) break;
    }
  }
  return best;
}

void BruteCaster::Cast(std::span<const Ray> rays, std::span<Hit> hits) const {
  if (rays.size() != hits.size())
    throw std::invalid_argument("BruteCaster::Cast: rays and hits differ in size");
  const size_t n = rays.size();
  const size_t workers =
      std::max<size_t>(1, std::min<size_t>(std::thread::hardware_concurrency(), n / 4096));
  auto run = [&](size_t w) {
    std::vector<uint32_t> stamp(mesh_.TriangleCount(), 0);
    uint32_t id = 0;
    for (size_t i = w; i < n; i += workers) hits[i] = CastOne(rays[i], stamp, ++id);
  };
  // One task per stride of rays, each with its own triangle stamps.
  core::ParallelFor(static_cast<int64_t>(workers), static_cast<int>(workers),
                    [&](int64_t w, int) { run(static_cast<size_t>(w)); });
}

}  // namespace lagr::sensors

namespace lagr::sensors {

MjcfModel SceneMjcf(const scenes::Scene& scene, const std::optional<std::array<double, 4>>& crop) {
  const scenes::HeightField& g = scene.ground;
  auto keep = [&](double x0, double x1, double y0, double y1) {
    if (!crop) return true;
    const auto& c = *crop;
    return x1 >= c[0] && x0 <= c[1] && y1 >= c[2] && y0 <= c[3];
  };
  // Grid points of the kept cells (the mesh's rule at stride 1).
  int i0 = 0, i1 = g.nx - 1, j0 = 0, j1 = g.ny - 1;
  if (crop) {
    const auto& c = *crop;
    i0 = g.nx, i1 = -1, j0 = g.ny, j1 = -1;
    for (int i = 0; i + 1 < g.nx; ++i) {
      const double e0 = g.x0 + i * g.cell, e1 = g.x0 + (i + 1) * g.cell;
      if (e1 >= c[0] && e0 <= c[1]) i0 = std::min(i0, i), i1 = std::max(i1, i + 1);
    }
    for (int j = 0; j + 1 < g.ny; ++j) {
      const double e0 = g.y0 + j * g.cell, e1 = g.y0 + (j + 1) * g.cell;
      if (e1 >= c[2] && e0 <= c[3]) j0 = std::min(j0, j), j1 = std::max(j1, j + 1);
    }
  }
  if (i1 - i0 < 1 || j1 - j0 < 1)
    throw std::invalid_argument("SceneMjcf: the crop leaves no ground cell");
  const int ncol = i1 - i0 + 1, nrow = j1 - j0 + 1;
  float zmin = 1e30f, zmax = -1e30f;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) {
      const float z = g.z[static_cast<size_t>(j) * g.nx + i];
      zmin = std::min(zmin, z), zmax = std::max(zmax, z);
    }
  const double range = std::max(1e-6, double(zmax) - zmin);
  char buf[512];
  MjcfModel model;
  std::string& o = model.xml;
  o.reserve((scene.stems.size() + 64) * 200);
  o += "<mujoco model=\"lidar_reference\">\n  <compiler angle=\"radian\"/>\n  <asset>\n";
  // MuJoCo normalises height-field data to [0, 1] and scales it by size[2]: give z - zmin and
  // put the field at zmin. Rows are y (row 0 lowest), columns x.
  std::snprintf(buf, sizeof buf,
                "    <hfield name=\"ground\" file=\"ground.hfield\" size=\"%.9g %.9g %.9g 0.1\"",
                0.5 * (ncol - 1) * g.cell, 0.5 * (nrow - 1) * g.cell, range);
  o += buf;
  std::string bin(8 + 4 * static_cast<size_t>(nrow) * ncol, '\0');
  std::memcpy(bin.data(), &nrow, 4);
  std::memcpy(bin.data() + 4, &ncol, 4);
  size_t at = 8;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i, at += 4) {
      const float v = static_cast<float>(double(g.z[static_cast<size_t>(j) * g.nx + i]) - zmin);
      std::memcpy(bin.data() + at, &v, 4);
    }
  model.assets.emplace_back("ground.hfield", std::move(bin));
  o += "/>\n  </asset>\n  <worldbody>\n";
  std::snprintf(
      buf, sizeof buf,
      "    <geom name=\"ground\" type=\"hfield\" hfield=\"ground\" pos=\"%.9g %.9g %.9g\" "
      "contype=\"0\" conaffinity=\"0\" rgba=\"0.5 0.5 0.5 1\"/>\n",
      g.x0 + 0.5 * (i0 + i1) * g.cell, g.y0 + 0.5 * (j0 + j1) * g.cell, double(zmin));
  o += buf;
  auto capsule = [&](const char* name, size_t k, const scenes::Vec3& a, const scenes::Vec3& b,
                     double r) {
    if (!keep(std::min(a[0], b[0]) - r, std::max(a[0], b[0]) + r, std::min(a[1], b[1]) - r,
              std::max(a[1], b[1]) + r))
      return;
    std::snprintf(
        buf, sizeof buf,
        "    <geom name=\"%s%zu\" type=\"capsule\" fromto=\"%.9g %.9g %.9g %.9g %.9g %.9g\" "
        "size=\"%.9g\" contype=\"0\" conaffinity=\"0\" rgba=\"0.4 0.3 0.2 1\"/>\n",
        name, k, a[0], a[1], a[2], b[0], b[1], b[2], r);
    o += buf;
  };
  auto ellipsoid = [&](const char* name, size_t k, size_t l, const scenes::Ellipsoid& e) {
    const auto& c = e.center;
    const auto& R = e.radii;
    if (!keep(c[0] - R[0], c[0] + R[0], c[1] - R[1], c[1] + R[1])) return;
    std::snprintf(buf, sizeof buf,
                  "    <geom name=\"%s%zu_%zu\" type=\"ellipsoid\" pos=\"%.9g %.9g %.9g\" "
                  "size=\"%.9g %.9g %.9g\" "
                  "contype=\"0\" conaffinity=\"0\" rgba=\"0.2 0.5 0.2 1\"/>\n",
                  name, k, l, c[0], c[1], c[2], R[0], R[1], R[2]);
    o += buf;
  };
  for (size_t k = 0; k < scene.stems.size(); ++k)
    capsule("stem", k, scene.stems[k].base, scene.stems[k].tip, scene.stems[k].radius);
  for (size_t k = 0; k < scene.bushes.size(); ++k) {
    const auto& b = scene.bushes[k];
    for (size_t l = 0; l < b.lobes.size(); ++l) ellipsoid("lobe", k, l, b.lobes[l]);
    const auto z = scenes::BushCoreZ(b);
    const double r = b.core_radius;
    if (keep(b.base[0] - r, b.base[0] + r, b.base[1] - r, b.base[1] + r)) {
      std::snprintf(
          buf, sizeof buf,
          "    <geom name=\"core%zu\" type=\"cylinder\" pos=\"%.9g %.9g %.9g\" size=\"%.9g %.9g\" "
          "contype=\"0\" conaffinity=\"0\" rgba=\"0.4 0.3 0.2 1\"/>\n",
          k, b.base[0], b.base[1], 0.5 * (z[0] + z[1]), r, 0.5 * (z[1] - z[0]));
      o += buf;
    }
  }
  for (size_t k = 0; k < scene.trees.size(); ++k) {
    const auto& t = scene.trees[k];
    capsule("trunk", k, t.base, {t.base[0], t.base[1], t.base[2] + t.trunk_height}, t.trunk_radius);
    ellipsoid("canopy", k, 0, t.canopy);
  }
  o += "  </worldbody>\n</mujoco>\n";
  return model;
}

MjcfModel MeshMjcf(const scenes::Mesh& mesh) {
  MjcfModel model;
  model.xml =
      "<mujoco model=\"lidar_reference_mesh\">\n  <compiler angle=\"radian\"/>\n  <asset>\n";
  std::string geoms;
  for (int ground = 1; ground >= 0; --ground) {
    // The part's vertices, renumbered.
    std::vector<int32_t> id(mesh.VertexCount(), -1);
    std::vector<float> vert;
    std::vector<int32_t> face;
    for (size_t t = 0; t < mesh.TriangleCount(); ++t) {
      if ((mesh.tri_part[t] == scenes::Part::kGround) != (ground == 1)) continue;
      for (uint32_t v : mesh.triangles[t]) {
        if (id[v] < 0) {
          id[v] = static_cast<int32_t>(vert.size() / 3);
          vert.insert(vert.end(), mesh.vertices[v].begin(), mesh.vertices[v].end());
        }
        face.push_back(id[v]);
      }
    }
    if (face.empty()) continue;
    const std::string name = ground ? "ground" : "objects";
    // .msh: int32 nvertex, nnormal, ntexcoord, nface; float vertex[3 nvertex]; int32 face[3 nface].
    const int32_t head[4] = {static_cast<int32_t>(vert.size() / 3), 0, 0,
                             static_cast<int32_t>(face.size() / 3)};
    std::string bin(sizeof head + 4 * vert.size() + 4 * face.size(), '\0');
    std::memcpy(bin.data(), head, sizeof head);
    std::memcpy(bin.data() + sizeof head, vert.data(), 4 * vert.size());
    std::memcpy(bin.data() + sizeof head + 4 * vert.size(), face.data(), 4 * face.size());
    model.assets.emplace_back(name + ".msh", std::move(bin));
    model.xml += "    <mesh name=\"" + name + "\" file=\"" + name + ".msh\"/>\n";
    geoms += "    <geom name=\"" + name + "\" type=\"mesh\" mesh=\"" + name +
             "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.5 0.5 0.5 1\"/>\n";
  }
  model.xml += "  </asset>\n  <worldbody>\n" + geoms + "  </worldbody>\n</mujoco>\n";
  return model;
}

}  // namespace lagr::sensors
