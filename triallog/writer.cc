#include "triallog/writer.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "core/format.h"
#include "triallog/lidar_ply.h"

namespace lagr::triallog {
namespace fs = std::filesystem;
namespace {

using core::FormatNumber;

std::string F9(double v) { return core::Fixed(v, 9); }

std::string Matrix3(const std::array<double, 9>& m) {
  std::string o = "[";
  for (int i = 0; i < 3; ++i) {
    o += i ? ", [" : "[";
    for (int j = 0; j < 3; ++j) {
      if (j) o += ", ";
      o += F9(m[3 * i + j]);
    }
    o += "]";
  }
  o += "]";
  return o;
}

std::string Vector3(const std::array<double, 3>& v) {
  // Appended piece by piece: GCC 12 misreports "[" + std::string with -Wrestrict.
  std::string o = "[";
  o += F9(v[0]);
  o += ", ";
  o += F9(v[1]);
  o += ", ";
  o += F9(v[2]);
  o += "]";
  return o;
}

// The lidar's extrinsics and, for each camera, the camera <- lidar transform:
// X_C = R_CV (R_VL X_L + t_VL) + t_CV = R_CL X_L + t_CL.
std::string LidarCalibrationYaml(const LidarExtrinsics& lidar,
                                 const std::vector<CameraCalibration>& cams) {
  const auto& R_VL = lidar.R_VL;
  const auto& t_VL = lidar.t_VL;
  std::string o;
  o += "  lidar:  # the wobbler frame L (mechanism at rest) in V: X_V = R_VL X_L + t_VL; "
       "lidar/stop_NNN.ply points are in V already\n";
  o += "    mount: " + lidar.mount + "\n";
  o += "    R_VL: " + Matrix3(R_VL) + "\n";
  o += "    t_VL_m: " + Vector3(t_VL) + "\n";
  if (!cams.empty()) {
    o += "    cameras:  # X_C = R_CL X_L + t_CL for each camera\n";
    for (const auto& c : cams) {
      std::array<double, 9> R_CL{};
      std::array<double, 3> t_CL{};
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k) R_CL[3 * i + j] += c.R_CV[3 * i + k] * R_VL[3 * k + j];
        t_CL[i] = c.t_CV[i];
        for (int k = 0; k < 3; ++k) t_CL[i] += c.R_CV[3 * i + k] * t_VL[k];
      }
      o += "      - {name: " + c.name + ", R_CL: " + Matrix3(R_CL) + ", t_CL_m: " + Vector3(t_CL) +
           "}\n";
    }
  }
  return o;
}

void HeaderYaml(const TrialLog& l, int version, std::ostringstream& o) {
  o << "# lagrsim TrialLog; format documented in docs/triallog.md\n";
  o << "format: " << kTrialLogFormat << "\n";
  o << "version: " << version << "\n";
  o << "locale: {id: \"" << l.locale_id << "\", role: " << l.locale_role << "}\n";
  o << "scenario: \"" << l.scenario << "\"\n";
  o << "seed: " << l.seed << "\n";
  o << "frames:\n";
  o << "  local: \"L: the robot's pose-estimate frame, fixed at the trial start; x forward at the "
       "start, z up; 2-D poses\"\n";
  o << "  vehicle: \"V: origin at the centre of the front wheel axle projected on the ground, x "
       "forward, y left, z up\"\n";
  o << "robot:\n";
  o << "  wheel_track_m: " << core::Fixed(l.wheel_track_m, 4) << "\n";
  o << "  wheel_radius_m: " << core::Fixed(l.wheel_radius_m, 4) << "\n";
  o << "  bumper_front_x_m: " << core::Fixed(l.bumper_front_x_m, 4) << "\n";
  o << "procedure:\n";
  o << "  speed_mps: " << core::Fixed(l.speed_mps, 4) << "\n";
  o << "  waypoint_spacing_m: " << core::Fixed(l.waypoint_spacing_m, 4) << "\n";
  o << "  stop_duration_s: " << core::Fixed(l.stop_duration_s, 4) << "\n";
  o << "  final_drive_m: " << core::Fixed(l.final_drive_m, 4) << "\n";
  o << "duration_s: " << core::Fixed(l.duration_s, 3) << "\n";
  o << "end: {reason: " << l.end_reason << ", t_rest: " << core::Fixed(l.t_rest_s, 3) << "}\n";
  o << "stops:  # index, waypoint, t_start, t_end (s), robot's pose estimate at the midpoint (m, "
       "m, rad)\n";
  for (const Stop& s : l.stops)
    o << "  - {index: " << s.index << ", waypoint: " << s.waypoint
      << ", t_start: " << core::Fixed(s.t_start, 3) << ", t_end: " << core::Fixed(s.t_end, 3)
      << ", x: " << core::Fixed(s.x, 4) << ", y: " << core::Fixed(s.y, 4)
      << ", yaw: " << core::Fixed(s.yaw, 5) << "}\n";
  o << "moving_intervals:  # to_waypoint -1 = the final drive into the above-ground class\n";
  for (const MovingInterval& m : l.moves)
    o << "  - {index: " << m.index << ", to_waypoint: " << m.to_waypoint
      << ", t_start: " << core::Fixed(m.t_start, 3) << ", t_end: " << core::Fixed(m.t_end, 3)
      << ", t_cv_start: " << core::Fixed(m.t_cv_start, 3)
      << ", t_cv_end: " << core::Fixed(m.t_cv_end, 3) << "}\n";
  if (l.classes.empty()) return;
  o << "classes:  # the class vocabulary of labels/intervals.csv (class value = position)\n";
  for (const std::string& c : l.classes) o << "  - \"" << c << "\"\n";
}

void SensorsYaml(const std::vector<SensorInfo>& sensors, std::ostringstream& o) {
  if (sensors.empty()) return;
  o << "sensors:  # proprio/<name>.wav: float samples = output / range, at the board's rate and "
       "clock\n";
  for (const SensorInfo& s : sensors) {
    o << "  - {name: " << s.name << ", type: " << s.type << ", medium: " << s.medium
      << ", unit: " << s.unit << ", range: " << FormatNumber(s.range)
      << ", gain: " << FormatNumber(s.gain) << ", mount: " << s.mount << ", mount_pos_m: ["
      << core::Fixed(s.mount_pos_m[0], 4) << ", " << core::Fixed(s.mount_pos_m[1], 4) << ", "
      << core::Fixed(s.mount_pos_m[2], 4) << "], axis: [" << core::Fixed(s.axis[0], 4) << ", "
      << core::Fixed(s.axis[1], 4) << ", " << core::Fixed(s.axis[2], 4)
      << "], bandwidth_hz: " << FormatNumber(s.bandwidth_hz) << ", board: " << s.board
      << ", rate_hz: " << FormatNumber(s.rate_hz) << ", samples: " << s.samples
      << ", clipped: " << s.clipped << ", file: " << s.file << "}\n";
  }
}

void ExteroYaml(const std::vector<ExteroStop>& extero, std::ostringstream& o) {
  if (extero.empty()) return;
  o << "extero:  # per stop: image pair at t_image (the stop's midpoint), lidar cloud of "
       "[t_lidar_start, t_lidar_end)\n";
  for (const ExteroStop& e : extero) {
    o << "  - {stop: " << e.stop << ", t_image: " << core::Fixed(e.t_image, 3);
    if (!e.lidar.empty())
      o << ", t_lidar_start: " << core::Fixed(e.t_lidar_start, 3)
        << ", t_lidar_end: " << core::Fixed(e.t_lidar_end, 3)
        << ", lidar_points: " << e.lidar_points << ", lidar: " << e.lidar
        << ", truth_lidar: " << e.lidar_truth;
    if (!e.left.empty())
      o << ", left: " << e.left << ", right: " << e.right << ", left_label: " << e.left_label
        << ", right_label: " << e.right_label;
    o << "}\n";
  }
}

}  // namespace

std::string CalibrationBlock(const std::vector<CameraCalibration>& cameras,
                             const std::optional<LidarExtrinsics>& lidar) {
  std::string o = cameras.empty() ? "" : CalibrationYaml(cameras);
  if (lidar) {
    if (o.empty()) o = "calibration:\n";
    o += LidarCalibrationYaml(*lidar, cameras);
  }
  return o;
}

int TrialYamlVersion(const TrialYaml& y) {
  bool v3 = !y.log.classes.empty() || y.boards_synchronised;
  for (const SensorInfo& s : y.sensors) v3 = v3 || s.rate_hz != std::round(s.rate_hz);
  return v3 ? 3 : 2;
}

std::string TrialYamlText(const TrialYaml& y) {
  std::ostringstream o;
  HeaderYaml(y.log, TrialYamlVersion(y), o);
  SensorsYaml(y.sensors, o);
  o << CalibrationBlock(y.cameras, y.lidar);
  ExteroYaml(y.log.extero, o);
  o << "files:\n";
  o << "  pose: pose.csv\n";
  o << "  labels: labels/intervals.csv\n";
  if (y.simulator_truth) {
    o << "  truth_pose: truth/pose.csv\n";
    o << "  truth_state: truth/state.csv\n";
    o << "  truth_events: truth/events.csv\n";
    o << "  truth_objects: truth/objects.csv\n";
    o << "  truth_scenario: truth/scenario.yaml\n";
    o << "  truth_map: truth/scene_map.png\n";
  }
  if (!y.sensors.empty()) {
    o << "  proprio_clocks: proprio/clocks.yaml\n";
    if (y.simulator_truth) o << "  truth_clocks: truth/clocks.yaml\n";
  }
  return o.str();
}

void WritePng(const fs::path& path, const cv::Mat& img) {
  std::vector<uint8_t> buf;
  if (img.empty() || !cv::imencode(".png", img, buf))
    throw core::IoError(path.string() + ": error: cannot encode the image as PNG");
  core::WriteFileAtomic(path,
                        std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

TrialLogWriter::TrialLogWriter(const fs::path& dir, bool replace) : dir_(dir, replace) {}

void TrialLogWriter::WriteFile(const std::string& rel, const std::string& bytes) {
  core::WriteFileAtomic(Path(rel), bytes);
}

void TrialLogWriter::WriteTrialYaml(const TrialYaml& y) {
  WriteFile("trial.yaml", TrialYamlText(y));
}

void TrialLogWriter::WritePose(const std::vector<PoseSample>& pose) {
  std::string o = "t,x,y,yaw,speed\n";
  for (const PoseSample& s : pose)
    o += core::Fixed(s.t, 3) + "," + core::Fixed(s.x, 5) + "," + core::Fixed(s.y, 5) + "," +
         core::Fixed(s.yaw, 6) + "," + core::Fixed(s.speed, 4) + "\n";
  WriteFile("pose.csv", o);
}

void TrialLogWriter::WriteLabels(const std::vector<TimeLabel>& labels,
                                 const std::vector<std::string>& classes) {
  std::string o = "t_start,t_end,class\n";
  for (const TimeLabel& l : labels) {
    const auto i = static_cast<size_t>(l.cls);
    if (!classes.empty() && i >= classes.size())
      throw std::runtime_error(Path("labels/intervals.csv").string() + ": error: class value " +
                               std::to_string(i) + " is not in the log's vocabulary of " +
                               std::to_string(classes.size()) + " classes");
    o += core::Fixed(l.t_start, 3) + "," + core::Fixed(l.t_end, 3) + "," +
         ClassLabel(classes, l.cls) + "\n";
  }
  WriteFile("labels/intervals.csv", o);
}

void TrialLogWriter::WriteClocks(const std::vector<BoardInfo>& boards,
                                 const std::string& robot_clock_board,
                                 const std::vector<BoardClock>* truth, bool synchronised) {
  std::string known =
      "# what is known about the DAQ boards; their offsets and drifts must be recovered\n"
      "# from the rubber-mallet bangs at the trial start\nboards:\n";
  for (const BoardInfo& b : boards) {
    std::string sig;
    for (const auto& s : b.signals) sig += (sig.empty() ? "" : ", ") + s;
    known += "  - {name: " + b.name + ", rate_hz: " + FormatNumber(b.rate_hz) +
             ", bits: " + std::to_string(b.bits) + ", signals: [" + sig + "]}\n";
  }
  if (!robot_clock_board.empty()) known += "robot_clock_board: " + robot_clock_board + "\n";
  if (synchronised)
    known +=
        "# every board's samples are already on the robot's clock (version 3)\n"
        "synchronised: true\n";
  WriteFile("proprio/clocks.yaml", known);
  if (!truth) return;
  std::string t =
      "# the true board clocks: t_board = clock_offset_s + (1 + clock_drift_ppm * 1e-6) * "
      "t_robot\nboards:\n";
  for (const BoardClock& c : *truth)
    t += "  - {name: " + c.name + ", clock_offset_s: " + FormatNumber(c.clock_offset_s) +
         ", clock_drift_ppm: " + FormatNumber(c.clock_drift_ppm) + "}\n";
  WriteFile("truth/clocks.yaml", t);
}

std::unique_ptr<WavWriter> TrialLogWriter::OpenSignal(const std::string& name, int rate_hz) {
  const fs::path dir = Path("proprio");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw core::IoError(dir.string() + ": error: cannot create the folder: " + ec.message());
  return std::make_unique<WavWriter>((dir / (name + ".wav")).string(), rate_hz);
}

void TrialLogWriter::WriteCloud(const LidarCloud& cloud) {
  WriteStopCloud(dir_.path().string(), cloud);
}

std::array<std::string, 2> TrialLogWriter::WriteStopImages(const std::string& camera, int stop,
                                                           const cv::Mat& image,
                                                           const cv::Mat& mask) {
  char name[32];
  std::snprintf(name, sizeof name, "/stop_%03d.png", stop);
  const std::array<std::string, 2> rel = {"camera/" + camera + name, "labels/" + camera + name};
  WritePng(Path(rel[0]), image);
  WritePng(Path(rel[1]), mask);
  return rel;
}

}  // namespace lagr::triallog
