#pragma once
// The vehicle of the scenario language (scenario.h's `vehicle:`): its mount sites, its mass,
// drivetrain, suspension and tyres, and the body boxes every consumer agrees on. All in the
// vehicle frame V: origin at the centre of the front wheel axle projected on the ground, x
// forward, y left, z up (SPEC.md §3).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenarios/config_io.h"

namespace lagr::scenarios {

/// A named point on the vehicle where a sensor can be mounted. A scenario's `vehicle.mounts`
/// merges by name with the defaults (core::MergedByName).
struct MountSite {
  static constexpr bool kMergeByName = true;
  std::string name;
  std::string body = "chassis";
  std::string structure = "chassis";
  Vec3 pos_m = {0, 0, 0};
  bool remove = false;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name,
            {"site name, referenced by sensor suites; a default's name changes only the keys "
             "given",
             "",
             {},
             true});
    v.Field("remove", remove, {"true: drop the default mount of this name"});
    v.Field("body", body, {"rigid part it moves with: chassis, axle_left or axle_right"});
    v.Field(
        "structure", structure,
        {"structural vibration path to it: axle (before the suspension), chassis, bumper or mast"});
    v.Field("pos_m", pos_m, {"position in the vehicle frame V at rest", "m"});
    v.Require(body == "chassis" || body == "axle_left" || body == "axle_right", "body",
              "must be chassis, axle_left or axle_right; got '" + body + "'");
    v.Require(structure == "axle" || structure == "chassis" || structure == "bumper" ||
                  structure == "mast",
              "structure", "must be axle, chassis, bumper or mast; got '" + structure + "'");
  }
};

/// The LAGR vehicle. No published mass or suspension values exist; these are estimates for a
/// LAGR-sized differential-drive robot (SIGNALS.md §2), all in the vehicle frame V.
struct VehicleSpec {
  double chassis_mass_kg = 58.0;
  double axle_mass_kg = 2.5;
  double wheel_mass_kg = 3.0;
  double chassis_front_x_m = 0.22;
  double chassis_rear_x_m = -0.80;
  double chassis_width_m = 0.56;
  Vec2 chassis_z_m = {0.16, 0.62};
  double wheel_radius_m = 0.195;
  double wheel_width_m = 0.09;
  double wheel_track_m = 0.66;
  double caster_x_m = -0.72;
  double caster_track_m = 0.46;
  double caster_radius_m = 0.08;
  double bumper_front_x_m = 0.42;
  double bumper_depth_m = 0.06;
  double bumper_width_m = 0.62;
  Vec2 bumper_z_m = {0.10, 0.36};
  double mast_x_m = -0.30;
  double mast_height_m = 1.25;
  double suspension_stiffness_n_per_m = 15000.0;
  double suspension_damping_ns_per_m = 500.0;
  double suspension_travel_m = 0.03;
  double tyre_stiffness_n_per_m = 60000.0;
  double tyre_damping_ratio = 0.3;
  double tyre_mass_kg = 1.0;
  double contact_patch_m = 0.05;
  double motor_max_torque_nm = 10.0;
  double brake_torque_nm = 60.0;
  double brake_stiffness_nm_per_rad = 2000.0;
  double brake_damping_nms_per_rad = 40.0;
  double speed_kp_nm_s = 40.0;
  double speed_ki_nm = 120.0;
  std::vector<MountSite> mounts = DefaultMounts();
  static std::vector<MountSite> DefaultMounts();
  template <class V>
  void Visit(V& v) {
    v.Field("chassis_mass_kg", chassis_mass_kg,
            {"sprung mass incl. mast and sensors", "kg", Between(5, 1000)});
    v.Field("axle_mass_kg", axle_mass_kg,
            {"unsprung mass of each front axle stub (excl. wheel)", "kg", Positive()});
    v.Field("wheel_mass_kg", wheel_mass_kg, {"mass of each driven wheel", "kg", Positive()});
    v.Field("chassis_front_x_m", chassis_front_x_m, {"front face of the body box", "m"});
    v.Field("chassis_rear_x_m", chassis_rear_x_m, {"rear face of the body box", "m"});
    v.Field("chassis_width_m", chassis_width_m, {"body box width", "m", Positive()});
    v.Field("chassis_z_m", chassis_z_m, {"[bottom, top] of the body box", "m", Positive()});
    v.Field("wheel_radius_m", wheel_radius_m, {"driven wheel radius", "m", Between(0.05, 1)});
    v.Field("wheel_width_m", wheel_width_m, {"driven wheel width", "m", Positive()});
    v.Field("wheel_track_m", wheel_track_m,
            {"front wheel track = footprint width", "m", Between(0.2, 3)});
    v.Field("caster_x_m", caster_x_m, {"x of the rear caster axles", "m"});
    v.Field("caster_track_m", caster_track_m,
            {"lateral distance between casters", "m", Positive()});
    v.Field("caster_radius_m", caster_radius_m, {"caster wheel radius", "m", Positive()});
    v.Field("bumper_front_x_m", bumper_front_x_m, {"front face of the bumper", "m", Positive()});
    v.Field("bumper_depth_m", bumper_depth_m, {"bumper thickness along x", "m", Positive()});
    v.Field("bumper_width_m", bumper_width_m, {"bumper width", "m", Positive()});
    v.Field("bumper_z_m", bumper_z_m, {"[bottom, top] of the bumper", "m", Positive()});
    v.Field("mast_x_m", mast_x_m, {"x of the sensor mast", "m"});
    v.Field("mast_height_m", mast_height_m, {"height of the mast top", "m", Positive()});
    v.Field("suspension_stiffness_n_per_m", suspension_stiffness_n_per_m,
            {"front suspension spring per wheel", "N/m", Positive()});
    v.Field("suspension_damping_ns_per_m", suspension_damping_ns_per_m,
            {"front suspension damper per wheel", "N s/m", NonNegative()});
    v.Field("suspension_travel_m", suspension_travel_m,
            {"suspension travel each way", "m", Positive()});
    v.Field("tyre_stiffness_n_per_m", tyre_stiffness_n_per_m,
            {"radial tyre stiffness", "N/m", Positive()});
    v.Field("tyre_damping_ratio", tyre_damping_ratio,
            {"damping ratio of the tyre's own radial mode (hub on the tyre, suspension aside); "
             "the wheel-hop mode also has the suspension's damping",
             "", Between(0.01, 2)});
    v.Field("tyre_mass_kg", tyre_mass_kg,
            {"mass of each tyre (tread and carcass) below its radial compliance; part of "
             "wheel_mass_kg",
             "kg", Positive()});
    v.Require(tyre_mass_kg < wheel_mass_kg, "tyre_mass_kg", "must be < wheel_mass_kg");
    v.Field("contact_patch_m", contact_patch_m,
            {"tyre contact-patch length; the wheel rides on the terrain averaged over it", "m",
             Between(0, 0.3)});
    v.Field("motor_max_torque_nm", motor_max_torque_nm,
            {"peak drive torque per wheel", "N m", Positive()});
    v.Field("brake_torque_nm", brake_torque_nm,
            {"holding brake torque per wheel", "N m", Positive()});
    v.Field("brake_stiffness_nm_per_rad", brake_stiffness_nm_per_rad,
            {"holding brake's lock on the wheel angle (stiff enough to hold on a slope, stable at "
             "1 ms)",
             "N m/rad", Positive()});
    v.Field("brake_damping_nms_per_rad", brake_damping_nms_per_rad,
            {"holding brake's damping", "N m s/rad", NonNegative()});
    v.Field("speed_kp_nm_s", speed_kp_nm_s,
            {"wheel-speed loop proportional gain", "N m s/rad", Positive()});
    v.Field("speed_ki_nm", speed_ki_nm,
            {"wheel-speed loop integral gain", "N m/rad", NonNegative()});
    v.Field("mounts", mounts,
            {"named sensor mount sites; merges by name with the defaults (an entry with a "
             "default's name changes the keys it gives, a new name adds a site, remove: true drops "
             "one)"});
    for (size_t i = 0; i < mounts.size(); ++i) {
      const auto& p = mounts[i].pos_m;
      const bool inside = p[0] >= chassis_rear_x_m - 0.1 && p[0] <= bumper_front_x_m + 0.05 &&
                          std::abs(p[1]) <= wheel_track_m / 2 + wheel_width_m && p[2] >= 0.0 &&
                          p[2] <= mast_height_m + 0.3;
      v.Require(inside, ("mounts[" + mounts[i].name + "].pos_m").c_str(),
                "mount site '" + mounts[i].name + "' lies outside the vehicle (x in [" +
                    FormatNumber(chassis_rear_x_m - 0.1) + ", " +
                    FormatNumber(bumper_front_x_m + 0.05) +
                    "], |y| <= " + FormatNumber(wheel_track_m / 2 + wheel_width_m) + ", z in [0, " +
                    FormatNumber(mast_height_m + 0.3) + "] m)");
    }
    v.Require(chassis_rear_x_m < chassis_front_x_m, "chassis_rear_x_m",
              "must be < chassis_front_x_m");
    v.Require(chassis_z_m[0] < chassis_z_m[1], "chassis_z_m", "bottom must be < top");
    v.Require(bumper_z_m[0] < bumper_z_m[1], "bumper_z_m", "bottom must be < top");
    v.Require(bumper_front_x_m - bumper_depth_m >= chassis_front_x_m - 1e-9, "bumper_front_x_m",
              "the bumper must sit ahead of the body box (bumper_front_x_m - bumper_depth_m >= "
              "chassis_front_x_m)");
    v.Require(bumper_front_x_m > wheel_radius_m, "bumper_front_x_m",
              "must be ahead of the front wheels (> wheel_radius_m)");
    v.Require(caster_x_m < 0 && caster_x_m > chassis_rear_x_m - 0.3, "caster_x_m",
              "must be behind the front axle and under the body");
    v.Require(wheel_track_m > chassis_width_m, "wheel_track_m",
              "wheels sit outside the body: must be > chassis_width_m");
    for (size_t i = 0; i < mounts.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (mounts[j].name == mounts[i].name) {
          const std::string key = "mounts[" + mounts[i].name + "].name";
          v.Require(false, key.c_str(), "duplicate mount name '" + mounts[i].name + "'");
          break;
        }
  }
};

/// A named solid part of the vehicle, an axis-aligned box in V (m).
struct VehicleBox {
  const char* name;
  core::Box box;
};

/// The vehicle's body as the four boxes every consumer agrees on (the MuJoCo geoms in
/// sim/lagr_model.cc, the lidar's self-occlusion, the camera and lidar mount checks), in this
/// order: "body box" (the chassis), "bumper", "left wheel", "right wheel" (each wheel's bounding
/// box, from the ground to twice its radius).
inline std::array<VehicleBox, 4> VehicleBodyBoxes(const VehicleSpec& veh) {
  const double hw = veh.chassis_width_m / 2, bw = veh.bumper_width_m / 2;
  const double wt = veh.wheel_track_m / 2, ww = veh.wheel_width_m / 2, wr = veh.wheel_radius_m;
  return {{
      {"body box",
       {{veh.chassis_rear_x_m, -hw, veh.chassis_z_m[0]},
        {veh.chassis_front_x_m, hw, veh.chassis_z_m[1]}}},
      {"bumper",
       {{veh.bumper_front_x_m - veh.bumper_depth_m, -bw, veh.bumper_z_m[0]},
        {veh.bumper_front_x_m, bw, veh.bumper_z_m[1]}}},
      {"left wheel", {{-wr, wt - ww, 0}, {wr, wt + ww, 2 * wr}}},
      {"right wheel", {{-wr, -wt - ww, 0}, {wr, -wt + ww, 2 * wr}}},
  }};
}

}  // namespace lagr::scenarios
