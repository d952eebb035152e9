#pragma once
// The exteroceptive part of a TrialLog (docs/triallog.md, format version 2): at every stop, the
// wobbler lidar's cloud of the window centred on the stop's midpoint (lidar/stop_NNN.ply,
// truth/lidar/stop_NNN.ply) and the camera pair's images and painted masks at the midpoint
// (camera/{left,right}/stop_NNN.png, labels/{left,right}/stop_NNN.png), all from one
// triangulation of the scene (scenes/mesh.h), so lidar points and pixels agree about where
// things are (DESIGN.md boundary 2).
#include <atomic>
#include <condition_variable>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/profile.h"
#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/timeline.h"
#include "triallog/writer.h"

namespace lagr::pipeline {

struct ExteroResult {
  bool lidar = false, cameras = false;
  /// trial.yaml's `calibration:` (empty / unset when there are no stops).
  std::vector<triallog::CameraCalibration> calibration;
  std::optional<triallog::LidarExtrinsics> lidar_extrinsics;
  std::vector<triallog::ExteroStop> stops;  ///< trial.yaml's `extero:` list
  size_t triangles = 0;                     ///< of the scene's triangulation
};

/// How the exteroceptive sensors run.
struct ExteroOptions {
  int threads = 0;                        ///< ray-casting workers (0 = all cores)
  core::StageProfile* profile = nullptr;  ///< per-stage wall-clock time (optional)
  std::string within;  ///< the profile stage these stages run within ("" = top level)
  /// Overlapped: the BVH is built while the GL scene is uploaded, each stop's lidar scan is cast
  /// while its images are rendered, and its PLY and PNG files are encoded and written while the
  /// next stop is cast and rendered (at most one stop waits). false: one after the other.
  bool pipelined = true;
};

/// The lidar and cameras of a trial, ready to scan and render: the scene's triangulation, its
/// Embree BVH and its GL scene, built once per trial. They need only the scene, so they can be
/// built while the physics runs. Not thread-safe: one thread builds, scans and renders (the GL
/// context belongs to it). Throws as WriteExteroceptive does.
class ExteroSensors {
 public:
  ExteroSensors(const scenarios::Scenario& sc, const scenes::Scene& scene, ExteroOptions opt);
  ~ExteroSensors();
  ExteroSensors(const ExteroSensors&) = delete;
  ExteroSensors& operator=(const ExteroSensors&) = delete;
  /// Scans and renders every stop of `tl` into the log `w` is building (see WriteExteroceptive).
  /// `cancel` (optional): checked between stops; once set, throws instead of going on.
  ExteroResult WriteStops(const sim::Timeline& tl, triallog::TrialLogWriter& w,
                          const std::atomic<bool>* cancel = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Scans and renders every stop of `tl` into the log `w` is building. Stops shorter than the
/// lidar window still get a cloud of the window centred on their midpoint (the robot is at rest
/// there by construction of the stop). Throws std::runtime_error (EmbreeError/GlError) when
/// Embree or OpenGL fail, and for an empty cloud or an all-black image at a stop: never a silent
/// empty product. The files' bytes do not depend on `opt`. Without stops (or without lidar and
/// cameras) nothing is built.
ExteroResult WriteExteroceptive(const scenarios::Scenario& sc, const scenes::Scene& scene,
                                const sim::Timeline& tl, triallog::TrialLogWriter& w,
                                const ExteroOptions& opt = {});

/// The exteroceptive sensors on a thread of their own, for a trial whose sensors overlap: the
/// constructor starts the thread, which builds ExteroSensors (while the caller runs the
/// physics); Start() hands it the timeline and the log, and it writes the stops and then calls
/// `then` (more files of the log); Wait() returns the result or rethrows the thread's exception.
/// Destroyed without Start() (an exception in the caller), the thread stops after building.
class ExteroThread {
 public:
  ExteroThread(const scenarios::Scenario& sc, const scenes::Scene& scene, ExteroOptions opt);
  ~ExteroThread();
  ExteroThread(const ExteroThread&) = delete;
  ExteroThread& operator=(const ExteroThread&) = delete;
  /// `failed` (optional) is set when the thread fails (so that the caller's own work can stop).
  void Start(const sim::Timeline& tl, triallog::TrialLogWriter& w, std::function<void()> then,
             std::atomic<bool>* failed = nullptr);
  /// Asks the thread to stop between stops (the caller failed); Wait() then throws.
  void Cancel() { cancel_ = true; }
  ExteroResult Wait();

 private:
  void Body(const scenarios::Scenario& sc, const scenes::Scene& scene, const ExteroOptions& opt);
  std::mutex mu_;
  std::condition_variable cv_;
  bool started_ = false, quit_ = false;
  const sim::Timeline* tl_ = nullptr;
  triallog::TrialLogWriter* w_ = nullptr;
  std::function<void()> then_;
  std::atomic<bool>* failed_ = nullptr;
  std::atomic<bool> cancel_{false};
  std::promise<ExteroResult> result_;
  std::future<ExteroResult> future_;
  std::thread thread_;
};

}  // namespace lagr::pipeline
