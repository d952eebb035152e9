#pragma once
// Configuration of the wobbler lidar (SPEC.md §5; thesis §3.3, §4.1): the scan head, its
// roll + pitch mechanism, ranging and returns, and the reflectivity of each class.
// Owned by the lidar model (sensors/lidar.h); every number has a documented default and unit.
//
// Frames (sensors/lidar.h has the formulas). The wobbler frame M sits at the lidar's mount site
// (VehicleSpec::mounts; origin between the roll and pitch motor axes), turned on it by
//   R_VM = Rz(yaw) * Ry(pitch) * Rx(roll)   from rpy_deg = [roll, pitch, yaw],
// so [0, 0, 0] is level and facing V's x; pitch > 0 tilts it nose down, yaw > 0 turns it left.
// The mechanism turns the scan head S on M by R_MS(t) = Rx(roll(t)) * Ry(pitch(t)) with
//   roll(t) = roll_amplitude * sin(2 pi t / period + phase),
//   pitch(t) = pitch_amplitude * cos(2 pi t / period + phase),
// so the scan plane's normal circles once per period (t on the robot clock). The scan plane is
// S's x-y plane, scan_plane_offset_m above M's origin along S's z; beam angle 0 is S's x
// (forward), positive to the left.
//
// Datasheet numbers (SICK LMS151 / LMS1xx operating instructions): 270 deg at 0.25 or 0.5 deg,
// 25 or 50 Hz; range 0.5-50 m, 18 m at 10 % remission; statistical error 12 mm typical (1
// sigma); beam diameter 8 mm at the front screen growing by 15 mrad (0.86 deg); two echoes.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "core/geometry.h"
#include "scenarios/config_io.h"

namespace lagr::scenarios {

/// The SICK LMS151 scan head.
struct LidarScannerSpec {
  double fov_deg = 270.0;
  double resolution_deg = 0.5;
  double scan_rate_hz = 50.0;
  double range_min_m = 0.8;
  double range_max_m = 50.0;
  double range_noise_m = 0.012;
  double divergence_mrad = 15.0;
  double aperture_m = 0.008;
  int beam_samples = 7;
  int max_returns = 2;
  double echo_separation_m = 0.6;
  double detection_reflectivity = 0.10;
  double detection_range_m = 18.0;
  template <class V>
  void Visit(V& v) {
    v.Field("fov_deg", fov_deg,
            {"angular width of the planar fan, centred on the scan head's forward axis (LMS151: "
             "270)",
             "deg", Range{0, 360, true, false}});
    v.Field("resolution_deg", resolution_deg,
            {"angle between neighbouring beams (LMS151: 0.25 or 0.5); the fan holds "
             "fov_deg / resolution_deg + 1 beams",
             "deg", Range{0, 10, true, false}});
    v.Field("scan_rate_hz", scan_rate_hz,
            {"mirror revolutions (scans) per second (LMS151: 25 or 50); scan k starts at robot "
             "time k / scan_rate_hz and the beams of a scan fire in order of angle, from -fov/2 "
             "(right) to +fov/2 (left), at one mirror revolution per scan",
             "Hz", Range{0, 200, true, false}});
    v.Field(
        "range_min_m", range_min_m,
        {"shortest range reported (LMS151 datasheet: 0.5 m; SPEC.md uses 0.8 m)", "m", Positive()});
    v.Field("range_max_m", range_max_m, {"longest range reported (LMS151: 50 m)", "m", Positive()});
    v.Field("range_noise_m", range_noise_m,
            {"standard deviation of the range error (LMS1xx statistical error: 12 mm typical)", "m",
             Between(0, 1)});
    v.Field("divergence_mrad", divergence_mrad,
            {"full-angle beam divergence: the spot's diameter is aperture_m + range * divergence "
             "(LMS1xx: 15 mrad)",
             "mrad", Between(0, 200)});
    v.Field("aperture_m", aperture_m,
            {"beam diameter at the front screen (LMS1xx: 8 mm)", "m", Between(0, 0.1)});
    v.Field("beam_samples", beam_samples,
            {"rays traced across each beam's spot (1 = the beam axis only); partly covered "
             "spots give weaker, mixed or split echoes",
             "", Between(1, 64)});
    v.Field("max_returns", max_returns,
            {"echoes reported per beam: 1 = the first; 2 = the first and the last (LMS151 "
             "evaluates two echoes)",
             "", Between(1, 2)});
    v.Field("echo_separation_m", echo_separation_m,
            {"surfaces closer together along a beam than this merge into one echo at their "
             "power-weighted mean range (a pulse of about 4 ns)",
             "m", Positive()});
    v.Field("detection_reflectivity", detection_reflectivity,
            {"with detection_range_m, the detection threshold: an echo is reported when its "
             "power reaches that of a whole spot on a Lambertian target of this reflectivity at "
             "normal incidence at detection_range_m",
             "", Range{0, 1, true, false}});
    v.Field("detection_range_m", detection_range_m,
            {"see detection_reflectivity (LMS151: 18 m at 10 % remission)", "m", Positive()});
    v.Require(range_min_m < range_max_m, "range_max_m",
              "must be > range_min_m (" + FormatNumber(range_min_m) + " m)");
    if (fov_deg > 0 && resolution_deg > 0) {
      const double steps = fov_deg / resolution_deg;
      v.Require(std::abs(steps - std::round(steps)) < 1e-6, "resolution_deg",
                "fov_deg (" + FormatNumber(fov_deg) +
                    " deg) must be a whole number of resolution_deg steps");
    }
  }
};

/// The roll + pitch mechanism (NREC wobbler).
struct WobblerSpec {
  double period_s = 3.0;
  double roll_amplitude_deg = 30.0;
  double pitch_amplitude_deg = 30.0;
  double phase_deg = 0.0;
  double scan_plane_offset_m = 0.05;
  template <class V>
  void Visit(V& v) {
    v.Field("period_s", period_s,
            {"one revolution of the scan plane's normal (thesis: 3 s, one revolution per stop)",
             "s", Between(0.1, 60)});
    v.Field("roll_amplitude_deg", roll_amplitude_deg,
            {"amplitude of the roll motion about the wobbler's x axis", "deg", Between(0, 60)});
    v.Field("pitch_amplitude_deg", pitch_amplitude_deg,
            {"amplitude of the pitch motion, 90 deg out of phase with the roll", "deg",
             Between(0, 60)});
    v.Field("phase_deg", phase_deg, {"mechanism phase at robot time 0", "deg", Between(-360, 360)});
    v.Field("scan_plane_offset_m", scan_plane_offset_m,
            {"distance from the wobbler origin (between the motor axes) to the scan plane, along "
             "the scan head's z",
             "m", Between(-0.3, 0.3)});
  }
};

/// Near-infrared (905 nm) Lambertian reflectivity of each class's surfaces. Green leaves are
/// bright in the near infrared (about 0.45), dry leaves and bark less, asphalt dark.
struct LidarReflectivitySpec {
  double grass = 0.45;
  double grass_leaves = 0.38;
  double pavement = 0.15;
  double veg_soft = 0.45;
  double bramble = 0.30;
  double bush = 0.45;
  double tree_big = 0.35;
  template <class V>
  void Visit(V& v) {
    const Range r{0, 1, true, false};
    v.Field("grass", grass, {"grass", "", r});
    v.Field("grass-leaves", grass_leaves, {"dead leaves on grass", "", r});
    v.Field("pavement", pavement, {"asphalt or concrete", "", r});
    v.Field("vegSoft", veg_soft, {"soft vegetation stems", "", r});
    v.Field("bramble", bramble, {"bramble canes", "", r});
    v.Field("bush", bush, {"bush foliage and core", "", r});
    v.Field("treeBig", tree_big, {"trunks and canopies", "", r});
  }
  /// The reflectivity of class `c`.
  double Of(TerrainClass c) const {
    switch (c) {
      case TerrainClass::kGrass:
        return grass;
      case TerrainClass::kGrassLeaves:
        return grass_leaves;
      case TerrainClass::kPavement:
        return pavement;
      case TerrainClass::kVegSoft:
        return veg_soft;
      case TerrainClass::kBramble:
        return bramble;
      case TerrainClass::kBush:
        return bush;
      case TerrainClass::kTreeBig:
        return tree_big;
    }
    return 0.0;
  }
};

/// Gaps in foliage: the fraction of the rays meeting a bush's foliage or a tree's canopy that
/// pass through it (each ray of a beam passes or not, drawn from the seed).
struct FoliageTransmissionSpec {
  double bush = 0.25;
  double tree_big = 0.5;
  template <class V>
  void Visit(V& v) {
    v.Field("bush", bush, {"bush foliage lobes", "", Between(0, 1)});
    v.Field("treeBig", tree_big, {"tree canopies", "", Between(0, 1)});
  }
};

struct LidarSpec {
  bool enabled = true;
  std::string site = "lidar";
  std::array<double, 3> rpy_deg = {0.0, 15.0, 0.0};
  double window_s = 3.0;
  LidarScannerSpec scanner;
  WobblerSpec wobbler;
  LidarReflectivitySpec reflectivity;
  FoliageTransmissionSpec foliage_transmission;
  template <class V>
  void Visit(V& v) {
    v.Field("enabled", enabled, {"scan at every stop and write lidar/stop_NNN.ply"});
    v.Field("site", site, {"mount site in vehicle.mounts: the wobbler's origin"});
    v.Field(
        "rpy_deg", rpy_deg,
        {"[roll, pitch, yaw] of the wobbler on its site, R_VM = Rz(yaw) Ry(pitch) Rx(roll); "
         "pitch > 0 = nose down. The default 15 deg nose down with the 30 deg wobble sweeps "
         "the forward beam from 45 deg down (the ground 1 m ahead of the front axle) to 15 deg up, "
         "covering the cameras' view",
         "deg", Between(-180, 180)});
    v.Field("window_s", window_s,
            {"each stop's cloud: the scans that start within this window centred on the stop's "
             "midpoint (thesis: 3 s)",
             "s", Range{0, 60, true, false}});
    v.Field("scanner", scanner, {"the SICK LMS151 scan head"});
    v.Field("wobbler", wobbler, {"the roll + pitch mechanism"});
    v.Field("reflectivity", reflectivity, {"near-infrared reflectivity per class"});
    v.Field("foliage_transmission", foliage_transmission, {"gaps in foliage"});
    v.Require(window_s >= wobbler.period_s - 1e-9, "window_s",
              "must hold one whole wobbler revolution (>= wobbler.period_s = " +
                  FormatNumber(wobbler.period_s) + " s)");
  }
};

/// Cross-checks of the lidar against the vehicle and the procedure (called from
/// Scenario::Visit): the site must exist (when the scenario has no `lidar` section and the vehicle
/// no such site, the vehicle carries no lidar: sensors/lidar.h HasLidar); the wobbler origin and
/// the scan plane's centre must lie outside the body box, bumper and wheels; the scan centre (beam
/// angle 0 with the mechanism at rest) must not point into them; the window must fit in a stop.
/// `Vehicle` is scenarios::VehicleSpec, `Trial` scenarios::TrialSpec.
template <class V, class Vehicle, class Trial>
void CheckLidarMount(V& v, const LidarSpec& l, const Vehicle& veh, const Trial& trial) {
  if (!l.enabled) return;
  v.Require(l.window_s <= trial.stop_duration_s + 1e-9, "lidar.window_s",
            "must fit in a stop (<= trial.stop_duration_s = " +
                FormatNumber(trial.stop_duration_s) + " s)");
  int mount = -1;
  for (size_t i = 0; i < veh.mounts.size(); ++i)
    if (veh.mounts[i].name == l.site) mount = static_cast<int>(i);
  if (mount < 0) {
    // A vehicle written without the site carries no lidar unless the lidar section asks for one.
    if (!v.Given("lidar")) return;
    std::string all;
    for (const auto& m : veh.mounts) all += (all.empty() ? "" : ", ") + m.name;
    v.Require(false, "lidar.site",
              "unknown mount site '" + l.site +
                  "' (vehicle.mounts: " + (all.empty() ? std::string("none") : all) + ")");
    return;
  }
  const auto boxes = VehicleBodyBoxes(veh);
  using core::kDeg;
  // Columns of R_VM = Rz(yaw) Ry(pitch) Rx(roll): M's x (forward) and z (up) in V.
  const core::Mat3 r_vm = core::Rpy(l.rpy_deg[0] * kDeg, l.rpy_deg[1] * kDeg, l.rpy_deg[2] * kDeg);
  const core::Vec3 fwd = {r_vm[0], r_vm[3], r_vm[6]};
  const core::Vec3 up = {r_vm[2], r_vm[5], r_vm[8]};
  const core::Vec3& p = veh.mounts[mount].pos_m;
  const double o = l.wobbler.scan_plane_offset_m;
  const core::Vec3 head = {p[0] + o * up[0], p[1] + o * up[1], p[2] + o * up[2]};
  const std::string mkey = "vehicle.mounts[" + veh.mounts[mount].name + "].pos_m";
  const std::string rkey = v.Given("lidar") ? "lidar.rpy_deg" : mkey;
  for (const auto& b : boxes) {
    if (b.box.Contains(p) || b.box.Contains(head)) {
      v.Require(false, mkey.c_str(),
                "the lidar at mount '" + l.site + "' lies inside the vehicle's " + b.name);
      return;
    }
  }
  for (const auto& b : boxes)
    if (std::isfinite(core::RayBoxEntry(b.box, head, fwd))) {
      v.Require(false, rkey.c_str(),
                "the lidar's scan centre points into the vehicle's " + std::string(b.name));
      return;
    }
}

}  // namespace lagr::scenarios
