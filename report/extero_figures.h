#pragma once
// Figures and checks of a TrialLog's exteroceptive part (docs/triallog.md, version 2): a stop's
// lidar cloud projected into its camera image with the log's own calibration (trial.yaml
// `calibration:`, read by perception/calibration.h, projected by cv::projectPoints), coloured by
// class (truth) or by range, like thesis Figures 4.7-4.10; and the agreement between the
// projected points' true classes and the painted class masks.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "triallog/terrain_class.h"

namespace lagr::report {

enum class PointColour { kClass, kRange };

struct ProjectionOptions {
  std::string camera = "left";
  PointColour colour = PointColour::kClass;
  bool on_mask = false;     ///< draw over the painted mask instead of the image
  double max_range_m = 20;  ///< range colour scale [0, max_range_m]
  int radius_px = 1;        ///< drawn point radius
};

/// The image (or mask) of stop `stop` of the log in `dir` with its lidar points drawn. Points
/// are drawn far to near so that near points stay on top. Class colours need the log's
/// truth/lidar/; without it the class colouring throws std::runtime_error.
cv::Mat DrawProjection(const std::string& dir, int stop, const ProjectionOptions& opt);

/// How the projected points of a stop agree with the painted mask.
struct ProjectionCheck {
  int64_t points = 0;         ///< points of the cloud
  int64_t in_image = 0;       ///< in front of the camera and inside the image
  int64_t occluded = 0;       ///< of those, hidden from the camera (when visibility is given)
  int64_t off_surface = 0;    ///< of those, mixed echoes on no surface (when visibility is given)
  int64_t near_boundary = 0;  ///< of the rest, within boundary_px of a class boundary (or sky)
  int64_t checked = 0;        ///< in_image - occluded - off_surface - near_boundary
  int64_t agree = 0;          ///< checked points whose pixel shows their true class
  int64_t on_no_class = 0;    ///< checked points on a pixel of no class (sky colour)
  /// confusion[true class][painted class], painted index kNumClasses = no class.
  std::array<std::array<int64_t, triallog::kNumClasses + 1>, triallog::kNumClasses> confusion{};
  double Fraction() const { return checked ? static_cast<double>(agree) / checked : 0.0; }
};

/// Projects stop `stop`'s cloud into `camera`'s image with the log's calibration only and
/// compares each point's true class with the painted mask at its (rounded) pixel, leaving out
/// the pixels within `boundary_px` of a class boundary and, when `visible` is given (one flag
/// per point: 0 hidden, 1 visible, 2 off any surface; regress/extero_truth.h), the points the
/// camera cannot see and the mixed echoes. Throws
/// std::runtime_error for a log without lidar, cameras or truth.
ProjectionCheck CheckProjection(const std::string& dir, int stop,
                                const std::string& camera = "left", int boundary_px = 3,
                                const std::vector<uint8_t>* visible = nullptr);

/// Number of stops with exteroceptive products in the log (trial.yaml `extero:`).
int ExteroStops(const std::string& dir);

}  // namespace lagr::report
