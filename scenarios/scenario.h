#pragma once
// The scenario language: typed configuration structs with documented defaults and units.
// Every tunable number of the testbed lives here (DESIGN.md boundary 5); code reads it from a
// `Scenario`, never from a literal. Frames: the locale frame W has its origin at the trial start
// (the robot's vehicle frame at t = 0), x along the path towards the final waypoint, z up. The
// vehicle frame V has its origin at the centre of the front wheel axle projected on the ground,
// x forward, y left, z up (SPEC.md §3).
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenarios/camera_spec.h"
#include "scenarios/class_params.h"
#include "scenarios/config_io.h"
#include "scenarios/lidar_spec.h"
#include "scenarios/proprio_spec.h"
#include "scenarios/terrain_class.h"
#include "scenarios/vehicle_spec.h"

namespace lagr::scenarios {

/// One ground-class strip crossing the path, in order from the start.
struct GroundStrip {
  TerrainClass cls = TerrainClass::kGrass;
  double length_m = 0.0;
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"ground class of the strip", "", {}, true});
    v.Field(
        "length_m", length_m,
        {"length along the path; 0 = the rest of the path (last strip only)", "m", NonNegative()});
    v.Require(IsGround(cls), "class", "must be a ground class (grass, grass-leaves, pavement)");
  }
};

/// Patches of a ground class scattered beside the path (clutter; never on the path itself).
struct GroundPatchSpec {
  TerrainClass cls = TerrainClass::kGrassLeaves;
  int count = 4;
  Vec2 radius_m = {0.6, 1.6};
  double min_offset_m = 1.0;
  double max_offset_m = 9.0;
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"ground class of the patches", "", {}, true});
    v.Field("count", count, {"number of patches", "", Between(0, 200)});
    v.Field("radius_m", radius_m, {"[min, max] patch radius", "m", Positive()});
    v.Field("min_offset_m", min_offset_m,
            {"minimum lateral clearance between a patch edge and the robot's path edge", "m",
             NonNegative()});
    v.Field("max_offset_m", max_offset_m,
            {"maximum lateral offset of a patch centre", "m", Positive()});
    v.Require(IsGround(cls), "class", "must be a ground class (grass, grass-leaves, pavement)");
    v.Require(radius_m[0] <= radius_m[1], "radius_m", "min must be <= max");
    v.Require(min_offset_m < max_offset_m, "max_offset_m", "must be > min_offset_m");
  }
};

/// Patches of another ground class inside the strips of one ground class, on the path as well as
/// off it (leaf drifts on pavement, leaves blown off the grass): blobs where a seeded Gaussian
/// field of correlation length size_m exceeds the level that covers `fraction` of the strip.
struct InclusionSpec {
  TerrainClass cls = TerrainClass::kGrassLeaves;
  TerrainClass within = TerrainClass::kPavement;
  double fraction = 0.1;
  double size_m = 1.2;
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"ground class of the patches", "", {}, true});
    v.Field("within", within, {"ground class of the strips they lie in", "", {}, true});
    v.Field("fraction", fraction,
            {"expected fraction of those strips' area covered", "", Between(0, 0.6)});
    v.Field("size_m", size_m,
            {"correlation length of the patch field (typical patch size)", "m", Between(0.1, 20)});
    v.Require(IsGround(cls), "class", "must be a ground class (grass, grass-leaves, pavement)");
    v.Require(IsGround(within), "within", "must be a ground class (grass, grass-leaves, pavement)");
    v.Require(cls != within, "within", "must differ from class");
  }
};

/// Short growth on the ground strips (weeds, trailing bramble runners): stems of a stem class in
/// patches (a seeded Gaussian field like InclusionSpec's), part of the vegetation model, the
/// meshes, the masks and the class map.
struct BrushSpec {
  TerrainClass cls = TerrainClass::kVegSoft;
  TerrainClass within = TerrainClass::kGrass;
  double fraction = 0.1;
  double size_m = 1.5;
  double density_per_m2 = 8.0;
  Vec2 height_m = {0.15, 0.45};
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"stem class of the growth (vegSoft or bramble)", "", {}, true});
    v.Field("within", within, {"ground class of the strips it grows on", "", {}, true});
    v.Field("fraction", fraction,
            {"expected fraction of those strips' area with growth", "", Between(0, 0.6)});
    v.Field("size_m", size_m, {"correlation length of the growth patches", "m", Between(0.1, 20)});
    v.Field("density_per_m2", density_per_m2,
            {"stem density inside a patch", "1/m^2", Between(0, 400)});
    v.Field("height_m", height_m,
            {"[min, max] stem height (short: below the class's own)", "m", Between(0.05, 2)});
    v.Require(cls == TerrainClass::kVegSoft || cls == TerrainClass::kBramble, "class",
              "must be a stem class (vegSoft, bramble)");
    v.Require(IsGround(within), "within", "must be a ground class (grass, grass-leaves, pavement)");
    v.Require(height_m[0] <= height_m[1], "height_m", "min must be <= max");
  }
};

/// Above-ground objects standing off the path (e.g. the trees beside the bramble1-1 path).
struct OffPathObjectSpec {
  TerrainClass cls = TerrainClass::kTreeBig;
  int count = 3;
  double min_offset_m = 3.0;
  double max_offset_m = 8.0;
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"above-ground class of the objects", "", {}, true});
    v.Field("count", count, {"number of objects", "", Between(0, 100)});
    v.Field("min_offset_m", min_offset_m,
            {"minimum lateral distance of the object's edge from the path edge", "m", Positive()});
    v.Field("max_offset_m", max_offset_m,
            {"maximum lateral distance of the object's centre from the path centre line", "m",
             Positive()});
    v.Require(!IsGround(cls), "class",
              "must be an above-ground class (vegSoft, bramble, bush, treeBig)");
    v.Require(min_offset_m < max_offset_m, "max_offset_m", "must be > min_offset_m");
  }
};

/// The locale's one above-ground class, at the end of the path (SPEC.md §3).
struct AboveGroundSpec {
  TerrainClass cls = TerrainClass::kBramble;
  double depth_m = 6.0;
  double width_m = 14.0;
  double gap_m = 0.25;
  template <class V>
  void Visit(V& v) {
    v.Field("class", cls, {"above-ground class at the end of the path", "", {}, true});
    v.Field("depth_m", depth_m, {"extent of the region along the path", "m", Between(0.5, 50)});
    v.Field("width_m", width_m, {"extent of the region across the path", "m", Between(1, 100)});
    v.Field("gap_m", gap_m,
            {"distance from the bumper at the final waypoint to the region's front on the path "
             "centre line",
             "m", Between(0, 2)});
    v.Require(!IsGround(cls), "class",
              "must be an above-ground class (vegSoft, bramble, bush, treeBig)");
  }
};

/// Shape of the ground and moderate per-locale variation of its mechanical properties.
struct TerrainSpec {
  double cell_m = 0.05;
  double behind_m = 4.0;
  double ahead_m = 6.0;
  double half_width_m = 12.0;
  double undulation_m = 0.04;
  double undulation_wavelength_m = 6.0;
  double boundary_wobble_m = 0.3;
  double boundary_wobble_wavelength_m = 3.0;
  double boundary_jitter_m = 0.4;
  double roughness_scale = 1.0;
  double stem_density_scale = 1.0;
  double moisture = 0.5;
  double clumping = 0.5;
  double clump_size_m = 1.2;
  template <class V>
  void Visit(V& v) {
    v.Field("clumping", clumping,
            {"rms of the log stem density across vegSoft and bramble (clumps and gaps: a seeded "
             "log-normal field of mean 1); 0 = uniform",
             "", Between(0, 1.5)});
    v.Field("clump_size_m", clump_size_m,
            {"correlation length of the clumps and gaps", "m", Between(0.2, 20)});
    v.Field("cell_m", cell_m, {"height-field grid spacing", "m", Between(0.01, 0.5)});
    v.Field("behind_m", behind_m, {"terrain extent behind the start", "m", Between(1, 50)});
    v.Field("ahead_m", ahead_m,
            {"terrain extent beyond the above-ground region", "m", Between(1, 60)});
    v.Field("half_width_m", half_width_m,
            {"terrain extent to each side of the path", "m", Between(2, 60)});
    v.Field("undulation_m", undulation_m,
            {"rms of the smooth large-scale ground undulation", "m", Between(0, 0.5)});
    v.Field("undulation_wavelength_m", undulation_wavelength_m,
            {"shortest wavelength of the undulation", "m", Between(1, 100)});
    v.Field("boundary_wobble_m", boundary_wobble_m,
            {"rms lateral waviness of class boundaries", "m", Between(0, 2)});
    v.Field("boundary_wobble_wavelength_m", boundary_wobble_wavelength_m,
            {"typical wavelength of boundary waviness", "m", Between(0.2, 50)});
    v.Field(
        "boundary_jitter_m", boundary_jitter_m,
        {"random shift of each strip boundary along the path (uniform, +-)", "m", Between(0, 3)});
    v.Field("roughness_scale", roughness_scale,
            {"multiplies every ground class's roughness PSD level (per-locale variation)", "",
             Between(0.1, 10)});
    v.Field("stem_density_scale", stem_density_scale,
            {"multiplies the stem density of vegSoft and bramble (per-locale variation)", "",
             Between(0.1, 5)});
    v.Field("moisture", moisture,
            {"ground and vegetation moisture, 0 dry .. 1 soaked (consumed by the signal models)",
             "", Between(0, 1)});
  }
};

/// A locale: its classes and their layout (SPEC.md §2).
struct LocaleSpec {
  std::string id;
  std::string role = "previous";
  std::string description;
  double path_length_m = 16.0;
  std::vector<GroundStrip> ground = {GroundStrip{}};
  AboveGroundSpec above_ground;
  std::vector<GroundPatchSpec> patches;
  std::vector<InclusionSpec> inclusions;
  std::vector<BrushSpec> brush;
  std::vector<OffPathObjectSpec> off_path;
  TerrainSpec terrain;
  template <class V>
  void Visit(V& v) {
    v.Field("id", id, {"locale name, e.g. sea2-11", "", {}, true});
    v.Field("role", role,
            {"previous (training), validation, current (test) or vae (VAE training data only)"});
    v.Field("description", description, {"free text"});
    v.Field("path_length_m", path_length_m,
            {"distance from the start to the final waypoint (the thesis uses 10-20 m)", "m",
             Between(4, 40)});
    v.Field("ground", ground, {"ground strips along the path, from the start", "", {}, true});
    v.Field("above_ground", above_ground,
            {"the above-ground class at the end of the path", "", {}, true});
    v.Field("patches", patches, {"off-path ground patches"});
    v.Field("inclusions", inclusions,
            {"patches of another ground class inside the strips, on and off the path"});
    v.Field("brush", brush, {"short growth (stems) in patches on the ground strips"});
    v.Field("off_path", off_path, {"off-path above-ground objects"});
    v.Field("terrain", terrain, {"ground shape and per-locale variation"});
    v.Require(role == "previous" || role == "validation" || role == "current" || role == "vae",
              "role", "must be one of previous, validation, current, vae; got '" + role + "'");
    v.Require(!ground.empty(), "ground", "must list at least one strip");
    for (size_t i = 0; i + 1 < ground.size(); ++i)
      v.Require(ground[i].length_m > 0, "ground",
                "strip " + std::to_string(i) + " needs length_m > 0 (only the last may be 0)");
  }
};

/// A rubber-mallet bang at the trial start (thesis §3.4: the boards' clocks are synchronised from
/// them): a half-sine blow on a mount site, felt by the physics (a force at the site) and by the
/// synthesis (the timeline's mallet event) alike.
struct MalletSpec {
  std::string site;
  double time_s = 1.0;
  double force_n = 400.0;
  double width_s = 0.001;
  Vec3 direction = {0, 0, -1};
  template <class V>
  void Visit(V& v) {
    v.Field("site", site, {"mount site struck (a name of vehicle.mounts)", "", {}, true});
    v.Field("time_s", time_s, {"time of the blow on the robot clock", "s", NonNegative()});
    v.Field("force_n", force_n, {"peak force of the half-sine blow", "N", Positive()});
    v.Field(
        "width_s", width_s,
        {"duration of the half-sine contact (a rubber mallet: ~1 ms)", "s", Between(1e-5, 0.1)});
    v.Field("direction", direction,
            {"direction of the blow in the vehicle frame V (normalised; e.g. [0, 0, -1] down)"});
    v.Require(std::hypot(direction[0], direction[1], direction[2]) > 1e-9, "direction",
              "must not be the zero vector");
  }
};

/// The thesis's procedure: a bang near the bumper suite, then one near the axle suite 0.5 s later.
inline std::vector<MalletSpec> DefaultMallets() {
  return {{"bumper-suite", 1.0, 400.0, 0.001, {-0.70710678118654752, 0, -0.70710678118654752}},
          {"axle-suite", 1.5, 400.0, 0.001, {0, 0, -1}}};
}

/// The data-collection procedure of SPEC.md §3.
struct TrialSpec {
  double speed_mps = 0.5;
  double accel_mps2 = 0.4;
  double waypoint_spacing_m = 2.0;
  double stop_duration_s = 3.5;
  double final_drive_m = 4.0;
  double start_idle_s = 3.0;
  std::vector<MalletSpec> mallets = DefaultMallets();
  double end_idle_s = 1.0;
  double bumper_threshold_n = 80.0;
  double stall_speed_mps = 0.05;
  double stall_time_s = 1.5;
  double cv_tolerance_mps = 0.02;
  double heading_kp = 1.5;
  double lateral_kp = 1.0;
  double max_duration_s = 300.0;
  double rest_speed_mps = 0.01;
  double arrive_tolerance_m = 0.002;
  double stall_grace_s = 1.0;
  double timeout_slack_s = 15.0;
  double max_yaw_rate_rps = 0.5;
  template <class V>
  void Visit(V& v) {
    v.Field("speed_mps", speed_mps, {"constant speed while moving", "m/s", Between(0.05, 2)});
    v.Field("accel_mps2", accel_mps2,
            {"acceleration and braking of the speed profile", "m/s^2", Between(0.05, 5)});
    v.Field("waypoint_spacing_m", waypoint_spacing_m,
            {"waypoints every this far back from the final one", "m", Between(0.5, 10)});
    v.Field("stop_duration_s", stop_duration_s,
            {"time stopped at each waypoint (>= 3 s: one lidar revolution)", "s", AtLeast(3)});
    v.Field("final_drive_m", final_drive_m,
            {"maximum drive into the above-ground class", "m", Between(0.5, 20)});
    v.Field("start_idle_s", start_idle_s, {"idle time before the first move", "s", AtLeast(0.5)});
    v.Field("mallets", mallets,
            {"rubber-mallet bangs before the first move (default: the bumper suite at 1 s, "
             "the axle suite at 1.5 s, 400 N, 1 ms)"});
    v.Field("end_idle_s", end_idle_s,
            {"recording time after the robot came to rest at the end", "s", NonNegative()});
    v.Field("bumper_threshold_n", bumper_threshold_n,
            {"bumper force that counts as a hit and brakes", "N", Positive()});
    v.Field("stall_speed_mps", stall_speed_mps,
            {"speed below which a commanded robot counts as stalled", "m/s", Positive()});
    v.Field("stall_time_s", stall_time_s,
            {"time below stall_speed_mps that declares a stall", "s", Positive()});
    v.Field(
        "cv_tolerance_mps", cv_tolerance_mps,
        {"a moving interval's constant-velocity part is where |speed - speed_mps| is below this",
         "m/s", Positive()});
    v.Field("heading_kp", heading_kp,
            {"yaw-rate command per rad of heading error", "1/s", NonNegative()});
    v.Field("lateral_kp", lateral_kp,
            {"heading correction per m of cross-track error", "rad/m", NonNegative()});
    v.Field("max_duration_s", max_duration_s,
            {"safety limit on the trial length", "s", Positive()});
    v.Field("rest_speed_mps", rest_speed_mps,
            {"own and true speed below which the robot counts as at rest", "m/s",
             Between(0.0001, 0.5)});
    v.Field("arrive_tolerance_m", arrive_tolerance_m,
            {"remaining distance below which a waypoint counts as reached", "m",
             Between(0.00001, 0.5)});
    v.Field("stall_grace_s", stall_grace_s,
            {"the final drive's stall detector waits this long after its start (the robot "
             "accelerates first)",
             "s", NonNegative()});
    v.Field("timeout_slack_s", timeout_slack_s,
            {"slack on the final drive's nominal duration before it times out", "s", Positive()});
    v.Field("max_yaw_rate_rps", max_yaw_rate_rps,
            {"limit of the yaw-rate command", "rad/s", Between(0.01, 5)});
    for (size_t i = 0; i < mallets.size(); ++i) {
      const std::string key = "mallets[" + std::to_string(i) + "].time_s";
      v.Require(mallets[i].time_s + mallets[i].width_s < start_idle_s, key.c_str(),
                "the bang (" + FormatNumber(mallets[i].time_s) + " s + " +
                    FormatNumber(mallets[i].width_s) + " s) must end before start_idle_s (" +
                    FormatNumber(start_idle_s) + " s)");
    }
  }
};

/// Errors of the robot's own 2-D point-and-shoot pose estimate (gyro heading + wheel encoders).
struct PoseEstimateSpec {
  double gyro_rate_hz = 100.0;
  double gyro_bias_dps = 0.01;
  double gyro_noise_dps = 0.05;
  double encoder_scale_error = 0.004;
  int encoder_ticks_per_rev = 4096;
  double initial_yaw_error_deg = 0.0;
  double start_yaw_std_deg = 1.0;
  template <class V>
  void Visit(V& v) {
    v.Field("gyro_rate_hz", gyro_rate_hz, {"gyro sample rate", "Hz", Between(10, 2000)});
    v.Field("gyro_bias_dps", gyro_bias_dps,
            {"residual gyro bias after the at-rest calibration (sign drawn from the seed)", "deg/s",
             NonNegative()});
    v.Field("gyro_noise_dps", gyro_noise_dps,
            {"white noise per gyro sample", "deg/s", NonNegative()});
    v.Field("encoder_scale_error", encoder_scale_error,
            {"relative error of the assumed wheel radius (sign per wheel from the seed)", "",
             Between(0, 0.2)});
    v.Field("encoder_ticks_per_rev", encoder_ticks_per_rev,
            {"encoder resolution", "", Between(16, 1000000)});
    v.Field("initial_yaw_error_deg", initial_yaw_error_deg,
            {"heading error of the estimate at the start", "deg", Between(-30, 30)});
    v.Field("start_yaw_std_deg", start_yaw_std_deg,
            {"std of the robot's true start heading about the path direction (it was driven there "
             "by hand)",
             "deg", Between(0, 10)});
  }
};

/// How the "person" marks the time labels (labels/intervals.csv).
struct LabelSpec {
  double min_moving_s = 0.5;
  double min_contact_s = 0.4;
  template <class V>
  void Visit(V& v) {
    v.Field(
        "min_moving_s", min_moving_s,
        {"a ground moving interval is labelled only if its constant-velocity part lasts this long",
         "s", NonNegative()});
    v.Field("min_contact_s", min_contact_s,
            {"the above-ground sequence runs from first contact to rest, but at least this long "
             "(a person marks a bumper impact with its ring-down)",
             "s", NonNegative()});
  }
};

/// Physics settings.
struct PhysicsSpec {
  double timestep_s = 0.002;
  int solver_iterations = 30;
  double timeline_rate_hz = 100.0;
  template <class V>
  void Visit(V& v) {
    v.Field("timestep_s", timestep_s,
            {"MuJoCo time step; 2 ms resolves the vehicle's rigid-body modes (body ~3-4 Hz, wheel "
             "hop ~21 Hz, the tyre's contact ~40 Hz) with a margin; vibration and sound above them "
             "are synthesised by "
             "the sensor models from the timeline",
             "s", Between(0.0001, 0.005)});
    v.Field("solver_iterations", solver_iterations,
            {"MuJoCo constraint solver iterations", "", Between(1, 1000)});
    v.Field("timeline_rate_hz", timeline_rate_hz,
            {"rate of truth/state.csv", "Hz", Between(1, 1000)});
  }
};

struct SuiteSpec;

/// A whole scenario file.
struct Scenario {
  std::string name;
  uint64_t seed = 1;
  std::string suite = "thesis19.yaml";
  LocaleSpec locale;
  ClassParams classes;
  VehicleSpec vehicle;
  TrialSpec trial;
  PoseEstimateSpec pose_estimate;
  LabelSpec labels;
  PhysicsSpec physics;
  ProprioSpec proprio;
  LidarSpec lidar;
  CameraSpec cameras;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"scenario name (defaults to the locale id)"});
    v.Field("seed", seed, {"seed of every random stream"});
    v.Field("suite", suite,
            {"proprioceptive sensor suite file, relative to this file or to scenarios/suites/; "
             "empty = no proprioceptive signals"});
    v.Field("locale", locale, {"the locale", "", {}, true});
    v.Field("classes", classes, {"per-class geometry and mechanics"});
    v.Field("vehicle", vehicle, {"the LAGR vehicle"});
    v.Field("trial", trial, {"the data-collection procedure"});
    v.Field("pose_estimate", pose_estimate, {"errors of the robot's own pose estimate"});
    v.Field("labels", labels, {"how the human time labels are marked"});
    v.Field("physics", physics, {"physics settings"});
    v.Field("proprio", proprio, {"models of the proprioceptive signals"});
    v.Field("lidar", lidar, {"the wobbler lidar"});
    v.Field("cameras", cameras, {"the camera pair and the locale's appearance"});
    CheckCameraRig(v, cameras, vehicle);        // mounts and view against the body (camera_spec.h)
    CheckLidarMount(v, lidar, vehicle, trial);  // site, body, stop length (lidar_spec.h)
    // The tyre's own mode on its stiff ground contact (sim/lagr_model.cc) is stable while the
    // step resolves it: sqrt(k / m) dt <= 0.85 (measured stable up to there at 2 ms).
    v.Require(
        std::sqrt(vehicle.tyre_stiffness_n_per_m / vehicle.tyre_mass_kg) * physics.timestep_s <=
            0.85,
        "vehicle.tyre_mass_kg",
        "the tyre's mode sqrt(tyre_stiffness_n_per_m / tyre_mass_kg) = " +
            FormatNumber(std::sqrt(vehicle.tyre_stiffness_n_per_m / vehicle.tyre_mass_kg)) +
            " rad/s is too fast for physics.timestep_s (must be <= 0.85 / timestep_s = " +
            FormatNumber(0.85 / physics.timestep_s) + "): raise tyre_mass_kg or shorten the step");
    for (size_t i = 0; i < trial.mallets.size(); ++i) {
      bool known = false;
      for (const auto& m : vehicle.mounts) known = known || m.name == trial.mallets[i].site;
      const std::string key = "trial.mallets[" + std::to_string(i) + "].site";
      v.Require(known, key.c_str(),
                "unknown mount '" + trial.mallets[i].site + "' (not in vehicle.mounts)");
    }
    double strips = 0;
    for (size_t i = 0; i + 1 < locale.ground.size(); ++i) strips += locale.ground[i].length_m;
    if (!locale.ground.empty() && locale.ground.back().length_m > 0)
      strips += locale.ground.back().length_m;
    v.Require(strips <= locale.path_length_m + 1e-9, "locale.ground",
              "strip lengths add up to " + FormatNumber(strips) + " m, more than path_length_m (" +
                  FormatNumber(locale.path_length_m) + " m)");
    v.Require(locale.path_length_m >= 2 * trial.waypoint_spacing_m, "locale.path_length_m",
              "must be at least two waypoint spacings");
  }
};

/// Loads and validates a scenario file and its sensor suite (`suite_out`, when given); throws
/// ConfigError listing every problem.
Scenario LoadScenario(const std::string& path, SuiteSpec* suite_out = nullptr);
/// Where `scenario_path`'s suite file is: relative to the scenario's folder if it exists there,
/// else in the bundled scenarios/suites/. Empty when the scenario names no suite.
std::string ResolveSuitePath(const std::string& scenario_path, const std::string& suite);
/// The scenario as YAML, every field included (the effective configuration of a run).
std::string ScenarioToYaml(const Scenario& s);
/// Markdown reference of every scenario key with its default, unit, range and meaning.
std::string ScenarioReferenceMarkdown();

}  // namespace lagr::scenarios
