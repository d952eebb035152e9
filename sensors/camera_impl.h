#pragma once
// CameraRig's state, shared by its parts (internal to sensors/camera*.cc): camera.cc (the rig and
// the render passes), camera_scene.cc (the GPU scene: chunked geometry with levels of detail,
// textures, the shadow map) and camera_post.cc (lens resampling, exposure, noise, tone curve).
#include "sensors/camera_gl.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "scenes/appearance.h"
#include "sensors/camera.h"

namespace lagr::sensors::camera_detail {

using core::Mat3;
using scenarios::CameraSpec;
using scenarios::TerrainClass;

using core::kDeg;
using core::kPi;
inline constexpr double kChunkM = 2.0;  // side of the culling and level-of-detail chunks, m
inline constexpr int kLevels = 6;  // ground levels of detail: every 1, 2, 4, ..., 32 grid points
inline constexpr double kNearM = 8.0;  // ground chunks nearer than this blend two texture lookups

struct CamSetup {
  CameraCalibration cal;
  int rw = 0, rh = 0;  // pinhole render size, px
  double fxr = 0, fyr = 0, cxr = 0, cyr = 0;
  int taps = 1;                       // bilinear samples per output pixel
  std::vector<int32_t> nearest;       // per output pixel: read-back index of the mask sample
  std::vector<int32_t> tap_index;     // per output pixel and tap: read-back index of (i0, j0)
  std::vector<float> tap_fu, tap_fv;  // bilinear weights towards (i0 + 1, j0 + 1)
  std::vector<float> gain;            // vignetting per output pixel
};

struct Range {
  uint32_t first = 0, count = 0;  // indices
};

struct GroundChunk {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  Range level[kLevels];
  float error_m[kLevels] = {};  // largest height deviation from the mesh, m
  int levels = 1;
};

struct ObjectChunk {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  Range full, lod;                            // lod: everything but the stems
  uint32_t stems_first = 0, stems_count = 0;  // the stems, drawn as ribbons at the lod level
  float lod_error_m = 0;  // largest distance of a ribbon's outline from the mesh's, m
};

// A stem drawn as a ribbon facing the camera: the capsule's outline, one radius beyond the tip.
struct RibbonStem {
  float base[3], tip[3], radius;
  uint32_t info;
};

struct ObjectVertex {
  float p[3], n[3];
  uint32_t info;
};

inline void Grow(float* lo, float* hi, const float* p) {
  for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

// Distance from a point to a box, m.
inline double BoxDistance(const float* lo, const float* hi, const Vec3& p) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double d =
        std::max({static_cast<double>(lo[k]) - p[k], 0.0, p[k] - static_cast<double>(hi[k])});
    s += d * d;
  }
  return std::sqrt(s);
}

// One draw of a chunk's index range, at distance d from the camera.
struct Draw {
  double d;
  Range r;
};

// The chunks a frame draws, nearest first.
struct DrawLists {
  std::vector<Draw> ground, objects, ribbon_chunks;
};

// A camera's pose for one frame: W -> C and the camera centre in W.
struct View {
  Mat3 R_CW, R_WC;
  Vec3 t_CW, cam_w;
};

/// The post-processing's tone curve: linear [0, 1] in 65536 steps -> 8 bits.
std::vector<uint8_t> MakeToneLut(double hdr_compression);

}  // namespace lagr::sensors::camera_detail

namespace lagr::sensors {

using namespace camera_detail;  // NOLINT: the parts of one class

struct CameraRig::Impl {
  std::mutex mu;
  std::unique_ptr<GlContext> ctx;
  CameraSpec spec;
  uint64_t seed = 0;
  std::vector<CameraCalibration> cals;
  CamSetup cams[2];
  RenderStats stats;
  bool culling = true;
  // Geometry.
  std::vector<GroundChunk> ground_chunks;
  std::vector<ObjectChunk> object_chunks;
  size_t ground_index_count = 0, object_full_count = 0;
  std::vector<Range> ground_level0, object_full;  // for the shadow pass
  std::vector<RibbonStem> ribbons;
  std::vector<ObjectVertex> ribbon_verts;  // this frame's ribbons
  GLuint ribbon_vao = 0, ribbon_vbo = 0;
  // Ground lookup.
  int nx = 0, ny = 0;
  std::array<float, 4> grid_xf{};
  std::array<float, 4> var_xf{};
  std::array<float, 3> ground_scale{};
  std::array<float, 3> object_scale{};
  std::array<float, 9> dry_tint{};
  // GL objects.
  GLuint ground_vao = 0, object_vao = 0, empty_vao = 0;
  GLuint ground_vbo = 0, ground_ibo = 0, object_vbo = 0, object_ibo = 0;
  GLuint class_tex = 0, var_tex = 0, ground_tex = 0, object_tex = 0, noise_tex = 0, shadow_tex = 0;
  GLuint shadow_fbo = 0;
  GLuint fbo = 0, color_rb = 0, class_rb = 0, depth_rb = 0;
  GLuint ground_prog = 0, object_prog = 0, sky_prog = 0, shadow_prog = 0;
  int fbo_w = 0, fbo_h = 0;
  std::array<float, 16> light{};
  float shadow_bias = 0;
  scenes::LocaleTextures tex;
  std::vector<uint8_t> tone_lut;  // linear [0, 1] in 65536 steps -> 8 bits
  std::vector<float> color_buf;
  std::vector<uint8_t> class_buf;

  ~Impl() {
    if (!ctx) return;
    try {
      ctx->MakeCurrent();
    } catch (...) {
      return;
    }
    const GLuint bufs[] = {ground_vbo, ground_ibo, object_vbo, object_ibo, ribbon_vbo};
    glDeleteBuffers(5, bufs);
    const GLuint texs[] = {class_tex, var_tex, ground_tex, object_tex, noise_tex, shadow_tex};
    glDeleteTextures(6, texs);
    const GLuint rbs[] = {color_rb, class_rb, depth_rb};
    glDeleteRenderbuffers(3, rbs);
    const GLuint fbos[] = {fbo, shadow_fbo};
    glDeleteFramebuffers(2, fbos);
    const GLuint vaos[] = {ground_vao, object_vao, empty_vao, ribbon_vao};
    glDeleteVertexArrays(4, vaos);
    for (GLuint p : {ground_prog, object_prog, sky_prog, shadow_prog})
      if (p) glDeleteProgram(p);
  }

  void SetupCamera(int c);
  void BuildGround(const scenes::Scene& scene, const scenes::Mesh& mesh);
  void BuildObjects(const scenes::Scene& scene, const scenes::Mesh& mesh);
  void UploadTextures(const scenes::Scene& scene);
  void BuildShadowMap(const scenes::Mesh& mesh);
  void EnsureFramebuffer(int w, int h);
  void SetCommonUniforms(GLuint prog, const CamSetup& cs, const Mat3& R_CW, const Vec3& t_CW,
                         const Vec3& cam_w);
  void UploadGround(const std::vector<float>& verts, const std::vector<uint8_t>& cls,
                    const std::vector<uint32_t>& idx, const scenes::HeightField& g);
  DrawLists ChooseDraws(const CamSetup& cs, const View& view) const;
  void BuildRibbons(const std::vector<Draw>& ribbon_chunks, const Vec3& cam_w);
  void DrawGeometry(const CamSetup& cs, const View& view, const DrawLists& lists);
  void DrawSky(const CamSetup& cs, const View& view);
  void ReadBack(const CamSetup& cs);
  CameraFrame Render(int c, const VehiclePose& pose, uint64_t noise_index);
  void Post(const CamSetup& cs, uint64_t key, CameraFrame& out, int v0, int v1) const;
};

}  // namespace lagr::sensors
