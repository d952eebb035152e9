#include "scenarios/scenario.h"

#include <filesystem>

#include "scenarios/suite.h"

#ifndef LAGR_SCENARIOS_DIR
#error "LAGR_SCENARIOS_DIR must name the bundled scenarios/ folder"
#endif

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
      {"snowball", "chassis", "mast", {-0.30, 0.0, 1.20}},
      {"vt500-axle", "chassis", "chassis", {0.05, 0.22, 0.24}},
      {"vt500-bumper", "chassis", "bumper", {0.38, 0.0, 0.40}},
      {"imu", "chassis", "mast", {-0.30, 0.0, 0.85}},
      {"axle-suite", "axle_left", "axle", {0.0, 0.24, 0.195}},
      {"bumper-suite", "chassis", "bumper", {0.36, 0.0, 0.26}},
      {"lidar", "chassis", "mast", {-0.10, 0.0, 1.05}},
      {"camera-left", "chassis", "mast", {-0.05, 0.06, 1.12}},
      {"camera-right", "chassis", "mast", {-0.05, -0.06, 1.12}},
  };
}

std::string ResolveSuitePath(const std::string& scenario_path, const std::string& suite) {
  namespace fs = std::filesystem;
  if (suite.empty()) return "";
  const fs::path p(suite);
  if (p.is_absolute()) return suite;
  const fs::path beside = fs::path(scenario_path).parent_path() / p;
  if (fs::exists(beside)) return beside.lexically_normal().string();
  return (fs::path(LAGR_SCENARIOS_DIR) / "suites" / p).lexically_normal().string();
}

namespace {

// A scenario's suite file that exists neither beside it nor among the bundled suites: reported
// at the scenario's `suite` value, naming every place looked in.
Diagnostic MissingSuite(const std::string& path, const std::string& suite, const std::string& sp) {
  namespace fs = std::filesystem;
  Diagnostic d{path, 0, 0, "suite", "suite file '" + suite + "' not found"};
  if (fs::path(suite).is_absolute())
    d.message += " (" + sp + ")";
  else
    d.message += " beside the scenario (" +
                 (fs::path(path).parent_path() / suite).lexically_normal().string() +
                 ") or in the bundled suites (" + sp + ")";
  const YAML::Node root = LoadYamlFile(path);
  if (const YAML::Node n = root["suite"]; n && n.Mark().line >= 0) {
    d.line = n.Mark().line + 1;
    d.col = n.Mark().column + 1;
  }
  return d;
}

}  // namespace

Scenario LoadScenario(const std::string& path, SuiteSpec* suite_out) {
  Scenario s;
  LoadConfigFile(path, s);
  if (s.name.empty()) s.name = s.locale.id;
  // The suite is checked with the scenario, so a bad suite fails before anything runs.
  const std::string sp = ResolveSuitePath(path, s.suite);
  if (!sp.empty()) {
    std::error_code ec;
    if (!std::filesystem::exists(sp, ec)) throw ConfigError({MissingSuite(path, s.suite, sp)});
    std::vector<std::string> mounts;
    for (const auto& m : s.vehicle.mounts) mounts.push_back(m.name);
    SuiteSpec suite = LoadSuite(sp, mounts);
    std::vector<Diagnostic> diags;
    for (const auto& b : suite.boards)
      if (b.rate_hz > s.proprio.master_rate_hz)
        diags.push_back({path, 0, 0, "proprio.master_rate_hz",
                         "must be >= every board's rate: board '" + b.name + "' of " + sp +
                             " samples at " + FormatNumber(b.rate_hz) + " Hz, above " +
                             FormatNumber(s.proprio.master_rate_hz) + " Hz"});
    if (!diags.empty()) throw ConfigError(diags);
    if (suite_out) *suite_out = std::move(suite);
  }
  return s;
}

std::string ScenarioToYaml(const Scenario& s) { return ToYaml(s); }

std::string ScenarioReferenceMarkdown() {
  Scenario s;
  SchemaWriter w;
  return w.Document(s);
}

}  // namespace lagr::scenarios
