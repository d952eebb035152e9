#include "sim/trial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/lagr_model.h"
#include "sim/mujoco_env.h"
#include "sim/vegetation.h"
#include "core/rng.h"

namespace lagr::sim {
namespace {

using scenarios::TerrainClass;
constexpr double kPi = 3.14159265358979323846;
// Brake lock gains (N m/rad, N m s/rad): stiff enough to hold on a slope, stable at 1 ms.
constexpr double kBrakeStiffness = 2000.0;
constexpr double kBrakeDamping = 40.0;

double WrapAngle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}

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
};

}  // namespace

double ExpectedDuration(const scenarios::Scenario& sc, const scenes::Scene& scene) {
  const auto& tr = sc.trial;
  const double drive = scene.path.length_m / tr.speed_mps +
                      scene.path.waypoints_x.size() * (tr.speed_mps / tr.accel_mps2 + 0.5);
  return tr.start_idle_s + drive + scene.path.waypoints_x.size() * (tr.stop_duration_s + 0.3) +
         tr.final_drive_m / tr.speed_mps + tr.end_idle_s + 2.0;
}

Timeline RunTrial(const scenarios::Scenario& sc, const scenes::Scene& scene,
                  OnboardEstimator& est, const ProgressFn& progress) {
  const auto& v = sc.vehicle;
  const auto& tr = sc.trial;
  const double dt = sc.physics.timestep_s;
  const double r = v.wheel_radius_m;
  const double half_track = v.wheel_track_m / 2;

  core::Rng start_rng(sc.seed, "sim.start_pose");
  const double yaw0 = start_rng.Normal() * sc.pose_estimate.start_yaw_std_deg * kPi / 180;
  auto env = MujocoEnv::FromXml(BuildMjcf(sc, scene, StartPose{yaw0}));
  const mjModel* m = env->model();
  mjData* d = env->data();

  Ids id{};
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
  // Where each contact element's proxy sits (the active one for wheels), for the timeline.
  double proxy_xy[4][2] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  if (!scene.trees.empty()) {
    id.first_trunk_geom = env->Id(mjOBJ_GEOM, std::string(names::kTrunkPrefix) + "0");
    id.ntrunks = static_cast<int>(scene.trees.size());
  }

  const auto& hf = scene.ground;
  // Places the four terrain proxies under the wheels and casters.
  auto place_proxies = [&]() {
    const mjtNum* R = d->xmat + 9 * id.chassis;
    const double fx = R[0], fy = R[3];
    const double fn = std::max(1e-9, std::hypot(fx, fy));
    for (int p = 0; p < 4; ++p) {
      double cx, cy;
      if (p < 2) {
        cx = d->xpos[3 * id.wheel_body[p]];
        cy = d->xpos[3 * id.wheel_body[p] + 1];
      } else {
        const mjtNum* gp = d->geom_xpos + 3 * id.caster_geom[p - 2];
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
      proxy_xy[p][0] = cx, proxy_xy[p][1] = cy;
      int mocap;
      if (p < 2) {
        const int active = static_cast<int>(hf.GroundAt(cx, cy));
        for (int c = 0; c < 3; ++c) {
          mjtNum* parked = d->mocap_pos + 3 * id.wheel_proxy_mocap[p][c];
          parked[0] = cx, parked[1] = cy, parked[2] = h - 5.0;
        }
        mocap = id.wheel_proxy_mocap[p][active];
      } else {
        mocap = id.caster_proxy_mocap[p - 2];
      }
      mjtNum* mp = d->mocap_pos + 3 * mocap;
      mp[0] = cx, mp[1] = cy, mp[2] = h;
      QuatFromNormal(n, d->mocap_quat + 4 * mocap);
    }
  };

  // Settle the vehicle on its wheels before the trial clock starts.
  est.Reset(yaw0);
  {
    // Lower the chassis so the tyres just touch.
    const int root_qpos = 0;
    d->qpos[root_qpos + 2] = hf.Height(0, 0);
    env->Forward();
    for (int k = 0; k < static_cast<int>(1.0 / dt); ++k) {
      place_proxies();
      for (int s = 0; s < 2; ++s) {
        const double w = d->qvel[id.wheel_jnt_dof[s]];
        d->ctrl[id.act[s]] = -std::clamp(40.0 * w, -v.brake_torque_nm, v.brake_torque_nm);
      }
      env->Step();
    }
    d->time = 0;
    // Wheel angles at the start define encoder zero; keep them.
  }

  VegetationModel veg(sc, scene);
  Timeline tl;
  tl.dt = dt;
  const int64_t max_steps = static_cast<int64_t>(tr.max_duration_s / dt);
  tl.samples.reserve(static_cast<size_t>(ExpectedDuration(sc, scene) / dt * 1.3));
  const double t_expected = ExpectedDuration(sc, scene);

  Phase phase = Phase::kIdle;
  int wp = 0;  // waypoint being driven to
  const int nwp = static_cast<int>(scene.path.waypoints_x.size());
  double v_cmd = 0, phase_t0 = 0, rest_since = -1, travelled = 0, final_start_x = 0;
  double final_est_start = 0, stall_since = -1;
  double integ[2] = {0, 0};
  double brake_lock[2] = {0, 0};  // wheel angle held by the brakes
  bool braking[2] = {false, false};
  const double wheel_angle0[2] = {d->qpos[id.wheel_jnt_qpos[0]], d->qpos[id.wheel_jnt_qpos[1]]};
  double prev_axle_v[2][3] = {{0, 0, 0}, {0, 0, 0}};
  MovingInterval cur_move;
  bool in_move = false;
  double mallet_t[2] = {tr.mallet_time_s, tr.mallet_time_s + 0.5};
  const char* mallet_site[2] = {"bumper-suite", "axle-suite"};
  bool mallet_done[2] = {false, false};
  bool first_contact = false;
  double done_since = -1;

  auto start_move = [&](double t, int to) {
    in_move = true;
    cur_move = MovingInterval{};
    cur_move.index = static_cast<int>(tl.moves.size());
    cur_move.to_waypoint = to;
    cur_move.t_start = t;
  };
  auto end_move = [&](double t) {
    if (!in_move) return;
    cur_move.t_end = t;
    tl.moves.push_back(cur_move);
    in_move = false;
  };

  for (int64_t step = 0;; ++step) {
    const double t = step * dt;
    if (step > max_steps)
      throw std::runtime_error("trial exceeded trial.max_duration_s = " +
                               std::to_string(tr.max_duration_s) + " s");
    if (progress && step % 2000 == 0) progress(t, t_expected);

    place_proxies();
    const mjtNum* R = d->xmat + 9 * id.chassis;
    const mjtNum* pos = d->xpos + 3 * id.chassis;
    double roll, pitch, yaw;
    Rpy(R, &roll, &pitch, &yaw);
    // Body-frame velocity: cvel is [angular, linear] at the subtree com in world orientation;
    // use the free joint's qvel (world linear velocity of the body origin, body angular rate).
    const double vxw = d->qvel[0], vyw = d->qvel[1], vzw = d->qvel[2];
    const double v_fwd = R[0] * vxw + R[3] * vyw + R[6] * vzw;
    const double v_lat = R[1] * vxw + R[4] * vyw + R[7] * vzw;
    const double gyro_z = d->qvel[5];  // free joint angular velocity is in the body frame
    travelled += v_fwd * dt;  // signed: a pull-back reduces it

    const double speed_est = est.speed();
    const double ex = est.x(), ey = est.y(), eyaw = est.yaw();

    // --- Controller (the robot's low-level software, on its own estimate) ---
    bool brake = false;
    double w_cmd = 0;
    switch (phase) {
      case Phase::kIdle:
        brake = true;
        if (t >= tr.start_idle_s) {
          phase = nwp > 0 ? Phase::kMoving : Phase::kFinalDrive;
          phase_t0 = t;
          v_cmd = 0;
          tl.events.push_back({t, "start", "", pos[0], pos[1], pos[2], 0});
          start_move(t, nwp > 0 ? 0 : -1);
          if (nwp == 0) final_start_x = pos[0], final_est_start = ex;
        }
        break;
      case Phase::kMoving:
      case Phase::kFinalDrive: {
        const double target =
            phase == Phase::kMoving ? scene.path.waypoints_x[wp] : final_est_start + tr.final_drive_m;
        const double remaining = target - ex;
        double vc = std::min({tr.speed_mps, v_cmd + tr.accel_mps2 * dt,
                              std::sqrt(2 * tr.accel_mps2 * std::max(0.0, remaining))});
        if (remaining <= 0.002) vc = 0;
        v_cmd = std::max(0.0, vc);
        const double psi_d = -std::atan(tr.lateral_kp * ey);
        w_cmd = std::clamp(tr.heading_kp * WrapAngle(psi_d - eyaw), -0.5, 0.5) *
                std::min(1.0, v_cmd / tr.speed_mps);
        if (v_cmd == 0) {
          brake = true;
          if (phase == Phase::kMoving) {
            phase = Phase::kStopped;
            phase_t0 = t;
            rest_since = -1;
          } else {
            phase = Phase::kDone;
            tl.end_reason = "distance";
            tl.events.push_back({t, "final_distance", "", pos[0], pos[1], pos[2], 0});
          }
        }
        if (phase == Phase::kFinalDrive) {
          // Stall: commanded forward but the robot's speed output stays near zero.
          if (t - phase_t0 > 1.0 && speed_est < tr.stall_speed_mps) {
            if (stall_since < 0) stall_since = t;
            if (t - stall_since >= tr.stall_time_s) {
              phase = Phase::kDone;
              tl.end_reason = "stall";
              tl.events.push_back({t, "stall", "", pos[0], pos[1], pos[2], speed_est});
              brake = true;
            }
          } else {
            stall_since = -1;
          }
          if (phase == Phase::kFinalDrive &&
              t - phase_t0 > tr.final_drive_m / tr.speed_mps + 15.0) {
            phase = Phase::kDone;
            tl.end_reason = "timeout";
            tl.events.push_back({t, "timeout", "", pos[0], pos[1], pos[2], 0});
            brake = true;
          }
        }
        break;
      }
      case Phase::kStopped:
        brake = true;
        if (rest_since < 0 && std::abs(speed_est) < 0.01) {
          rest_since = t;
          end_move(t);
          tl.events.push_back({t, "arrive", std::to_string(wp), pos[0], pos[1], pos[2], ex});
        }
        if (rest_since >= 0 && t - rest_since >= tr.stop_duration_s) {
          tl.stops.push_back({wp, rest_since, t});
          ++wp;
          v_cmd = 0;
          phase_t0 = t;
          if (wp < nwp) {
            phase = Phase::kMoving;
            start_move(t, wp);
          } else {
            phase = Phase::kFinalDrive;
            final_start_x = pos[0];
            final_est_start = ex;
            start_move(t, -1);
          }
        }
        break;
      case Phase::kBraking:
        brake = true;
        if (std::abs(speed_est) < 0.01 && std::abs(v_fwd) < 0.01) phase = Phase::kDone;
        break;
      case Phase::kDone:
        brake = true;
        break;
    }

    // Wheel torques: speed PI per wheel, or the brakes.
    double torque[2];
    for (int s = 0; s < 2; ++s) {
      const double w = d->qvel[id.wheel_jnt_dof[s]];
      if (brake) {
        // Holding brake: a stiff lock on the wheel angle where it engaged.
        const double ang = d->qpos[id.wheel_jnt_qpos[s]];
        if (!braking[s]) braking[s] = true, brake_lock[s] = ang;
        integ[s] = 0;
        torque[s] = std::clamp(-kBrakeStiffness * (ang - brake_lock[s]) - kBrakeDamping * w,
                               -v.brake_torque_nm, v.brake_torque_nm);
      } else {
        braking[s] = false;
        const double ref = (v_cmd + (s == 0 ? -1 : 1) * w_cmd * half_track) / r;
        const double e = ref - w;
        integ[s] = std::clamp(integ[s] + e * dt, -v.motor_max_torque_nm / std::max(1e-9, v.speed_ki_nm),
                              v.motor_max_torque_nm / std::max(1e-9, v.speed_ki_nm));
        torque[s] = std::clamp(v.speed_kp_nm_s * e + v.speed_ki_nm * integ[s], -v.motor_max_torque_nm,
                               v.motor_max_torque_nm);
      }
      d->ctrl[id.act[s]] = torque[s];
    }

    // --- External forces: vegetation, mallet bangs ---
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    PlanarPose pp{pos[0], pos[1], yaw};
    const VegetationForce vf = veg.Update(t, pp, travelled, v_fwd, &tl.events);
    {
      const double c = std::cos(yaw), s = std::sin(yaw);
      const double Fw[3] = {c * vf.force_v[0] - s * vf.force_v[1], s * vf.force_v[0] + c * vf.force_v[1], 0};
      const double px = pos[0] + c * vf.point_v[0] - s * vf.point_v[1];
      const double py = pos[1] + s * vf.point_v[0] + c * vf.point_v[1];
      const double pz = pos[2] + vf.point_v[2];
      const mjtNum* com = d->xipos + 3 * id.chassis;
      mjtNum* xf = d->xfrc_applied + 6 * id.chassis;
      xf[0] += Fw[0], xf[1] += Fw[1];
      const double rx = px - com[0], ry = py - com[1], rz = pz - com[2];
      xf[3] += ry * Fw[2] - rz * Fw[1];
      xf[4] += rz * Fw[0] - rx * Fw[2];
      xf[5] += rx * Fw[1] - ry * Fw[0];
    }
    for (int k = 0; k < 2; ++k) {
      if (t >= mallet_t[k] && t < mallet_t[k] + 0.002) {
        // A rubber-mallet bang: a 2 ms, 300 N downward blow on the suite.
        mjtNum* xf = d->xfrc_applied + 6 * (k == 0 ? id.chassis : id.axle_body[0]);
        xf[2] -= 300.0;
        if (!mallet_done[k]) {
          mallet_done[k] = true;
          tl.events.push_back({t, "mallet", mallet_site[k], pos[0], pos[1], pos[2], 300.0});
        }
      }
    }

    env->Step();

    // --- Record ---
    StateSample smp;
    smp.t = t;
    smp.x = pos[0], smp.y = pos[1], smp.z = pos[2];
    smp.roll = roll, smp.pitch = pitch, smp.yaw = yaw;
    smp.v_forward = static_cast<float>(v_fwd);
    smp.v_lateral = static_cast<float>(v_lat);
    smp.yaw_rate = static_cast<float>(R[8] * d->qvel[5] + R[7] * d->qvel[4] + R[6] * d->qvel[3]);
    smp.gyro_z = static_cast<float>(gyro_z);
    {
      // Chassis acceleration over this step, from the free joint's world velocity, in V.
      double aw[3];
      const double vw[3] = {vxw, vyw, vzw};
      for (int k = 0; k < 3; ++k) aw[k] = (d->qvel[k] - vw[k]) / dt;
      for (int k = 0; k < 3; ++k)
        smp.acc_v[k] = static_cast<float>(R[k] * aw[0] + R[3 + k] * aw[1] + R[6 + k] * aw[2]);
      for (int s = 0; s < 2; ++s) {
        mjtNum vel[6];
        mj_objectVelocity(m, d, mjOBJ_BODY, id.axle_body[s], vel, 0);
        for (int k = 0; k < 3; ++k) {
          const double a = (vel[3 + k] - prev_axle_v[s][k]) / dt;
          prev_axle_v[s][k] = vel[3 + k];
          aw[k] = a;
        }
        for (int k = 0; k < 3; ++k)
          smp.acc_axle[s][k] = static_cast<float>(R[k] * aw[0] + R[3 + k] * aw[1] + R[6 + k] * aw[2]);
      }
    }
    for (int s = 0; s < 2; ++s) {
      smp.wheel_angle[s] = d->qpos[id.wheel_jnt_qpos[s]] - wheel_angle0[s];
      smp.wheel_omega[s] = static_cast<float>(d->qvel[id.wheel_jnt_dof[s]]);
      smp.suspension[s] = static_cast<float>(d->qpos[id.susp_qpos[s]]);
      smp.torque[s] = static_cast<float>(torque[s]);
    }
    for (int p = 0; p < 4; ++p) {
      smp.contact[p].cls = static_cast<uint8_t>(hf.GroundAt(proxy_xy[p][0], proxy_xy[p][1]));
      smp.contact[p].x = static_cast<float>(proxy_xy[p][0]);
      smp.contact[p].y = static_cast<float>(proxy_xy[p][1]);
    }
    double trunk_push = 0;
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      mjtNum f6[6];
      mj_contactForce(m, d, c, f6);
      for (int p = 0; p < 4; ++p) {
        const int g = p < 2 ? id.wheel_geom[p] : id.caster_geom[p - 2];
        if (con.geom1 == g || con.geom2 == g) smp.contact[p].normal_n += static_cast<float>(f6[0]);
      }
      const bool trunk1 = id.ntrunks && con.geom1 >= id.first_trunk_geom &&
                          con.geom1 < id.first_trunk_geom + id.ntrunks;
      const bool trunk2 = id.ntrunks && con.geom2 >= id.first_trunk_geom &&
                          con.geom2 < id.first_trunk_geom + id.ntrunks;
      if ((trunk1 || trunk2) && (con.geom1 == id.bumper_geom || con.geom2 == id.bumper_geom ||
                                 con.geom1 == id.body_geom || con.geom2 == id.body_geom)) {
        // Normal force along -x of V.
        const double nx = con.frame[0], ny = con.frame[1], nz = con.frame[2];
        const double along = std::abs(R[0] * nx + R[3] * ny + R[6] * nz);
        trunk_push += f6[0] * along;
        smp.veg_class = static_cast<uint8_t>(TerrainClass::kTreeBig);
      }
    }
    for (int s = 0; s < 2; ++s) {
      // Slip: forward speed of the wheel centre minus its rolling speed.
      mjtNum vel[6];
      mj_objectVelocity(m, d, mjOBJ_BODY, id.wheel_body[s], vel, 0);
      const double vf = R[0] * vel[3] + R[3] * vel[4] + R[6] * vel[5];
      smp.contact[s].slip_mps = static_cast<float>(smp.wheel_omega[s] * r - vf);
    }
    smp.bumper_force_n = static_cast<float>(vf.bumper_push_n + trunk_push);
    smp.veg_force[0] = static_cast<float>(vf.force_v[0] - trunk_push);
    smp.veg_force[1] = static_cast<float>(vf.force_v[1]);
    if (vf.cls != kNoClass) smp.veg_class = static_cast<uint8_t>(vf.cls);
    smp.stems_bent = static_cast<uint16_t>(vf.bent);
    smp.stems_scraping = static_cast<uint16_t>(vf.scraping);
    smp.stems_entangled = static_cast<uint16_t>(vf.entangled);
    smp.phase = phase;
    smp.v_cmd = static_cast<float>(v_cmd);
    smp.waypoint = static_cast<int8_t>(std::min(wp, 127));

    if (!first_contact && smp.veg_class != kNoClass &&
        static_cast<TerrainClass>(smp.veg_class) == scene.above_ground &&
        (phase == Phase::kFinalDrive || phase == Phase::kBraking || phase == Phase::kDone)) {
      first_contact = true;
      tl.t_first_contact = t;
      tl.events.push_back({t, "first_contact", std::string(scenarios::ClassName(scene.above_ground)),
                           pos[0], pos[1], pos[2], smp.bumper_force_n});
    }
    if (phase == Phase::kFinalDrive && smp.bumper_force_n > tr.bumper_threshold_n) {
      phase = Phase::kBraking;
      tl.end_reason = "bumper";
      tl.events.push_back({t, "bumper_hit", "", pos[0], pos[1], pos[2], smp.bumper_force_n});
    }

    // The estimator sees this step's gyro and encoders.
    const double ang[2] = {smp.wheel_angle[0], smp.wheel_angle[1]};
    est.Update(step, d->qvel[5], ang);
    smp.est_x = est.x(), smp.est_y = est.y(), smp.est_yaw = est.yaw();
    smp.est_speed = static_cast<float>(est.speed());
    tl.samples.push_back(smp);

    if (phase == Phase::kDone) {
      if (done_since < 0 && std::abs(est.speed()) < 0.01 && std::abs(v_fwd) < 0.01) {
        done_since = t;
        tl.t_rest = t;
        end_move(t);
        tl.final_drive_m = pos[0] - final_start_x;
        tl.events.push_back({t, "end", tl.end_reason, pos[0], pos[1], pos[2], tl.final_drive_m});
      }
      if (done_since >= 0 && t - done_since >= tr.end_idle_s) break;
    }
  }

  // Constant-velocity part of each moving interval: the longest run where the robot's own
  // speed output is within the tolerance of the commanded speed.
  for (auto& mv : tl.moves) {
    double best0 = mv.t_start, best1 = mv.t_start, run0 = -1;
    const size_t i0 = static_cast<size_t>(std::llround(mv.t_start / dt));
    const size_t i1 = std::min(tl.samples.size(), static_cast<size_t>(std::llround(mv.t_end / dt)) + 1);
    for (size_t i = i0; i < i1; ++i) {
      const auto& s = tl.samples[i];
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
  if (progress) progress(t_expected, t_expected);
  return tl;
}

const char* PhaseName(Phase p) {
  switch (p) {
    case Phase::kIdle: return "idle";
    case Phase::kMoving: return "moving";
    case Phase::kStopped: return "stopped";
    case Phase::kFinalDrive: return "final_drive";
    case Phase::kBraking: return "braking";
    case Phase::kDone: return "done";
  }
  return "?";
}

}  // namespace lagr::sim
