#include "report/extero_figures.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "triallog/calibration.h"
#include "triallog/lidar_io.h"
#include "triallog/trial_log.h"

namespace lagr::report {

namespace {

using triallog::TerrainClass;

struct StopFiles {
  std::string image, mask;
};

// trial.yaml's `extero:` list, through the TrialLog reader.
std::vector<triallog::ExteroStop> Extero(const std::string& dir) {
  auto ex = triallog::ReadTrialLog(dir).extero;
  if (ex.empty())
    throw std::runtime_error(
        dir +
        "/trial.yaml: no 'extero:' list (a TrialLog without lidar and cameras, or of version 1)");
  return ex;
}

StopFiles FilesOf(const std::string& dir, int stop, const std::string& camera) {
  for (const auto& e : Extero(dir))
    if (e.stop == stop) {
      const std::string img = camera == "left" ? e.left : camera == "right" ? e.right : "";
      const std::string lab = camera == "left"    ? e.left_label
                              : camera == "right" ? e.right_label
                                                  : "";
      if (img.empty() || lab.empty())
        throw std::runtime_error(dir + "/trial.yaml: extero: stop " + std::to_string(stop) +
                                 " has no '" + camera + "' image and label");
      return {dir + "/" + img, dir + "/" + lab};
    }
  throw std::runtime_error(dir + "/trial.yaml: extero: no stop " + std::to_string(stop));
}

cv::Mat ReadPng(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error(path + ": cannot read the image");
  return m;
}

// Painted class of each mask pixel: class index, kNumClasses for "no class".
cv::Mat MaskClasses(const cv::Mat& mask, const std::string& path) {
  cv::Mat idx(mask.size(), CV_8U, cv::Scalar(triallog::kNumClasses));
  std::array<cv::Vec3b, triallog::kNumClasses> col;
  for (int k = 0; k < triallog::kNumClasses; ++k) {
    const auto c = triallog::ClassColorBgr(static_cast<TerrainClass>(k));
    col[k] = cv::Vec3b(c[0], c[1], c[2]);
  }
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      const cv::Vec3b p = mask.at<cv::Vec3b>(y, x);
      int k = 0;
      while (k < triallog::kNumClasses && col[k] != p) ++k;
      if (k == triallog::kNumClasses && p != cv::Vec3b(0, 0, 0))
        throw std::runtime_error(path + ": pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                 ") has a colour that is no class colour");
      idx.at<uint8_t>(y, x) = static_cast<uint8_t>(k);
    }
  return idx;
}

struct Projected {
  std::vector<cv::Point2d> px;
  std::vector<uint8_t> front;
  std::vector<triallog::LidarPoint> pts;
};

Projected Project(const std::string& dir, int stop, const std::string& camera) {
  Projected p;
  const auto cams = triallog::ReadCalibrationFile(dir + "/trial.yaml");
  const auto& cam = triallog::FindCamera(cams, camera);
  p.pts = triallog::ReadLidarPly(triallog::LidarPlyPath(dir, stop));
  std::vector<cv::Point3d> v;
  v.reserve(p.pts.size());
  for (const auto& q : p.pts) v.emplace_back(q.x, q.y, q.z);
  p.px = triallog::ProjectPoints(cam, v, &p.front);
  return p;
}

}  // namespace

int ExteroStops(const std::string& dir) { return static_cast<int>(Extero(dir).size()); }

cv::Mat DrawProjection(const std::string& dir, int stop, const ProjectionOptions& opt) {
  const StopFiles f = FilesOf(dir, stop, opt.camera);
  cv::Mat img = ReadPng(opt.on_mask ? f.mask : f.image);
  const Projected p = Project(dir, stop, opt.camera);
  std::vector<triallog::LidarPoint> truth = p.pts;  // the truth fields are read when needed
  if (opt.colour == PointColour::kClass)
    triallog::ReadLidarTruthPly(triallog::LidarTruthPlyPath(dir, stop), &truth);
  std::vector<size_t> order(p.pts.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return p.pts[a].range > p.pts[b].range; });
  cv::Mat lut(1, 256, CV_8UC3);
  {
    cv::Mat ramp(1, 256, CV_8U);
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::applyColorMap(ramp, lut, cv::COLORMAP_TURBO);
  }
  for (size_t i : order) {
    if (!p.front[i]) continue;
    const cv::Point q(static_cast<int>(std::lround(p.px[i].x)),
                      static_cast<int>(std::lround(p.px[i].y)));
    if (q.x < 0 || q.y < 0 || q.x >= img.cols || q.y >= img.rows) continue;
    cv::Scalar c;
    if (opt.colour == PointColour::kClass) {
      const auto k = triallog::ClassColorBgr(static_cast<TerrainClass>(truth[i].cls));
      c = opt.on_mask ? cv::Scalar(255 - k[0], 255 - k[1], 255 - k[2])
                      : cv::Scalar(k[0], k[1], k[2]);
    } else {
      const int b = std::clamp(static_cast<int>(255 * p.pts[i].range / opt.max_range_m), 0, 255);
      const cv::Vec3b v = lut.at<cv::Vec3b>(0, b);
      c = cv::Scalar(v[0], v[1], v[2]);
    }
    cv::circle(img, q, opt.radius_px, c, cv::FILLED, cv::LINE_8);
  }
  return img;
}

ProjectionCheck CheckProjection(const std::string& dir, int stop, const std::string& camera,
                                int boundary_px, const std::vector<uint8_t>* visible) {
  const StopFiles f = FilesOf(dir, stop, camera);
  const cv::Mat cls = MaskClasses(ReadPng(f.mask), f.mask);
  // Pixels within boundary_px of another class (or of no class): the max and min of the class
  // index over the square neighbourhood differ.
  cv::Mat hi, lo;
  const cv::Mat k =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * boundary_px + 1, 2 * boundary_px + 1));
  cv::dilate(cls, hi, k);
  cv::erode(cls, lo, k);
  const Projected p = Project(dir, stop, camera);
  std::vector<triallog::LidarPoint> truth = p.pts;
  triallog::ReadLidarTruthPly(triallog::LidarTruthPlyPath(dir, stop), &truth);
  if (visible && visible->size() != p.pts.size())
    throw std::invalid_argument("CheckProjection: visibility flags for " +
                                std::to_string(visible->size()) + " points, the cloud has " +
                                std::to_string(p.pts.size()));
  ProjectionCheck r;
  r.points = static_cast<int64_t>(p.pts.size());
  for (size_t i = 0; i < p.pts.size(); ++i) {
    if (!p.front[i]) continue;
    const int x = static_cast<int>(std::lround(p.px[i].x)),
              y = static_cast<int>(std::lround(p.px[i].y));
    if (x < 0 || y < 0 || x >= cls.cols || y >= cls.rows) continue;
    ++r.in_image;
    if (visible && (*visible)[i] != 1) {
      ++((*visible)[i] == 0 ? r.occluded : r.off_surface);
      continue;
    }
    if (hi.at<uint8_t>(y, x) != lo.at<uint8_t>(y, x)) {
      ++r.near_boundary;
      continue;
    }
    ++r.checked;
    const int painted = cls.at<uint8_t>(y, x);
    const int actual = static_cast<int>(truth[i].cls);
    ++r.confusion[actual][painted];
    if (painted == actual) ++r.agree;
    if (painted == triallog::kNumClasses) ++r.on_no_class;
  }
  return r;
}

}  // namespace lagr::report
