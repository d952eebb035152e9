#pragma once
// The wobbler lidar (SPEC.md §5; thesis §3.3, §4.1): a SICK LMS151 on the NREC roll + pitch
// mechanism, scanning while the robot stands at a stop. Its configuration and the frame
// conventions are in scenarios/lidar_spec.h; the model, in the order it is applied:
//
// 1. Ray pattern (ideal sensor). Scan k starts at robot time k / scan_rate_hz (integer ticks);
//    its beams, at angles theta_b = -fov/2 + b * resolution (b = 0 .. fov/resolution), fire in
//    that order while the mirror turns one revolution per scan: beam b fires at
//    (k + b * resolution / 360) / scan_rate_hz. At the fire time the mechanism angles give
//    R_MS = Rx(roll(t)) Ry(pitch(t)); the beam leaves the scan head S (origin
//    R_MS * (0, 0, scan_plane_offset_m) in M) along R_MS * (cos theta, sin theta, 0).
// 2. Beam footprint. `beam_samples` rays spread over the spot (diameter aperture_m + range *
//    divergence): ray 0 on the axis, the others on a sunflower pattern, equal weights.
// 3. Vehicle. Rays that meet the vehicle's body box, bumper, front wheels or mast first are lost
//    (a real driver masks its own body). The robot's true pose X_WV(t) places the rays in W.
// 4. Surfaces. Each ray ends on the first surface it meets. A bush's foliage or a tree's canopy
//    lets the ray through with probability foliage_transmission (decided per ray from the seed;
//    gaps between leaves); leaving a lobe or canopy does not stop it.
// 5. Echoes. A ray ending at range r on a surface of reflectivity rho at incidence alpha
//    contributes power w * rho * cos(alpha) / r^2. Along a beam, surfaces closer together than
//    echo_separation_m merge into one echo at their power-weighted mean range. An echo is
//    detected when its power reaches detection_reflectivity / detection_range_m^2 (a whole spot
//    on that target at normal incidence). The first detected echo is return 1; with
//    max_returns 2 the last one, when it differs, is return 2.
// 6. Measurement. Range noise N(0, range_noise_m) from the stream (seed, "sensors.lidar.noise",
//    stop); a return outside [range_min_m, range_max_m] is dropped. The point is placed from the
//    noisy range along the beam axis with the (ideal, calibrated) mechanism angles, in V.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "scenarios/scenario.h"
#include "scenes/mesh.h"
#include "sensors/ray_caster.h"
#include "sim/timeline.h"
#include "triallog/lidar_cloud.h"

namespace lagr::sensors {

/// A pose of the vehicle frame V in W, as in sim::StateSample: position (m) and
/// R_WV = Rz(yaw) Ry(pitch) Rx(roll) (rad).
using Pose6 = core::Pose6;
/// The vehicle's true pose at robot time t (s).
using PoseFn = std::function<Pose6(double t)>;

/// The true pose of V in W at time t, linearly interpolated between the timeline's samples
/// (angles through the shortest turn), clamped to the first and last sample. Throws
/// std::invalid_argument for an empty timeline.
Pose6 PoseAt(const sim::Timeline& timeline, double t);

/// The points of a stop, one type from the model to the TrialLog's files and their reader.
using triallog::LidarCloud;
using triallog::LidarPoint;

/// True when `scenario` carries a lidar: enabled and its site is a mount of the vehicle (a
/// scenario whose vehicle has no such site and that does not write a `lidar` section has none;
/// scenarios/lidar_spec.h CheckLidarMount).
bool HasLidar(const scenarios::Scenario& scenario);

/// The wobbler lidar. Immutable; ScanStop may be called from several threads at once.
class WobblerLidar {
 public:
  /// Throws std::invalid_argument when the vehicle has no mount site `spec.site`.
  WobblerLidar(const scenarios::LidarSpec& spec, const scenarios::VehicleSpec& vehicle,
               uint64_t seed);

  const scenarios::LidarSpec& spec() const { return spec_; }
  /// Beams per scan: fov_deg / resolution_deg + 1 (541 for the LMS151 at 0.5 deg).
  int Beams() const { return beams_; }
  /// Angle of beam b in the scan plane, rad.
  double BeamAngle(int b) const;
  /// Fire time of beam b of scan k, s.
  double FireTime(uint64_t scan, int b) const;
  /// Mechanism angles at robot time t, rad.
  void MechanismAngles(double t, double* roll, double* pitch) const;
  /// Origin (the scan head, m) and unit direction of the axis of beam b at time t, in V.
  void BeamInV(double t, int b, double org[3], double dir[3]) const;
  /// The wobbler frame M in V: position (m) and R_VM (row-major), the lidar's extrinsics.
  std::array<double, 3> MountPosition() const { return p_vm_; }
  std::array<double, 9> MountRotation() const { return r_vm_; }

  /// The footprint rays (in W) of every beam of the window's scans, in firing order (scan,
  /// beam, footprint ray), as ScanStop casts them first: for benchmarks and tests.
  std::vector<Ray> StopRays(const PoseFn& pose, double t_center) const;

  /// Scans the window of spec().window_s centred on t_center (robot time, s) with the vehicle
  /// at pose(t), casting with `caster` (whose mesh carries the classes and parts), drawing noise
  /// and foliage gaps from the streams of `stop`. Deterministic: the same inputs give the same
  /// cloud whatever the caster's thread count.
  LidarCloud ScanStop(const RayCaster& caster, const PoseFn& pose, double t_center, int stop) const;
  /// The same with the vehicle at rest at `pose`.
  LidarCloud ScanStop(const RayCaster& caster, const Pose6& pose, double t_center, int stop) const;

 private:
  scenarios::LidarSpec spec_;
  uint64_t seed_;
  int beams_ = 0;
  std::array<double, 3> p_vm_{};
  std::array<double, 9> r_vm_{};
  struct Beam;
  // Scans [k0, k1) of the window: every beam's axis and its footprint rays.
  void MakeRays(uint32_t k0, uint32_t k1, const PoseFn& pose, std::vector<Beam>* beams,
                std::vector<Ray>* rays) const;
  // Scan indices [k0, k1) that start in the window centred on t_center.
  void WindowScans(double t_center, uint32_t* k0, uint32_t* k1) const;
  std::vector<core::Box> vehicle_;              // occluders in V
  std::vector<std::array<double, 3>> samples_;  // (radial fraction, cos phi, sin phi)
};

}  // namespace lagr::sensors
