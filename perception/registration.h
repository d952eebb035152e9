#pragma once
// Registration of proprioceptive windows with a stop's lidar points and image (thesis §4.1,
// §4.2; SPEC.md §6). Everything here reads the TrialLog only (trial.yaml, pose.csv, lidar/,
// camera calibration) and never truth/, so it runs on real robot logs.
//
// Frames: L is the pose-estimate frame fixed at the trial start; V the vehicle frame (origin at
// the centre of the front axle on the ground, x forward, y left). Poses are 2-D (x, y, yaw), z,
// roll and pitch zero (§4.1), taken from the log's own pose.csv, interpolated linearly in time.
//
// Footprints: a window [t0, t1] becomes the rectangle on the floor of L from the pose at t0 to
// the pose at t1, as wide as the front wheel track, centred on the path of V's origin and
// extruded into an infinite vertical prism. A window labelled (or predicted) as a hard class
// (bush, treeBig; triallog::IsHardAboveGround) is extended `hard_extension_m` forward along the
// heading at t1 (§4.2: the robot stops in front of the obstacle); bramble is not extended. A
// window with (almost) no motion and no extension has no area and contains nothing.
//
// Per stop (the image pair nearest the stop's midpoint, trial.yaml `extero:`): the lidar points
// of the window of `lidar_window_s` centred on the image time whose range lies in
// [min_range_m, max_range_m] (the point's `range` when the file has it, else its distance from
// V's origin) are moved to L with the pose at the image time, tested against the footprints of
// every window that starts at or after the stop's end (the path ahead), and projected into the
// camera with trial.yaml's calibration alone (triallog::ProjectPoints). Points behind the camera
// or whose patch is not wholly inside the image are dropped (a patch at the border would need
// invented pixels; the thesis does not say, so the border band of patch_px / 2 carries no data
// points).
//
// Inside / outside: a point is inside the path when it lies in any footprint of the path (every
// window of every moving interval, labelled or not, and the extended labelled ones); outside
// otherwise. Overlapping footprints (50 % window overlap, sequence boundaries): the thesis is
// silent; a point takes the class most of its containing labelled footprints carry, a tie going
// to the footprint whose centre is nearest to the point (then the earlier one). Inside points in
// no labelled footprint (accelerating parts, unlabelled boundary intervals) have no label.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "triallog/calibration.h"
#include "triallog/terrain_class.h"
#include "triallog/trial_log.h"

namespace lagr::perception {

/// A 2-D pose of V in L: m, m, rad.
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

/// The log's pose estimate at robot time `t_s`: pose.csv interpolated linearly (yaw along the
/// shorter arc), clamped to its first and last sample. Throws triallog::TrialLogError naming
/// pose.csv when the log has no pose sample.
Pose2 PoseAt(const triallog::TrialLog& log, double t_s);

/// A time window with an optional class (a human label or a proprioceptive prediction).
struct LabelledSpan {
  double t0_s = 0, t1_s = 0;
  std::optional<triallog::TerrainClass> cls;
};

/// A footprint on the floor of L: the rectangle of points q with 0 <= (q - p0) . d <= length
/// and |(q - p0) x d| <= half_width.
struct Footprint {
  double t0_s = 0, t1_s = 0;
  std::array<double, 2> p0{};  ///< rear edge centre (the pose at t0), m
  std::array<double, 2> d{};   ///< unit forward direction
  double length_m = 0, half_width_m = 0;
  bool extended = false;  ///< a hard class, extended forward
  std::optional<triallog::TerrainClass> cls;
  /// True when (x, y) of L lies in the prism.
  bool Contains(double x, double y) const;
  /// The four corners in L (rear right, front right, front left, rear left).
  std::array<std::array<double, 2>, 4> Corners() const;
  /// The centre of the rectangle in L.
  std::array<double, 2> Centre() const;
};

/// The footprints of `spans` (in that order), wheel_track_m wide (trial.yaml robot), the hard
/// ones extended by `hard_extension_m`. Throws triallog::TrialLogError when the log has no
/// pose or no wheel track, std::invalid_argument for a span with t1 < t0.
std::vector<Footprint> MakeFootprints(const triallog::TrialLog& log,
                                      std::span<const LabelledSpan> spans, double hard_extension_m);

/// Every window of every moving interval of the log (dataset.h WindowStarts, no label): the
/// path the robot drove.
std::vector<LabelledSpan> PathSpans(const triallog::TrialLog& log, double window_s, double overlap);

/// Parameters of the registration; the defaults are the thesis's.
struct RegistrationOptions {
  std::string camera = "left";
  int patch_px = 28;              ///< side of the patches that must fit inside the image
  double min_range_m = 0.8;       ///< SPEC.md §5
  double max_range_m = 50;        ///< SPEC.md §5
  double lidar_window_s = 3;      ///< points of this window centred on the image time
  double hard_extension_m = 0.3;  ///< thesis §4.2
};

/// One lidar point of a stop that became a data point.
struct RegisteredPoint {
  int32_t index = 0;           ///< its index in lidar/stop_NNN.ply
  std::array<float, 3> p_v{};  ///< the point in V at the stop, m
  std::array<float, 2> p_l{};  ///< its (x, y) in L, m
  int32_t u = 0, v = 0;        ///< the patch centre: the projected pixel, rounded
  bool inside = false;         ///< in some footprint of the path
  /// Per labelling (RegisterStop's `labellings`, in order): the class, -1 for none.
  std::vector<int8_t> labels;
};

/// What the registration did with one stop's cloud.
struct StopRegistration {
  int stop = 0;
  double t_image_s = 0;
  Pose2 pose;                           ///< the pose estimate at the image time
  int64_t cloud_points = 0;             ///< points of the file
  int64_t in_window = 0;                ///< of those, in the lidar window
  int64_t in_range = 0;                 ///< of those, in [min_range_m, max_range_m]
  int64_t in_front = 0;                 ///< of those, in front of the camera
  int64_t in_image = 0;                 ///< of those, whose patch lies wholly inside the image
  std::vector<RegisteredPoint> points;  ///< the in_image points, in file order
  int64_t Inside() const;
};

/// Registers stop `stop` of `log` (trial.yaml `extero:` entry, lidar/stop_NNN.ply) against the
/// footprints of `path` and of each labelling that start at or after the stop's end. Throws
/// triallog::TrialLogError "<dir>/trial.yaml: error: ..." when the log has no lidar for the
/// stop or no calibration of the camera, and what the readers throw.
StopRegistration RegisterStop(const triallog::TrialLog& log,
                              const std::vector<triallog::CameraCalibration>& cams, int stop,
                              std::span<const Footprint> path,
                              const std::vector<std::vector<Footprint>>& labellings,
                              const RegistrationOptions& opt);

/// The camera calibration of a log (trial.yaml `calibration:`); throws triallog::TrialLogError
/// "<dir>/trial.yaml: error: the log has no camera calibration ..." when there is none.
std::vector<triallog::CameraCalibration> LogCalibration(const triallog::TrialLog& log);

/// The stops of the log with exteroceptive products; throws triallog::TrialLogError naming
/// trial.yaml when there are none or a stop has no lidar cloud.
std::vector<int> LidarStops(const triallog::TrialLog& log);

/// Every stop of LidarStops registered, in parallel over stops on `threads` workers (0: all
/// cores); the result does not depend on the thread count.
std::vector<StopRegistration> RegisterLog(const triallog::TrialLog& log,
                                          std::span<const Footprint> path,
                                          const std::vector<std::vector<Footprint>>& labellings,
                                          const RegistrationOptions& opt, int threads = 0);

}  // namespace lagr::perception
