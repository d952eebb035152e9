#include "sim/lagr_model.h"

#include <cmath>
#include <sstream>

#include "core/geometry.h"

namespace lagr::sim {

std::string names::WheelProxyName(int side, int ground_class) {
  return std::string(side == 0 ? "proxy_wheel_left_" : "proxy_wheel_right_") +
         std::string(scenarios::ClassName(static_cast<scenarios::TerrainClass>(ground_class)));
}

namespace {

struct Xml {
  std::ostringstream s;
  Xml() { s.precision(10); }
};

}  // namespace

std::string BuildMjcf(const scenarios::Scenario& sc, const scenes::Scene& scene,
                      const StartPose& start) {
  const auto& v = sc.vehicle;
  const double r = v.wheel_radius_m;
  const double half_track = v.wheel_track_m / 2;
  const double g = 9.81;
  // Unsprung mass per wheel and the static load on each front wheel (share of the chassis
  // weight carried by the front axle from the lever arms of the casters and the centre of mass).
  const double m_unsprung = v.axle_mass_kg + v.wheel_mass_kg;
  const double com_x = 0.5 * (v.chassis_front_x_m + v.chassis_rear_x_m) + 0.05;
  const double front_share = std::clamp(1.0 - com_x / v.caster_x_m, 0.1, 0.9);
  const double front_load = v.chassis_mass_kg * g * front_share / 2;
  // Pre-load the suspension spring so the chassis rests at its nominal height.
  const double sag = front_load / v.suspension_stiffness_n_per_m;
  // The tyre's radial compliance as a slide joint between the hub (axle and wheel less the
  // tyre) and the tyre, whose contact with the ground is stiff; the spring is pre-loaded with
  // the static load so the wheel centre rests at the wheel radius.
  const double m_hub = m_unsprung - v.tyre_mass_kg;
  const double tyre_load = front_load + m_hub * g;
  const double tyre_damping =
      2 * v.tyre_damping_ratio * std::sqrt(v.tyre_stiffness_n_per_m * m_hub);
  // The tyre-ground contact: a critically damped reference of time constant 2 steps, given as
  // direct stiffness and damping (negative solref), at a constant impedance of 0.9. It holds the
  // tyre at the ground (static penetration ~0.4 mm, stiffness ~0.5 MN/m in series with the
  // tyre's 60 kN/m). Positive solref (timeconst, dampratio) at the same values halved the hub's
  // damping at 2 ms steps, and an impedance of 0.99 left ~6 um of penetration that the ring-down
  // lifted off (tests/sim/tyre_contact_test.cc, docs/proprio_model.md).
  const double tc = 2.0 * sc.physics.timestep_s;
  const double tc_caster = std::max(0.02, 2.0 * sc.physics.timestep_s);

  Xml x;
  auto& o = x.s;
  o << "<mujoco model=\"lagr_" << scene.locale_id << "\">\n";
  o << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  o << "  <option timestep=\"" << sc.physics.timestep_s << "\" iterations=\""
    << sc.physics.solver_iterations << "\" gravity=\"0 0 -" << g << "\"/>\n";
  o << "  <size njmax=\"400\" nconmax=\"100\"/>\n";
  o << "  <visual><global offwidth=\"720\" offheight=\"487\"/></visual>\n";
  o << "  <worldbody>\n";
  o << "    <light directional=\"true\" pos=\"0 0 10\" dir=\"0.3 0.2 -1\"/>\n";
  auto proxy = [&](const std::string& name) {
    o << "    <body name=\"" << name << "\" mocap=\"true\" pos=\"0 0 -5\">"
      << "<geom name=\"" << name
      << "\" type=\"plane\" size=\"0.3 0.3 0.05\" contype=\"0\" conaffinity=\"0\""
      << " group=\"3\" rgba=\"0.5 0.5 0.5 0.2\"/></body>\n";
  };
  for (int s = 0; s < 2; ++s)
    for (int c = 0; c < 3; ++c) proxy(names::WheelProxyName(s, c));
  for (int s = 0; s < 2; ++s) proxy(names::kCasterProxy[s]);
  for (size_t i = 0; i < scene.trees.size(); ++i) {
    const auto& t = scene.trees[i];
    o << "    <geom name=\"" << names::kTrunkPrefix << i << "\" type=\"capsule\" fromto=\""
      << t.base[0] << " " << t.base[1] << " " << t.base[2] << " " << t.base[0] << " " << t.base[1]
      << " " << t.base[2] + t.trunk_height << "\" size=\"" << t.trunk_radius
      << "\" contype=\"0\" conaffinity=\"1\" rgba=\"0.35 0.25 0.15 1\"/>\n";
  }
  const double cy = std::cos(start.yaw_rad / 2), sy = std::sin(start.yaw_rad / 2);
  o << "    <body name=\"" << names::kChassis << "\" pos=\"0 0 " << scene.ground.Height(0, 0)
    << "\" quat=\"" << cy << " 0 0 " << sy << "\">\n";
  o << "      <freejoint name=\"root\"/>\n";
  // The body box and the bumper as every other consumer sees them (scenarios::VehicleBodyBoxes).
  const auto boxes = scenarios::VehicleBodyBoxes(v);
  const core::Box& body = boxes[0].box;
  const core::Box& bumper = boxes[1].box;
  const double bx = 0.5 * (body.hi[0] + body.lo[0]);
  const double hx = 0.5 * (body.hi[0] - body.lo[0]);
  const double hy = body.hi[1];
  const double hz = 0.5 * (body.hi[2] - body.lo[2]);
  const double bz = 0.5 * (body.hi[2] + body.lo[2]);
  const double m = v.chassis_mass_kg;
  o << "      <inertial pos=\"" << com_x << " 0 " << bz - 0.05 << "\" mass=\"" << m
    << "\" diaginertia=\"" << m / 3 * (hy * hy + hz * hz) << " " << m / 3 * (hx * hx + hz * hz)
    << " " << m / 3 * (hx * hx + hy * hy) << "\"/>\n";
  o << "      <geom name=\"" << names::kBodyBox << "\" type=\"box\" pos=\"" << bx << " 0 " << bz
    << "\" size=\"" << hx << " " << hy << " " << hz
    << "\" contype=\"1\" conaffinity=\"0\" mass=\"0\" rgba=\"0.15 0.15 0.18 1\"/>\n";
  // Half the depth from the spec, not (hi - lo) / 2: front - (front - depth) need not round
  // back to depth.
  const double bbx = bumper.hi[0] - v.bumper_depth_m / 2;
  const double bbz = 0.5 * (bumper.lo[2] + bumper.hi[2]);
  o << "      <geom name=\"" << names::kBumper << "\" type=\"box\" pos=\"" << bbx << " 0 " << bbz
    << "\" size=\"" << v.bumper_depth_m / 2 << " " << bumper.hi[1] << " "
    << 0.5 * (bumper.hi[2] - bumper.lo[2])
    << "\" contype=\"1\" conaffinity=\"0\" mass=\"0\" rgba=\"0.8 0.6 0.1 1\"/>\n";
  o << "      <geom name=\"mast\" type=\"cylinder\" fromto=\"" << v.mast_x_m << " 0 "
    << v.chassis_z_m[1] << " " << v.mast_x_m << " 0 " << v.mast_height_m
    << "\" size=\"0.03\" contype=\"0\" conaffinity=\"0\" mass=\"0\" rgba=\"0.3 0.3 0.3 1\"/>\n";
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1 : -1;
    o << "      <geom name=\"" << names::kCaster[s] << "\" type=\"sphere\" size=\""
      << v.caster_radius_m << "\" pos=\"" << v.caster_x_m << " " << side * v.caster_track_m / 2
      << " " << v.caster_radius_m << "\" contype=\"0\" conaffinity=\"0\" mass=\"0\"/>\n";
  }
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? 1 : -1;
    o << "      <body name=\"" << names::kAxle[s] << "\" pos=\"0 " << side * half_track << " " << r
      << "\">\n";
    o << "        <joint name=\"" << names::kSuspension[s]
      << "\" type=\"slide\" axis=\"0 0 1\" stiffness=\"" << v.suspension_stiffness_n_per_m
      << "\" springref=\"" << -sag << "\" damping=\"" << v.suspension_damping_ns_per_m
      << "\" range=\"" << -v.suspension_travel_m << " " << v.suspension_travel_m << "\"/>\n";
    o << "        <inertial pos=\"0 0 0\" mass=\""
      << v.axle_mass_kg + v.wheel_mass_kg - v.tyre_mass_kg
      << "\" diaginertia=\"0.01 0.01 0.01\"/>\n";
    for (const auto& site : v.mounts) {
      if (site.body != names::kAxle[s]) continue;
      o << "        <site name=\"site_" << site.name << "\" pos=\"" << site.pos_m[0] << " "
        << site.pos_m[1] - side * half_track << " " << site.pos_m[2] - r << "\" size=\"0.02\"/>\n";
    }
    o << "        <body name=\"" << names::kWheel[s] << "\">\n";
    o << "          <joint name=\"" << names::kTyre[s]
      << "\" type=\"slide\" axis=\"0 0 1\" stiffness=\"" << v.tyre_stiffness_n_per_m
      << "\" springref=\"" << -tyre_load / v.tyre_stiffness_n_per_m << "\" damping=\""
      << tyre_damping << "\"/>\n";
    o << "          <joint name=\"" << names::kWheel[s] << "\" type=\"hinge\" axis=\"0 1 0\"/>\n";
    // The whole wheel's spin inertia turns with the tyre; its mass is split across the spring.
    const double iw = 0.5 * v.wheel_mass_kg * r * r;
    o << "          <inertial pos=\"0 0 0\" mass=\"" << v.tyre_mass_kg << "\" diaginertia=\""
      << iw / 2 << " " << iw << " " << iw / 2 << "\"/>\n";
    o << "          <geom name=\"" << names::kWheel[s] << "\" type=\"sphere\" size=\"" << r
      << "\" contype=\"0\" conaffinity=\"0\" mass=\"0\" rgba=\"0.1 0.1 0.1 1\"/>\n";
    o << "        </body>\n";
    o << "      </body>\n";
  }
  for (const auto& site : v.mounts) {
    if (site.body != "chassis") continue;
    o << "      <site name=\"site_" << site.name << "\" pos=\"" << site.pos_m[0] << " "
      << site.pos_m[1] << " " << site.pos_m[2] << "\" size=\"0.02\"/>\n";
  }
  o << "      <site name=\"bumper_center\" pos=\"" << v.bumper_front_x_m << " 0 " << bbz
    << "\" size=\"0.02\"/>\n";
  o << "    </body>\n";
  o << "  </worldbody>\n";
  o << "  <contact>\n";
  for (int s = 0; s < 2; ++s) {
    for (int c = 0; c < 3; ++c) {
      const double fric = sc.classes.Ground(static_cast<scenarios::TerrainClass>(c)).friction;
      o << "    <pair geom1=\"" << names::kWheel[s] << "\" geom2=\"" << names::WheelProxyName(s, c)
        << "\" condim=\"3\" friction=\"" << fric << " " << fric
        << " 0.005 0.0001 0.0001\" solref=\"" << -1 / (tc * tc) << " " << -2 / tc
        << "\" solimp=\"0.9 0.9 0.001\"/>\n";
    }
    o << "    <pair geom1=\"" << names::kCaster[s] << "\" geom2=\"" << names::kCasterProxy[s]
      << "\" condim=\"1\" solref=\"" << tc_caster << " 1\"/>\n";
  }
  o << "  </contact>\n";
  o << "  <actuator>\n";
  for (int s = 0; s < 2; ++s)
    o << "    <motor name=\"" << names::kDrive[s] << "\" joint=\"" << names::kWheel[s]
      << "\" gear=\"1\" ctrlrange=\"" << -v.brake_torque_nm << " " << v.brake_torque_nm << "\"/>\n";
  o << "  </actuator>\n";
  o << "</mujoco>\n";
  return o.str();
}

}  // namespace lagr::sim
