#pragma once
// The exteroceptive part of a TrialLog (docs/triallog.md, format version 2): at every stop, the
// wobbler lidar's cloud of the window centred on the stop's midpoint (lidar/stop_NNN.ply,
// truth/lidar/stop_NNN.ply) and the camera pair's images and painted masks at the midpoint
// (camera/{left,right}/stop_NNN.png, labels/{left,right}/stop_NNN.png), all from one
// triangulation of the scene (scenes/mesh.h), so lidar points and pixels agree about where
// things are (DESIGN.md boundary 2).
#include <optional>
#include <string>
#include <vector>

#include "core/profile.h"
#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/timeline.h"
#include "triallog/writer.h"

namespace lagr::pipeline {

struct ExteroResult {
  bool lidar = false, cameras = false;
  /// trial.yaml's `calibration:` (empty / unset when there are no stops).
  std::vector<triallog::CameraCalibration> calibration;
  std::optional<triallog::LidarExtrinsics> lidar_extrinsics;
  std::vector<triallog::ExteroStop> stops;  ///< trial.yaml's `extero:` list
  size_t triangles = 0;                     ///< of the scene's triangulation
};

/// How WriteExteroceptive runs.
struct ExteroOptions {
  int threads = 0;                        ///< ray-casting workers (0 = all cores)
  core::StageProfile* profile = nullptr;  ///< per-stage wall-clock time (optional)
  std::string within;  ///< the profile stage these stages run within ("" = top level)
  /// Each stop's PLY and PNG files are encoded and written in a thread of their own while the
  /// next stop is scanned and rendered (at most one stop waits). false: one after the other.
  bool pipelined = true;
};

/// Scans and renders every stop of `tl` into the log `w` is building. Stops shorter than the
/// lidar window still get a cloud of the window centred on their midpoint (the robot is at rest
/// there by construction of the stop). Throws std::runtime_error (EmbreeError/GlError) when
/// Embree or OpenGL fail, and for an empty cloud or an all-black image at a stop: never a silent
/// empty product. The files' bytes do not depend on `opt`.
ExteroResult WriteExteroceptive(const scenarios::Scenario& sc, const scenes::Scene& scene,
                                const sim::Timeline& tl, triallog::TrialLogWriter& w,
                                const ExteroOptions& opt = {});

}  // namespace lagr::pipeline
