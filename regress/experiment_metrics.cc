#include "regress/experiment_metrics.h"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "core/format.h"
#include "perception/experiment_suite.h"
#include "perception/proprio_experiment.h"
#include "perception/vision_experiment.h"
#include "pipeline/locale_cache.h"
#include "regress/registration_quality.h"
#include "triallog/terrain_class.h"

namespace lagr::regress {
namespace {

bool StartsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

bool AnyWith(const std::vector<std::string>& metrics, const std::string& prefix) {
  return std::any_of(metrics.begin(), metrics.end(),
                     [&](const std::string& m) { return StartsWith(m, prefix); });
}

// proprio.* of one result: recall.<class>, mean_recall, min_of_min; by_move.min_of_min.
void ProprioMetrics(const perception::ProprioResult& r, const std::vector<std::string>& metrics,
                    std::map<std::string, Measured>& out) {
  for (const auto& m : metrics) {
    if (m == "proprio.min_of_min") out[m] = Measured::Number(r.filtered.metrics.min_of_min);
    if (m == "proprio.mean_recall") out[m] = Measured::Number(r.filtered.metrics.mean_recall);
    if (m == "proprio.by_move.min_of_min") out[m] = Measured::Number(r.by_move.metrics.min_of_min);
    if (!StartsWith(m, "proprio.recall.")) continue;
    const auto cls = triallog::ParseClass(m.substr(15));
    const perception::ClassMetrics* c = cls ? r.filtered.metrics.Find(*cls) : nullptr;
    out[m] = c ? Measured::Number(c->recall)
               : Measured::Error("class '" + m.substr(15) + "' is not labelled in the test locale");
  }
}

// Selection (when asked) and proprio experiment (when asked), as `experiment proprio
// --selection` runs them: the proprio experiment tests the selection's own winner model.
void RunProprioSide(const std::string& file, const perception::ExperimentSuite& suite,
                    const std::vector<std::string>& metrics, const std::string& cache_dir,
                    int threads, std::map<std::string, Measured>& out) {
  const bool sel = AnyWith(metrics, "selection."), prop = AnyWith(metrics, "proprio.");
  std::vector<std::string> roles = {"train"};
  if (sel) roles.push_back("validation");
  if (prop) roles.push_back("test");
  const auto data = pipeline::LoadSuiteRoles(suite, roles, cache_dir, false, threads);
  const auto train = pipeline::WithRole(data, "train");
  perception::RunSpec spec{suite.proprio.sensors, suite.proprio.window_s};
  std::shared_ptr<const perception::DagClassifier> model;
  if (sel) {
    const auto val = pipeline::WithRole(data, "validation");
    if (train.empty() || val.empty())
      throw std::runtime_error(file + ": the selection needs train and validation locales");
    const auto r = perception::RunSelection(train, *val[0], suite, nullptr, threads);
    if (r.runs.empty()) throw std::runtime_error(file + ": the selection has no runs");
    spec = r.runs[0].spec;
    model = r.winner_model;
    out["selection.min_of_min"] = Measured::Number(r.runs[0].metrics.min_of_min);
    out["selection.winner"] =
        Measured::Text(spec.SensorLabel() + " " + core::Fixed(spec.window_s, 2) + " s");
  }
  if (!prop) return;
  const auto test = pipeline::WithRole(data, "test");
  if (train.empty() || test.empty())
    throw std::runtime_error(file + ": the proprio experiment needs train and test locales");
  if (spec.sensors.empty())
    throw std::runtime_error(file +
                             ": proprio.sensors is empty: give sensors or bound a selection.* "
                             "metric too (its winner is then tested)");
  ProprioMetrics(perception::RunProprio(train, *test[0], spec, suite, model), metrics, out);
}

// registration.quality.<locale> and registration.quality_min over the locales with cameras.
void RunRegistration(const perception::ExperimentSuite& suite,
                     const std::vector<std::string>& metrics, const std::string& cache_dir,
                     int threads, std::map<std::string, Measured>& out) {
  std::map<std::string, double> quality;
  std::string skipped;
  for (const auto& loc : suite.locales) {
    if (loc.role == "unused") continue;
    const auto r = pipeline::ResolveLocale(loc, cache_dir, false, threads);
    try {
      const auto v = perception::LoadVisionLocale(loc.name, loc.role, r.dir, suite.vision,
                                                  suite.proprio.window_s, suite.pipeline.overlap,
                                                  nullptr, threads);
      quality[loc.name] = MeasureRegistration(v).Fraction();
    } catch (const std::exception& e) {
      skipped += (skipped.empty() ? "" : "; ") + loc.name + ": " + e.what();
    }
  }
  for (const auto& m : metrics) {
    if (m == "registration.quality_min") {
      if (quality.empty()) {
        out[m] = Measured::Error("no locale with lidar and cameras (" + skipped + ")");
        continue;
      }
      double lo = 1;
      for (const auto& [name, q] : quality) lo = std::min(lo, q);
      out[m] = Measured::Number(lo);
    } else if (StartsWith(m, "registration.quality.")) {
      const std::string name = m.substr(21);
      const auto it = quality.find(name);
      out[m] = it != quality.end()
                   ? Measured::Number(it->second)
                   : Measured::Error("locale '" + name + "' has no registration (" +
                                     (skipped.empty() ? "not in the suite" : skipped) + ")");
    }
  }
}

}  // namespace

bool IsExperimentMetric(const std::string& m) {
  for (const char* n :
       {"selection.min_of_min", "selection.winner", "proprio.min_of_min", "proprio.mean_recall",
        "proprio.by_move.min_of_min", "registration.quality_min"})
    if (m == n) return true;
  if (StartsWith(m, "proprio.recall.")) return triallog::ParseClass(m.substr(15)).has_value();
  return StartsWith(m, "registration.quality.") && m.size() > 21;
}

bool TextExperimentMetric(const std::string& m) { return m == "selection.winner"; }

std::string ExperimentMetricNamesHelp() {
  return "selection.min_of_min, selection.winner, proprio.min_of_min, proprio.mean_recall, "
         "proprio.recall.<class>, proprio.by_move.min_of_min, registration.quality_min, "
         "registration.quality.<locale>";
}

std::map<std::string, Measured> MeasureExperiment(const std::string& suite_file,
                                                  const std::vector<std::string>& metrics,
                                                  const std::string& cache_dir, int threads) {
  const perception::ExperimentSuite suite = perception::LoadExperimentSuite(suite_file);
  std::map<std::string, Measured> out;
  if (AnyWith(metrics, "selection.") || AnyWith(metrics, "proprio."))
    RunProprioSide(suite_file, suite, metrics, cache_dir, threads, out);
  if (AnyWith(metrics, "registration.")) RunRegistration(suite, metrics, cache_dir, threads, out);
  for (const auto& m : metrics)
    if (!out.count(m)) out[m] = Measured::Error("not measured");
  return out;
}

}  // namespace lagr::regress
