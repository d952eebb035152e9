#pragma once
// The one writer of a TrialLog (docs/triallog.md). A TrialLogWriter builds the log in a hidden
// folder beside its destination (core::AtomicDir) and moves it into place at Commit(); destroyed
// without Commit() (an exception) it removes everything it wrote, and an existing log is
// replaced only at Commit(). Every file of the format is written here, from the schema structs
// the reader returns (triallog/trial_log.h, proprio_io.h, calibration.h, lidar_cloud.h), so a
// converter of real robot data writes logs the same way the simulator does. Errors throw
// std::runtime_error (core::IoError for I/O) naming the path: "path: error: message".
#include <array>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "triallog/calibration.h"
#include "triallog/lidar_cloud.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"
#include "triallog/wav.h"

namespace lagr::triallog {

/// The lidar's extrinsics in trial.yaml's `calibration.lidar`: the wobbler frame L (mechanism at
/// rest) in V, X_V = R_VL X_L + t_VL. The writer adds each camera's R_CL, t_CL.
struct LidarExtrinsics {
  std::string mount;
  std::array<double, 9> R_VL{};  ///< row-major
  std::array<double, 3> t_VL{};  ///< m
};

/// Everything trial.yaml holds. `log` gives the header, the stops and the moving intervals (its
/// pose and labels go to their own files); `sensors` the proprioceptive signals (their `file`
/// relative to the log); the calibration is written when there are cameras or a lidar.
struct TrialYaml {
  TrialLog log;
  std::vector<SensorInfo> sensors;
  std::vector<CameraCalibration> cameras;
  std::optional<LidarExtrinsics> lidar;
  /// Simulator ground truth written beside the log (listed under `files:`): truth/pose.csv,
  /// state.csv, events.csv, objects.csv, scenario.yaml, scene_map.png and, with sensors,
  /// truth/clocks.yaml.
  bool simulator_truth = false;
  /// The boards already run on the robot's clock (WriteClocks' `synchronised`; version 3).
  bool boards_synchronised = false;
};

/// The version trial.yaml gets: the oldest that holds it (3 with a class vocabulary, synchronised
/// boards or a fractional board rate, else 2), so simulated logs keep their version-2 bytes.
int TrialYamlVersion(const TrialYaml& y);

/// The text of trial.yaml (format name and version first), fixed precision.
std::string TrialYamlText(const TrialYaml& y);
/// trial.yaml's `calibration:` block: the cameras (CalibrationYaml) and the lidar, ending in a
/// newline; "" when there are neither.
std::string CalibrationBlock(const std::vector<CameraCalibration>& cameras,
                             const std::optional<LidarExtrinsics>& lidar);

/// Encodes `img` (CV_8UC3 BGR or CV_8U) as PNG and writes it to `path` atomically.
void WritePng(const std::filesystem::path& path, const cv::Mat& img);

class TrialLogWriter {
 public:
  /// Refuses an existing `dir` unless `replace` (core::IoError "dir: error: already exists").
  TrialLogWriter(const std::filesystem::path& dir, bool replace);

  /// Where a file of the log (relative path) is being written.
  std::filesystem::path Path(const std::string& rel) const { return dir_.path() / rel; }
  const std::filesystem::path& destination() const { return dir_.destination(); }

  void WriteTrialYaml(const TrialYaml& y);
  /// pose.csv: the robot's own estimate (t, x, y, yaw, speed), t increasing.
  void WritePose(const std::vector<PoseSample>& pose);
  /// labels/intervals.csv, the classes named by `classes` (the log's vocabulary, TrialLog::classes;
  /// empty: the thesis's names). Throws std::runtime_error for a class outside the vocabulary.
  void WriteLabels(const std::vector<TimeLabel>& labels,
                   const std::vector<std::string>& classes = {});
  /// proprio/clocks.yaml (what is known about the boards) and, when `truth` is given,
  /// truth/clocks.yaml (simulation only). `synchronised`: every board already runs on the
  /// robot's clock (`synchronised: true`, version 3; set TrialYaml::boards_synchronised too).
  void WriteClocks(const std::vector<BoardInfo>& boards, const std::string& robot_clock_board,
                   const std::vector<BoardClock>* truth, bool synchronised = false);
  /// proprio/<name>.wav, to be filled block by block and closed by the caller.
  std::unique_ptr<WavWriter> OpenSignal(const std::string& name, int rate_hz);
  /// lidar/stop_NNN.ply and truth/lidar/stop_NNN.ply of `cloud`.
  void WriteCloud(const LidarCloud& cloud);
  /// camera/<camera>/stop_NNN.png and labels/<camera>/stop_NNN.png; returns their paths
  /// relative to the log (image, mask).
  std::array<std::string, 2> WriteStopImages(const std::string& camera, int stop,
                                             const cv::Mat& image, const cv::Mat& mask);
  /// Any other file (simulator truth), as bytes.
  void WriteFile(const std::string& rel, const std::string& bytes);

  /// Moves the finished log into place.
  void Commit() { dir_.Commit(); }

 private:
  core::AtomicDir dir_;
};

}  // namespace lagr::triallog
