#include "pipeline/simulate.h"

#include <chrono>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "pipeline/assemble.h"
#include "pipeline/extero.h"
#include "scenarios/suite.h"
#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sim/labels.h"

namespace lagr::pipeline {

SimulationResult SimulateToLog(const scenarios::Scenario& sc, const scenarios::SuiteSpec* suite,
                               const std::string& out_dir, bool overwrite,
                               const sim::ProgressFn& progress, int threads, bool overlap) {
  using Clock = std::chrono::steady_clock;
  if (!overwrite && std::filesystem::exists(out_dir))
    throw std::runtime_error(out_dir + ": already exists (pass --force to replace it)");
  const auto t0 = Clock::now();
  SimulationResult r;
  core::StageProfile& prof = r.profile;
  const scenes::Scene scene = prof.Time("scene build", [&] { return scenes::BuildScene(sc); });
  sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                      sc.physics.timestep_s, sc.seed);
  // Overlapped: the lidar's BVH and the cameras' GL scene are built in the extero thread while
  // this one runs the physics, which they do not need.
  const std::string within = overlap ? kOverlapStage : "";
  const auto t_overlap = Clock::now();
  std::unique_ptr<ExteroThread> extero;
  if (overlap) {
    prof.Add(within, 0);  // its place in the table: before the stages that follow it
    ExteroOptions eo;
    eo.threads = threads, eo.profile = &prof, eo.within = within;
    extero = std::make_unique<ExteroThread>(sc, scene, eo);
  }
  // Progress: physics first, then the signal synthesis, as one fraction of the whole.
  const double t_phys = sim::ExpectedDuration(sc, scene);
  const sim::Timeline tl = prof.Time(
      "physics and controller (MuJoCo)",
      [&] {
        return sim::RunTrial(sc, scene, est, [&](double t, double e) {
          if (progress) progress(0.5 * t / std::max(1e-9, e) * t_phys, t_phys);
        });
      },
      within);
  const auto labels = prof.Time(
      "human labels", [&] { return sim::MakeHumanLabels(tl, scene, sc.labels); }, within);
  if (overlap) prof.Add(within, std::chrono::duration<double>(Clock::now() - t_overlap).count());
  // Board clocks the suite leaves out, drawn for this trial's seed.
  const scenarios::SuiteSpec clocked =
      suite ? scenarios::DrawBoardClocks(*suite, sc.seed) : scenarios::SuiteSpec{};
  TrialProducts products{&sc,     &scene,  &tl,   &labels, suite ? &clocked : nullptr,
                         threads, nullptr, &prof, overlap, extero.get()};
  if (progress)
    products.progress = [&](double done, double total) {
      progress((0.5 + 0.5 * done / std::max(1e-9, total)) * t_phys, t_phys);
    };
  WriteTrialLog(products, out_dir, overwrite);
  r.summary = sim::Summarize(tl, scene, labels);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace lagr::pipeline
