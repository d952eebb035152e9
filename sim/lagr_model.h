#pragma once
// The LAGR vehicle in MuJoCo and the MJCF of a locale.
//
// The vehicle: a sprung chassis (body box, front bumper, mast) on a free joint; two driven
// front wheels, each on an unsprung axle stub with a vertical suspension slide, the tyre's radial
// compliance a second slide (spring and damper) between the hub and the tyre; two rear
// casters fixed to the chassis and frictionless (an ideal swivel offers no lateral resistance).
// Wheels and casters are spheres; each touches its own terrain proxy, a mocap plane placed
// every step on the scene's height field under the wheel (the plane through the tyre's contact
// patch), so MuJoCo's contact solver handles the tyre's stiff ground contact and friction on
// exactly the ground Embree and OSMesa see. Each wheel has one proxy per ground class, with that
// class's friction; only the proxy of the class under the wheel is placed, the others are parked
// far below. Casters are frictionless and need one proxy each. Tree trunks are static capsules the
// body and bumper collide with. Vegetation compliance (stems, bushes) is applied as forces by
// vegetation.h.
#include <string>

#include "scenarios/scenario.h"
#include "scenes/scene.h"

namespace lagr::sim {

/// Names shared by the MJCF builder and the code that reads the model.
namespace names {
inline constexpr const char* kChassis = "chassis";
inline constexpr const char* kBumper = "bumper";
inline constexpr const char* kBodyBox = "body";
inline constexpr const char* kWheel[2] = {"wheel_left", "wheel_right"};
inline constexpr const char* kAxle[2] = {"axle_left", "axle_right"};
inline constexpr const char* kSuspension[2] = {"susp_left", "susp_right"};
inline constexpr const char* kTyre[2] = {"tyre_left", "tyre_right"};
inline constexpr const char* kCaster[2] = {"caster_left", "caster_right"};
inline constexpr const char* kDrive[2] = {"drive_left", "drive_right"};
inline constexpr const char* kCasterProxy[2] = {"proxy_caster_left", "proxy_caster_right"};
/// Name of wheel `side`'s proxy for ground class index `ground_class` (0 grass, 1 grass-leaves,
/// 2 pavement).
std::string WheelProxyName(int side, int ground_class);
inline constexpr const char* kTrunkPrefix = "trunk_";
}  // namespace names

/// Initial pose of the vehicle frame V in W: at the start (0, 0), with heading `yaw_rad`.
struct StartPose {
  double yaw_rad = 0;
};

/// Builds the MJCF text of the vehicle in `scene`. Mount sites become MuJoCo sites named
/// "site_<name>". Throws std::runtime_error on an inconsistent vehicle.
std::string BuildMjcf(const scenarios::Scenario& scenario, const scenes::Scene& scene,
                      const StartPose& start);

}  // namespace lagr::sim
