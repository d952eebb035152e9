#include "sim/trial.h"

#include "core/format.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "core/geometry.h"
#include "core/rng.h"
#include "sim/lagr_model.h"
#include "sim/mujoco_env.h"
#include "sim/trial_controller.h"
#include "sim/vegetation.h"

namespace lagr::sim {
namespace {

using scenarios::TerrainClass;

// Rotation matrix (row-major 3x3) -> roll, pitch, yaw (ZYX).
void Rpy(const mjtNum* R, double* roll, double* pitch, double* yaw) {
  *yaw = std::atan2(R[3], R[0]);
  *pitch = std::asin(std::clamp(-R[6], -1.0, 1.0));
  *roll = std::atan2(R[7], R[8]);
}

// Quaternion rotating +z onto unit normal n.
void QuatFromNormal(const scenes::Vec3& n, mjtNum q[4]) {
  const double c = n[2];
  const double ax = -n[1], ay = n[0];  // z x n
  const double s = std::sqrt(ax * ax + ay * ay);
  if (s < 1e-12) {
    q[0] = 1, q[1] = q[2] = q[3] = 0;
    return;
  }
  const double ang = std::atan2(s, c);
  q[0] = std::cos(ang / 2);
  q[1] = ax / s * std::sin(ang / 2);
  q[2] = ay / s * std::sin(ang / 2);
  q[3] = 0;
}

struct Ids {
  int chassis, bumper_geom, body_geom, first_trunk_geom = -1, ntrunks = 0;
  int wheel_body[2], axle_body[2], wheel_jnt_qpos[2], wheel_jnt_dof[2], susp_qpos[2];
  int wheel_geom[2], caster_geom[2], act[2];
  int wheel_proxy_mocap[2][3], wheel_proxy_geom[2][3], caster_proxy_mocap[2], caster_proxy_geom[2];
  std::vector<int> mallet_site;  // MuJoCo site of each trial.mallets entry
};

// The chassis state before a step, as the controller and the record see it.
struct PreStep {
  double roll = 0, pitch = 0, yaw = 0;
  double vw[3] = {0, 0, 0};  // free joint's world linear velocity
  double v_fwd = 0, v_lat = 0, gyro_z = 0;
  double w_body[3] = {0, 0, 0};  // free joint's angular velocity, in the body frame V
};

// The MuJoCo side of a trial: the LAGR in its locale, the terrain proxies under its wheels, the
// wheel drives and brakes, the external forces, and what one step records.
class Plant {
 public:
  Plant(const scenarios::Scenario& sc, const scenes::Scene& scene, double yaw0);
  // Places the four terrain proxies under the wheels and casters.
  void PlaceProxies();
  // Settles the vehicle on its wheels before the trial clock starts (1 s, brakes on).
  void Settle();
  PreStep ReadState() const;
  // Wheel torques for `cmd`: a speed PI per wheel, or a stiff brake lock; applied to ctrl.
  void Drive(const ControllerCommand& cmd, double torque[2]);
  // Vegetation force and the mallet bangs as xfrc_applied.
  void ApplyExternal(double t, const VegetationForce& vf, double yaw, std::vector<Event>* events);
  // Mallet `k`'s blow over the coming step as a force at its site; its event at the first.
  void ApplyMallet(size_t k, double t, std::vector<Event>* events);
  void Step() { env_->Step(); }
  // The sample of the step just taken (everything but the controller's and estimator's parts).
  StateSample Record(double t, const PreStep& pre, const double torque[2],
                     const VegetationForce& vf);
  const double* pos() const { return d_->xpos + 3 * id_.chassis; }
  // True once when a trunk first touches the bumper or body after being clear of it.
  bool TakeTrunkOnset() {
    const bool onset = trunk_touch_ && !trunk_touch_prev_;
    trunk_touch_prev_ = trunk_touch_;
    return onset;
  }
  std::array<double, 3> Pos() const { return {pos()[0], pos()[1], pos()[2]}; }
  double yaw_rate_body() const { return d_->qvel[5]; }

 private:
  const double* R() const { return d_->xmat + 9 * id_.chassis; }
  void LookUpIds(const scenes::Scene& scene);
  // Normal force pushing trunks give the body or bumper, along x of V; sets smp->veg_class.
  double TrunkPush(StateSample* smp);
  const scenarios::VehicleSpec& v_;
  const scenarios::TrialSpec& tr_;
  const scenarios::ClassParams& sc_classes_;
  const scenes::Scene& scene_;
  const double dt_;
  std::unique_ptr<MujocoEnv> env_;
  const mjModel* m_;
  mjData* d_;
  Ids id_{};
  // Where each contact element's proxy sits (the active one for wheels), for the timeline.
  double proxy_xy_[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  double integ_[2] = {0, 0};
  double brake_lock_[2] = {0, 0};  // wheel angle held by the brakes
  bool braking_[2] = {false, false};
  double wheel_angle0_[2] = {0, 0};
  double prev_axle_v_[2][3] = {{0, 0, 0}, {0, 0, 0}};
  std::vector<char> mallet_done_;  // per trial.mallets entry: its event is recorded
  bool trunk_touch_ = false, trunk_touch_prev_ = false;
  double last_normal_[2] = {0, 0};  // each wheel's normal force at the last step, N
};

Plant::Plant(const scenarios::Scenario& sc, const scenes::Scene& scene, double yaw0)
    : v_(sc.vehicle),
      tr_(sc.trial),
      sc_classes_(sc.classes),
      scene_(scene),
      dt_(sc.physics.timestep_s),
      env_(MujocoEnv::FromXml(BuildMjcf(sc, scene, StartPose{yaw0}))),
      m_(env_->model()),
      d_(env_->data()) {
  LookUpIds(scene);
}

void Plant::LookUpIds(const scenes::Scene& scene) {
  MujocoEnv* env = env_.get();
  const mjModel* m = m_;
  Ids& id = id_;
  id.chassis = env->Id(mjOBJ_BODY, names::kChassis);
  id.bumper_geom = env->Id(mjOBJ_GEOM, names::kBumper);
  id.body_geom = env->Id(mjOBJ_GEOM, names::kBodyBox);
  for (int s = 0; s < 2; ++s) {
    id.wheel_body[s] = env->Id(mjOBJ_BODY, names::kWheel[s]);
    id.axle_body[s] = env->Id(mjOBJ_BODY, names::kAxle[s]);
    const int wj = env->Id(mjOBJ_JOINT, names::kWheel[s]);
    id.wheel_jnt_qpos[s] = m->jnt_qposadr[wj];
    id.wheel_jnt_dof[s] = m->jnt_dofadr[wj];
    id.susp_qpos[s] = m->jnt_qposadr[env->Id(mjOBJ_JOINT, names::kSuspension[s])];
    id.wheel_geom[s] = env->Id(mjOBJ_GEOM, names::kWheel[s]);
    id.caster_geom[s] = env->Id(mjOBJ_GEOM, names::kCaster[s]);
    id.act[s] = env->Id(mjOBJ_ACTUATOR, names::kDrive[s]);
  }
  for (int s = 0; s < 2; ++s) {
    for (int c = 0; c < 3; ++c) {
      const std::string n = names::WheelProxyName(s, c);
      id.wheel_proxy_mocap[s][c] = m->body_mocapid[env->Id(mjOBJ_BODY, n)];
      id.wheel_proxy_geom[s][c] = env->Id(mjOBJ_GEOM, n);
    }
    id.caster_proxy_mocap[s] = m->body_mocapid[env->Id(mjOBJ_BODY, names::kCasterProxy[s])];
    id.caster_proxy_geom[s] = env->Id(mjOBJ_GEOM, names::kCasterProxy[s]);
  }
  if (!scene.trees.empty()) {
    id.first_trunk_geom = env->Id(mjOBJ_GEOM, std::string(names::kTrunkPrefix) + "0");
    id.ntrunks = static_cast<int>(scene.trees.size());
  }
  for (const auto& ms : tr_.mallets)
    id.mallet_site.push_back(env->Id(mjOBJ_SITE, "site_" + ms.site));
  mallet_done_.assign(tr_.mallets.size(), 0);
}

void Plant::PlaceProxies() {
  const auto& hf = scene_.ground;
  const auto& v = v_;
  mjData* d = d_;
  const mjtNum* R = d->xmat + 9 * id_.chassis;
  const double fx = R[0], fy = R[3];
  const double fn = std::max(1e-9, std::hypot(fx, fy));
  for (int p = 0; p < 4; ++p) {
    double cx, cy;
    if (p < 2) {
      cx = d->xpos[3 * id_.wheel_body[p]];
      cy = d->xpos[3 * id_.wheel_body[p] + 1];
    } else {
      const mjtNum* gp = d->geom_xpos + 3 * id_.caster_geom[p - 2];
      cx = gp[0], cy = gp[1];
    }
    // Tyre enveloping: the wheel rides on the ground averaged over its contact patch.
    const double L = p < 2 ? v.contact_patch_m : 0.0;
    double h = 0;
    for (int k = -1; k <= 1; ++k)
      h += hf.Height(cx + k * L / 2 * fx / fn, cy + k * L / 2 * fy / fn) / 3;
    // The plane the tyre sits on: heights across the patch and the wheel's width.
    const double span = std::max(2 * hf.cell, std::max(L, v.wheel_width_m));
    const double hx1 = hf.Height(cx + span / 2, cy), hx0 = hf.Height(cx - span / 2, cy);
    const double hy1 = hf.Height(cx, cy + span / 2), hy0 = hf.Height(cx, cy - span / 2);
    const double gx = (hx1 - hx0) / span, gy = (hy1 - hy0) / span;
    const double gn = std::sqrt(gx * gx + gy * gy + 1);
    const scenes::Vec3 n = {-gx / gn, -gy / gn, 1 / gn};
    proxy_xy_[p][0] = cx, proxy_xy_[p][1] = cy;
    int mocap;
    if (p < 2) {
      const int active = static_cast<int>(hf.GroundAt(cx, cy));
      for (int c = 0; c < 3; ++c) {
        mjtNum* parked = d->mocap_pos + 3 * id_.wheel_proxy_mocap[p][c];
        parked[0] = cx, parked[1] = cy, parked[2] = h - 5.0;
      }
      mocap = id_.wheel_proxy_mocap[p][active];
    } else {
      mocap = id_.caster_proxy_mocap[p - 2];
    }
    mjtNum* mp = d->mocap_pos + 3 * mocap;
    mp[0] = cx, mp[1] = cy, mp[2] = h;
    QuatFromNormal(n, d->mocap_quat + 4 * mocap);
  }
}

void Plant::Settle() {
  mjData* d = d_;
  // Lower the chassis so the tyres just touch.
  const int root_qpos = 0;
  d->qpos[root_qpos + 2] = scene_.ground.Height(0, 0);
  env_->Forward();
  for (int k = 0; k < static_cast<int>(1.0 / dt_); ++k) {
    PlaceProxies();
    for (int s = 0; s < 2; ++s) {
      const double w = d->qvel[id_.wheel_jnt_dof[s]];
      d->ctrl[id_.act[s]] = -std::clamp(40.0 * w, -v_.brake_torque_nm, v_.brake_torque_nm);
    }
    env_->Step();
  }
  d->time = 0;
  // Wheel angles at the start define encoder zero; keep them.
  for (int s = 0; s < 2; ++s) wheel_angle0_[s] = d->qpos[id_.wheel_jnt_qpos[s]];
}

PreStep Plant::ReadState() const {
  const mjtNum* R = this->R();
  PreStep ps;
  Rpy(R, &ps.roll, &ps.pitch, &ps.yaw);
  // Body-frame velocity: cvel is [angular, linear] at the subtree com in world orientation;
  // use the free joint's qvel (world linear velocity of the body origin, body angular rate).
  const double vxw = d_->qvel[0], vyw = d_->qvel[1], vzw = d_->qvel[2];
  ps.vw[0] = vxw, ps.vw[1] = vyw, ps.vw[2] = vzw;
  ps.v_fwd = R[0] * vxw + R[3] * vyw + R[6] * vzw;
  ps.v_lat = R[1] * vxw + R[4] * vyw + R[7] * vzw;
  ps.gyro_z = d_->qvel[5];  // free joint angular velocity is in the body frame
  for (int k = 0; k < 3; ++k) ps.w_body[k] = d_->qvel[3 + k];
  return ps;
}

void Plant::Drive(const ControllerCommand& cmd, double torque[2]) {
  const auto& v = v_;
  const double r = v.wheel_radius_m, half_track = v.wheel_track_m / 2;
  for (int s = 0; s < 2; ++s) {
    const double w = d_->qvel[id_.wheel_jnt_dof[s]];
    if (cmd.brake) {
      // Holding brake: a stiff lock on the wheel angle where it engaged.
      const double ang = d_->qpos[id_.wheel_jnt_qpos[s]];
      if (!braking_[s]) braking_[s] = true, brake_lock_[s] = ang;
      integ_[s] = 0;
      torque[s] = std::clamp(
          -v.brake_stiffness_nm_per_rad * (ang - brake_lock_[s]) - v.brake_damping_nms_per_rad * w,
          -v.brake_torque_nm, v.brake_torque_nm);
    } else {
      braking_[s] = false;
      const double ref = (cmd.v_cmd + (s == 0 ? -1 : 1) * cmd.w_cmd * half_track) / r;
      const double e = ref - w;
      const double integ_max = v.motor_max_torque_nm / std::max(1e-9, v.speed_ki_nm);
      integ_[s] = std::clamp(integ_[s] + e * dt_, -integ_max, integ_max);
      torque[s] = std::clamp(v.speed_kp_nm_s * e + v.speed_ki_nm * integ_[s],
                             -v.motor_max_torque_nm, v.motor_max_torque_nm);
    }
    d_->ctrl[id_.act[s]] = torque[s];
    // Rolling resistance of the ground under the wheel: a torque c_rr N r against its rotation
    // (smoothed through zero speed), so the motors' load and stalls feel the ground.
    const auto cls = scene_.ground.GroundAt(proxy_xy_[s][0], proxy_xy_[s][1]);
    const double crr = sc_classes_.Ground(cls).rolling_resistance;
    d_->qfrc_applied[id_.wheel_jnt_dof[s]] = -crr * last_normal_[s] * r * std::tanh(w / 0.2);
  }
}

void Plant::ApplyExternal(double t, const VegetationForce& vf, double yaw,
                          std::vector<Event>* events) {
  mjData* d = d_;
  const double* pos = this->pos();
  mju_zero(d->xfrc_applied, 6 * m_->nbody);
  {
    const double c = std::cos(yaw), s = std::sin(yaw);
    const double Fw[3] = {c * vf.force_v[0] - s * vf.force_v[1],
                          s * vf.force_v[0] + c * vf.force_v[1], 0};
    const double px = pos[0] + c * vf.point_v[0] - s * vf.point_v[1];
    const double py = pos[1] + s * vf.point_v[0] + c * vf.point_v[1];
    const double pz = pos[2] + vf.point_v[2];
    const mjtNum* com = d->xipos + 3 * id_.chassis;
    mjtNum* xf = d->xfrc_applied + 6 * id_.chassis;
    xf[0] += Fw[0], xf[1] += Fw[1];
    const double rx = px - com[0], ry = py - com[1], rz = pz - com[2];
    xf[3] += ry * Fw[2] - rz * Fw[1];
    xf[4] += rz * Fw[0] - rx * Fw[2];
    xf[5] += rx * Fw[1] - ry * Fw[0];
  }
  for (size_t k = 0; k < tr_.mallets.size(); ++k) ApplyMallet(k, t, events);
}

// The force of a half-sine blow of peak f and width w starting at 0, averaged over [a, b].
double HalfSineMean(double f, double w, double a, double b) {
  const double lo = std::clamp(a, 0.0, w), hi = std::clamp(b, 0.0, w);
  if (hi <= lo) return 0;
  return f * w / core::kPi * (std::cos(core::kPi * lo / w) - std::cos(core::kPi * hi / w)) /
         (b - a);
}

void Plant::ApplyMallet(size_t k, double t, std::vector<Event>* events) {
  const scenarios::MalletSpec& ms = tr_.mallets[k];
  const double f = HalfSineMean(ms.force_n, ms.width_s, t - ms.time_s, t + dt_ - ms.time_s);
  if (f <= 0) return;
  // The blow's direction from V to W (the chassis orientation; an axle stub only slides).
  const double n = std::hypot(ms.direction[0], ms.direction[1], ms.direction[2]);
  const mjtNum* R = this->R();
  double dir[3];
  for (int i = 0; i < 3; ++i)
    dir[i] = (R[3 * i] * ms.direction[0] + R[3 * i + 1] * ms.direction[1] +
              R[3 * i + 2] * ms.direction[2]) /
             n;
  const int site = id_.mallet_site[k], body = m_->site_bodyid[site];
  const mjtNum* p = d_->site_xpos + 3 * site;
  const mjtNum* com = d_->xipos + 3 * body;
  mjtNum* xf = d_->xfrc_applied + 6 * body;
  const double F[3] = {f * dir[0], f * dir[1], f * dir[2]};
  const double r[3] = {p[0] - com[0], p[1] - com[1], p[2] - com[2]};
  for (int i = 0; i < 3; ++i) xf[i] += F[i];
  xf[3] += r[1] * F[2] - r[2] * F[1];
  xf[4] += r[2] * F[0] - r[0] * F[2];
  xf[5] += r[0] * F[1] - r[1] * F[0];
  if (mallet_done_[k]) return;
  mallet_done_[k] = true;
  Event e{ms.time_s, "mallet", ms.site, p[0], p[1], p[2], ms.force_n};
  e.width_s = ms.width_s;
  for (int i = 0; i < 3; ++i) e.direction[i] = ms.direction[i] / n;
  events->push_back(e);
}

double Plant::TrunkPush(StateSample* smp) {
  const mjtNum* R = this->R();
  double trunk_push = 0;
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    mjtNum f6[6];
    mj_contactForce(m_, d_, c, f6);
    for (int p = 0; p < 4; ++p) {
      const int g = p < 2 ? id_.wheel_geom[p] : id_.caster_geom[p - 2];
      if (con.geom1 == g || con.geom2 == g) smp->contact[p].normal_n += static_cast<float>(f6[0]);
    }
    const bool trunk1 = id_.ntrunks && con.geom1 >= id_.first_trunk_geom &&
                        con.geom1 < id_.first_trunk_geom + id_.ntrunks;
    const bool trunk2 = id_.ntrunks && con.geom2 >= id_.first_trunk_geom &&
                        con.geom2 < id_.first_trunk_geom + id_.ntrunks;
    if ((trunk1 || trunk2) && (con.geom1 == id_.bumper_geom || con.geom2 == id_.bumper_geom ||
                               con.geom1 == id_.body_geom || con.geom2 == id_.body_geom)) {
      // Normal force along -x of V.
      const double nx = con.frame[0], ny = con.frame[1], nz = con.frame[2];
      const double along = std::abs(R[0] * nx + R[3] * ny + R[6] * nz);
      trunk_push += f6[0] * along;
      smp->veg_class = static_cast<uint8_t>(TerrainClass::kTreeBig);
    }
  }
  return trunk_push;
}

StateSample Plant::Record(double t, const PreStep& pre, const double torque[2],
                          const VegetationForce& vf) {
  const mjtNum* R = this->R();
  const double* pos = this->pos();
  const double dt = dt_;
  mjData* d = d_;
  StateSample smp;
  smp.t = t;
  smp.x = pos[0], smp.y = pos[1], smp.z = pos[2];
  smp.roll = pre.roll, smp.pitch = pre.pitch, smp.yaw = pre.yaw;
  smp.v_forward = static_cast<float>(pre.v_fwd);
  smp.v_lateral = static_cast<float>(pre.v_lat);
  smp.yaw_rate = static_cast<float>(R[8] * d->qvel[5] + R[7] * d->qvel[4] + R[6] * d->qvel[3]);
  smp.gyro_z = static_cast<float>(pre.gyro_z);
  {
    // Chassis acceleration over this step, from the free joint's world velocity, in V.
    double aw[3];
    for (int k = 0; k < 3; ++k) aw[k] = (d->qvel[k] - pre.vw[k]) / dt;
    for (int k = 0; k < 3; ++k)
      smp.acc_v[k] = static_cast<float>(R[k] * aw[0] + R[3 + k] * aw[1] + R[6 + k] * aw[2]);
    // The body's rotation, for the rigid-body acceleration at every mount site (lever arms).
    for (int k = 0; k < 3; ++k) {
      smp.omega_v[k] = static_cast<float>(d->qvel[3 + k]);
      smp.alpha_v[k] = static_cast<float>((d->qvel[3 + k] - pre.w_body[k]) / dt);
    }
    for (int s = 0; s < 2; ++s) {
      mjtNum vel[6];
      mj_objectVelocity(m_, d, mjOBJ_BODY, id_.axle_body[s], vel, 0);
      for (int k = 0; k < 3; ++k) {
        const double a = (vel[3 + k] - prev_axle_v_[s][k]) / dt;
        prev_axle_v_[s][k] = vel[3 + k];
        aw[k] = a;
      }
      for (int k = 0; k < 3; ++k)
        smp.acc_axle[s][k] = static_cast<float>(R[k] * aw[0] + R[3 + k] * aw[1] + R[6 + k] * aw[2]);
    }
  }
  for (int s = 0; s < 2; ++s) {
    smp.wheel_angle[s] = d->qpos[id_.wheel_jnt_qpos[s]] - wheel_angle0_[s];
    smp.wheel_omega[s] = static_cast<float>(d->qvel[id_.wheel_jnt_dof[s]]);
    smp.suspension[s] = static_cast<float>(d->qpos[id_.susp_qpos[s]]);
    smp.torque[s] = static_cast<float>(torque[s]);
  }
  const auto& hf = scene_.ground;
  for (int p = 0; p < 4; ++p) {
    smp.contact[p].cls = static_cast<uint8_t>(hf.GroundAt(proxy_xy_[p][0], proxy_xy_[p][1]));
    smp.contact[p].x = static_cast<float>(proxy_xy_[p][0]);
    smp.contact[p].y = static_cast<float>(proxy_xy_[p][1]);
  }
  const double trunk_push = TrunkPush(&smp);
  trunk_touch_ = trunk_push > 1.0;
  for (int s = 0; s < 2; ++s) last_normal_[s] = smp.contact[s].normal_n;
  for (int s = 0; s < 2; ++s) {
    // Slip: forward speed of the wheel centre minus its rolling speed.
    mjtNum vel[6];
    mj_objectVelocity(m_, d, mjOBJ_BODY, id_.wheel_body[s], vel, 0);
    const double vfw = R[0] * vel[3] + R[3] * vel[4] + R[6] * vel[5];
    smp.contact[s].slip_mps = static_cast<float>(smp.wheel_omega[s] * v_.wheel_radius_m - vfw);
  }
  smp.bumper_force_n = static_cast<float>(vf.bumper_push_n + trunk_push);
  smp.veg_force[0] = static_cast<float>(vf.force_v[0] - trunk_push);
  smp.veg_force[1] = static_cast<float>(vf.force_v[1]);
  if (vf.cls != kNoClass) smp.veg_class = static_cast<uint8_t>(vf.cls);
  smp.stems_bent = static_cast<uint16_t>(vf.bent);
  smp.stems_scraping = static_cast<uint16_t>(vf.scraping);
  smp.stems_entangled = static_cast<uint16_t>(vf.entangled);
  return smp;
}

// Constant-velocity part of each moving interval: the longest run where the robot's own
// speed output is within the tolerance of the commanded speed.
void MarkConstantVelocity(const scenarios::TrialSpec& tr, Timeline* tl) {
  const double dt = tl->dt;
  for (auto& mv : tl->moves) {
    double best0 = mv.t_start, best1 = mv.t_start, run0 = -1;
    const size_t i0 = static_cast<size_t>(std::llround(mv.t_start / dt));
    const size_t i1 =
        std::min(tl->samples.size(), static_cast<size_t>(std::llround(mv.t_end / dt)) + 1);
    for (size_t i = i0; i < i1; ++i) {
      const auto& s = tl->samples[i];
      const bool ok = s.v_cmd == static_cast<float>(tr.speed_mps) &&
                      std::abs(s.est_speed - tr.speed_mps) < tr.cv_tolerance_mps;
      if (ok && run0 < 0) run0 = s.t;
      if ((!ok || i + 1 == i1) && run0 >= 0) {
        const double run1 = ok ? s.t : s.t - dt;
        if (run1 - run0 > best1 - best0) best0 = run0, best1 = run1;
        run0 = -1;
      }
    }
    mv.t_cv_start = best0;
    mv.t_cv_end = best1;
  }
}

}  // namespace

double ExpectedDuration(const scenarios::Scenario& sc, const scenes::Scene& scene) {
  const auto& tr = sc.trial;
  const double drive = scene.path.length_m / tr.speed_mps +
                       scene.path.waypoints_x.size() * (tr.speed_mps / tr.accel_mps2 + 0.5);
  return tr.start_idle_s + drive + scene.path.waypoints_x.size() * (tr.stop_duration_s + 0.3) +
         tr.final_drive_m / tr.speed_mps + tr.end_idle_s + 2.0;
}

Timeline RunTrial(const scenarios::Scenario& sc, const scenes::Scene& scene, OnboardEstimator& est,
                  const ProgressFn& progress) {
  const auto& tr = sc.trial;
  const double dt = sc.physics.timestep_s;

  core::Rng start_rng(sc.seed, "sim.start_pose");
  const double yaw0 = start_rng.Normal() * sc.pose_estimate.start_yaw_std_deg * core::kPi / 180;
  Plant plant(sc, scene, yaw0);
  est.Reset(yaw0);
  plant.Settle();

  VegetationModel veg(sc, scene);
  Timeline tl;
  tl.dt = dt;
  const int64_t max_steps = static_cast<int64_t>(tr.max_duration_s / dt);
  tl.samples.reserve(static_cast<size_t>(ExpectedDuration(sc, scene) / dt * 1.3));
  const double t_expected = ExpectedDuration(sc, scene);
  TrialController ctl(tr, scene.path.waypoints_x, dt);
  double travelled = 0;  // signed: a pull-back reduces it
  bool first_contact = false;

  for (int64_t step = 0;; ++step) {
    const double t = step * dt;
    if (step > max_steps)
      throw std::runtime_error(
          "trial exceeded trial.max_duration_s = " + core::FormatNumber(tr.max_duration_s) +
          " s (phase " + PhaseName(ctl.phase()) + ", driven " +
          core::FormatNumber(core::RoundTo(travelled, 2)) + " m)");
    if (progress && step % 2000 == 0) progress(t, t_expected);

    plant.PlaceProxies();
    const PreStep pre = plant.ReadState();
    travelled += pre.v_fwd * dt;

    // The robot's low-level software, on its own estimate.
    ControllerInput in;
    in.t = t;
    in.est_x = est.x(), in.est_y = est.y(), in.est_yaw = est.yaw();
    in.est_speed = est.speed();
    in.true_v_forward = pre.v_fwd;
    in.true_pos = plant.Pos();
    const ControllerCommand cmd = ctl.Command(in, &tl);
    double torque[2];
    plant.Drive(cmd, torque);

    const PlanarPose pp{plant.pos()[0], plant.pos()[1], pre.yaw};
    const VegetationForce vf = veg.Update(t, pp, travelled, pre.v_fwd, &tl.events);
    plant.ApplyExternal(t, vf, pre.yaw, &tl.events);
    plant.Step();

    StateSample smp = plant.Record(t, pre, torque, vf);
    const Phase phase = ctl.phase();
    smp.phase = phase;
    smp.v_cmd = static_cast<float>(ctl.v_cmd());
    smp.waypoint = static_cast<int8_t>(std::min(ctl.waypoint(), 127));
    if (!first_contact && smp.veg_class != kNoClass &&
        static_cast<TerrainClass>(smp.veg_class) == scene.above_ground &&
        (phase == Phase::kFinalDrive || phase == Phase::kBraking || phase == Phase::kDone)) {
      first_contact = true;
      tl.t_first_contact = t;
      const double* pos = plant.pos();
      tl.events.push_back({t, "first_contact",
                           std::string(scenarios::ClassName(scene.above_ground)), pos[0], pos[1],
                           pos[2], smp.bumper_force_n});
    }
    if (plant.TakeTrunkOnset()) {
      // The bumper meets a trunk: its closing speed sets the impact (sensors' trunk_impact).
      const double* pos = plant.pos();
      tl.events.push_back(
          {t, "trunk_impact", "treeBig", pos[0], pos[1], pos[2], std::max(0.0, pre.v_fwd)});
    }
    ctl.OnBumper(t, smp.bumper_force_n, plant.Pos(), &tl);

    // The estimator sees this step's gyro and encoders.
    const double ang[2] = {smp.wheel_angle[0], smp.wheel_angle[1]};
    est.Update(step, plant.yaw_rate_body(), ang);
    smp.est_x = est.x(), smp.est_y = est.y(), smp.est_yaw = est.yaw();
    smp.est_speed = static_cast<float>(est.speed());
    tl.samples.push_back(smp);

    if (ctl.Finished(t, est.speed(), pre.v_fwd, plant.Pos(), &tl)) break;
  }

  MarkConstantVelocity(tr, &tl);
  if (progress) progress(t_expected, t_expected);
  return tl;
}

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kIdle:
      return "idle";
    case Phase::kMoving:
      return "moving";
    case Phase::kStopped:
      return "stopped";
    case Phase::kFinalDrive:
      return "final_drive";
    case Phase::kBraking:
      return "braking";
    case Phase::kDone:
      return "done";
  }
  return "?";
}

}  // namespace lagr::sim
