#pragma once
// Compliance of the above-ground classes as forces on the vehicle (MuJoCo handles the rigid
// trunks). Stems (vegSoft, bramble) bend against the bumper with their bending stiffness until
// they slip under it; an overridden stem scrapes the underside; a bramble stem may hook onto the
// vehicle and pull back elastically until it snaps. Denser stems deeper into a bramble region
// therefore slow the robot until it stalls. A bush's leafy shell yields softly, its woody core
// stops the bumper within centimetres.
#include <array>
#include <vector>

#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/timeline.h"

namespace lagr::sim {

/// Planar pose of the vehicle frame V in W.
struct PlanarPose {
  double x = 0, y = 0, yaw = 0;
};

/// Vegetation forces for one step.
struct VegetationForce {
  std::array<double, 2> force_v = {0, 0};     ///< total force on the vehicle in V (x, y), N
  double bumper_push_n = 0;                   ///< part of it on the bumper, along -x of V, N
  std::array<double, 3> point_v = {0, 0, 0};  ///< application point in V, m
  int bent = 0, scraping = 0, entangled = 0;
  int cls = kNoClass;  ///< class in contact, kNoClass when none
};

/// The radius at which a stem has its class's stiffness_n_per_m: the fourth-power mean of the
/// class's (uniform) radii, so that the class's mean stem stiffness is that value.
double StemReferenceRadius(const scenarios::StemClassParams& sp);

class VegetationModel {
 public:
  VegetationModel(const scenarios::Scenario& scenario, const scenes::Scene& scene);
  /// Advances the stem states to the vehicle's pose at time t and returns the forces.
  /// `travelled_m` is the vehicle's signed distance travelled forward; `speed` its forward speed.
  /// New contacts, overrides, entanglements and snaps are appended to `events`.
  VegetationForce Update(double t, const PlanarPose& pose, double travelled_m, double speed,
                         std::vector<Event>* events);

 private:
  enum class StemState : uint8_t { kFree, kBent, kScraping, kEntangled, kGone };
  struct StemRuntime {
    StemState state = StemState::kFree;
    double peak = 0;      ///< peak bending force, N
    double anchor_s = 0;  ///< travelled distance when it hooked, m
  };
  void QueryStems(const PlanarPose& pose, std::vector<int>* out) const;
  const scenarios::Scenario& sc_;
  const scenes::Scene& scene_;
  std::vector<StemRuntime> stems_;
  std::vector<double> stem_z_bumper_;  // 0/1 fraction at bumper height, per stem
  std::vector<double> stem_k_;         // bending stiffness at the bumper contact, per stem
  // Penetration of the bumper line (x = xb, |y| <= hw in V) into bush b's foliage outline at the
  // bumper's height (the union of its lobes' cross-sections) and into its woody core.
  void BushPenetration(size_t b, double xb, double hw, double zb,
                       const std::array<double, 2>& q_base, double c, double s, double px,
                       double py, double* pen_outline, double* pen_core) const;
  std::vector<int> active_;  // stems not free and not gone
  // Spatial hash of stem bases.
  double hash_cell_ = 0.5, hx0_ = 0, hy0_ = 0;
  int hnx_ = 0, hny_ = 0;
  std::vector<std::vector<int>> hash_;
  std::vector<double> bush_prev_pen_;
  std::vector<bool> bush_touched_;
};

}  // namespace lagr::sim
