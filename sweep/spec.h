#pragma once
// Sweep specs (issue 13, item 2): a base scenario (or the scenario of a regression-suite case), a
// grid or a list of overrides of scenario keys, the seeds and the regress metrics to collect.
// Read through the strict reader of core/config_io.h; the grid and the point list (whose keys
// are scenario paths, not spec keys) are read beside it with the same file:line:col diagnostics.
// Every point's scenario is built and checked by the scenario loader when the spec is loaded, so
// an unknown key or an out-of-range value is an error at the spec's line and nothing runs.
//
//   name: speed
//   scenario: ../locales/wood1-8.yaml     # relative to this file; or case: {suite: F, name: N}
//   no_extero: true                       # lidar and cameras off in every point
//   grid:                                 # every combination, the first key varying slowest
//     trial.speed_mps: [0.3, 0.5]
//     vehicle.mounts[2].pos_m: [[0.38, 0, 0.40], [0.30, 0, 0.40]]
//   seeds: [1, 2, 3]                      # innermost: each combination x each seed
//   metrics: [stops, end_reason, signal.vt500-bumper.rms]
//
// Instead of `grid`, `points` lists the combinations: `points: [{trial.speed_mps: 0.3}, ...]`.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config_io.h"
#include "regress/suite.h"

namespace lagr::sweep {

/// A regression-suite case used as the base: its scenario, no_extero, seeds and metrics.
struct CaseRef {
  std::string suite;  ///< the suite file (relative to the sweep spec)
  std::string name;   ///< the case's name
  template <class V>
  void Visit(V& v) {
    v.Field("suite", suite, {"regression suite file (relative to the sweep spec)", "", {}, true});
    v.Field("name", name, {"name of a scenario case of that suite", "", {}, true});
  }
};

/// The keys of a spec the reflection reader checks (grid and points are read beside it).
struct SpecFields {
  std::string name;
  std::string scenario;
  CaseRef case_ref;
  bool no_extero = false;
  bool keep_logs = true;
  std::vector<uint64_t> seeds;
  std::vector<std::string> metrics;
  bool has_case = false, has_seeds = false, has_metrics = false;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"sweep name (letters, digits, . _ -)", "", {}, true});
    v.Field("scenario", scenario, {"base scenario file (relative to the spec)"});
    v.Field("case", case_ref, {"or a regression-suite case as the base"});
    v.Field("no_extero", no_extero, {"simulate without lidar and cameras"});
    v.Field("keep_logs", keep_logs, {"keep each point's TrialLog (false: only its metrics)"});
    v.Field("seeds", seeds, {"seeds of every combination (explicit list)"});
    v.Field("metrics", metrics, {"regress metrics to collect (docs/regression.md)"});
    has_case = v.Given("case");
    has_seeds = v.Given("seeds");
    has_metrics = v.Given("metrics");
    v.Require(scenario.empty() != !has_case, "scenario",
              "give exactly one of 'scenario' and 'case' (a regression-suite case)");
    v.Require(!has_seeds || !seeds.empty(), "seeds", "must list at least one seed");
    v.Require(regress::Case::DistinctSeeds(seeds), "seeds", "lists a seed twice");
    v.Require(has_case || has_seeds, "seeds", "a scenario sweep needs an explicit list of seeds");
    v.Require(has_case || has_metrics, "metrics", "a scenario sweep needs the metrics to collect");
    v.Require(!has_metrics || !metrics.empty(), "metrics", "must list at least one metric");
    v.Require(regress::Case::ValidName(name), "name",
              "must be letters, digits, '.', '_' or '-'; got '" + name + "'");
    CheckMetrics(v);
  }

 private:
  template <class V>
  void CheckMetrics(V& v) {
    for (size_t i = 0; i < metrics.size(); ++i) {
      const std::string key = "metrics[" + std::to_string(i) + "]";
      v.Require(regress::KnownMetric(metrics[i]), key.c_str(),
                regress::UnknownMetricMessage(metrics[i]));
      // A point is one trial: experiment results (regress/experiment_metrics.h) are not its.
      v.Require(
          !regress::KnownMetric(metrics[i]) || regress::LogMetric(metrics[i]), key.c_str(),
          "'" + metrics[i] + "' is an experiment result, not measured on a sweep point's trial");
      for (size_t j = 0; j < i; ++j)
        if (metrics[j] == metrics[i]) {
          v.Require(false, key.c_str(), "lists metric '" + metrics[i] + "' twice");
          break;
        }
    }
  }
};

/// One override of a point: a scenario key path and the YAML text of its value.
struct Override {
  std::string key;    ///< e.g. "trial.speed_mps", "vehicle.mounts[2].pos_m"
  std::string value;  ///< as written in the spec, in YAML flow form ("0.3", "[0.38, 0, 0.4]")
};

/// One point: a combination of overrides and a seed, and the scenario it makes.
struct Point {
  std::string id;  ///< "p000", "p001", ... in point order
  std::vector<Override> overrides;
  uint64_t seed = 0;
  std::string scenario_yaml;  ///< the base with the overrides, no_extero and the seed applied
  std::string hash;           ///< 16 hex digits over the scenario, its sensor suite and metrics
};

struct SweepSpec {
  std::string name;
  std::string file;               ///< the spec file
  std::string base_file;          ///< the base scenario file (resolved)
  std::vector<std::string> keys;  ///< every override key, in first-appearance order
  std::vector<std::string> metrics;
  std::vector<uint64_t> seeds;
  bool no_extero = false;
  bool keep_logs = true;
  std::vector<Point> points;  ///< in point order
};

/// Loads a sweep spec and builds every point's scenario; throws core::ConfigError listing every
/// problem (of the spec, or of a point's scenario at the spec's line of the offending override).
/// With `only`, only that point's scenario is run through the scenario loader (a point's process:
/// the command that started it checked them all).
SweepSpec LoadSweepSpec(const std::string& path, std::optional<size_t> only = std::nullopt);

}  // namespace lagr::sweep
