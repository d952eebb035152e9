#include "scenarios/scenario.h"

namespace lagr::scenarios {

const GroundClassParams& ClassParams::Ground(TerrainClass c) const {
  switch (c) {
    case TerrainClass::kGrassLeaves:
      return grass_leaves;
    case TerrainClass::kPavement:
      return pavement;
    default:
      return grass;
  }
}

const StemClassParams& ClassParams::Stems(TerrainClass c) const {
  return c == TerrainClass::kVegSoft ? veg_soft : bramble;
}

std::vector<MountSite> VehicleSpec::DefaultMounts() {
  // Positions estimated from the thesis's Figures 3.4-3.7.
  return {
      {"snowball", "chassis", {-0.30, 0.0, 1.20}},
      {"vt500-axle", "chassis", {0.05, 0.22, 0.24}},
      {"vt500-bumper", "chassis", {0.38, 0.0, 0.42}},
      {"imu", "chassis", {-0.30, 0.0, 0.85}},
      {"axle-suite", "axle_left", {0.0, 0.24, 0.195}},
      {"bumper-suite", "chassis", {0.36, 0.0, 0.26}},
      {"lidar", "chassis", {-0.10, 0.0, 1.05}},
      {"camera-left", "chassis", {-0.05, 0.06, 1.12}},
      {"camera-right", "chassis", {-0.05, -0.06, 1.12}},
  };
}

Scenario LoadScenario(const std::string& path) {
  Scenario s;
  LoadConfigFile(path, s);
  if (s.name.empty()) s.name = s.locale.id;
  return s;
}

std::string ScenarioToYaml(const Scenario& s) { return ToYaml(s); }

std::string ScenarioReferenceMarkdown() {
  Scenario s;
  SchemaWriter w;
  return w.Document(s);
}

}  // namespace lagr::scenarios
