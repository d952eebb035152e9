#pragma once
// The tables of `lagrsim evaluate` (docs/evaluation.md): per metric the mean, sample standard
// deviation, min and max over the seeds of each variant, beside the thesis's number (SPEC.md §7,
// §9; thesis Tables 5.9 and 7.14-7.16), and every seed's values. Built from the units'
// result.txt only, so the same units give the same bytes however they were run.
#include <string>
#include <vector>

#include "evaluate/unit.h"

namespace lagr::evaluate {

/// The one metric of a unit whose world did not simulate at its seed: the locale and why.
inline constexpr const char* kUnitFailed = "unit.failed";

/// The thesis's value of a metric ("" when the thesis gives none).
std::string ThesisValue(const std::string& metric);

/// Mean, sample standard deviation (0 for one value), min and max of the numeric values.
struct Stats {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
Stats Summarise(const std::vector<double>& v);

struct SeedResult {
  Unit unit;
  Metrics metrics;
};

/// What the header of evaluation.md says about the run.
struct EvaluationInfo {
  std::string suite;     ///< the suite file as given
  int seeds = 0;         ///< seeds per variant
  int vision_seeds = 0;  ///< of them, with the vision experiments (default variant)
  std::string features;  ///< patch features of the vision experiments
  std::string vae;       ///< the VAE's training counts, when features are vae
  std::vector<std::string> variants;
};

/// variant,metric,thesis,n,mean,sd,min,max (text metrics: n and the most frequent value in mean).
std::string EvaluationCsv(const std::vector<SeedResult>& r);
/// variant,seed,metric,value.
std::string EvaluationSeedsCsv(const std::vector<SeedResult>& r);
/// The thesis beside every variant's mean and spread, then a per-seed table per variant.
std::string EvaluationMarkdown(const std::vector<SeedResult>& r, const EvaluationInfo& info);

}  // namespace lagr::evaluate
