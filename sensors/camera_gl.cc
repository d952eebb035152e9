#include "sensors/camera_gl.h"

#include <cstdio>
#include <string>

#include "sensors/gl_context.h"

namespace lagr::sensors::camera_gl {
namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

GLuint LinkGroundProgram() { return Link(GroundVs().c_str(), GroundFs().c_str(), "ground"); }
GLuint LinkObjectProgram() { return Link(ObjectVs().c_str(), ObjectFs().c_str(), "object"); }
GLuint LinkSkyProgram() { return Link(kSkyVs, kSkyFs, "sky"); }
GLuint LinkShadowProgram() { return Link(kShadowVs, kShadowFs, "shadow"); }

std::array<float, 16> Mat4(const core::Mat3& R, const core::Vec3& t) {
  return {static_cast<float>(R[0]), static_cast<float>(R[3]), static_cast<float>(R[6]), 0.f,
          static_cast<float>(R[1]), static_cast<float>(R[4]), static_cast<float>(R[7]), 0.f,
          static_cast<float>(R[2]), static_cast<float>(R[5]), static_cast<float>(R[8]), 0.f,
          static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]), 1.f};
}

}  // namespace lagr::sensors::camera_gl
