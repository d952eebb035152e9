#include "tests/perception/vision_test_log.h"

#include <cmath>
#include <opencv2/core.hpp>

#include "triallog/lidar_cloud.h"
#include "triallog/writer.h"

namespace lagr::perception::testlog {

using triallog::TerrainClass;

TerrainClass ClassAt(double x, double y) {
  if (std::abs(y) <= 0.33) return x < 2 ? TerrainClass::kGrass : TerrainClass::kBramble;
  return y > 0 ? TerrainClass::kGrass : TerrainClass::kBramble;
}

namespace {

triallog::CameraCalibration Camera(const std::string& name, double y_v) {
  triallog::CameraCalibration c;
  c.name = name;
  c.mount = "mast";
  c.width = c.height = 200;
  c.fx = c.fy = 100;
  c.cx = c.cy = 100;
  c.R_CV = {0, -1, 0, 0, 0, -1, 1, 0, 0};  // C: x right (-y_V), y down (-z_V), z forward (x_V)
  c.t_CV = {y_v, 1, 0};                    // -R_CV (0, y_v, 1)
  return c;
}

// The image and the painted mask of a camera at (0, y_v, 1) of V: the ground by ClassAt, the
// sky (no class) above the horizon.
std::array<cv::Mat, 2> Render(const triallog::CameraCalibration& c, double y_v) {
  cv::Mat img(c.height, c.width, CV_8UC3), mask(c.height, c.width, CV_8UC3);
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const double xn = (u - c.cx) / c.fx, yn = (v - c.cy) / c.fy;
      if (yn <= 0.01) {
        img.at<cv::Vec3b>(v, u) = {200, 180, 150};
        mask.at<cv::Vec3b>(v, u) = {0, 0, 0};
        continue;
      }
      const double s = 1 / yn, x = s, y = y_v - xn * s;
      const TerrainClass k = ClassAt(x, y);
      const int n = static_cast<int>((u * 7 + v * 13) % 11) - 5;  // a little texture
      img.at<cv::Vec3b>(v, u) = k == TerrainClass::kGrass ? cv::Vec3b(40 + n, 150 + n, 50 + n)
                                                          : cv::Vec3b(40 + n, 60 + n, 140 + n);
      const auto m = triallog::ClassColorBgr(k);
      mask.at<cv::Vec3b>(v, u) = {m[0], m[1], m[2]};
    }
  return {img, mask};
}

triallog::LidarCloud Cloud() {
  triallog::LidarCloud cloud;
  cloud.stop = 0;
  cloud.t_center = 0.5;
  auto add = [&](double x, double y, double z, double t) {
    triallog::LidarPoint p;
    p.x = static_cast<float>(x), p.y = static_cast<float>(y), p.z = static_cast<float>(z);
    p.t = t;
    p.range = static_cast<float>(std::sqrt(x * x + y * y + (z - 1) * (z - 1)));
    p.cls = static_cast<uint8_t>(ClassAt(x, y));
    p.true_range = p.range;
    cloud.points.push_back(p);
  };
  for (int i = 5; i <= 55; ++i)
    for (int j = -30; j <= 30; ++j) add(0.1 * i, 0.1 * j, 0, 0.5);
  add(-2, 0, 0, 0.5);  // behind the cameras
  add(3, 0, 0, 2.5);   // outside the 3 s lidar window centred on 0.5 s
  return cloud;
}

triallog::TrialLog Header(const Options& o) {
  triallog::TrialLog l;
  l.locale_id = "handmade-vision";
  l.locale_role = "current";
  l.wheel_track_m = 0.66, l.wheel_radius_m = 0.195, l.bumper_front_x_m = 0.42;
  l.speed_mps = 1, l.waypoint_spacing_m = 4;
  l.duration_s = 6;
  l.end_reason = "stall";
  l.stops = {{0, 0, 0.0, 1.0, o.x0, o.y0, o.yaw0}};
  l.moves = {{0, -1, 1.0, 5.0, 1.2, 4.8}};
  l.labels = {{1.2, 3.0, TerrainClass::kGrass}, {3.0, 4.8, TerrainClass::kBramble}};
  for (int i = 0; i <= 60; ++i) {
    const double t = 0.1 * i, s = std::clamp(t - 1, 0.0, 4.0);
    l.pose.push_back({t, o.x0 + s * std::cos(o.yaw0), o.y0 + s * std::sin(o.yaw0), o.yaw0,
                      t > 1 && t < 5 ? 1.0 : 0.0});
  }
  return l;
}

}  // namespace

triallog::CameraCalibration LeftCamera() { return Camera("left", 0); }

void Write(const std::filesystem::path& dir, const Options& o) {
  triallog::TrialLogWriter w(dir, true);
  triallog::TrialYaml y;
  y.log = Header(o);
  triallog::ExteroStop e;
  e.stop = 0;
  e.t_image = 0.5;
  if (o.lidar) {
    const triallog::LidarCloud cloud = Cloud();
    w.WriteCloud(cloud);
    e.t_lidar_start = -1, e.t_lidar_end = 2;
    e.lidar_points = cloud.points.size();
    e.lidar = "lidar/stop_000.ply";
    e.lidar_truth = "truth/lidar/stop_000.ply";
  }
  std::vector<triallog::CameraCalibration> cams = {Camera("left", 0), Camera("right", -0.2)};
  if (o.cameras) {
    const auto l = Render(cams[0], 0), r = Render(cams[1], -0.2);
    const auto lp = w.WriteStopImages("left", 0, l[0], l[1]);
    const auto rp = w.WriteStopImages("right", 0, r[0], r[1]);
    e.left = lp[0], e.left_label = lp[1], e.right = rp[0], e.right_label = rp[1];
  }
  if (o.lidar || o.cameras) y.log.extero.push_back(e);
  cams[0].cx += o.cx_shift_px;
  if (o.calibration) y.cameras = cams;
  w.WriteTrialYaml(y);
  w.WritePose(y.log.pose);
  w.WriteLabels(y.log.labels);
  w.Commit();
}

}  // namespace lagr::perception::testlog
