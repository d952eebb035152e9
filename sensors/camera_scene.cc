#include <map>
#include <stdexcept>
#include <string>

#include "sensors/camera_impl.h"

// The GPU scene of the camera renderer: the mesh's geometry uploaded once, in chunks of
// kChunkM x kChunkM over the height field:
// - the ground, level 0 = the mesh's own ground triangles, levels 1-5 = every 2nd, 4th, ..., 32nd
//   grid point of the same lattice (same diagonal split), each with a vertical skirt around the
//   chunk that hides cracks between neighbouring levels. A fragment's ground class is read from
//   the mesh's class of the height-field cell under it, so the class boundaries are exactly the
//   mesh's at every level. A level is used only where its largest height deviation from the
//   mesh projects to at most cameras.lod_tolerance_px;
// - the objects with a per-vertex class | part | object tag; at a distance where the error is
//   below the same tolerance, stems are drawn as 4-sided prisms with a pyramid tip;
// - the locale's textures and the sun's shadow map.

namespace lagr::sensors {

using camera_gl::CheckFramebuffer;
using camera_gl::Mat4;
using scenarios::TerrainClass;
using scenes::Part;

namespace {

// Triangles of one coarse ground level over the lattice xs x ys (the mesh's diagonal split) into
// `tris`; returns the level's largest height deviation from the full grid, m.
double CoarseLevel(const std::vector<int>& xs, const std::vector<int>& ys,
                   const std::vector<int32_t>& grid, const scenes::HeightField& g,
                   std::vector<uint32_t>* tris) {
  const int nx = g.nx;
  auto gz = [&](int i, int j) { return g.z[static_cast<size_t>(j) * nx + i]; };
  auto V = [&](int i, int j) {
    return static_cast<uint32_t>(grid[static_cast<size_t>(j) * nx + i]);
  };
  double err = 0;
  for (size_t q = 0; q + 1 < ys.size(); ++q)
    for (size_t p = 0; p + 1 < xs.size(); ++p) {
      const int ia = xs[p], ib = xs[p + 1], ja = ys[q], jb = ys[q + 1];
      const uint32_t v00 = V(ia, ja), v10 = V(ib, ja), v11 = V(ib, jb), v01 = V(ia, jb);
      for (uint32_t v : {v00, v10, v11, v00, v11, v01}) tris->push_back(v);
      const double z00 = gz(ia, ja), z10 = gz(ib, ja), z11 = gz(ib, jb), z01 = gz(ia, jb);
      for (int j = ja; j <= jb; ++j)
        for (int i = ia; i <= ib; ++i) {
          const double u = static_cast<double>(i - ia) / (ib - ia),
                       w = static_cast<double>(j - ja) / (jb - ja);
          const double zc = u >= w ? z00 + u * (z10 - z00) + w * (z11 - z10)
                                   : z00 + w * (z01 - z00) + u * (z11 - z01);
          err = std::max(err, std::abs(zc - gz(i, j)));
        }
    }
  return err;
}

// The height-field grid point (i, j) a mesh vertex lies on; false if it is on none.
bool GridPoint(const scenes::HeightField& g, const std::array<float, 3>& p, int* i, int* j) {
  const int nx = g.nx, ny = g.ny;
  *i = static_cast<int>(std::lround((p[0] - g.x0) / g.cell));
  *j = static_cast<int>(std::lround((p[1] - g.y0) / g.cell));
  return *i >= 0 && *i < nx && *j >= 0 && *j < ny && std::abs(p[0] - (g.x0 + *i * g.cell)) < 1e-3 &&
         std::abs(p[1] - (g.y0 + *j * g.cell)) < 1e-3;
}

}  // namespace

void CameraRig::Impl::BuildGround(const scenes::Scene& scene, const scenes::Mesh& mesh) {
  const auto& g = scene.ground;
  nx = g.nx, ny = g.ny;
  if (nx < 2 || ny < 2)
    throw std::invalid_argument("CameraRig: the height field has fewer than 2 x 2 points");
  const size_t nt = mesh.TriangleCount();
  // Ground vertices of the mesh, by grid point.
  std::vector<int32_t> grid(static_cast<size_t>(nx) * ny, -1);
  std::vector<int32_t> remap(mesh.VertexCount(), -1);
  std::vector<float> verts;
  bool lattice = true;
  auto gridpoint = [&](uint32_t v, int* i, int* j) { return GridPoint(g, mesh.vertices[v], i, j); };
  auto add_vertex = [&](const std::array<float, 3>& p, const std::array<float, 3>& nrm) {
    for (int k = 0; k < 3; ++k) verts.push_back(p[k]);
    for (int k = 0; k < 3; ++k) verts.push_back(nrm[k]);
    return static_cast<uint32_t>(verts.size() / 6 - 1);
  };
  std::vector<uint8_t> cls(g.ground_class.begin(), g.ground_class.end());
  cls.resize(static_cast<size_t>(nx) * ny, static_cast<uint8_t>(TerrainClass::kGrass));
  std::vector<uint32_t> ground_tris;
  for (size_t t = 0; t < nt; ++t) {
    if (mesh.tri_part[t] != Part::kGround) continue;
    ground_tris.push_back(static_cast<uint32_t>(t));
    int imin = nx, imax = -1, jmin = ny, jmax = -1;
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[t][k];
      int i, j;
      if (gridpoint(v, &i, &j)) {
        if (remap[v] < 0) {
          remap[v] = static_cast<int32_t>(add_vertex(mesh.vertices[v], mesh.normals[v]));
          if (grid[static_cast<size_t>(j) * nx + i] < 0)
            grid[static_cast<size_t>(j) * nx + i] = remap[v];
        }
        imin = std::min(imin, i), imax = std::max(imax, i), jmin = std::min(jmin, j),
        jmax = std::max(jmax, j);
      } else {
        lattice = false;
        if (remap[v] < 0)
          remap[v] = static_cast<int32_t>(add_vertex(mesh.vertices[v], mesh.normals[v]));
      }
    }
    // The mesh's class of every height-field cell the triangle's lattice cell covers.
    for (int j = jmin; j < jmax; ++j)
      for (int i = imin; i < imax; ++i) cls[static_cast<size_t>(j) * nx + i] = mesh.tri_class[t];
  }
  // Chunks of C x C cells.
  const int C = std::max(8, static_cast<int>(std::lround(kChunkM / g.cell / 8)) * 8);
  const int cx_n = (nx - 1 + C - 1) / C, cy_n = (ny - 1 + C - 1) / C;
  std::vector<std::vector<uint32_t>> per_chunk(static_cast<size_t>(cx_n) * cy_n);
  for (uint32_t t : ground_tris) {
    const uint32_t cell = mesh.tri_object[t];
    const int i = std::min(static_cast<int>(cell % nx), nx - 2),
              j = std::min(static_cast<int>(cell / nx), ny - 2);
    per_chunk[static_cast<size_t>(j / C) * cx_n + i / C].push_back(t);
  }
  struct Pending {
    std::vector<uint32_t> tris[kLevels];
    std::vector<std::pair<uint32_t, uint32_t>> rim[kLevels];  // skirt edges (vertex pairs)
  };
  std::vector<Pending> pend(per_chunk.size());
  std::vector<GroundChunk> chunks(per_chunk.size());
  double max_error = 0;
  for (int b = 0; b < cy_n; ++b)
    for (int a = 0; a < cx_n; ++a) {
      const size_t ci = static_cast<size_t>(b) * cx_n + a;
      GroundChunk& ch = chunks[ci];
      Pending& pd = pend[ci];
      for (uint32_t t : per_chunk[ci])
        for (int k = 0; k < 3; ++k)
          pd.tris[0].push_back(static_cast<uint32_t>(remap[mesh.triangles[t][k]]));
      const int i0 = a * C, i1 = std::min(i0 + C, nx - 1), j0 = b * C,
                j1 = std::min(j0 + C, ny - 1);
      bool complete = lattice && spec.lod_tolerance_px > 0;
      for (int j = j0; j <= j1 && complete; ++j)
        for (int i = i0; i <= i1 && complete; ++i)
          complete = grid[static_cast<size_t>(j) * nx + i] >= 0;
      const int levels = complete ? kLevels : 1;
      for (int L = 0; L < levels; ++L) {
        const int step = 1 << L;
        auto lat = [&](int lo, int hi) {
          std::vector<int> v;
          for (int x = lo; x < hi; x += step) v.push_back(x);
          v.push_back(hi);
          return v;
        };
        const std::vector<int> xs = lat(i0, i1), ys = lat(j0, j1);
        auto V = [&](int i, int j) {
          return static_cast<uint32_t>(grid[static_cast<size_t>(j) * nx + i]);
        };
        if (L > 0) {
          const double err = CoarseLevel(xs, ys, grid, g, &pd.tris[L]);
          ch.error_m[L] = static_cast<float>(err);
          max_error = std::max(max_error, err);
        }
        if (complete) {
          for (size_t p = 0; p + 1 < xs.size(); ++p) {
            pd.rim[L].push_back({V(xs[p], j0), V(xs[p + 1], j0)});
            pd.rim[L].push_back({V(xs[p], j1), V(xs[p + 1], j1)});
          }
          for (size_t q = 0; q + 1 < ys.size(); ++q) {
            pd.rim[L].push_back({V(i0, ys[q]), V(i0, ys[q + 1])});
            pd.rim[L].push_back({V(i1, ys[q]), V(i1, ys[q + 1])});
          }
        }
      }
      ch.levels = levels;
    }
  // Skirts: each rim edge hangs down by more than any level's deviation (both windings).
  const float drop = static_cast<float>(max_error + 0.02);
  std::map<uint32_t, uint32_t> lowered;
  auto low = [&](uint32_t v) {
    auto it = lowered.find(v);
    if (it != lowered.end()) return it->second;
    const std::array<float, 3> p = {verts[6 * v], verts[6 * v + 1], verts[6 * v + 2] - drop};
    const std::array<float, 3> n = {verts[6 * v + 3], verts[6 * v + 4], verts[6 * v + 5]};
    const uint32_t nv = add_vertex(p, n);
    lowered[v] = nv;
    return nv;
  };
  std::vector<uint32_t> idx;
  for (size_t ci = 0; ci < chunks.size(); ++ci) {
    GroundChunk& ch = chunks[ci];
    for (int L = 0; L < ch.levels; ++L) {
      ch.level[L].first = static_cast<uint32_t>(idx.size());
      idx.insert(idx.end(), pend[ci].tris[L].begin(), pend[ci].tris[L].end());
      if (L > 0 || ch.levels > 1)
        for (const auto& [a, b] : pend[ci].rim[L]) {
          const uint32_t la = low(a), lb = low(b);
          for (uint32_t v : {a, b, lb, a, lb, la, a, lb, b, a, la, lb}) idx.push_back(v);
        }
      ch.level[L].count = static_cast<uint32_t>(idx.size()) - ch.level[L].first;
      for (uint32_t q = ch.level[L].first; q < ch.level[L].first + ch.level[L].count; ++q)
        Grow(ch.lo, ch.hi, &verts[6 * idx[q]]);
    }
  }
  for (const auto& ch : chunks)
    if (ch.level[0].count > 0) {
      ground_chunks.push_back(ch);
      ground_level0.push_back(ch.level[0]);
    }
  ground_index_count = idx.size();

  UploadGround(verts, cls, idx, g);
}

void CameraRig::Impl::UploadGround(const std::vector<float>& verts, const std::vector<uint8_t>& cls,
                                   const std::vector<uint32_t>& idx, const scenes::HeightField& g) {
  glGenVertexArrays(1, &ground_vao);
  glBindVertexArray(ground_vao);
  glGenBuffers(1, &ground_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, ground_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(float)), verts.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<void*>(3 * sizeof(float)));
  glGenBuffers(1, &ground_ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ground_ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(std::max<size_t>(1, idx.size()) * sizeof(uint32_t)),
               idx.empty() ? nullptr : idx.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  CheckGl("ground upload");

  glGenTextures(1, &class_tex);
  glBindTexture(GL_TEXTURE_2D, class_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8UI, nx, ny, 0, GL_RED_INTEGER, GL_UNSIGNED_BYTE, cls.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  CheckGl("class map upload");
  grid_xf = {static_cast<float>(g.x0), static_cast<float>(g.y0), static_cast<float>(1.0 / g.cell),
             0.f};
}

void CameraRig::Impl::BuildObjects(const scenes::Scene& scene, const scenes::Mesh& mesh) {
  const auto& g = scene.ground;
  const size_t nt = mesh.TriangleCount();
  const int C = std::max(8, static_cast<int>(std::lround(kChunkM / g.cell / 8)) * 8);
  const double chunk_m = C * g.cell;
  const int cx_n = std::max(1, (nx - 1 + C - 1) / C), cy_n = std::max(1, (ny - 1 + C - 1) / C);
  // Objects (part, index) in order of first appearance, with their triangles.
  struct Obj {
    Part part;
    uint32_t index;
    uint32_t info;
    std::vector<uint32_t> tris;
    float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  };
  std::vector<Obj> objs;
  std::map<uint64_t, size_t> obj_of;
  for (size_t t = 0; t < nt; ++t) {
    const Part part = mesh.tri_part[t];
    if (part == Part::kGround) continue;
    const uint64_t key = (static_cast<uint64_t>(part) << 32) | mesh.tri_object[t];
    auto it = obj_of.find(key);
    if (it == obj_of.end()) {
      it = obj_of.emplace(key, objs.size()).first;
      Obj o;
      o.part = part;
      o.index = mesh.tri_object[t];
      o.info = (mesh.tri_class[t] & 7u) | ((static_cast<uint32_t>(part) & 7u) << 3) |
               (mesh.tri_object[t] << 6);
      objs.push_back(std::move(o));
    }
    Obj& o = objs[it->second];
    o.tris.push_back(static_cast<uint32_t>(t));
    for (int k = 0; k < 3; ++k) Grow(o.lo, o.hi, mesh.vertices[mesh.triangles[t][k]].data());
  }
  std::vector<ObjectVertex> verts;
  std::map<uint64_t, uint32_t> vmap;  // (mesh vertex, object) -> vertex
  auto mesh_vertex = [&](uint32_t v, size_t o) {
    const uint64_t key = (static_cast<uint64_t>(v) << 24) ^ o;
    auto it = vmap.find(key);
    if (it != vmap.end()) return it->second;
    ObjectVertex ov;
    for (int k = 0; k < 3; ++k) ov.p[k] = mesh.vertices[v][k], ov.n[k] = mesh.normals[v][k];
    ov.info = objs[o].info;
    verts.push_back(ov);
    return vmap[key] = static_cast<uint32_t>(verts.size() - 1);
  };
  std::vector<std::vector<size_t>> per_chunk(static_cast<size_t>(cx_n) * cy_n);
  for (size_t o = 0; o < objs.size(); ++o) {
    const double xc = (objs[o].lo[0] + objs[o].hi[0]) / 2, yc = (objs[o].lo[1] + objs[o].hi[1]) / 2;
    const int a = std::clamp(static_cast<int>(std::floor((xc - g.x0) / chunk_m)), 0, cx_n - 1);
    const int b = std::clamp(static_cast<int>(std::floor((yc - g.y0) / chunk_m)), 0, cy_n - 1);
    per_chunk[static_cast<size_t>(b) * cx_n + a].push_back(o);
  }
  std::vector<uint32_t> idx;
  const bool lod = spec.lod_tolerance_px > 0;
  for (const auto& list : per_chunk) {
    if (list.empty()) continue;
    ObjectChunk ch;
    ch.full.first = static_cast<uint32_t>(idx.size());
    for (size_t o : list) {
      for (uint32_t t : objs[o].tris)
        for (int k = 0; k < 3; ++k) idx.push_back(mesh_vertex(mesh.triangles[t][k], o));
      Grow(ch.lo, ch.hi, objs[o].lo);
      Grow(ch.lo, ch.hi, objs[o].hi);
    }
    ch.full.count = static_cast<uint32_t>(idx.size()) - ch.full.first;
    ch.lod = ch.full;
    bool any_stem = false;
    for (size_t o : list)
      any_stem |= objs[o].part == Part::kStem && objs[o].index < scene.stems.size();
    if (lod && any_stem) {
      ch.lod.first = static_cast<uint32_t>(idx.size());
      ch.stems_first = static_cast<uint32_t>(ribbons.size());
      for (size_t o : list) {
        const Obj& ob = objs[o];
        if (ob.part != Part::kStem || ob.index >= scene.stems.size()) {
          for (uint32_t t : ob.tris)
            for (int k = 0; k < 3; ++k) idx.push_back(mesh_vertex(mesh.triangles[t][k], o));
          continue;
        }
        const auto& st = scene.stems[ob.index];
        RibbonStem rs;
        for (int k = 0; k < 3; ++k)
          rs.base[k] = static_cast<float>(st.base[k]), rs.tip[k] = static_cast<float>(st.tip[k]);
        rs.radius = static_cast<float>(st.radius);
        rs.info = ob.info;
        ribbons.push_back(rs);
        ++ch.stems_count;
        // The ribbon's outline is the cylinder's; its square end differs from the hemispherical
        // cap by at most 0.3 radius.
        ch.lod_error_m = std::max(ch.lod_error_m, static_cast<float>(0.3 * st.radius));
      }
      ch.lod.count = static_cast<uint32_t>(idx.size()) - ch.lod.first;
    }
    object_full.push_back(ch.full);
    object_chunks.push_back(ch);
  }
  object_full_count = 0;
  for (const auto& r : object_full) object_full_count += r.count;

  glGenVertexArrays(1, &object_vao);
  glBindVertexArray(object_vao);
  glGenBuffers(1, &object_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, object_vbo);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(std::max<size_t>(1, verts.size()) * sizeof(ObjectVertex)),
               verts.empty() ? nullptr : verts.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ObjectVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ObjectVertex),
                        reinterpret_cast<void*>(offsetof(ObjectVertex, n)));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(ObjectVertex),
                         reinterpret_cast<void*>(offsetof(ObjectVertex, info)));
  glGenBuffers(1, &object_ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, object_ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(std::max<size_t>(1, idx.size()) * sizeof(uint32_t)),
               idx.empty() ? nullptr : idx.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  CheckGl("object upload");
  glGenVertexArrays(1, &ribbon_vao);
  glBindVertexArray(ribbon_vao);
  glGenBuffers(1, &ribbon_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo);
  glBufferData(
      GL_ARRAY_BUFFER,
      static_cast<GLsizeiptr>(std::max<size_t>(6, 6 * ribbons.size()) * sizeof(ObjectVertex)),
      nullptr, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(ObjectVertex), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(ObjectVertex),
                        reinterpret_cast<void*>(offsetof(ObjectVertex, n)));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 1, GL_UNSIGNED_INT, sizeof(ObjectVertex),
                         reinterpret_cast<void*>(offsetof(ObjectVertex, info)));
  glBindVertexArray(0);
  CheckGl("ribbon buffer");
}

namespace {
// Uploads three equal continuous RGBA squares as one mipmapped, repeating texture array.
GLuint UploadLayers(const std::array<cv::Mat, 3>& layers, GLint min_filter, const char* what) {
  const int n = layers[0].cols;
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D_ARRAY, t);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, n, n, 3, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  for (int l = 0; l < 3; ++l) {
    const cv::Mat& m = layers[l];
    if (m.cols != n || m.rows != n || m.type() != CV_8UC4 || !m.isContinuous())
      throw std::invalid_argument(std::string("CameraRig: ") + what +
                                  " textures must be equal continuous RGBA squares");
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, l, n, n, 1, GL_RGBA, GL_UNSIGNED_BYTE, m.data);
  }
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, min_filter);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  return t;
}
}  // namespace

void CameraRig::Impl::UploadTextures(const scenes::Scene& scene) {
  tex = scenes::GenerateTextures(spec.appearance, seed);
  ground_tex = UploadLayers(tex.ground, GL_LINEAR_MIPMAP_LINEAR, "ground");
  for (int l = 0; l < 3; ++l) ground_scale[l] = 1.0f / tex.ground_tile_m[l];
  if (spec.anisotropy > 1) {
    GLfloat max_aniso = 1;
    glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &max_aniso);
    if (glGetError() == GL_NO_ERROR && max_aniso > 1)
      glTexParameterf(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_ANISOTROPY,
                      std::min<float>(max_aniso, static_cast<float>(spec.anisotropy)));
  }
  CheckGl("ground texture upload");
  // Dry patches: towards the look's secondary colour (dead grass, litter, hay).
  for (int l = 0; l < 3; ++l)
    for (int k = 0; k < 3; ++k) {
      const float base = std::max(1e-4f, tex.looks[l].base[k]);
      dry_tint[3 * l + k] = std::clamp(0.6f + 0.4f * tex.looks[l].alt[k] / base, 0.5f, 1.6f);
    }

  object_tex = UploadLayers(tex.objects, GL_LINEAR_MIPMAP_NEAREST, "object");
  for (int l = 0; l < 3; ++l) object_scale[l] = 1.0f / tex.object_tile_m[l];
  CheckGl("object texture upload");

  const int nn = tex.noise_px;
  glGenTextures(1, &noise_tex);
  glBindTexture(GL_TEXTURE_3D, noise_tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, nn, nn, nn, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               tex.noise3d.data());
  glGenerateMipmap(GL_TEXTURE_3D);
  // The nearest mip level (half the texels of trilinear): noise has no visible mip seams.
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_3D, w, GL_REPEAT);
  CheckGl("noise texture upload");

  const scenes::GroundVariation var = scenes::MakeGroundVariation(scene.ground, seed);
  glGenTextures(1, &var_tex);
  glBindTexture(GL_TEXTURE_2D, var_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, var.rgba.cols, var.rgba.rows, 0, GL_RGBA,
               GL_UNSIGNED_BYTE, var.rgba.data);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  CheckGl("variation texture upload");
  var_xf = {static_cast<float>(var.x0), static_cast<float>(var.y0),
            static_cast<float>(1.0 / (var.rgba.cols * var.cell_m)),
            static_cast<float>(1.0 / (var.rgba.rows * var.cell_m))};
}

void CameraRig::Impl::BuildShadowMap(const scenes::Mesh& mesh) {
  const auto& sun = spec.appearance.sun;
  const double az = sun.azimuth_deg * kDeg, el = sun.elevation_deg * kDeg;
  const Vec3 L = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  // Light frame: f looks along the light (-L); r, u span the map.
  const Vec3 f = {-L[0], -L[1], -L[2]};
  const Vec3 up = std::abs(f[2]) > 0.99 ? Vec3{1, 0, 0} : Vec3{0, 0, 1};
  Vec3 r = core::Cross(f, up);
  const double rn = core::Norm(r);
  for (auto& x : r) x /= rn;
  const Vec3 u = core::Cross(r, f);
  double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
  for (const auto& p : mesh.vertices) {
    const double q[3] = {r[0] * p[0] + r[1] * p[1] + r[2] * p[2],
                         u[0] * p[0] + u[1] * p[1] + u[2] * p[2],
                         f[0] * p[0] + f[1] * p[1] + f[2] * p[2]};
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  }
  for (int k = 0; k < 3; ++k) lo[k] -= 0.5, hi[k] += 0.5;
  // W -> [0, 1]^3: rows are the scaled light axes.
  const Vec3* axes[3] = {&r, &u, &f};
  Mat3 M{};
  Vec3 t{};
  for (int k = 0; k < 3; ++k) {
    const double s = 1.0 / (hi[k] - lo[k]);
    for (int j = 0; j < 3; ++j) M[3 * k + j] = (*axes[k])[j] * s;
    t[k] = -lo[k] * s;
  }
  light = Mat4(M, t);
  shadow_bias = static_cast<float>(0.02 / (hi[2] - lo[2]));
  const int n = spec.shadow_map_px;
  glGenTextures(1, &shadow_tex);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, n, n, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
               nullptr);
  // One texel per lookup (no 2 x 2 filter): a quarter of the cache misses, edges 1-2 cm hard.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float border[4] = {1, 1, 1, 1};
  glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  CheckGl("shadow map allocation");
  glGenFramebuffers(1, &shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  CheckFramebuffer("shadow map");
  glViewport(0, 0, n, n);
  const float one = 1.0f;
  glClearBufferfv(GL_DEPTH, 0, &one);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  glUseProgram(shadow_prog);
  glUniformMatrix4fv(glGetUniformLocation(shadow_prog, "u_light"), 1, GL_FALSE, light.data());
  glBindVertexArray(ground_vao);
  for (const Range& rg : ground_level0)
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(rg.count), GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(static_cast<uintptr_t>(rg.first) * sizeof(uint32_t)));
  glBindVertexArray(object_vao);
  for (const Range& rg : object_full)
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(rg.count), GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(static_cast<uintptr_t>(rg.first) * sizeof(uint32_t)));
  glBindVertexArray(0);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glFinish();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  CheckGl("shadow pass");
}

}  // namespace lagr::sensors
