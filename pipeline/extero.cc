#include "pipeline/extero.h"

#include <exception>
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

// The lidar scan and the camera pair of stop `i`, with their checks. Pipelined, the scan is cast
// in a thread of its own while this one renders (the GL context is this thread's).
StopProducts ScanAndRender(const sim::Timeline& tl, size_t i, const EmbreeCaster* caster,
                           const WobblerLidar* lidar, CameraRig* rig, bool pipelined,
                           triallog::ExteroStop& e, Timer& time) {
  StopProducts s;
  s.stop = static_cast<int>(i);
  const double t_mid = 0.5 * (tl.stops[i].t_start + tl.stops[i].t_end);
  e.stop = s.stop;
  e.t_image = t_mid;
  auto scan = [&] {
    return time("lidar casting", [&] {
      return lidar->ScanStop(
          *caster, [&](double t) { return PoseAt(tl, t); }, t_mid, s.stop);
    });
  };
  std::future<LidarCloud> scanning;
  if (lidar && pipelined) scanning = std::async(std::launch::async, scan);
  if (lidar && !pipelined) s.cloud = scan();
  if (rig) {
    const Pose6 p6 = PoseAt(tl, t_mid);
    const VehiclePose pose{p6.x, p6.y, p6.z, p6.roll, p6.pitch, p6.yaw};
    s.images =
        time("camera rendering (images and masks)", [&] { return rig->RenderStop(pose, s.stop); });
  }
  if (scanning.valid()) s.cloud = scanning.get();
  if (lidar) {
    if (s.cloud->points.empty())
      throw std::runtime_error("lidar: stop " + std::to_string(s.stop) + " gave an empty cloud (" +
                               std::to_string(s.cloud->beams_fired) + " beams fired)");
    e.t_lidar_start = s.cloud->t_start;
    e.t_lidar_end = s.cloud->t_end;
    e.lidar_points = s.cloud->points.size();
  }
  if (rig) {
    CheckNotBlack(s.images->left.image, "left", s.stop);
    CheckNotBlack(s.images->right.image, "right", s.stop);
  }
  return s;
}

}  // namespace

struct ExteroSensors::Impl {
  ExteroOptions opt;
  core::StageProfile scratch;
  bool lidar_on = false, cameras_on = false;
  std::optional<scenes::Mesh> mesh;
  std::unique_ptr<EmbreeCaster> caster;
  std::unique_ptr<WobblerLidar> lidar;
  std::unique_ptr<CameraRig> rig;
  Timer Time() { return Timer{opt.profile ? *opt.profile : scratch, opt.within}; }
};

ExteroSensors::ExteroSensors(const scenarios::Scenario& sc, const scenes::Scene& scene,
                             ExteroOptions opt)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = std::move(opt);
  Timer time = m.Time();
  m.lidar_on = HasLidar(sc);
  m.cameras_on = sc.cameras.enabled;
  if (!m.lidar_on && !m.cameras_on) return;
  m.mesh.emplace(time("scene triangulation", [&] { return scenes::TriangulateScene(scene); }));
  // The BVH is built while the GL scene is uploaded (pipelined): both are one-off per trial.
  std::future<std::unique_ptr<EmbreeCaster>> building;
  if (m.lidar_on) {
    EmbreeCasterOptions eo;
    eo.threads = m.opt.threads;
    const scenes::Mesh& mesh = *m.mesh;
    auto build = [time, &mesh, eo]() mutable {
      return time("Embree BVH build", [&] { return std::make_unique<EmbreeCaster>(mesh, eo); });
    };
    if (m.opt.pipelined)
      building = std::async(std::launch::async, build);
    else
      m.caster = build();
    m.lidar = std::make_unique<WobblerLidar>(sc.lidar, sc.vehicle, sc.seed);
  }
  if (m.cameras_on)
    m.rig = time("GL context and scene upload",
                 [&] { return std::make_unique<CameraRig>(sc, scene, *m.mesh); });
  if (building.valid()) m.caster = building.get();
}

ExteroSensors::~ExteroSensors() = default;

ExteroResult ExteroSensors::WriteStops(const sim::Timeline& tl, triallog::TrialLogWriter& w,
                                       const std::atomic<bool>* cancel) {
  Impl& m = *impl_;
  Timer time = m.Time();
  ExteroResult r;
  r.lidar = m.lidar_on;
  r.cameras = m.cameras_on;
  // Without stops the log holds no calibration (as when nothing was built).
  if ((!r.lidar && !r.cameras) || tl.stops.empty()) return r;
  r.triangles = m.mesh->TriangleCount();
  if (m.lidar)
    r.lidar_extrinsics = triallog::LidarExtrinsics{m.lidar->spec().site, m.lidar->MountRotation(),
                                                   m.lidar->MountPosition()};
  if (m.rig) r.calibration = m.rig->calibration();

  // Stop i is written (in its own thread when pipelined) while stop i + 1 is cast and rendered.
  r.stops.resize(tl.stops.size());
  std::future<void> writing;
  for (size_t i = 0; i < tl.stops.size(); ++i) {
    if (cancel && cancel->load())
      throw std::runtime_error("exteroceptive sensors: stopped, another part of the log failed");
    StopProducts s = ScanAndRender(tl, i, m.caster.get(), m.lidar.get(), m.rig.get(),
                                   m.opt.pipelined, r.stops[i], time);
    if (writing.valid()) writing.get();
    triallog::ExteroStop& e = r.stops[i];
    if (m.opt.pipelined)
      writing = std::async(std::launch::async, [&w, &e, time, s = std::move(s)]() mutable {
        WriteStop(w, s, e, time);
      });
    else
      WriteStop(w, s, e, time);
  }
  if (writing.valid()) writing.get();
  return r;
}

ExteroResult WriteExteroceptive(const scenarios::Scenario& sc, const scenes::Scene& scene,
                                const sim::Timeline& tl, triallog::TrialLogWriter& w,
                                const ExteroOptions& opt) {
  ExteroResult r;
  r.lidar = HasLidar(sc);
  r.cameras = sc.cameras.enabled;
  if ((!r.lidar && !r.cameras) || tl.stops.empty()) return r;
  ExteroSensors sensors(sc, scene, opt);
  return sensors.WriteStops(tl, w);
}

ExteroThread::ExteroThread(const scenarios::Scenario& sc, const scenes::Scene& scene,
                           ExteroOptions opt)
    : future_(result_.get_future()) {
  thread_ = std::thread([this, &sc, &scene, opt = std::move(opt)] { Body(sc, scene, opt); });
}

ExteroThread::~ExteroThread() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  cancel_ = true;
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ExteroThread::Start(const sim::Timeline& tl, triallog::TrialLogWriter& w,
                         std::function<void()> then, std::atomic<bool>* failed) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    tl_ = &tl, w_ = &w, then_ = std::move(then), failed_ = failed;
    started_ = true;
  }
  cv_.notify_all();
}

ExteroResult ExteroThread::Wait() { return future_.get(); }

void ExteroThread::Body(const scenarios::Scenario& sc, const scenes::Scene& scene,
                        const ExteroOptions& opt) {
  std::unique_ptr<ExteroSensors> sensors;
  std::exception_ptr error;
  try {
    sensors = std::make_unique<ExteroSensors>(sc, scene, opt);
  } catch (...) {
    error = std::current_exception();
  }
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return started_ || quit_; });
    if (!started_) return;
  }
  try {
    if (error) std::rethrow_exception(error);
    ExteroResult r = sensors->WriteStops(*tl_, *w_, &cancel_);
    sensors.reset();  // the GL context goes with the thread that made it
    if (then_) then_();
    result_.set_value(std::move(r));
  } catch (...) {
    if (failed_) *failed_ = true;
    result_.set_exception(std::current_exception());
  }
}

}  // namespace lagr::pipeline
