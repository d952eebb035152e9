#include "regress/extero_truth.h"

#include <cmath>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "scenarios/scenario.h"
#include "scenes/mesh.h"
#include "scenes/scene.h"
#include "sensors/embree_caster.h"
#include "sensors/lidar.h"
#include "triallog/calibration.h"
#include "triallog/lidar_io.h"
#include "triallog/trial_log.h"

namespace lagr::regress {

struct TruthVisibility::Impl {
  std::string dir;
  scenes::Mesh mesh;
  std::unique_ptr<sensors::EmbreeCaster> caster;
  std::vector<triallog::CameraCalibration> cams;
  std::vector<std::array<double, 7>> pose;  // t, x, y, z, roll, pitch, yaw
  std::vector<triallog::ExteroStop> extero;
};

TruthVisibility::TruthVisibility(const std::string& dir) : impl_(std::make_unique<Impl>()) {
  impl_->dir = dir;
  const auto sc = scenarios::LoadScenario(dir + "/truth/scenario.yaml");
  const scenes::Scene scene = scenes::BuildScene(sc);
  impl_->mesh = scenes::TriangulateScene(scene);
  impl_->caster = std::make_unique<sensors::EmbreeCaster>(impl_->mesh);
  impl_->cams = triallog::ReadCalibrationFile(dir + "/trial.yaml");
  impl_->extero = triallog::ReadTrialLog(dir).extero;
  for (const auto& p : triallog::ReadTruthPose(dir))
    impl_->pose.push_back({p.t, p.x, p.y, p.z, p.roll, p.pitch, p.yaw});
}

TruthVisibility::~TruthVisibility() = default;

std::vector<uint8_t> TruthVisibility::Visible(int stop, const std::string& camera,
                                              float slack_m) const {
  double t_image = -1;
  for (const auto& e : impl_->extero)
    if (e.stop == stop) t_image = e.t_image;
  if (t_image < 0)
    throw std::runtime_error(impl_->dir + "/trial.yaml: extero: no stop " + std::to_string(stop));
  // The vehicle at rest: the truth sample nearest the image time.
  const std::array<double, 7>* best = &impl_->pose[0];
  for (const auto& p : impl_->pose)
    if (std::abs(p[0] - t_image) < std::abs((*best)[0] - t_image)) best = &p;
  const auto& P = *best;
  const auto& cam = triallog::FindCamera(impl_->cams, camera);
  // Optical centre in V: -R^T t.
  double c_v[3];
  for (int i = 0; i < 3; ++i) {
    c_v[i] = 0;
    for (int k = 0; k < 3; ++k) c_v[i] -= cam.R_CV[3 * k + i] * cam.t_CV[k];
  }
  const double cr = std::cos(P[4]), sr = std::sin(P[4]), cp = std::cos(P[5]), sp = std::sin(P[5]),
               cy = std::cos(P[6]), sy = std::sin(P[6]);
  // R_WV = Rz(yaw) Ry(pitch) Rx(roll).
  const double R[9] = {cy * cp,
                       cy * sp * sr - sy * cr,
                       cy * sp * cr + sy * sr,
                       sy * cp,
                       sy * sp * sr + cy * cr,
                       sy * sp * cr - cy * sr,
                       -sp,
                       cp * sr,
                       cp * cr};
  float c_w[3];
  for (int i = 0; i < 3; ++i)
    c_w[i] = static_cast<float>(P[1 + i] + R[3 * i] * c_v[0] + R[3 * i + 1] * c_v[1] +
                                R[3 * i + 2] * c_v[2]);
  const auto truth = triallog::ReadStopCloud(impl_->dir, stop, /*with_truth=*/true).points;
  std::vector<sensors::Ray> rays(truth.size());
  std::vector<float> dist(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const float d[3] = {truth[i].true_w[0] - c_w[0], truth[i].true_w[1] - c_w[1],
                        truth[i].true_w[2] - c_w[2]};
    const float n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    dist[i] = n;
    rays[i].org = {c_w[0], c_w[1], c_w[2]};
    rays[i].dir = {d[0] / n, d[1] / n, d[2] / n};
    rays[i].tmin = 0;
    rays[i].tmax = n + slack_m;
  }
  std::vector<sensors::Hit> hits(rays.size());
  impl_->caster->Cast(rays, hits);
  std::vector<uint8_t> vis(truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    if (!hits[i].hit())
      vis[i] = kOffSurface;
    else if (hits[i].t < dist[i] - slack_m)
      vis[i] = kHidden;
    else
      vis[i] = kVisible;
  }
  return vis;
}

}  // namespace lagr::regress
