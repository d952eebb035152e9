#include "sensors/camera.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/geometry.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "sensors/camera_impl.h"

// The camera rig: calibration, the per-frame render passes (frustum culling and levels of detail
// over the GPU scene of camera_scene.cc, sky, read-back) and the post-processing of
// camera_post.cc. The renderer's state is CameraRig::Impl (camera_impl.h).

namespace lagr::sensors {
namespace {

using core::Apply;
using core::Mul;
using core::Rx;
using core::Ry;
using core::Rz;
using core::Transpose;
using scenarios::CameraSpec;
using scenarios::CameraUnitSpec;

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
// The render passes.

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
  camera_gl::CheckFramebuffer("camera render");
  fbo_w = w, fbo_h = h;
}

void CameraRig::Impl::SetCommonUniforms(GLuint P, const CamSetup& cs, const Mat3& R_CW,
                                        const Vec3& t_CW, const Vec3& cam_w) {
  glUseProgram(P);
  const auto view = camera_gl::Mat4(R_CW, t_CW);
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

// Chunks in the view frustum, nearest first, at their level of detail.
DrawLists CameraRig::Impl::ChooseDraws(const CamSetup& cs, const View& view) const {
  const Mat3& R_CW = view.R_CW;
  const Vec3& t_CW = view.t_CW;
  const Vec3& cam_w = view.cam_w;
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
  DrawLists lists;
  std::vector<Draw>& ground = lists.ground;
  std::vector<Draw>& objects = lists.objects;
  std::vector<Draw>& ribbon_chunks = lists.ribbon_chunks;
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
  return lists;
}

// Ribbons of the far stems, facing the camera at cam_w (both outline edges at one radius).
void CameraRig::Impl::BuildRibbons(const std::vector<Draw>& ribbon_chunks, const Vec3& cam_w) {
  ribbon_verts.clear();
  for (const Draw& dr : ribbon_chunks)
    for (uint32_t i = dr.r.first; i < dr.r.first + dr.r.count; ++i) {
      const RibbonStem& st = ribbons[i];
      Vec3 a = {static_cast<double>(st.tip[0]) - st.base[0],
                static_cast<double>(st.tip[1]) - st.base[1],
                static_cast<double>(st.tip[2]) - st.base[2]};
      const double len = core::Norm(a);
      if (!(len > 0)) continue;
      for (auto& x : a) x /= len;
      Vec3 v = {cam_w[0] - (st.base[0] + st.tip[0]) / 2.0,
                cam_w[1] - (st.base[1] + st.tip[1]) / 2.0,
                cam_w[2] - (st.base[2] + st.tip[2]) / 2.0};
      Vec3 side = core::Cross(a, v);
      const double sn = core::Norm(side);
      if (!(sn > 1e-12)) continue;  // seen along its axis: a dot, skip
      for (auto& x : side) x /= sn;
      // Facing direction: the part of v perpendicular to the axis.
      const Vec3 face = core::Cross(side, a);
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
}

// The object and ground passes (objects first: they hide the ground behind them).
void CameraRig::Impl::DrawGeometry(const CamSetup& cs, const View& view, const DrawLists& lists) {
  const Mat3& R_CW = view.R_CW;
  const Vec3& t_CW = view.t_CW;
  const Vec3& cam_w = view.cam_w;
  const std::vector<Draw>& ground = lists.ground;
  const std::vector<Draw>& objects = lists.objects;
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
}

// Sky and backdrop where nothing was drawn.
void CameraRig::Impl::DrawSky(const CamSetup& cs, const View& view) {
  const Mat3& R_WC = view.R_WC;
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
}

// Reads the render back into color_buf and class_buf.
void CameraRig::Impl::ReadBack(const CamSetup& cs) {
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
}

CameraFrame CameraRig::Impl::Render(int c, const VehiclePose& pose, uint64_t noise_index) {
  if (c < 0 || c > 1)
    throw std::invalid_argument("CameraRig::Render: camera must be 0 (left) or 1 (right)");
  std::lock_guard<std::mutex> lock(mu);
  ctx->MakeCurrent();
  const CamSetup& cs = cams[c];
  const CameraCalibration& k = cs.cal;
  // W -> C.
  const Mat3 R_WV = pose.R();
  const Mat3 R_CW = Mul(k.R_CV, Transpose(R_WV));
  const Vec3 Rp = Apply(R_CW, {pose.x, pose.y, pose.z});
  const Vec3 t_CW = {k.t_CV[0] - Rp[0], k.t_CV[1] - Rp[1], k.t_CV[2] - Rp[2]};
  const Mat3 R_WC = Transpose(R_CW);
  const Vec3 q = Apply(R_WC, t_CW);
  const View view{R_CW, R_WC, t_CW, {-q[0], -q[1], -q[2]}};

  EnsureFramebuffer(cs.rw, cs.rh);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, cs.rw, cs.rh);
  // Only depth: the sky pass writes colour and class wherever no geometry did.
  const float one = 1.0f;
  glClearBufferfv(GL_DEPTH, 0, &one);
  CheckGl("clear");

  const DrawLists lists = ChooseDraws(cs, view);
  BuildRibbons(lists.ribbon_chunks, view.cam_w);
  DrawGeometry(cs, view, lists);
  DrawSky(cs, view);
  ReadBack(cs);

  CameraFrame out;
  out.image.create(k.height, k.width, CV_8UC3);
  out.mask.create(k.height, k.width, CV_8UC3);
  out.class_index.create(k.height, k.width, CV_8U);
  const uint64_t key = core::Rng(seed, "sensors.camera.noise", noise_index).Next();
  // Rows are independent: split them over threads (the bytes do not depend on the split).
  const int nthreads = std::min(core::ResolveThreads(0), 4);
  const int h = k.height;
  core::ParallelFor(nthreads, nthreads, [&](int64_t t, int) {
    Post(cs, key, out, static_cast<int>(h * t / nthreads),
         static_cast<int>(h * (t + 1) / nthreads));
  });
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
  m.tone_lut = MakeToneLut(sc.cameras.sensor.hdr_compression);
  m.ctx = std::make_unique<GlContext>(gl);
  m.ground_prog = camera_gl::LinkGroundProgram();
  m.object_prog = camera_gl::LinkObjectProgram();
  m.sky_prog = camera_gl::LinkSkyProgram();
  m.shadow_prog = camera_gl::LinkShadowProgram();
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
