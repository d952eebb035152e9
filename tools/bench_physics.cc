// Benchmark: real-time factor of a 20 m trial (physics + controller + onboard estimate) on a
// thesis locale, against the trial's own simulated duration measured in the same run.
#include <chrono>
#include <cstdio>
#include <string>

#include "scenes/scene.h"
#include "sensors/odometry.h"
#include "sim/trial.h"

int main(int argc, char** argv) {
  const std::string file =
      argc > 1 ? argv[1] : std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/bramble1-1.yaml";
  auto sc = lagr::scenarios::LoadScenario(file);
  sc.locale.path_length_m = 20;
  const auto scene = lagr::scenes::BuildScene(sc);
  double best = 1e9, sim_s = 0;
  for (int rep = 0; rep < 3; ++rep) {
    lagr::sensors::PointAndShootEstimator est(sc.pose_estimate, sc.vehicle.wheel_radius_m,
                                              sc.physics.timestep_s, sc.seed);
    const auto t0 = std::chrono::steady_clock::now();
    const auto tl = lagr::sim::RunTrial(sc, scene, est);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, wall);
    sim_s = tl.samples.back().t;
  }
  std::printf(
      "bench physics: %s with a 20 m path: %.1f s of trial simulated in %.3f s (best of 3) "
      "=> real-time factor %.0fx (target >= 100x)\n",
      sc.name.c_str(), sim_s, best, sim_s / best);
  return 0;
}
