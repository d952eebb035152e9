#include "pipeline/extero.h"

#include <future>
#include <memory>
#include <optional>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "scenes/mesh.h"
#include "sensors/camera.h"
#include "sensors/embree_caster.h"
#include "sensors/lidar.h"

namespace lagr::pipeline {
namespace {

using namespace lagr::sensors;

// Fails on an all-black image: a render that silently produced nothing.
void CheckNotBlack(const cv::Mat& image, const char* camera, int stop) {
  double lo = 0, hi = 0;
  cv::minMaxLoc(image.reshape(1), &lo, &hi);
  if (hi <= 0)
    throw std::runtime_error(std::string("camera ") + camera + ": stop " + std::to_string(stop) +
                             " rendered an all-black image");
}

// The profile of one WriteExteroceptive: its stages within opt.within.
struct Timer {
  core::StageProfile& prof;
  const std::string& within;
  template <class F>
  decltype(auto) operator()(const std::string& stage, F&& fn) {
    return prof.Time(stage, std::forward<F>(fn), within);
  }
};

// One stop's products, cast and rendered, waiting to be written.
struct StopProducts {
  int stop = 0;
  std::optional<LidarCloud> cloud;
  std::optional<StopImages> images;
};

// Writes the files of `s` and fills their names into `e`.
void WriteStop(triallog::TrialLogWriter& w, const StopProducts& s, triallog::ExteroStop& e,
               Timer& time) {
  if (s.cloud) {
    time("PLY writing", [&] { w.WriteCloud(*s.cloud); });
    e.lidar = "lidar/" + triallog::StopCloudFileName(s.stop);
    e.lidar_truth = "truth/lidar/" + triallog::StopCloudFileName(s.stop);
  }
  if (s.images) {
    time("PNG writing", [&] {
      const StopImages& im = *s.images;
      const auto left = w.WriteStopImages("left", s.stop, im.left.image, im.left.mask);
      const auto right = w.WriteStopImages("right", s.stop, im.right.image, im.right.mask);
      e.left = left[0], e.left_label = left[1];
      e.right = right[0], e.right_label = right[1];
    });
  }
}

// The lidar scan and the camera pair of stop `i`, with their checks.
StopProducts ScanAndRender(const sim::Timeline& tl, size_t i, const EmbreeCaster* caster,
                           const WobblerLidar* lidar, CameraRig* rig, triallog::ExteroStop& e,
                           Timer& time) {
  StopProducts s;
  s.stop = static_cast<int>(i);
  const double t_mid = 0.5 * (tl.stops[i].t_start + tl.stops[i].t_end);
  e.stop = s.stop;
  e.t_image = t_mid;
  if (lidar) {
    s.cloud = time("lidar casting", [&] {
      return lidar->ScanStop(
          *caster, [&](double t) { return PoseAt(tl, t); }, t_mid, s.stop);
    });
    if (s.cloud->points.empty())
      throw std::runtime_error("lidar: stop " + std::to_string(s.stop) + " gave an empty cloud (" +
                               std::to_string(s.cloud->beams_fired) + " beams fired)");
    e.t_lidar_start = s.cloud->t_start;
    e.t_lidar_end = s.cloud->t_end;
    e.lidar_points = s.cloud->points.size();
  }
  if (rig) {
    const Pose6 p6 = PoseAt(tl, t_mid);
    const VehiclePose pose{p6.x, p6.y, p6.z, p6.roll, p6.pitch, p6.yaw};
    s.images =
        time("camera rendering (images and masks)", [&] { return rig->RenderStop(pose, s.stop); });
    CheckNotBlack(s.images->left.image, "left", s.stop);
    CheckNotBlack(s.images->right.image, "right", s.stop);
  }
  return s;
}

}  // namespace

ExteroResult WriteExteroceptive(const scenarios::Scenario& sc, const scenes::Scene& scene,
                                const sim::Timeline& tl, triallog::TrialLogWriter& w,
                                const ExteroOptions& opt) {
  core::StageProfile scratch;
  Timer time{opt.profile ? *opt.profile : scratch, opt.within};
  ExteroResult r;
  r.lidar = HasLidar(sc);
  r.cameras = sc.cameras.enabled;
  if ((!r.lidar && !r.cameras) || tl.stops.empty()) return r;
  const scenes::Mesh mesh =
      time("scene triangulation", [&] { return scenes::TriangulateScene(scene); });
  r.triangles = mesh.TriangleCount();

  // The BVH is built while the GL scene is uploaded (pipelined): both are one-off per trial.
  std::future<std::unique_ptr<EmbreeCaster>> building;
  std::unique_ptr<EmbreeCaster> caster;
  std::unique_ptr<WobblerLidar> lidar;
  if (r.lidar) {
    EmbreeCasterOptions eo;
    eo.threads = opt.threads;
    auto build = [&time, &mesh, eo] {
      return time("Embree BVH build", [&] { return std::make_unique<EmbreeCaster>(mesh, eo); });
    };
    if (opt.pipelined)
      building = std::async(std::launch::async, build);
    else
      caster = build();
    lidar = std::make_unique<WobblerLidar>(sc.lidar, sc.vehicle, sc.seed);
    r.lidar_extrinsics = triallog::LidarExtrinsics{lidar->spec().site, lidar->MountRotation(),
                                                   lidar->MountPosition()};
  }
  std::unique_ptr<CameraRig> rig;
  if (r.cameras) {
    rig = time("GL context and scene upload",
               [&] { return std::make_unique<CameraRig>(sc, scene, mesh); });
    r.calibration = rig->calibration();
  }
  if (building.valid()) caster = building.get();

  // Stop i is written (in its own thread when pipelined) while stop i + 1 is cast and rendered.
  r.stops.resize(tl.stops.size());
  std::future<void> writing;
  for (size_t i = 0; i < tl.stops.size(); ++i) {
    StopProducts s = ScanAndRender(tl, i, caster.get(), lidar.get(), rig.get(), r.stops[i], time);
    if (writing.valid()) writing.get();
    triallog::ExteroStop& e = r.stops[i];
    if (opt.pipelined)
      writing = std::async(std::launch::async,
                           [&w, &e, &time, s = std::move(s)] { WriteStop(w, s, e, time); });
    else
      WriteStop(w, s, e, time);
  }
  if (writing.valid()) writing.get();
  return r;
}

}  // namespace lagr::pipeline
