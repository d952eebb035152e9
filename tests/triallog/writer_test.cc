// The TrialLog writer (triallog/writer.h) against the reader, on a small log the test builds
// itself (not the simulator's): every file of the format written, read back and compared; the
// writer's refusal of an existing log, its replacement and its clean-up after a failure. And the
// calibration reader on a hand-written trial.yaml.
#include "triallog/writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "triallog/calibration.h"
#include "triallog/lidar_io.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    static int counter = 0;
    path = fs::temp_directory_path() /
           ("lagr_writer_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  // Names in the folder, hidden ones included (temporary siblings of a log).
  std::vector<std::string> Entries() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(path)) v.push_back(e.path().filename().string());
    std::sort(v.begin(), v.end());
    return v;
  }
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CameraCalibration Camera(const std::string& name, double shift) {
  CameraCalibration c;
  c.name = name;
  c.mount = "mast";
  c.width = 64, c.height = 48;
  c.fx = 50, c.fy = 51, c.cx = 31.5, c.cy = 23.5;
  c.dist = {-0.1, 0.01, 0.001, -0.002, 0};
  c.R_CV = {0, -1, 0, 0, 0, -1, 1, 0, 0};  // x_C = -y_V, y_C = -z_V, z_C = x_V
  c.t_CV = {shift, 1.2, -0.3};
  return c;
}

// A log as a converter of real robot data would write it: one microphone, a lidar stop and one
// camera, without simulator truth.
struct HandLog {
  TrialYaml yaml;
  std::vector<PoseSample> pose;
  std::vector<TimeLabel> labels;
  std::vector<BoardInfo> boards;
  std::vector<float> mic;
  LidarCloud cloud;
  cv::Mat image, mask;

  HandLog() {
    TrialLog& l = yaml.log;
    l.locale_id = "yard", l.locale_role = "current";
    l.wheel_track_m = 0.66, l.wheel_radius_m = 0.195, l.bumper_front_x_m = 0.42;
    l.speed_mps = 0.5, l.waypoint_spacing_m = 2, l.stop_duration_s = 0.5, l.final_drive_m = 1;
    l.duration_s = 3, l.end_reason = "stall", l.t_rest_s = 2.9;
    l.stops = {{0, 0, 0.0, 0.5, 0.0, 0.0, 0.0}, {1, 1, 1.5, 2.0, 0.5, 0.01, 0.02}};
    l.moves = {{0, 1, 0.5, 1.5, 0.6, 1.2}, {1, -1, 2.0, 3.0, 2.1, 2.8}};
    ExteroStop e;
    e.stop = 1, e.t_image = 1.75, e.t_lidar_start = 1.6, e.t_lidar_end = 1.9, e.lidar_points = 2;
    e.lidar = "lidar/stop_001.ply", e.lidar_truth = "truth/lidar/stop_001.ply";
    e.left = "camera/left/stop_001.png", e.right = "camera/right/stop_001.png";
    e.left_label = "labels/left/stop_001.png", e.right_label = "labels/right/stop_001.png";
    l.extero = {e};
    for (int i = 0; i < 7; ++i) pose.push_back({0.5 * i, 0.1 * i, 0, 0.01 * i, 0.5});
    labels = {{0.5, 1.5, triallog::TerrainClass::kGrass},
              {2.0, 3.0, triallog::TerrainClass::kBramble}};
    SensorInfo s;
    s.name = "mic", s.type = "Electret", s.medium = "air", s.unit = "Pa", s.range = 20;
    s.gain = 2, s.mount = "bumper", s.mount_pos_m = {0.4, 0, 0.3}, s.axis = {1, 0, 0};
    s.bandwidth_hz = 4000, s.board = "daq", s.rate_hz = 8000, s.file = "proprio/mic.wav";
    for (int k = 0; k < 8000 * 3; ++k) mic.push_back(0.5f * std::sin(0.01f * k));
    s.samples = mic.size();
    yaml.sensors = {s};
    boards = {{"daq", 8000, {"mic"}, 16}};
    yaml.cameras = {Camera("left", 0.06), Camera("right", -0.06)};
    yaml.lidar = LidarExtrinsics{"mast", {1, 0, 0, 0, 1, 0, 0, 0, 1}, {0.1, 0, 1.0}};
    cloud.stop = 1;
    for (int i = 0; i < 2; ++i) {
      LidarPoint p;
      p.x = 3.0f + i, p.y = 0.5f, p.z = 0.1f, p.t = 1.7 + 0.01 * i, p.range = 3.1f;
      p.intensity = 0.4f, p.ret = 1, p.returns = 1, p.beam = 0.2f, p.beam_index = 5;
      p.cls = 4, p.part = 1, p.object = 3, p.true_range = 3.05f, p.true_w = {3, 0.5f, 0.1f};
      cloud.points.push_back(p);
    }
    image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(10, 120, 200));
    image(cv::Rect(12, 12, 16, 16)) = cv::Scalar(255, 0, 0);
    mask = cv::Mat(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
    mask(cv::Rect(0, 24, 64, 24)) = cv::Scalar(0, 200, 0);
  }

  void Write(TrialLogWriter& w) const {
    w.WriteTrialYaml(yaml);
    w.WritePose(pose);
    w.WriteLabels(labels);
    w.WriteClocks(boards, "daq", nullptr);
    auto wav = w.OpenSignal("mic", 8000);
    wav->Write(mic.data(), 1000);
    wav->Write(mic.data() + 1000, mic.size() - 1000);
    wav->Close();
    w.WriteCloud(cloud);
    for (const char* c : {"left", "right"}) w.WriteStopImages(c, 1, image, mask);
  }
};

TEST(TrialLogWriterTest, HandWrittenLogRoundTripsThroughTheReaders) {
  TempDir tmp;
  const HandLog h;
  const fs::path dir = tmp.path / "log";
  {
    TrialLogWriter w(dir, false);
    h.Write(w);
    EXPECT_FALSE(fs::exists(dir)) << "the log must appear only at Commit()";
    w.Commit();
  }
  const TrialLog l = ReadTrialLog(dir.string());
  EXPECT_EQ(l.version, 2);  // the oldest version that holds it: no version-3 key
  EXPECT_EQ(l.locale_id, "yard");
  EXPECT_EQ(l.locale_role, "current");
  EXPECT_DOUBLE_EQ(l.wheel_track_m, 0.66);
  EXPECT_DOUBLE_EQ(l.stop_duration_s, 0.5);
  EXPECT_DOUBLE_EQ(l.t_rest_s, 2.9);
  EXPECT_EQ(l.end_reason, "stall");
  ASSERT_EQ(l.stops.size(), 2u);
  EXPECT_DOUBLE_EQ(l.stops[1].yaw, 0.02);
  ASSERT_EQ(l.moves.size(), 2u);
  EXPECT_EQ(l.moves[1].to_waypoint, -1);
  ASSERT_EQ(l.pose.size(), h.pose.size());
  EXPECT_DOUBLE_EQ(l.pose[6].x, 0.6);
  ASSERT_EQ(l.labels.size(), 2u);
  EXPECT_EQ(l.labels[1].cls, triallog::TerrainClass::kBramble);
  ASSERT_EQ(l.extero.size(), 1u);
  EXPECT_EQ(l.extero[0].stop, 1);
  EXPECT_EQ(l.extero[0].lidar_points, 2u);
  EXPECT_EQ(l.extero[0].right_label, "labels/right/stop_001.png");

  const ProprioLog p = ReadProprio(dir.string());
  ASSERT_EQ(p.sensors.size(), 1u);
  EXPECT_EQ(p.sensors[0].unit, "Pa");
  EXPECT_DOUBLE_EQ(p.sensors[0].range, 20);
  EXPECT_EQ(p.sensors[0].mount_pos_m[0], 0.4);
  EXPECT_EQ(p.robot_clock_board, "daq");
  ASSERT_EQ(p.boards.size(), 1u);
  EXPECT_EQ(p.boards[0].bits, 16);
  EXPECT_EQ(LoadSignal(p, "mic").samples, h.mic);
  EXPECT_FALSE(ReadTrueClocks(dir.string()).present);

  const LidarCloud c = ReadStopCloud(dir.string(), 1, true);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1].x, 4.0f);
  EXPECT_EQ(c.points[1].t, 1.71);
  EXPECT_EQ(c.points[1].cls, 4);
  EXPECT_EQ(c.points[1].true_w, h.cloud.points[1].true_w);

  const auto cams = ReadCalibrationFile((dir / "trial.yaml").string());
  ASSERT_EQ(cams.size(), 2u);
  const CameraCalibration& left = FindCamera(cams, "left");
  EXPECT_EQ(left.width, 64);
  EXPECT_EQ(left.dist, h.yaml.cameras[0].dist);
  EXPECT_EQ(left.R_CV, h.yaml.cameras[0].R_CV);
  EXPECT_EQ(left.t_CV, h.yaml.cameras[0].t_CV);
  for (const std::string rel : {"camera/left/stop_001.png", "labels/right/stop_001.png"}) {
    const cv::Mat want = rel[0] == 'c' ? h.image : h.mask;
    const cv::Mat got = cv::imread((dir / rel).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(got.size(), want.size()) << rel;
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0) << rel;
  }
  // Without simulator truth the file index names none.
  const std::string yaml = Slurp(dir / "trial.yaml");
  EXPECT_EQ(yaml.find("truth_pose"), std::string::npos);
  EXPECT_NE(yaml.find("proprio_clocks: proprio/clocks.yaml"), std::string::npos);
  // The same log written twice gives the same bytes.
  const fs::path again = tmp.path / "again";
  {
    TrialLogWriter w(again, false);
    h.Write(w);
    w.Commit();
  }
  for (const char* f : {"trial.yaml", "pose.csv", "proprio/mic.wav", "lidar/stop_001.ply",
                        "camera/left/stop_001.png", "proprio/clocks.yaml"})
    EXPECT_EQ(Slurp(dir / f), Slurp(again / f)) << f;
}

TEST(TrialLogWriterTest, RefusesReplacesAndCleansUp) {
  TempDir tmp;
  const HandLog h;
  const fs::path dir = tmp.path / "log";
  {
    TrialLogWriter w(dir, false);
    h.Write(w);
    w.Commit();
  }
  const std::string before = Slurp(dir / "trial.yaml");
  try {
    TrialLogWriter w(dir, false);
    ADD_FAILURE() << "an existing log was not refused";
  } catch (const core::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("already exists"), std::string::npos) << e.what();
  }
  // A failure half-way (an empty image cannot be encoded): the old log stays, nothing is left.
  try {
    TrialLogWriter w(dir, true);
    HandLog other;
    other.yaml.log.locale_id = "other";
    other.Write(w);
    w.WriteStopImages("left", 0, cv::Mat(), cv::Mat());
    w.Commit();
    ADD_FAILURE() << "an empty image was written";
  } catch (const core::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("stop_000.png: error: cannot encode"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Slurp(dir / "trial.yaml"), before);
  EXPECT_EQ(tmp.Entries(), std::vector<std::string>{"log"});
  // Replacing: the new log in place of the old one, no temporary folder left.
  {
    TrialLogWriter w(dir, true);
    HandLog other;
    other.yaml.log.locale_id = "other";
    other.Write(w);
    EXPECT_EQ(ReadTrialLog(dir.string()).locale_id, "yard") << "replaced before Commit()";
    w.Commit();
  }
  EXPECT_EQ(ReadTrialLog(dir.string()).locale_id, "other");
  EXPECT_EQ(tmp.Entries(), std::vector<std::string>{"log"});
}

TEST(WritePngTest, WritesAtomicallyAndFailsCleanly) {
  TempDir tmp;
  cv::Mat img(20, 30, CV_8UC3, cv::Scalar(10, 200, 30));
  WritePng(tmp.path / "a.png", img);
  const cv::Mat back = cv::imread((tmp.path / "a.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0);
  // The folder cannot be made (a file is in the way): an error, and no temporary left behind.
  std::ofstream(tmp.path / "file") << "x";
  EXPECT_THROW(WritePng(tmp.path / "file" / "b.png", img), core::IoError);
  EXPECT_THROW(WritePng(tmp.path / "c.png", cv::Mat()), core::IoError);
  EXPECT_EQ(tmp.Entries(), (std::vector<std::string>{"a.png", "file"}));
}

// A trial.yaml written by hand, as from a real checkerboard calibration.
const char* kCalibrationYaml = R"(format: lagrsim-triallog
version: 2
calibration:
  cameras:
    - name: left
      image_size_px: [640, 480]
      K: [[500, 0, 319.5], [0, 505, 239.5], [0, 0, 1]]
      distortion: [0, 0, 0, 0, 0]
      R_CV: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
      t_CV_m: [0.1, 1.0, -0.2]
    - name: right
      mount: mast
      image_size_px: [640, 480]
      K: [[500, 0, 319.5], [0, 500, 239.5], [0, 0, 1]]
      distortion: [-0.2, 0.05, 0, 0, 0]
      R_CV: [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
      t_CV_m: [-0.1, 1.0, -0.2]
)";

TEST(CalibrationReaderTest, ReadsAHandWrittenBlock) {
  TempDir tmp;
  const fs::path ty = tmp.path / "trial.yaml";
  std::ofstream(ty) << kCalibrationYaml;
  const auto cams = ReadCalibrationFile(ty.string());
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].mount, "");
  EXPECT_EQ(cams[1].mount, "mast");
  EXPECT_EQ(cams[0].fy, 505);
  EXPECT_EQ(cams[1].dist[0], -0.2);
  EXPECT_EQ(cams[1].t_CV[0], -0.1);
  try {
    FindCamera(cams, "middle");
    ADD_FAILURE() << "an unknown camera was found";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "calibration: no camera 'middle' (cameras: left, right)");
  }
  // A point 10 m ahead of the vehicle and one behind it: OpenCV's projection agrees with the
  // model's for the first and flags the second as behind the camera.
  const CameraCalibration& r = FindCamera(cams, "right");
  std::vector<uint8_t> front;
  const auto px = ProjectPoints(r, {{10, 0.5, 0.3}, {-5, 0, 1}}, &front);
  ASSERT_EQ(px.size(), 2u);
  EXPECT_EQ(front, (std::vector<uint8_t>{1, 0}));
  double u = 0, v = 0;
  ASSERT_TRUE(r.Project({10, 0.5, 0.3}, &u, &v));
  EXPECT_NEAR(px[0].x, u, 1e-6);
  EXPECT_NEAR(px[0].y, v, 1e-6);
  EXPECT_FALSE(r.Project({-5, 0, 1}, &u, &v));
}

TEST(CalibrationReaderTest, ErrorsNameTheFileTheLineAndTheKey) {
  TempDir tmp;
  const fs::path ty = tmp.path / "trial.yaml";
  auto error = [&](const std::string& text) {
    std::ofstream(ty) << text;
    try {
      ReadCalibrationFile(ty.string());
    } catch (const TrialLogError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // No calibration block at all.
  EXPECT_EQ(error("format: lagrsim-triallog\nversion: 2\n"),
            ty.string() + ": error: calibration: expected a mapping");
  // The second camera's K with a skew (line 14 of the text, column 10 = the value).
  std::string skew = kCalibrationYaml;
  skew.replace(skew.find("[[500, 0, 319.5], [0, 500,"), 8, "[[500, 1");
  EXPECT_EQ(error(skew), ty.string() +
                             ":14:10: error: calibration.cameras[1].K: must be "
                             "[[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
  // A rotation that is not one.
  std::string bad_r = kCalibrationYaml;
  bad_r.replace(bad_r.find("R_CV: [[0, -1, 0]"), 17, "R_CV: [[0, -2, 0]");
  EXPECT_EQ(error(bad_r), ty.string() +
                              ":9:13: error: calibration.cameras[0].R_CV: must be a "
                              "rotation (orthonormal, determinant +1)");
  // A missing entry: the position of the camera that lacks it.
  std::string no_t = kCalibrationYaml;
  no_t.erase(no_t.find("      t_CV_m: [0.1"),
             std::string("      t_CV_m: [0.1, 1.0, -0.2]\n").size());
  EXPECT_EQ(error(no_t), ty.string() +
                             ":5:7: error: calibration.cameras[0].t_CV_m: expected a "
                             "list of 3 numbers");
}

}  // namespace
}  // namespace lagr::triallog
