#pragma once
// Regression suites (issue 13, item 1): cases that name a scenario file (simulated once per seed)
// or an existing TrialLog, and `expect:` bounds on named metrics of the result (regress/metrics.h).
// Read through the strict reader of core/config_io.h: unknown keys, an unknown metric, an empty
// seed list or a bound that does not fit its metric are file:line:col diagnostics.
//
//   name: ci
//   cases:
//     - name: bramble
//       scenario: ../locales/bramble1-1.yaml   # relative to this file; or log: DIR
//       no_extero: true                        # skip lidar and cameras (trial/signal facts only)
//       seeds: [11, 12]
//       expect:
//         - {metric: stops, min: 5}
//         - {metric: end_reason, one_of: [stall, distance]}
//         - {metric: signal.vt500-bumper.rms, min: 1.0e-4, max: 0.5}
#include <cstdint>
#include <string>
#include <vector>

#include "core/config_io.h"
#include "perception/experiment_suite.h"

namespace lagr::regress {

/// Whether `metric` names a metric regress can measure (regress/metrics.h), and whether its
/// value is text (end_reason) rather than a number.
bool KnownMetric(const std::string& metric);
bool TextMetric(const std::string& metric);
/// Whether `metric` is measured on a TrialLog (scenario and log cases) rather than on an
/// experiment (experiment cases, regress/experiment_metrics.h).
bool LogMetric(const std::string& metric);
/// The metric names and patterns, for messages and docs.
std::string MetricNamesHelp();
/// Why `metric` is not known: an unknown class of labelled.<class>, else the list of names.
std::string UnknownMetricMessage(const std::string& metric);

/// One bound: min and/or max (numbers), or equals (a number, or the text of a text metric), or
/// one_of (texts of a text metric).
struct Expectation {
  std::string metric;
  double min = 0, max = 0;
  std::string equals;
  std::vector<std::string> one_of;
  bool has_min = false, has_max = false, has_equals = false, has_one_of = false;
  /// "in [5, inf)", "= stall", "one of {stall, bumper}".
  std::string Describe() const;
  template <class V>
  void Visit(V& v) {
    v.Field("metric", metric, {"metric name (see docs/regression.md)", "", {}, true});
    v.Field("min", min, {"smallest accepted value"});
    v.Field("max", max, {"largest accepted value"});
    v.Field("equals", equals, {"the exact value (number, or text for end_reason)"});
    v.Field("one_of", one_of, {"accepted texts (end_reason)"});
    has_min = v.Given("min");
    has_max = v.Given("max");
    has_equals = v.Given("equals");
    has_one_of = v.Given("one_of");
    v.Require(KnownMetric(metric), "metric", UnknownMetricMessage(metric));
    v.Require(has_min || has_max || has_equals || has_one_of, "metric",
              "needs a bound: min, max, equals or one_of");
    v.Require(!((has_min || has_max) && (has_equals || has_one_of)), "metric",
              "give min/max or equals or one_of, not several kinds");
    v.Require(!(has_equals && has_one_of), "equals", "give equals or one_of, not both");
    v.Require(!(has_min && has_max && min > max), "max", "must be >= min");
    v.Require(!(TextMetric(metric) && (has_min || has_max)), "metric",
              "'" + metric + "' is text: use equals or one_of");
    v.Require(!(has_one_of && !TextMetric(metric)), "one_of",
              "only for text metrics (end_reason); use min/max for '" + metric + "'");
    v.Require(!(has_one_of && one_of.empty()), "one_of", "must list at least one value");
    v.Require(!(has_equals && !TextMetric(metric) && !IsNumber(equals)), "equals",
              "'" + metric + "' is a number; got '" + equals + "'");
  }
  static bool IsNumber(const std::string& s);
};

/// One case: a scenario (simulated per seed), a log (measured as it is) or an experiment suite
/// (its selection, proprio experiment and registration run and measured), and its bounds.
struct Case {
  std::string name;
  std::string scenario;    ///< scenario file (relative to the suite file)
  std::string log;         ///< existing TrialLog directory (relative to the suite file)
  std::string experiment;  ///< experiment suite file (relative to the suite file)
  bool no_extero = false;
  std::vector<uint64_t> seeds;
  std::vector<Expectation> expect;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"case name (letters, digits, . _ -)", "", {}, true});
    v.Field("scenario", scenario, {"scenario file to simulate (relative to the suite file)"});
    v.Field("log", log, {"existing TrialLog directory (relative to the suite file)"});
    v.Field("experiment", experiment,
            {"experiment suite file whose selection, proprio experiment and registration are run "
             "and measured (relative to the suite file)"});
    v.Field("no_extero", no_extero, {"simulate without lidar and cameras"});
    v.Field("seeds", seeds, {"seeds to simulate the scenario with (explicit list)"});
    v.Field("expect", expect, {"bounds on metrics", "", {}, true});
    v.Require(scenario.empty() + log.empty() + experiment.empty() == 2, "scenario",
              "give exactly one of 'scenario' (simulate), 'log' (an existing TrialLog) and "
              "'experiment' (an experiment suite)");
    v.Require(log.empty() || !v.Given("seeds"), "seeds",
              "a log case is measured as it is; its seed is the log's (drop 'seeds')");
    v.Require(experiment.empty() || !v.Given("seeds"), "seeds",
              "an experiment case runs its suite's locales with their own seeds (drop 'seeds')");
    CheckMetricKinds(v);
    v.Require(!v.Given("seeds") || !seeds.empty(), "seeds", "must list at least one seed");
    v.Require(DistinctSeeds(seeds), "seeds", "lists a seed twice");
    v.Require(scenario.empty() || v.Given("seeds"), "seeds",
              "a scenario case needs an explicit list of seeds");
    v.Require(log.empty() || !no_extero, "no_extero", "only for scenario cases");
    v.Require(!expect.empty(), "expect", "must list at least one bound");
    v.Require(ValidName(name), "name",
              "must be letters, digits, '.', '_' or '-'; got '" + name + "'");
  }
  static bool ValidName(const std::string& s);
  static bool DistinctSeeds(const std::vector<uint64_t>& seeds);

 private:
  // Log metrics on scenario and log cases, experiment metrics on experiment cases.
  template <class V>
  void CheckMetricKinds(V& v) {
    for (size_t i = 0; i < expect.size(); ++i) {
      const std::string& m = expect[i].metric;
      if (!KnownMetric(m)) continue;
      const std::string key = "expect[" + std::to_string(i) + "].metric";
      if (experiment.empty())
        v.Require(LogMetric(m), key.c_str(),
                  "'" + m + "' is an experiment result: bound it in a case with 'experiment:'");
      else
        v.Require(!LogMetric(m), key.c_str(),
                  "'" + m + "' is measured on a TrialLog: bound it in a scenario or log case");
    }
  }
};

struct RegressionSuite {
  std::string name;
  std::vector<Case> cases;
  std::string file;      ///< the suite file (set by the loader)
  std::string base_dir;  ///< its folder (set by the loader before reading)
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"suite name", "", {}, true});
    v.Field("cases", cases, {"the cases", "", {}, true});
    v.Require(!cases.empty(), "cases", "must list at least one case");
    v.Require(Case::ValidName(name), "name",
              "must be letters, digits, '.', '_' or '-'; got '" + name + "'");
    CheckCases(v);
  }

 private:
  template <class V>
  void CheckCases(V& v);
  template <class V>
  void CheckRegistrationLocales(V& v, size_t i, const std::string& suite_file);
};

/// Loads and validates a suite; throws core::ConfigError listing every problem. Scenario and
/// log paths are resolved against the file's folder and must exist.
RegressionSuite LoadRegressionSuite(const std::string& path);

// registration.quality.<locale> must name a locale of the experiment suite (which must load).
template <class V>
void RegressionSuite::CheckRegistrationLocales(V& v, size_t i, const std::string& suite_file) {
  const perception::ExperimentSuite es = perception::LoadExperimentSuite(suite_file);
  const auto& expect = cases[i].expect;
  for (size_t k = 0; k < expect.size(); ++k) {
    const std::string& m = expect[k].metric;
    if (m.rfind("registration.quality.", 0) != 0) continue;
    const std::string name = m.substr(21);
    bool found = false;
    std::string names;
    for (const auto& l : es.locales) {
      found = found || l.name == name;
      names += (names.empty() ? "" : ", ") + l.name;
    }
    const std::string key =
        "cases[" + std::to_string(i) + "].expect[" + std::to_string(k) + "].metric";
    v.Require(found, key.c_str(),
              "no locale '" + name + "' in the experiment suite (its locales: " + names + ")");
  }
}

template <class V>
void RegressionSuite::CheckCases(V& v) {
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    for (size_t j = 0; j < i; ++j)
      if (cases[j].name == c.name) {
        const std::string key = "cases[" + std::to_string(i) + "].name";
        v.Require(false, key.c_str(), "duplicate case name '" + c.name + "'");
        break;
      }
    if (base_dir.empty()) continue;
    const char* field = !c.scenario.empty() ? "scenario" : !c.log.empty() ? "log" : "experiment";
    const std::string p = !c.scenario.empty() ? c.scenario : !c.log.empty() ? c.log : c.experiment;
    if (p.empty()) continue;
    const std::string key = "cases[" + std::to_string(i) + "]." + field;
    const std::string what = c.scenario.empty() && c.log.empty() ? "experiment suite file '"
                             : c.scenario.empty()                ? "TrialLog directory '"
                                                                 : "scenario file '";
    v.Require(perception::PathExists(perception::ResolveRelative(base_dir, p)), key.c_str(),
              what + p + "' not found relative to the suite file's folder");
    const bool only_experiment = c.scenario.empty() && c.log.empty();
    if (only_experiment && perception::PathExists(perception::ResolveRelative(base_dir, p)))
      CheckRegistrationLocales(v, i, perception::ResolveRelative(base_dir, p));
  }
}

}  // namespace lagr::regress
