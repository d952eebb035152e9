#include "sensors/camera.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/geometry.h"
#include "core/rng.h"
#include "scenes/appearance.h"

namespace lagr::sensors {
namespace {

using scenarios::CameraSpec;
using scenarios::CameraUnitSpec;
using scenarios::TerrainClass;
using scenes::Part;
using core::Mat3;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kChunkM = 2.0;  // side of the culling and level-of-detail chunks, m
constexpr int kLevels = 6;       // ground levels of detail: every 1, 2, 4, ..., 32 grid points
constexpr double kNearM = 8.0;   // ground chunks nearer than this blend two texture lookups

using core::Apply;
using core::Mul;
using core::Rx;
using core::Ry;
using core::Rz;
using core::Transpose;

// R_WV of a vehicle pose.
Mat3 VehicleRotation(const VehiclePose& p) { return p.R(); }

// Counter-based noise: SplitMix64 finaliser.
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
// 65536 standard normal deviates, the quantiles of evenly spaced probabilities (by bisection
// on erfc): a 16-bit random index draws from N(0, 1) in one table read. Deterministic and
// platform-independent (no library distribution).
const std::vector<float>& NormalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int i = 0; i < 65536; ++i) {
      const double p = (i + 0.5) / 65536.0;
      double lo = -9, hi = 9;
      for (int it = 0; it < 60; ++it) {
        const double mid = (lo + hi) / 2;
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = static_cast<float>((lo + hi) / 2);
    }
    return t;
  }();
  return table;
}

// ---------------------------------------------------------------------------------------------
// GL helpers.

GLuint Compile(GLenum type, const char* src, const char* what) {
  GLuint s = glCreateShader(type);
  if (!s) throw GlError(std::string("glCreateShader failed for ") + what);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetShaderInfoLog(s, sizeof log - 1, nullptr, log);
    glDeleteShader(s);
    throw GlError(std::string("shader ") + what + " does not compile: " + log);
  }
  return s;
}

GLuint Link(const char* vs, const char* fs, const char* what) {
  const GLuint v = Compile(GL_VERTEX_SHADER, vs, what);
  const GLuint f = Compile(GL_FRAGMENT_SHADER, fs, what);
  GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    glGetProgramInfoLog(p, sizeof log - 1, nullptr, log);
    glDeleteProgram(p);
    throw GlError(std::string("program ") + what + " does not link: " + log);
  }
  CheckGl(what);
  return p;
}

void CheckFramebuffer(const char* what) {
  const GLenum st = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (st != GL_FRAMEBUFFER_COMPLETE) {
    char b[32];
    std::snprintf(b, sizeof b, "0x%04x", st);
    CheckGl(what);
    throw GlError(std::string("framebuffer ") + what + " is incomplete (status " + b + ")");
  }
  CheckGl(what);
}

// Shared by the ground and object programs: W -> C -> clip for the pinhole render.
const char* kVsCommon = R"(
uniform mat4 u_view;   // W -> C (OpenCV camera frame)
uniform vec4 u_proj;   // 2fx/W, 2fy/H, 2(cx+0.5)/W - 1, 1 - 2(cy+0.5)/H of the render
uniform vec2 u_depth;  // z_clip = A Z + B
vec4 Project(vec3 p) {
  vec4 c = u_view * vec4(p, 1.0);
  return vec4(u_proj.x * c.x + u_proj.z * c.z, -u_proj.y * c.y + u_proj.w * c.z,
              u_depth.x * c.z + u_depth.y, c.z);
}
)";

// Light: sun (shadow-mapped) and sky, then aerial haze.
const char* kFsLight = R"(
uniform sampler2DShadow u_shadow;
uniform mat4 u_light;
uniform float u_shadow_bias;
uniform int u_use_shadow;
uniform vec3 u_cam;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_rgb;
uniform vec3 u_amb_rgb;
uniform vec3 u_haze_rgb;
uniform float u_haze_k;
// Textures hold sRGB-encoded albedo in plain RGBA8: filtered as stored, decoded here (a cubic
// fit of the sRGB curve, within 0.003 of it) - cheaper than llvmpipe's per-texel sRGB decode.
vec3 SrgbToLinear(vec3 c) { return c * (c * (c * 0.305306011 + 0.682171111) + 0.012522878); }
vec3 Shade(vec3 alb, vec3 n, vec3 ng, float wrap, float occ) {
  float diff = max((dot(n, u_sun_dir) + wrap) / (1.0 + wrap), 0.0);
  float lit = 1.0;
  if (u_use_shadow != 0) {
    vec4 s = u_light * vec4(v_world + ng * 0.015, 1.0);
    lit = texture(u_shadow, vec3(s.xy, s.z - u_shadow_bias));
  }
  vec3 col = alb * (u_sun_rgb * diff * lit + u_amb_rgb * occ * (0.6 + 0.4 * n.z));
  return mix(u_haze_rgb, col, exp(-length(v_world - u_cam) * u_haze_k));
}
)";

const char* kGroundVsMain = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
out vec3 v_world;
out vec3 v_nrm;
void main() {
  gl_Position = Project(a_pos);
  v_world = a_pos;
  v_nrm = a_nrm;
}
)";

const char* kGroundFsMain = R"(
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_class;
uniform usampler2D u_class;     // ground class of every height-field cell (the mesh's)
uniform vec4 u_grid;            // x0, y0, 1 / cell
uniform sampler2DArray u_ground;
uniform vec3 u_ground_scale;    // 1 / tile side per ground class, 1/m
uniform sampler2D u_var;        // low-frequency variation (scenes/appearance.h)
uniform vec4 u_var_xf;
uniform vec3 u_dry[3];          // dry-patch tint per ground class
uniform float u_undergrowth;
uniform int u_near;
void main() {
  ivec2 cell = clamp(ivec2(floor((v_world.xy - u_grid.xy) * u_grid.z)), ivec2(0),
                     textureSize(u_class, 0) - 1);
  uint cls = texelFetch(u_class, cell, 0).r;
  int layer = int(cls);
  vec4 var = texture(u_var, (v_world.xy - u_var_xf.xy) * u_var_xf.zw);
  vec2 uv = v_world.xy * u_ground_scale[layer];
  vec3 alb = texture(u_ground, vec3(uv, float(layer))).rgb;
  if (u_near != 0) {  // near chunks: a second, rotated lookup hides the tile's repetition
    vec2 uv2 = mat2(0.8, 0.6, -0.6, 0.8) * uv * 0.73 + vec2(0.37, 0.61);
    vec3 b = texture(u_ground, vec3(uv2, float(layer))).rgb;
    alb = mix(alb, b, smoothstep(0.3, 0.7, var.g));
  }
  alb = SrgbToLinear(alb) * (0.72 + 0.56 * var.r);
  alb *= mix(vec3(1.0), u_dry[layer], var.a);
  alb *= 1.0 - u_undergrowth * var.b;
  vec3 n = normalize(v_nrm);
  o_color = vec4(Shade(alb, n, n, 0.0, 1.0 - 0.5 * u_undergrowth * var.b), 1.0);
  o_class = cls;
}
)";

const char* kObjectVsMain = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in uint a_info;  // class | part << 3 | object << 6
uniform vec3 u_base[8];
uniform vec3 u_alt[8];
uniform vec3 u_jit[8];
uniform float u_feat[8];
out vec3 v_world;
out vec3 v_nrm;
flat out uint v_info;
flat out vec3 v_base;  // the object's colours, tinted (per object: computed here, not per pixel)
flat out vec3 v_alt;
flat out vec4 v_obj;   // tint, a random number, 1 / feature size, youth of a stem
float Hash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return float(x & 0xffffffu) / 16777216.0;
}
void main() {
  gl_Position = Project(a_pos);
  v_world = a_pos;
  v_nrm = a_nrm;
  v_info = a_info;
  uint cls = a_info & 7u, part = (a_info >> 3) & 7u, obj = a_info >> 6;
  int look = part == 5u ? 7 : int(cls);  // the canopy has its own look
  float h1 = Hash(obj * 13u + part * 7919u + 1u), h2 = Hash(obj * 13u + part * 7919u + 2u);
  float tint = 1.0 + u_jit[look].z * (2.0 * h1 - 1.0);
  v_base = u_base[look] * tint;
  v_alt = u_alt[look] * tint;
  v_obj = vec4(tint, h1, 1.0 / u_feat[look], smoothstep(0.6, 0.85, h2));
}
)";

const char* kObjectFsMain = R"(
flat in uint v_info;
flat in vec3 v_base;
flat in vec3 v_alt;
flat in vec4 v_obj;
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_class;
uniform sampler3D u_noise;
uniform sampler2DArray u_objtex;  // bush foliage, canopy foliage, bark
uniform vec3 u_obj_scale;         // 1 / tile side, 1/m
void main() {
  uint cls = v_info & 7u;
  uint part = (v_info >> 3) & 7u;
  vec3 ng = normalize(v_nrm);
  if (!gl_FrontFacing) ng = -ng;
  vec3 n = ng;
  float tint = v_obj.x;
  vec3 alb;
  float wrap = 0.0, occ = 1.0;
  if (part == 1u) {  // stems, a few pixels wide: the main colour, some young (alt) ones, banded
    float band = 0.5 + 0.5 * sin(v_world.z * v_obj.z * 6.2832 + 6.2832 * v_obj.y);
    float young = clamp(v_obj.w + 0.35 * band * smoothstep(0.3, 0.7, v_obj.y), 0.0, 1.0);
    alb = mix(v_base, v_alt, young) * (0.85 + 0.3 * band);
    wrap = 0.3;
  } else if (part == 2u || part == 5u) {  // foliage: leaves mapped from the top and the side
    int layer = part == 5u ? 1 : 0;
    float sc = u_obj_scale[layer];
    vec3 an = abs(ng);
    vec2 side = an.x > an.y ? v_world.yz : v_world.xz;
    vec3 top = texture(u_objtex, vec3(v_world.xy * sc, float(layer))).rgb;
    vec3 sid = texture(u_objtex, vec3(side * sc + vec2(0.31, 0.57), float(layer))).rgb;
    vec4 nz = texture(u_noise, v_world * (v_obj.z / 24.0));
    alb = SrgbToLinear(mix(sid, top, smoothstep(0.45, 0.8, an.z))) * tint * (0.7 + 0.6 * nz.g);
    n = normalize(ng + 1.2 * (nz.rgb - 0.5));  // clumps
    wrap = 0.5;
    occ = 0.6 + 0.4 * nz.b;
  } else if (part == 3u) {  // bush core: the shaded interior, leaves and twigs
    vec3 an = abs(ng);
    vec2 side = an.x > an.y ? v_world.yz : v_world.xz;
    vec3 leaves = texture(u_objtex, vec3(side * u_obj_scale[0], 0.0)).rgb;
    vec3 twigs = texture(u_objtex, vec3(side * u_obj_scale[2] * 2.0, 2.0)).rgb;
    alb = SrgbToLinear(mix(leaves, twigs, 0.35)) * 0.55 * tint;
    occ = 0.5;
  } else {  // bark: furrows along the trunk, lichen
    vec3 an = abs(ng);
    vec2 uv = vec2(an.x > an.y ? v_world.y : v_world.x, v_world.z) * u_obj_scale[2];
    alb = SrgbToLinear(texture(u_objtex, vec3(uv, 2.0)).rgb) * tint;
  }
  o_color = vec4(Shade(alb, n, ng, wrap, occ), 1.0);
  o_class = cls;
}
)";

// Sky and the distant backdrop: a full-screen triangle at the far plane, drawn last so that
// only pixels no geometry covered run it.
const char* kSkyVs = R"(#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

const char* kSkyFs = R"(#version 330 core
layout(location = 0) out vec4 o_color;
layout(location = 1) out uint o_class;
uniform vec4 u_K;        // fx, fy, cx, cy of the render
uniform float u_height;  // render rows
uniform mat3 u_R_wc;     // C -> W
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec3 u_backdrop;
uniform vec3 u_sun_dir;
uniform vec3 u_sun_rgb;
uniform float u_treeline;  // rad
uniform sampler3D u_noise;
float Hash(uint x) {
  x ^= x >> 16; x *= 0x7feb352du; x ^= x >> 15; x *= 0x846ca68bu; x ^= x >> 16;
  return float(x & 0xffffffu) / 16777216.0;
}
float Crown(float az, float width, float offset) {
  float u = az / width + offset;
  float f = fract(u) * 2.0 - 1.0;
  float h = Hash(uint(int(floor(u)) + 100000) * 2u + uint(offset * 2.0));
  return (0.5 + 0.5 * h) * sqrt(max(0.0, 1.0 - f * f));
}
void main() {
  float u = gl_FragCoord.x - 0.5, v = u_height - gl_FragCoord.y - 0.5;
  vec3 d = normalize(u_R_wc * vec3((u - u_K.z) / u_K.x, (v - u_K.w) / u_K.y, 1.0));
  float el = asin(clamp(d.z, -1.0, 1.0));
  vec2 h = normalize(d.xy + vec2(1e-9, 0.0));
  // Tree line: crowns of a few sizes around the horizon.
  vec4 nz = texture(u_noise, vec3(0.5 + 0.45 * h.x, 0.5 + 0.45 * h.y, 0.3));
  vec4 nz2 = texture(u_noise, vec3(3.0 * h.x, 3.0 * h.y, 0.6));
  vec4 nz3 = texture(u_noise, vec3(9.0 * h.x, 9.0 * h.y, 0.2) + vec3(0.0, 0.0, 40.0 * el));
  // Tree crowns: rounded bumps of random height about a degree wide, in two staggered rows.
  float az = atan(d.y, d.x);
  float crowns = max(Crown(az, 0.02, 0.0), Crown(az, 0.02, 0.5));
  float tl = u_treeline * (0.5 + 0.5 * nz.g + 0.3 * nz2.b) * (0.55 + 0.45 * crowns);
  vec3 sky = mix(u_horizon, u_zenith, pow(clamp(el / 1.3, 0.0, 1.0), 0.55));
  float sd = max(dot(d, u_sun_dir), 0.0);
  sky += u_sun_rgb * (0.25 * pow(sd, 24.0) + 2.0 * pow(sd, 2000.0));
  vec3 col;
  if (el < 0.0) {  // distant fields and hedges
    vec4 nz4 = texture(u_noise, vec3(14.0 * h.x, 14.0 * h.y, 0.45 - 30.0 * el));
    col = u_backdrop * (0.55 + 0.7 * nz3.r * nz4.g) * (0.7 + 0.6 * nz2.g);
    col = mix(col, u_horizon, 0.1 * exp(el * 40.0));
  } else if (el < tl) {  // a tree line: dark crowns, hazier at their tops
    col = mix(u_backdrop * (0.5 + 0.8 * nz3.a) * (0.8 + 0.4 * nz2.r), u_horizon,
              0.06 + 0.14 * (el / max(tl, 1e-4)));
  } else {
    col = sky;
  }
  o_color = vec4(col, 1.0);
  o_class = 255u;
}
)";

const char* kShadowVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_light;  // W -> [0, 1]^3 of the shadow map
void main() {
  vec4 s = u_light * vec4(a_pos, 1.0);
  gl_Position = vec4(s.xyz * 2.0 - 1.0, 1.0);
}
)";

const char* kShadowFs = R"(#version 330 core
void main() {}
)";

std::string GroundVs() { return std::string("#version 330 core\n") + kVsCommon + kGroundVsMain; }
std::string GroundFs() {
  return std::string("#version 330 core\nin vec3 v_world;\nin vec3 v_nrm;\n") + kFsLight +
         kGroundFsMain;
}
std::string ObjectVs() { return std::string("#version 330 core\n") + kVsCommon + kObjectVsMain; }
std::string ObjectFs() {
  return std::string("#version 330 core\nin vec3 v_world;\nin vec3 v_nrm;\n") + kFsLight +
         kObjectFsMain;
}

// Column-major 4x4 of a rotation R (row-major) and translation t.
std::array<float, 16> Mat4(const Mat3& R, const Vec3& t) {
  return {static_cast<float>(R[0]), static_cast<float>(R[3]), static_cast<float>(R[6]), 0.f,
          static_cast<float>(R[1]), static_cast<float>(R[4]), static_cast<float>(R[7]), 0.f,
          static_cast<float>(R[2]), static_cast<float>(R[5]), static_cast<float>(R[8]), 0.f,
          static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]), 1.f};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Calibration.

VehiclePose PoseOf(const sim::StateSample& s) { return {s.x, s.y, s.z, s.roll, s.pitch, s.yaw}; }

std::vector<CameraCalibration> MakeCalibration(const scenarios::Scenario& sc) {
  const CameraSpec& cs = sc.cameras;
  std::vector<CameraCalibration> out;
  const CameraUnitSpec* units[2] = {&cs.left, &cs.right};
  const char* names[2] = {"left", "right"};
  // R_0: camera axes in V (x_C = -y_V, y_C = -z_V, z_C = x_V), as columns.
  const Mat3 R0 = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  for (int c = 0; c < 2; ++c) {
    const CameraUnitSpec& u = *units[c];
    const scenarios::MountSite* m = nullptr;
    for (const auto& s : sc.vehicle.mounts)
      if (s.name == u.mount) m = &s;
    if (!m)
      throw std::invalid_argument(std::string("camera '") + names[c] + "': no mount site '" +
                                  u.mount + "' in vehicle.mounts");
    CameraCalibration k;
    k.name = names[c];
    k.mount = u.mount;
    k.width = cs.width_px;
    k.height = cs.height_px;
    k.fx = cs.Fx(u);
    k.fy = cs.Fy(u);
    k.cx = (cs.width_px - 1) / 2.0 + u.principal_offset_px[0];
    k.cy = (cs.height_px - 1) / 2.0 + u.principal_offset_px[1];
    k.dist = u.distortion;
    const Mat3 R_VC =
        Mul(Rz(u.yaw_deg * kDeg), Mul(Ry(u.pitch_deg * kDeg), Mul(Rx(u.roll_deg * kDeg), R0)));
    k.R_CV = Transpose(R_VC);
    const Vec3 t = Apply(k.R_CV, m->pos_m);
    k.t_CV = {-t[0], -t[1], -t[2]};
    out.push_back(k);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------------------
// The renderer.
//
// Geometry is uploaded once, in chunks of kChunkM x kChunkM over the height field:
// - the ground, level 0 = the mesh's own ground triangles, levels 1-5 = every 2nd, 4th, ..., 32nd
//   grid point of the same lattice (same diagonal split), each with a vertical skirt around the
//   chunk that hides cracks between neighbouring levels. A fragment's ground class is read from
//   the mesh's class of the height-field cell under it, so the class boundaries are exactly the
//   mesh's at every level. A level is used only where its largest height deviation from the
//   mesh projects to at most cameras.lod_tolerance_px;
// - the objects with a per-vertex class | part | object tag; at a distance where the error is
//   below the same tolerance, stems are drawn as 4-sided prisms with a pyramid tip.
// Every frame draws the chunks in the view frustum, nearest first.

namespace {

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

void Grow(float* lo, float* hi, const float* p) {
  for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
}

// Distance from a point to a box, m.
double BoxDistance(const float* lo, const float* hi, const Vec3& p) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double d =
        std::max({static_cast<double>(lo[k]) - p[k], 0.0, p[k] - static_cast<double>(hi[k])});
    s += d * d;
  }
  return std::sqrt(s);
}

}  // namespace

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
  CameraFrame Render(int c, const VehiclePose& pose, uint64_t noise_index);
  void Post(const CamSetup& cs, uint64_t key, CameraFrame& out, int v0, int v1) const;
};

void CameraRig::Impl::SetupCamera(int c) {
  CamSetup& cs = cams[c];
  cs.cal = cals[c];
  const CameraCalibration& k = cs.cal;
  const int w = k.width, h = k.height;
  const double s = spec.supersample;
  cs.fxr = s * k.fx;
  cs.fyr = s * k.fy;
  // Undistorted normalised coordinates of every output pixel.
  std::vector<double> xs(static_cast<size_t>(w) * h), ys(xs.size());
  double xmin = 1e30, xmax = -1e30, ymin = 1e30, ymax = -1e30;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y;
      if (!k.Undistort((u - k.cx) / k.fx, (v - k.cy) / k.fy, &x, &y))
        throw std::invalid_argument("camera '" + k.name +
                                    "': the lens distortion cannot be inverted at pixel (" +
                                    std::to_string(u) + ", " + std::to_string(v) + ")");
      const size_t i = static_cast<size_t>(v) * w + u;
      xs[i] = x, ys[i] = y;
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
      ymin = std::min(ymin, y), ymax = std::max(ymax, y);
    }
  const double pad = 3 + s;
  cs.rw = static_cast<int>(std::ceil((xmax - xmin) * cs.fxr + 2 * pad));
  cs.rh = static_cast<int>(std::ceil((ymax - ymin) * cs.fyr + 2 * pad));
  cs.cxr = -xmin * cs.fxr + pad;
  cs.cyr = -ymin * cs.fyr + pad;
  // Resampling maps (read-back rows run bottom-up).
  cs.taps = s >= 1.5 ? 4 : 1;
  const size_t n = xs.size();
  cs.nearest.resize(n);
  cs.tap_index.resize(n * cs.taps);
  cs.tap_fu.resize(n * cs.taps);
  cs.tap_fv.resize(n * cs.taps);
  cs.gain.resize(n);
  const double corner2 = std::pow((w / 2.0) / k.fx, 2) + std::pow((h / 2.0) / k.fy, 2);
  for (size_t i = 0; i < n; ++i) {
    const double ur = cs.fxr * xs[i] + cs.cxr, vr = cs.fyr * ys[i] + cs.cyr;
    const int in = static_cast<int>(std::floor(ur + 0.5)),
              jn = static_cast<int>(std::floor(vr + 0.5));
    cs.nearest[i] = (cs.rh - 1 - jn) * cs.rw + in;
    for (int t = 0; t < cs.taps; ++t) {
      const double ou = cs.taps == 1 ? 0.0 : ((t & 1) ? 0.25 : -0.25) * s;
      const double ov = cs.taps == 1 ? 0.0 : ((t & 2) ? 0.25 : -0.25) * s;
      const double uu = ur + ou, vv = vr + ov;
      const int i0 = static_cast<int>(std::floor(uu)), j0 = static_cast<int>(std::floor(vv));
      cs.tap_index[i * cs.taps + t] = (cs.rh - 1 - j0) * cs.rw + i0;
      cs.tap_fu[i * cs.taps + t] = static_cast<float>(uu - i0);
      cs.tap_fv[i * cs.taps + t] = static_cast<float>(vv - j0);
    }
    const int u = static_cast<int>(i % w), v = static_cast<int>(i / w);
    const double r2 = std::pow((u - k.cx) / k.fx, 2) + std::pow((v - k.cy) / k.fy, 2);
    cs.gain[i] = static_cast<float>(1 - spec.sensor.vignetting * std::pow(r2 / corner2, 2));
  }
}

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
  std::vector<int32_t> vi_of;  // grid point of each new vertex
  bool lattice = true;
  auto gridpoint = [&](uint32_t v, int* i, int* j) {
    const auto& p = mesh.vertices[v];
    *i = static_cast<int>(std::lround((p[0] - g.x0) / g.cell));
    *j = static_cast<int>(std::lround((p[1] - g.y0) / g.cell));
    return *i >= 0 && *i < nx && *j >= 0 && *j < ny &&
           std::abs(p[0] - (g.x0 + *i * g.cell)) < 1e-3 &&
           std::abs(p[1] - (g.y0 + *j * g.cell)) < 1e-3;
  };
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
  (void)vi_of;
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
  auto gz = [&](int i, int j) { return g.z[static_cast<size_t>(j) * nx + i]; };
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
          double err = 0;
          for (size_t q = 0; q + 1 < ys.size(); ++q)
            for (size_t p = 0; p + 1 < xs.size(); ++p) {
              const int ia = xs[p], ib = xs[p + 1], ja = ys[q], jb = ys[q + 1];
              const uint32_t v00 = V(ia, ja), v10 = V(ib, ja), v11 = V(ib, jb), v01 = V(ia, jb);
              for (uint32_t v : {v00, v10, v11, v00, v11, v01}) pd.tris[L].push_back(v);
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

void CameraRig::Impl::UploadTextures(const scenes::Scene& scene) {
  tex = scenes::GenerateTextures(spec.appearance, seed);
  const int n = tex.ground[0].cols;
  glGenTextures(1, &ground_tex);
  glBindTexture(GL_TEXTURE_2D_ARRAY, ground_tex);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, n, n, 3, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  for (int l = 0; l < 3; ++l) {
    const cv::Mat& m = tex.ground[l];
    if (m.cols != n || m.rows != n || m.type() != CV_8UC4 || !m.isContinuous())
      throw std::invalid_argument(
          "CameraRig: ground textures must be equal continuous RGBA squares");
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, l, n, n, 1, GL_RGBA, GL_UNSIGNED_BYTE, m.data);
    ground_scale[l] = 1.0f / tex.ground_tile_m[l];
  }
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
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

  const int no = tex.objects[0].cols;
  glGenTextures(1, &object_tex);
  glBindTexture(GL_TEXTURE_2D_ARRAY, object_tex);
  glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_RGBA8, no, no, 3, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  for (int l = 0; l < 3; ++l) {
    const cv::Mat& m = tex.objects[l];
    if (m.cols != no || m.rows != no || m.type() != CV_8UC4 || !m.isContinuous())
      throw std::invalid_argument(
          "CameraRig: object textures must be equal continuous RGBA squares");
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, l, no, no, 1, GL_RGBA, GL_UNSIGNED_BYTE, m.data);
    object_scale[l] = 1.0f / tex.object_tile_m[l];
  }
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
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
  Vec3 r = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  const double rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  for (auto& x : r) x /= rn;
  const Vec3 u = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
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

void CameraRig::Impl::EnsureFramebuffer(int w, int h) {
  if (fbo && w <= fbo_w && h <= fbo_h) return;
  w = std::max(w, fbo_w), h = std::max(h, fbo_h);
  GLint max_rb = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_rb);
  if (w > max_rb || h > max_rb)
    throw GlError("a render of " + std::to_string(w) + " x " + std::to_string(h) +
                  " px exceeds GL_MAX_RENDERBUFFER_SIZE " + std::to_string(max_rb));
  if (!fbo) {
    glGenFramebuffers(1, &fbo);
    glGenRenderbuffers(1, &color_rb);
    glGenRenderbuffers(1, &class_rb);
    glGenRenderbuffers(1, &depth_rb);
  }
  glBindRenderbuffer(GL_RENDERBUFFER, color_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, class_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8UI, w, h);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
  CheckGl("framebuffer storage");
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, class_rb);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb);
  const GLenum bufs[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glDrawBuffers(2, bufs);
  CheckFramebuffer("camera render");
  fbo_w = w, fbo_h = h;
}

void CameraRig::Impl::SetCommonUniforms(GLuint P, const CamSetup& cs, const Mat3& R_CW,
                                        const Vec3& t_CW, const Vec3& cam_w) {
  glUseProgram(P);
  const auto view = Mat4(R_CW, t_CW);
  glUniformMatrix4fv(glGetUniformLocation(P, "u_view"), 1, GL_FALSE, view.data());
  glUniform4f(glGetUniformLocation(P, "u_proj"), static_cast<float>(2 * cs.fxr / cs.rw),
              static_cast<float>(2 * cs.fyr / cs.rh),
              static_cast<float>(2 * (cs.cxr + 0.5) / cs.rw - 1),
              static_cast<float>(1 - 2 * (cs.cyr + 0.5) / cs.rh));
  const double n = spec.near_m, f = spec.far_m;
  glUniform2f(glGetUniformLocation(P, "u_depth"), static_cast<float>((f + n) / (f - n)),
              static_cast<float>(-2 * f * n / (f - n)));
  const auto& ap = spec.appearance;
  const double saz = ap.sun.azimuth_deg * kDeg, sel = ap.sun.elevation_deg * kDeg;
  const float sun_dir[3] = {static_cast<float>(std::cos(sel) * std::cos(saz)),
                            static_cast<float>(std::cos(sel) * std::sin(saz)),
                            static_cast<float>(std::sin(sel))};
  float sun_rgb[3], amb_rgb[3], hor[3];
  double sky_lum = 0;
  for (int i = 0; i < 3; ++i) sky_lum += (ap.sky.zenith_rgb[i] + ap.sky.horizon_rgb[i]) / 6;
  for (int i = 0; i < 3; ++i) {
    sun_rgb[i] = static_cast<float>(ap.sun.color_rgb[i] * ap.sun.irradiance);
    // Skylight: the sky's mean colour at the ambient level.
    const double sky_mean = (ap.sky.zenith_rgb[i] + ap.sky.horizon_rgb[i]) / 2;
    amb_rgb[i] = static_cast<float>(ap.sky.ambient * (sky_lum > 0 ? sky_mean / sky_lum : 1.0));
    hor[i] = static_cast<float>(ap.sky.horizon_rgb[i]);
  }
  glActiveTexture(GL_TEXTURE4);
  glBindTexture(GL_TEXTURE_2D, shadow_tex);
  glUniform1i(glGetUniformLocation(P, "u_shadow"), 4);
  glUniform1i(glGetUniformLocation(P, "u_use_shadow"), spec.shadows ? 1 : 0);
  glUniformMatrix4fv(glGetUniformLocation(P, "u_light"), 1, GL_FALSE, light.data());
  glUniform1f(glGetUniformLocation(P, "u_shadow_bias"), shadow_bias);
  const float camf[3] = {static_cast<float>(cam_w[0]), static_cast<float>(cam_w[1]),
                         static_cast<float>(cam_w[2])};
  glUniform3fv(glGetUniformLocation(P, "u_cam"), 1, camf);
  glUniform3fv(glGetUniformLocation(P, "u_sun_dir"), 1, sun_dir);
  glUniform3fv(glGetUniformLocation(P, "u_sun_rgb"), 1, sun_rgb);
  glUniform3fv(glGetUniformLocation(P, "u_amb_rgb"), 1, amb_rgb);
  glUniform3fv(glGetUniformLocation(P, "u_haze_rgb"), 1, hor);
  glUniform1f(glGetUniformLocation(P, "u_haze_k"), static_cast<float>(1.0 / ap.sky.haze_m));
}

// Distortion, exposure, noise and tone curve of output rows [v0, v1).
void CameraRig::Impl::Post(const CamSetup& cs, uint64_t key, CameraFrame& out, int v0,
                           int v1) const {
  const int w = cs.cal.width;
  uint8_t lut[256][3];
  for (int i = 0; i < 256; ++i) {
    const auto& b = i < scenarios::kNumClasses ? scenes::ClassColorBgr(static_cast<TerrainClass>(i))
                                               : kNoClassBgr;
    for (int ch = 0; ch < 3; ++ch) lut[i][ch] = b[ch];
  }
  const float exposure = static_cast<float>(std::pow(2.0, spec.appearance.exposure_ev));
  const float read2 = static_cast<float>(spec.sensor.read_noise * spec.sensor.read_noise);
  const float shot = static_cast<float>(spec.sensor.shot_noise);
  const bool noise = spec.sensor.noise;
  const int taps = cs.taps;
  const float inv_taps = 1.0f / taps;
  const float* gauss = NormalTable().data();
  const ptrdiff_t row = 4 * static_cast<ptrdiff_t>(cs.rw);
  for (int v = v0; v < v1; ++v) {
    uint8_t* img = out.image.ptr<uint8_t>(v);
    uint8_t* msk = out.mask.ptr<uint8_t>(v);
    uint8_t* idx = out.class_index.ptr<uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const uint8_t cls = class_buf[cs.nearest[i]];
      idx[u] = cls;
      for (int ch = 0; ch < 3; ++ch) msk[3 * u + ch] = lut[cls][ch];
      float rgb[3] = {0, 0, 0};
      for (int t = 0; t < taps; ++t) {
        const size_t ti = i * taps + t;
        const float fu = cs.tap_fu[ti], fv = cs.tap_fv[ti];
        // (i0, j0), (i0 + 1, j0), (i0, j0 + 1), (i0 + 1, j0 + 1); j0 + 1 is one read-back row
        // lower.
        const float* p00 = &color_buf[4 * static_cast<size_t>(cs.tap_index[ti])];
        const float* p01 = p00 - row;
        for (int ch = 0; ch < 3; ++ch)
          rgb[ch] += (1 - fv) * ((1 - fu) * p00[ch] + fu * p00[4 + ch]) +
                     fv * ((1 - fu) * p01[ch] + fu * p01[4 + ch]);
      }
      const float gn = exposure * cs.gain[i] * inv_taps;
      // One 64-bit draw per pixel: three 16-bit indices into the normal table.
      const uint64_t h = noise ? Mix64(key + i * 0x9E3779B97F4A7C15ULL) : 0;
      for (int ch = 0; ch < 3; ++ch) {
        float x = rgb[ch] * gn;
        if (noise) {
          const float sd = std::sqrt(read2 + shot * std::max(x, 0.0f));
          x += sd * gauss[(h >> (16 * ch)) & 0xffff];
        }
        const int li = x <= 0 ? 0 : (x >= 1 ? 65535 : static_cast<int>(x * 65535.0f + 0.5f));
        img[3 * u + 2 - ch] = tone_lut[li];  // BGR
      }
    }
  }
}

CameraFrame CameraRig::Impl::Render(int c, const VehiclePose& pose, uint64_t noise_index) {
  if (c < 0 || c > 1)
    throw std::invalid_argument("CameraRig::Render: camera must be 0 (left) or 1 (right)");
  std::lock_guard<std::mutex> lock(mu);
  ctx->MakeCurrent();
  const CamSetup& cs = cams[c];
  const CameraCalibration& k = cs.cal;
  // W -> C.
  const Mat3 R_WV = VehicleRotation(pose);
  const Mat3 R_CW = Mul(k.R_CV, Transpose(R_WV));
  const Vec3 Rp = Apply(R_CW, {pose.x, pose.y, pose.z});
  const Vec3 t_CW = {k.t_CV[0] - Rp[0], k.t_CV[1] - Rp[1], k.t_CV[2] - Rp[2]};
  const Mat3 R_WC = Transpose(R_CW);
  const Vec3 q = Apply(R_WC, t_CW);
  const Vec3 cam_w = {-q[0], -q[1], -q[2]};

  EnsureFramebuffer(cs.rw, cs.rh);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, cs.rw, cs.rh);
  // Only depth: the sky pass writes colour and class wherever no geometry did.
  const float one = 1.0f;
  glClearBufferfv(GL_DEPTH, 0, &one);
  CheckGl("clear");

  // Chunks in the view frustum, nearest first, at their level of detail.
  const double n = spec.near_m, f = spec.far_m;
  const double xl = (-0.5 - cs.cxr) / cs.fxr, xr = (cs.rw - 0.5 - cs.cxr) / cs.fxr;
  const double yt = (-0.5 - cs.cyr) / cs.fyr, yb = (cs.rh - 0.5 - cs.cyr) / cs.fyr;
  auto in_view = [&](const float* lo, const float* hi) {
    if (!culling) return true;
    int out[6] = {0, 0, 0, 0, 0, 0};
    for (int qd = 0; qd < 8; ++qd) {
      const Vec3 pw = {(qd & 1) ? hi[0] : lo[0], (qd & 2) ? hi[1] : lo[1],
                       (qd & 4) ? hi[2] : lo[2]};
      const Vec3 r = Apply(R_CW, pw);
      const double X = r[0] + t_CW[0], Y = r[1] + t_CW[1], Z = r[2] + t_CW[2];
      out[0] += Z<n, out[1] += Z> f;
      out[2] += X<xl * Z, out[3] += X> xr * Z;
      out[4] += Y<yt * Z, out[5] += Y> yb * Z;
    }
    for (int pl = 0; pl < 6; ++pl)
      if (out[pl] == 8) return false;
    return true;
  };
  const double fpx = std::max(cs.fxr, cs.fyr), tol = spec.lod_tolerance_px;
  struct Draw {
    double d;
    Range r;
  };
  std::vector<Draw> ground, objects, ribbon_chunks;
  for (const auto& ch : ground_chunks) {
    if (!in_view(ch.lo, ch.hi)) continue;
    const double d = BoxDistance(ch.lo, ch.hi, cam_w);
    int L = 0;
    while (culling && L + 1 < ch.levels && fpx * ch.error_m[L + 1] <= tol * std::max(d, 0.05)) ++L;
    ground.push_back({d, ch.level[L]});
  }
  for (const auto& ch : object_chunks) {
    if (!in_view(ch.lo, ch.hi)) continue;
    const double d = BoxDistance(ch.lo, ch.hi, cam_w);
    const bool lod =
        culling && ch.stems_count > 0 && fpx * ch.lod_error_m <= tol * std::max(d, 0.05);
    objects.push_back({d, lod ? ch.lod : ch.full});
    if (lod) ribbon_chunks.push_back({d, Range{ch.stems_first, ch.stems_count}});
  }
  auto nearest_first = [](const Draw& a, const Draw& b) {
    return a.d < b.d || (a.d == b.d && a.r.first < b.r.first);
  };
  std::sort(ground.begin(), ground.end(), nearest_first);
  std::sort(objects.begin(), objects.end(), nearest_first);
  std::sort(ribbon_chunks.begin(), ribbon_chunks.end(), nearest_first);
  // Ribbons of the far stems, facing this camera (both outline edges at one radius).
  ribbon_verts.clear();
  for (const Draw& dr : ribbon_chunks)
    for (uint32_t i = dr.r.first; i < dr.r.first + dr.r.count; ++i) {
      const RibbonStem& st = ribbons[i];
      Vec3 a = {static_cast<double>(st.tip[0]) - st.base[0],
                static_cast<double>(st.tip[1]) - st.base[1],
                static_cast<double>(st.tip[2]) - st.base[2]};
      const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      if (!(len > 0)) continue;
      for (auto& x : a) x /= len;
      Vec3 v = {cam_w[0] - (st.base[0] + st.tip[0]) / 2.0,
                cam_w[1] - (st.base[1] + st.tip[1]) / 2.0,
                cam_w[2] - (st.base[2] + st.tip[2]) / 2.0};
      Vec3 side = {a[1] * v[2] - a[2] * v[1], a[2] * v[0] - a[0] * v[2], a[0] * v[1] - a[1] * v[0]};
      const double sn = std::sqrt(side[0] * side[0] + side[1] * side[1] + side[2] * side[2]);
      if (!(sn > 1e-12)) continue;  // seen along its axis: a dot, skip
      for (auto& x : side) x /= sn;
      // Facing direction: the part of v perpendicular to the axis.
      Vec3 face = {side[1] * a[2] - side[2] * a[1], side[2] * a[0] - side[0] * a[2],
                   side[0] * a[1] - side[1] * a[0]};
      auto vert = [&](const float* c, double ext, double sgn) {
        ObjectVertex o;
        for (int k = 0; k < 3; ++k) {
          o.p[k] = static_cast<float>(c[k] + ext * a[k] + sgn * st.radius * side[k]);
          o.n[k] = static_cast<float>(0.8 * sgn * side[k] + 0.6 * face[k]);
        }
        o.info = st.info;
        return o;
      };
      const ObjectVertex b0 = vert(st.base, 0, -1), b1 = vert(st.base, 0, 1);
      const ObjectVertex t1 = vert(st.tip, st.radius, 1), t0 = vert(st.tip, st.radius, -1);
      for (const ObjectVertex& o : {b0, b1, t1, b0, t1, t0}) ribbon_verts.push_back(o);
    }
  stats = RenderStats{};
  stats.render_width = cs.rw, stats.render_height = cs.rh;
  stats.chunks_total = static_cast<int>(ground_chunks.size() + object_chunks.size());

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);
  GLint near_loc = -1;
  auto draw = [&](const std::vector<Draw>& list) {
    for (const Draw& dr : list) {
      if (near_loc >= 0) glUniform1i(near_loc, dr.d < kNearM ? 1 : 0);
      glDrawElements(
          GL_TRIANGLES, static_cast<GLsizei>(dr.r.count), GL_UNSIGNED_INT,
          reinterpret_cast<void*>(static_cast<uintptr_t>(dr.r.first) * sizeof(uint32_t)));
      ++stats.chunks_drawn;
      stats.triangles_drawn += dr.r.count / 3;
    }
  };
  // Objects first: they hide the ground behind them.
  SetCommonUniforms(object_prog, cs, R_CW, t_CW, cam_w);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_3D, noise_tex);
  glUniform1i(glGetUniformLocation(object_prog, "u_noise"), 1);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D_ARRAY, object_tex);
  glUniform1i(glGetUniformLocation(object_prog, "u_objtex"), 2);
  glUniform3fv(glGetUniformLocation(object_prog, "u_obj_scale"), 1, object_scale.data());
  float base[24], alt[24], jit[24], feat[8];
  for (int l = 0; l < 8; ++l) {
    for (int i = 0; i < 3; ++i) {
      base[3 * l + i] = tex.looks[l].base[i];
      alt[3 * l + i] = tex.looks[l].alt[i];
      jit[3 * l + i] = tex.looks[l].jitter[i];
    }
    feat[l] = tex.looks[l].feature_m;
  }
  glUniform3fv(glGetUniformLocation(object_prog, "u_base"), 8, base);
  glUniform3fv(glGetUniformLocation(object_prog, "u_alt"), 8, alt);
  glUniform3fv(glGetUniformLocation(object_prog, "u_jit"), 8, jit);
  glUniform1fv(glGetUniformLocation(object_prog, "u_feat"), 8, feat);
  CheckGl("object uniforms");
  glBindVertexArray(object_vao);
  draw(objects);
  if (!ribbon_verts.empty()) {
    glBindVertexArray(ribbon_vao);
    glBindBuffer(GL_ARRAY_BUFFER, ribbon_vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0,
                    static_cast<GLsizeiptr>(ribbon_verts.size() * sizeof(ObjectVertex)),
                    ribbon_verts.data());
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(ribbon_verts.size()));
    stats.triangles_drawn += ribbon_verts.size() / 3;
  }
  CheckGl("object pass");

  SetCommonUniforms(ground_prog, cs, R_CW, t_CW, cam_w);
  const GLuint G = ground_prog;
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, class_tex);
  glUniform1i(glGetUniformLocation(G, "u_class"), 0);
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D_ARRAY, ground_tex);
  glUniform1i(glGetUniformLocation(G, "u_ground"), 2);
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_2D, var_tex);
  glUniform1i(glGetUniformLocation(G, "u_var"), 3);
  glUniform4fv(glGetUniformLocation(G, "u_grid"), 1, grid_xf.data());
  glUniform4fv(glGetUniformLocation(G, "u_var_xf"), 1, var_xf.data());
  glUniform3fv(glGetUniformLocation(G, "u_ground_scale"), 1, ground_scale.data());
  glUniform3fv(glGetUniformLocation(G, "u_dry"), 3, dry_tint.data());
  glUniform1f(glGetUniformLocation(G, "u_undergrowth"),
              static_cast<float>(spec.appearance.undergrowth_shade));
  CheckGl("ground uniforms");
  glBindVertexArray(ground_vao);
  near_loc = glGetUniformLocation(G, "u_near");
  draw(ground);
  CheckGl("ground pass");

  // Sky and backdrop where nothing was drawn.
  const auto& ap = spec.appearance;
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glDisable(GL_CULL_FACE);
  glUseProgram(sky_prog);
  glUniform4f(glGetUniformLocation(sky_prog, "u_K"), static_cast<float>(cs.fxr),
              static_cast<float>(cs.fyr), static_cast<float>(cs.cxr), static_cast<float>(cs.cyr));
  glUniform1f(glGetUniformLocation(sky_prog, "u_height"), static_cast<float>(cs.rh));
  float rwc[9];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      rwc[3 * j + i] = static_cast<float>(R_WC[3 * i + j]);  // column-major
  glUniformMatrix3fv(glGetUniformLocation(sky_prog, "u_R_wc"), 1, GL_FALSE, rwc);
  float zen[3], hor[3], back[3], sun_rgb[3];
  for (int i = 0; i < 3; ++i) {
    zen[i] = static_cast<float>(ap.sky.zenith_rgb[i]);
    hor[i] = static_cast<float>(ap.sky.horizon_rgb[i]);
    back[i] = static_cast<float>(ap.sky.backdrop_rgb[i]);
    sun_rgb[i] = static_cast<float>(ap.sun.color_rgb[i] * ap.sun.irradiance);
  }
  const double saz = ap.sun.azimuth_deg * kDeg, sel = ap.sun.elevation_deg * kDeg;
  const float sun_dir[3] = {static_cast<float>(std::cos(sel) * std::cos(saz)),
                            static_cast<float>(std::cos(sel) * std::sin(saz)),
                            static_cast<float>(std::sin(sel))};
  glUniform3fv(glGetUniformLocation(sky_prog, "u_zenith"), 1, zen);
  glUniform3fv(glGetUniformLocation(sky_prog, "u_horizon"), 1, hor);
  glUniform3fv(glGetUniformLocation(sky_prog, "u_backdrop"), 1, back);
  glUniform3fv(glGetUniformLocation(sky_prog, "u_sun_dir"), 1, sun_dir);
  glUniform3fv(glGetUniformLocation(sky_prog, "u_sun_rgb"), 1, sun_rgb);
  glUniform1f(glGetUniformLocation(sky_prog, "u_treeline"),
              static_cast<float>(ap.sky.treeline_deg * kDeg));
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_3D, noise_tex);
  glUniform1i(glGetUniformLocation(sky_prog, "u_noise"), 1);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glDepthMask(GL_TRUE);
  CheckGl("sky pass");

  // Read back.
  const size_t np = static_cast<size_t>(cs.rw) * cs.rh;
  color_buf.resize(np * 4);
  class_buf.resize(np);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, cs.rw, cs.rh, GL_RGBA, GL_FLOAT, color_buf.data());
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, cs.rw, cs.rh, GL_RED_INTEGER, GL_UNSIGNED_BYTE, class_buf.data());
  CheckGl("read back");
  // Every pixel is geometry or sky, all with alpha 1: anything else means a broken render.
  for (size_t i = 0; i < np; i += 97)
    if (color_buf[4 * i + 3] != 1.0f)
      throw GlError("the camera render left pixels undrawn (neither sky nor geometry)");

  CameraFrame out;
  out.image.create(k.height, k.width, CV_8UC3);
  out.mask.create(k.height, k.width, CV_8UC3);
  out.class_index.create(k.height, k.width, CV_8U);
  const uint64_t key = core::Rng(seed, "sensors.camera.noise", noise_index).Next();
  // Rows are independent: split them over threads (the bytes do not depend on the split).
  const int nthreads = std::clamp(static_cast<int>(std::thread::hardware_concurrency()), 1, 4);
  std::vector<std::thread> pool;
  const int h = k.height;
  for (int t = 1; t < nthreads; ++t)
    pool.emplace_back([&, t] { Post(cs, key, out, h * t / nthreads, h * (t + 1) / nthreads); });
  Post(cs, key, out, 0, h / nthreads);
  for (auto& th : pool) th.join();
  return out;
}

CameraRig::CameraRig(const scenarios::Scenario& sc, const scenes::Scene& scene,
                     const scenes::Mesh& mesh, const GlContextOptions& gl)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.spec = sc.cameras;
  m.seed = sc.seed;
  const size_t nt = mesh.TriangleCount(), nv = mesh.VertexCount();
  if (nt == 0 || nv == 0) throw std::invalid_argument("CameraRig: empty mesh");
  if (mesh.normals.size() != nv || mesh.tri_class.size() != nt || mesh.tri_part.size() != nt ||
      mesh.tri_object.size() != nt)
    throw std::invalid_argument("CameraRig: inconsistent mesh arrays");
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] >= nv)
        throw std::invalid_argument("CameraRig: mesh triangle " + std::to_string(t) +
                                    " has a bad vertex index");
  m.cals = MakeCalibration(sc);
  for (int c = 0; c < 2; ++c) m.SetupCamera(c);
  m.tone_lut.resize(65536);
  const double k = sc.cameras.sensor.hdr_compression;
  for (int i = 0; i < 65536; ++i) {
    const double y = std::log1p(k * i / 65535.0) / std::log1p(k);
    m.tone_lut[i] = static_cast<uint8_t>(std::clamp(std::lround(255 * y), 0L, 255L));
  }
  m.ctx = std::make_unique<GlContext>(gl);
  m.ground_prog = Link(GroundVs().c_str(), GroundFs().c_str(), "ground");
  m.object_prog = Link(ObjectVs().c_str(), ObjectFs().c_str(), "object");
  m.sky_prog = Link(kSkyVs, kSkyFs, "sky");
  m.shadow_prog = Link(kShadowVs, kShadowFs, "shadow");
  glGenVertexArrays(1, &m.empty_vao);
  m.BuildGround(scene, mesh);
  m.BuildObjects(scene, mesh);
  m.UploadTextures(scene);
  if (m.spec.shadows) m.BuildShadowMap(mesh);
  m.EnsureFramebuffer(std::max(m.cams[0].rw, m.cams[1].rw), std::max(m.cams[0].rh, m.cams[1].rh));
}

CameraRig::~CameraRig() = default;

StopImages CameraRig::RenderStop(const VehiclePose& pose, int stop_index) {
  StopImages s;
  s.left = impl_->Render(0, pose, 2 * static_cast<uint64_t>(stop_index));
  s.right = impl_->Render(1, pose, 2 * static_cast<uint64_t>(stop_index) + 1);
  return s;
}

CameraFrame CameraRig::Render(int camera, const VehiclePose& pose, uint64_t noise_index) {
  return impl_->Render(camera, pose, noise_index);
}

const std::vector<CameraCalibration>& CameraRig::calibration() const { return impl_->cals; }

void CameraRig::set_culling_and_lod(bool on) {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->culling = on;
}

RenderStats CameraRig::last_stats() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->stats;
}

std::string CameraRig::renderer() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  impl_->ctx->MakeCurrent();
  return impl_->ctx->Renderer() + ", OpenGL " + impl_->ctx->Version();
}

}  // namespace lagr::sensors
