#include "regress/suite.h"

#include <cctype>
#include <cstdlib>
#include <filesystem>

#include "core/format.h"
#include "regress/experiment_metrics.h"
#include "regress/metrics.h"
#include "triallog/terrain_class.h"

namespace lagr::regress {
namespace {

const char* const kPlainMetrics[] = {"stops",
                                     "end_reason",
                                     "final_drive_m",
                                     "duration_s",
                                     "stall",
                                     "classes_labelled",
                                     "extero_stops",
                                     "lidar.points_per_stop_min",
                                     "lidar.points_per_stop_mean",
                                     "camera.images_present",
                                     "camera.projection_agreement"};

bool StartsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

bool EndsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

bool SignalMetric(const std::string& m) {
  if (!StartsWith(m, "signal.")) return false;
  for (const char* f : {".rms", ".clip_fraction", ".peak"})
    if (EndsWith(m, f) && m.size() > std::string("signal.").size() + std::string(f).size())
      return true;
  const size_t dot = m.rfind('.');
  double lo = 0, hi = 0;
  return dot > 7 && ParseBand(m.substr(dot + 1), &lo, &hi);
}

}  // namespace

bool KnownMetric(const std::string& metric) {
  if (IsExperimentMetric(metric)) return true;
  for (const char* m : kPlainMetrics)
    if (metric == m) return true;
  if (StartsWith(metric, "labelled.")) return triallog::ParseClass(metric.substr(9)).has_value();
  return SignalMetric(metric);
}

bool TextMetric(const std::string& metric) {
  return metric == "end_reason" || TextExperimentMetric(metric);
}

bool LogMetric(const std::string& metric) {
  return KnownMetric(metric) && !IsExperimentMetric(metric);
}

std::string MetricNamesHelp() {
  std::string s;
  for (const char* m : kPlainMetrics) s += std::string(m) + ", ";
  return s +
         "labelled.<class>, signal.<name>.rms, signal.<name>.clip_fraction, "
         "signal.<name>.peak, signal.<name>.band_<lo>_<hi>_hz; experiment cases: " +
         ExperimentMetricNamesHelp();
}

std::string UnknownMetricMessage(const std::string& metric) {
  if (StartsWith(metric, "proprio.recall."))
    return "unknown class '" + metric.substr(15) + "' in '" + metric +
           "' (expected one of: " + triallog::AllClassNames() + ")";
  if (StartsWith(metric, "proprio.recall."))
    return "unknown class '" + metric.substr(15) + "' in '" + metric +
           "' (expected one of: " + triallog::AllClassNames() + ")";
  if (StartsWith(metric, "labelled."))
    return "unknown class '" + metric.substr(9) + "' in '" + metric +
           "' (expected one of: " + triallog::AllClassNames() + ")";
  return "unknown metric '" + metric + "' (known: " + MetricNamesHelp() + ")";
}

bool Expectation::IsNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

std::string Expectation::Describe() const {
  if (has_one_of) {
    std::string s = "one of {";
    for (size_t i = 0; i < one_of.size(); ++i) s += (i ? ", " : "") + one_of[i];
    return s + "}";
  }
  if (has_equals) return "= " + equals;
  if (has_min && has_max)
    return "in [" + core::FormatNumber(min) + ", " + core::FormatNumber(max) + "]";
  if (has_min) return ">= " + core::FormatNumber(min);
  return "<= " + core::FormatNumber(max);
}

bool Case::ValidName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return false;
  return s != "." && s != "..";
}

bool Case::DistinctSeeds(const std::vector<uint64_t>& seeds) {
  for (size_t i = 0; i < seeds.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (seeds[i] == seeds[j]) return false;
  return true;
}

RegressionSuite LoadRegressionSuite(const std::string& path) {
  RegressionSuite s;
  s.file = path;
  s.base_dir = std::filesystem::path(path).parent_path().string();
  if (s.base_dir.empty()) s.base_dir = ".";
  core::LoadConfigFile(path, s);
  for (auto& c : s.cases) {
    c.scenario = perception::ResolveRelative(s.base_dir, c.scenario);
    c.log = perception::ResolveRelative(s.base_dir, c.log);
    c.experiment = perception::ResolveRelative(s.base_dir, c.experiment);
  }
  return s;
}

}  // namespace lagr::regress
