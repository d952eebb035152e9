#pragma once
// A hand-made TrialLog with a lidar cloud, an image pair and painted masks at one stop, for the
// registration and vision-experiment tests (written with triallog::TrialLogWriter, as a
// converter of real robot data would).
//
// The robot stands at `origin` (x, y, yaw in L) during stop 0 (t 0..1 s), then drives straight
// ahead at 1 m/s from t = 1 to 5 s (moving interval 0, the final drive; constant velocity
// 1.2..4.8 s), labelled grass 1.2..3.0 s and bramble 3.0..4.8 s. The world, in V at the stop
// (x forward, y left, the ground z = 0): the path band |y| <= 0.33 m is grass for x < 2 m and
// bramble beyond; left of it grass, right of it bramble. The left camera stands 1 m above V's
// origin looking along x (fx = fy = 100 px, 200 x 200 px, no distortion); the right one is the
// same 0.2 m to the right. The cloud is a 0.1 m ground grid (x 0.5..5.5 m, |y| <= 3 m: no patch
// reaches the sky) at the image time, plus a point 2 m behind and one outside the lidar window.
#include <filesystem>
#include <string>

#include "triallog/calibration.h"
#include "triallog/terrain_class.h"

namespace lagr::perception::testlog {

struct Options {
  double x0 = 0, y0 = 0, yaw0 = 0;  ///< pose of the stop in L
  bool cameras = true;              ///< write the image pair and masks
  bool lidar = true;                ///< write the cloud
  bool calibration = true;          ///< write trial.yaml's calibration
  double cx_shift_px = 0;           ///< added to the left camera's cx in trial.yaml
};

/// The class of the ground at (x, y) of V at the stop.
triallog::TerrainClass ClassAt(double x, double y);
/// The left camera of the log (before cx_shift_px).
triallog::CameraCalibration LeftCamera();
/// Writes the log into `dir` (replacing it).
void Write(const std::filesystem::path& dir, const Options& o = {});

}  // namespace lagr::perception::testlog
