#pragma once
// A TrialLog's camera calibration (trial.yaml `calibration:`, docs/triallog.md "Cameras and
// calibration"): the one CameraCalibration type the camera model, the writer and the reader
// share; its text, its reader and the projection of vehicle-frame points into an image, by the
// OpenCV model (cv::projectPoints): pinhole K, distortion (k1, k2, p1, p2, k3), camera frame C
// with x right, y down, z forward, and X_C = R_CV X_V + t_CV. Pixel (0, 0) is the centre of the
// top-left pixel. Depends on nothing of the simulator: a calibration from a real checkerboard
// run reads the same way.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace lagr::triallog {

using Vec3 = std::array<double, 3>;

/// Intrinsic and extrinsic calibration of one camera in OpenCV convention.
struct CameraCalibration {
  std::string name;                       ///< e.g. "left" or "right"
  std::string mount;                      ///< mount site on the vehicle (informative)
  int width = 0, height = 0;              ///< image size, px
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< pinhole intrinsics K, px
  std::array<double, 5> dist = {};        ///< k1, k2, p1, p2, k3
  std::array<double, 9> R_CV = {};        ///< rotation V -> C, row-major
  std::array<double, 3> t_CV = {};        ///< translation V -> C, m

  /// X_C = R_CV X_V + t_CV.
  Vec3 CameraFromVehicle(const Vec3& X_V) const;
  /// The camera's optical centre in V, m.
  Vec3 PositionInVehicle() const;
  /// OpenCV distortion of normalised pinhole coordinates (x, y) = (X/Z, Y/Z).
  std::array<double, 2> Distort(double x, double y) const;
  /// Inverse of Distort (Newton's method). False when it does not converge to 1e-12.
  bool Undistort(double xd, double yd, double* x, double* y) const;
  /// Pixel coordinates of a point of V. False (u, v untouched) when it is not in front of the
  /// camera (Z_C <= 1e-9 m); the pixel may lie outside the image.
  bool Project(const Vec3& X_V, double* u, double* v) const;
};

/// trial.yaml's `calibration:` section for `cams`: the top-level key and its `cameras:` block,
/// fixed precision, ending in a newline (a lidar block may follow, indented under the key).
std::string CalibrationYaml(const std::vector<CameraCalibration>& cams);

/// Reads the value of trial.yaml's `calibration:` key. Throws std::runtime_error naming the
/// key path ("calibration.cameras[0].K: ...") for a missing or malformed entry, a rotation that
/// is not orthonormal, or a non-positive focal length or image size.
std::vector<CameraCalibration> ReadCalibration(const YAML::Node& calibration);

/// Reads `calibration:` of a trial.yaml file. Throws TrialLogError
/// "path:line:col: error: calibration...: message" (no line when the block is missing).
std::vector<CameraCalibration> ReadCalibrationFile(const std::string& trial_yaml);

/// The camera called `name`; throws std::runtime_error listing the known ones when there is none.
const CameraCalibration& FindCamera(const std::vector<CameraCalibration>& cams,
                                    const std::string& name);

/// Pixel coordinates of points given in the vehicle frame V, by cv::projectPoints. `in_front`,
/// when given, receives 1 for points in front of the camera (Z_C > 0) and 0 for the others,
/// whose pixels are meaningless.
std::vector<cv::Point2d> ProjectPoints(const CameraCalibration& cam,
                                       const std::vector<cv::Point3d>& points_v,
                                       std::vector<uint8_t>* in_front = nullptr);

}  // namespace lagr::triallog
