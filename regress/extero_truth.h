#pragma once
// Ground-truth visibility for checking a TrialLog's exteroceptive products (simulated logs
// only): the world is rebuilt from truth/scenario.yaml (the same seed gives the same scene) and
// each lidar point's true position (truth/lidar/) is tested for a clear line of sight from a
// camera's optical centre with the Embree caster. The lidar and the cameras sit a few
// centimetres apart on the mast, so near objects hide different things from each (parallax):
// a point the lidar saw behind a trunk's edge may be hidden from the camera by the trunk.
#include <memory>
#include <string>
#include <vector>

namespace lagr::regress {

class TruthVisibility {
 public:
  /// Rebuilds the scene of the log in `dir`. Throws std::runtime_error for a log without
  /// truth/scenario.yaml or whose scenario no longer loads.
  explicit TruthVisibility(const std::string& dir);
  ~TruthVisibility();
  /// What `camera` sees of each point of stop `stop`'s cloud, from the point's noise-free
  /// position (truth/lidar/) and the rebuilt scene, casting from the camera's optical centre:
  static constexpr uint8_t kHidden = 0;   ///< a surface lies more than `slack_m` before the point
  static constexpr uint8_t kVisible = 1;  ///< the first surface on the ray is within slack_m of it
  /// No surface within slack_m of the point: a mixed echo (a beam footprint split between a thin
  /// stem or an edge and what lies behind, placed on the beam axis in the air between them),
  /// the 3-D counterpart of a pixel on a class boundary.
  static constexpr uint8_t kOffSurface = 2;
  std::vector<uint8_t> Visible(int stop, const std::string& camera, float slack_m = 0.03f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lagr::regress
