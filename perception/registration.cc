#include "perception/registration.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "core/parallel.h"
#include "perception/dataset.h"
#include "triallog/camera_io.h"
#include "triallog/lidar_io.h"

namespace lagr::perception {

using triallog::TerrainClass;
using triallog::TrialLog;
using triallog::TrialLogError;

namespace {

std::string TrialYaml(const TrialLog& log) {
  return (std::filesystem::path(log.dir) / "trial.yaml").string();
}

double WrapAngle(double a) {
  while (a > std::numbers::pi) a -= 2 * std::numbers::pi;
  while (a < -std::numbers::pi) a += 2 * std::numbers::pi;
  return a;
}

// Index of the footprint among `fs` that wins a point (x, y): most labelled footprints of one
// class, then the nearest centre, then the earliest. -1: in no labelled footprint.
int8_t LabelOf(std::span<const Footprint> fs, std::span<const int> containing, double x, double y) {
  std::array<int, triallog::kNumClasses> votes{};
  for (int i : containing) ++votes[static_cast<int>(*fs[i].cls)];
  const int best = *std::max_element(votes.begin(), votes.end());
  if (best == 0) return -1;
  int winner = -1;
  double best_d = 0;
  for (int i : containing) {
    if (votes[static_cast<int>(*fs[i].cls)] != best) continue;
    const auto c = fs[i].Centre();
    const double d = std::hypot(c[0] - x, c[1] - y);
    if (winner < 0 || d < best_d) winner = i, best_d = d;
  }
  return static_cast<int8_t>(*fs[winner].cls);
}

// True when the patch_px square centred on `c` lies wholly inside an image of `size`.
bool PatchFits(cv::Point c, int patch_px, cv::Size size) {
  const cv::Rect rect(c.x - patch_px / 2, c.y - patch_px / 2, patch_px, patch_px);
  return rect.x >= 0 && rect.y >= 0 && rect.x + rect.width <= size.width &&
         rect.y + rect.height <= size.height;
}

// The data point of lidar point `index` (p_v in V at the stop pose): its (x, y) in L, inside or
// outside the path, and its class under each labelling (footprints ahead: *_idx).
RegisteredPoint MakePoint(int32_t index, const cv::Point3d& p_v, cv::Point centre,
                          const Pose2& pose, std::span<const Footprint> path,
                          const std::vector<int>& path_idx,
                          const std::vector<std::vector<Footprint>>& labellings,
                          const std::vector<std::vector<int>>& lab_idx) {
  RegisteredPoint q;
  q.index = index;
  q.p_v = {static_cast<float>(p_v.x), static_cast<float>(p_v.y), static_cast<float>(p_v.z)};
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  const double xl = pose.x + c * p_v.x - s * p_v.y;
  const double yl = pose.y + s * p_v.x + c * p_v.y;
  q.p_l = {static_cast<float>(xl), static_cast<float>(yl)};
  q.u = centre.x;
  q.v = centre.y;
  for (int i : path_idx)
    if (path[i].Contains(xl, yl)) {
      q.inside = true;
      break;
    }
  q.labels.assign(labellings.size(), -1);
  std::vector<int> containing;
  for (size_t l = 0; l < labellings.size(); ++l) {
    containing.clear();
    for (int i : lab_idx[l])
      if (labellings[l][i].cls && labellings[l][i].Contains(xl, yl)) containing.push_back(i);
    if (containing.empty()) continue;
    q.inside = true;
    q.labels[l] = LabelOf(labellings[l], containing, xl, yl);
  }
  return q;
}

}  // namespace

Pose2 PoseAt(const TrialLog& log, double t_s) {
  const auto& p = log.pose;
  if (p.empty())
    throw TrialLogError((std::filesystem::path(log.dir) / "pose.csv").string() +
                        ": error: the log has no pose sample");
  if (t_s <= p.front().t) return {p.front().x, p.front().y, p.front().yaw};
  if (t_s >= p.back().t) return {p.back().x, p.back().y, p.back().yaw};
  const auto it = std::upper_bound(p.begin(), p.end(), t_s,
                                   [](double t, const triallog::PoseSample& s) { return t < s.t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = b.t > a.t ? (t_s - a.t) / (b.t - a.t) : 0.0;
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          WrapAngle(a.yaw + f * WrapAngle(b.yaw - a.yaw))};
}

bool Footprint::Contains(double x, double y) const {
  const double qx = x - p0[0], qy = y - p0[1];
  const double s = qx * d[0] + qy * d[1];
  if (s < 0 || s > length_m) return false;
  return std::abs(qx * d[1] - qy * d[0]) <= half_width_m;
}

std::array<std::array<double, 2>, 4> Footprint::Corners() const {
  // Right of the forward direction d = (dx, dy) is (dy, -dx).
  const double rx = d[1] * half_width_m, ry = -d[0] * half_width_m;
  const double fx = d[0] * length_m, fy = d[1] * length_m;
  return {{{p0[0] + rx, p0[1] + ry},
           {p0[0] + fx + rx, p0[1] + fy + ry},
           {p0[0] + fx - rx, p0[1] + fy - ry},
           {p0[0] - rx, p0[1] - ry}}};
}

std::array<double, 2> Footprint::Centre() const {
  return {p0[0] + 0.5 * length_m * d[0], p0[1] + 0.5 * length_m * d[1]};
}

std::vector<Footprint> MakeFootprints(const TrialLog& log, std::span<const LabelledSpan> spans,
                                      double hard_extension_m) {
  if (!(log.wheel_track_m > 0))
    throw TrialLogError(TrialYaml(log) + ": error: robot.wheel_track_m is missing or not > 0");
  std::vector<Footprint> out;
  out.reserve(spans.size());
  for (const auto& s : spans) {
    if (s.t1_s < s.t0_s)
      throw std::invalid_argument("registration: window [" + std::to_string(s.t0_s) + ", " +
                                  std::to_string(s.t1_s) + "] ends before it starts");
    const Pose2 a = PoseAt(log, s.t0_s), b = PoseAt(log, s.t1_s);
    Footprint f;
    f.t0_s = s.t0_s;
    f.t1_s = s.t1_s;
    f.cls = s.cls;
    f.half_width_m = 0.5 * log.wheel_track_m;
    f.p0 = {a.x, a.y};
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    // Below a millimetre the direction of travel is noise: the heading at t1 is the forward axis.
    if (len > 1e-3)
      f.d = {dx / len, dy / len};
    else
      f.d = {std::cos(b.yaw), std::sin(b.yaw)};
    f.length_m = len;
    if (s.cls && triallog::IsHardAboveGround(*s.cls) && hard_extension_m > 0) {
      f.length_m += hard_extension_m;
      f.extended = true;
    }
    out.push_back(f);
  }
  return out;
}

std::vector<LabelledSpan> PathSpans(const TrialLog& log, double window_s, double overlap) {
  std::vector<LabelledSpan> out;
  for (const auto& m : log.moves)
    for (double t0 : WindowStarts(m.t_start, m.t_end, window_s, overlap))
      out.push_back({t0, t0 + window_s, std::nullopt});
  return out;
}

int64_t StopRegistration::Inside() const {
  return std::count_if(points.begin(), points.end(),
                       [](const RegisteredPoint& p) { return p.inside; });
}

std::vector<triallog::CameraCalibration> LogCalibration(const TrialLog& log) {
  std::vector<triallog::CameraCalibration> cams;
  try {
    cams = triallog::ReadCalibrationFile(TrialYaml(log));
  } catch (const TrialLogError& e) {
    throw TrialLogError(std::string(e.what()) +
                        " (registration needs the camera calibration of trial.yaml)");
  }
  if (cams.empty())
    throw TrialLogError(TrialYaml(log) + ": error: the log has no camera calibration");
  return cams;
}

std::vector<int> LidarStops(const TrialLog& log) {
  std::vector<int> out;
  for (const auto& e : log.extero) {
    if (e.lidar.empty())
      throw TrialLogError(TrialYaml(log) + ": error: extero: stop " + std::to_string(e.stop) +
                          " has no lidar cloud (registration needs the lidar)");
    out.push_back(e.stop);
  }
  if (out.empty())
    throw TrialLogError(TrialYaml(log) +
                        ": error: the log has no lidar or cameras (no `extero:` entries)");
  return out;
}

StopRegistration RegisterStop(const TrialLog& log,
                              const std::vector<triallog::CameraCalibration>& cams, int stop,
                              std::span<const Footprint> path,
                              const std::vector<std::vector<Footprint>>& labellings,
                              const RegistrationOptions& opt) {
  const triallog::ExteroStop& ex = triallog::FindExteroStop(log, stop);
  if (ex.lidar.empty())
    throw TrialLogError(TrialYaml(log) + ": error: extero: stop " + std::to_string(stop) +
                        " has no lidar cloud");
  const triallog::CameraCalibration* cam = nullptr;
  for (const auto& c : cams)
    if (c.name == opt.camera) cam = &c;
  if (!cam)
    throw TrialLogError(TrialYaml(log) + ": error: calibration: no camera '" + opt.camera + "'");
  double t_stop_end = ex.t_image;
  for (const auto& s : log.stops)
    if (s.index == stop) t_stop_end = s.t_end;

  StopRegistration r;
  r.stop = stop;
  r.t_image_s = ex.t_image;
  r.pose = PoseAt(log, ex.t_image);
  const triallog::LidarCloud cloud = triallog::ReadStopCloud(log.dir, stop, false);
  r.cloud_points = static_cast<int64_t>(cloud.points.size());

  // The footprints ahead of the stop.
  auto ahead = [&](std::span<const Footprint> fs) {
    std::vector<int> idx;
    for (int i = 0; i < static_cast<int>(fs.size()); ++i)
      if (fs[i].t0_s >= t_stop_end) idx.push_back(i);
    return idx;
  };
  const std::vector<int> path_idx = ahead(path);
  std::vector<std::vector<int>> lab_idx;
  for (const auto& l : labellings) lab_idx.push_back(ahead(l));

  std::vector<int32_t> kept;
  std::vector<cv::Point3d> pts_v;
  const double half = 0.5 * opt.lidar_window_s;
  for (size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    if (std::abs(p.t - ex.t_image) > half) continue;
    ++r.in_window;
    const double range = p.range > 0 ? p.range : std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    if (range < opt.min_range_m || range > opt.max_range_m) continue;
    ++r.in_range;
    kept.push_back(static_cast<int32_t>(i));
    pts_v.emplace_back(p.x, p.y, p.z);
  }
  std::vector<uint8_t> front;
  const std::vector<cv::Point2d> px = triallog::ProjectPoints(*cam, pts_v, &front);
  const cv::Size size(cam->width, cam->height);
  for (size_t k = 0; k < kept.size(); ++k) {
    if (!front[k]) continue;
    ++r.in_front;
    if (!std::isfinite(px[k].x) || !std::isfinite(px[k].y)) continue;
    const cv::Point centre(static_cast<int>(std::lround(px[k].x)),
                           static_cast<int>(std::lround(px[k].y)));
    if (!PatchFits(centre, opt.patch_px, size)) continue;
    ++r.in_image;
    r.points.push_back(
        MakePoint(kept[k], pts_v[k], centre, r.pose, path, path_idx, labellings, lab_idx));
  }
  return r;
}

std::vector<StopRegistration> RegisterLog(const TrialLog& log, std::span<const Footprint> path,
                                          const std::vector<std::vector<Footprint>>& labellings,
                                          const RegistrationOptions& opt, int threads) {
  const auto cams = LogCalibration(log);
  const std::vector<int> stops = LidarStops(log);
  std::vector<StopRegistration> out(stops.size());
  core::ParallelFor(static_cast<int64_t>(stops.size()), threads, [&](int64_t i, int) {
    out[i] = RegisterStop(log, cams, stops[i], path, labellings, opt);
  });
  return out;
}

}  // namespace lagr::perception
