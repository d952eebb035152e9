#include "pipeline/extero.h"

#include <memory>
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

}  // namespace

ExteroResult WriteExteroceptive(const scenarios::Scenario& sc, const scenes::Scene& scene,
                                const sim::Timeline& tl, triallog::TrialLogWriter& w, int threads,
                                core::StageProfile* profile) {
  core::StageProfile scratch;
  core::StageProfile& prof = profile ? *profile : scratch;
  ExteroResult r;
  r.lidar = HasLidar(sc);
  r.cameras = sc.cameras.enabled;
  if ((!r.lidar && !r.cameras) || tl.stops.empty()) return r;
  const scenes::Mesh mesh =
      prof.Time("scene triangulation", [&] { return scenes::TriangulateScene(scene); });
  r.triangles = mesh.TriangleCount();

  std::unique_ptr<EmbreeCaster> caster;
  std::unique_ptr<WobblerLidar> lidar;
  if (r.lidar) {
    EmbreeCasterOptions eo;
    eo.threads = threads;
    caster =
        prof.Time("Embree BVH build", [&] { return std::make_unique<EmbreeCaster>(mesh, eo); });
    lidar = std::make_unique<WobblerLidar>(sc.lidar, sc.vehicle, sc.seed);
    r.lidar_extrinsics = triallog::LidarExtrinsics{lidar->spec().site, lidar->MountRotation(),
                                                   lidar->MountPosition()};
  }
  std::unique_ptr<CameraRig> rig;
  if (r.cameras) {
    rig = prof.Time("GL context and scene upload",
                    [&] { return std::make_unique<CameraRig>(sc, scene, mesh); });
    r.calibration = rig->calibration();
  }

  for (size_t i = 0; i < tl.stops.size(); ++i) {
    const int stop = static_cast<int>(i);
    const double t_mid = 0.5 * (tl.stops[i].t_start + tl.stops[i].t_end);
    triallog::ExteroStop e;
    e.stop = stop;
    e.t_image = t_mid;
    if (r.lidar) {
      const LidarCloud cloud = prof.Time("lidar casting", [&] {
        return lidar->ScanStop(
            *caster, [&](double t) { return PoseAt(tl, t); }, t_mid, stop);
      });
      if (cloud.points.empty())
        throw std::runtime_error("lidar: stop " + std::to_string(stop) + " gave an empty cloud (" +
                                 std::to_string(cloud.beams_fired) + " beams fired)");
      prof.Time("PLY writing", [&] { w.WriteCloud(cloud); });
      e.t_lidar_start = cloud.t_start;
      e.t_lidar_end = cloud.t_end;
      e.lidar_points = cloud.points.size();
      e.lidar = "lidar/" + triallog::StopCloudFileName(stop);
      e.lidar_truth = "truth/lidar/" + triallog::StopCloudFileName(stop);
    }
    if (r.cameras) {
      const Pose6 p6 = PoseAt(tl, t_mid);
      const VehiclePose pose{p6.x, p6.y, p6.z, p6.roll, p6.pitch, p6.yaw};
      const StopImages im = prof.Time("camera rendering (images and masks)",
                                      [&] { return rig->RenderStop(pose, stop); });
      CheckNotBlack(im.left.image, "left", stop);
      CheckNotBlack(im.right.image, "right", stop);
      prof.Time("PNG writing", [&] {
        const auto left = w.WriteStopImages("left", stop, im.left.image, im.left.mask);
        const auto right = w.WriteStopImages("right", stop, im.right.image, im.right.mask);
        e.left = left[0], e.left_label = left[1];
        e.right = right[0], e.right_label = right[1];
      });
    }
    r.stops.push_back(e);
  }
  return r;
}

}  // namespace lagr::pipeline
