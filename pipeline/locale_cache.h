#pragma once
// Resolves the locales of an experiment suite (perception/experiment_suite.h) to TrialLog
// directories: a locale given by `log` is used as it is; one given by `scenario` is simulated on
// demand into a cache folder and reused while the scenario, its sensor suite and the simulator
// are unchanged.
//
// Cache key: the scenario's name and seed, and a 64-bit FNV-1a hash of its effective YAML (every
// default included), its sensor suite's effective YAML and an identity of the simulator binary
// (path, size and modification time of /proc/self/exe): rebuilding lagrsim re-simulates.
#include <functional>
#include <string>
#include <vector>

#include "perception/experiment_suite.h"
#include "perception/proprio_experiment.h"

namespace lagr::pipeline {

struct ResolvedLocale {
  std::string name;
  std::string role;
  std::string dir;         ///< TrialLog directory
  bool simulated = false;  ///< simulated by this call (false: cached or given as a log)
};

/// The TrialLog of `loc`. Simulates into `cache_dir`/<key>/ when needed (atomically, so a killed
/// run leaves no partial log). Throws std::runtime_error naming the locale for a missing log
/// directory or a scenario that fails to load or simulate.
ResolvedLocale ResolveLocale(const perception::SuiteLocale& loc, const std::string& cache_dir,
                             bool verbose = true, int threads = 0);

/// The suite's locales whose role is one of `roles`, in suite order, each resolved (simulated if
/// need be, as ResolveLocale) and loaded (perception::LoadLocale with the suite's pipeline). With
/// `verbose`, prints on stderr which log each locale uses and its clock-sync warnings. A role
/// without a locale is not an error here: the caller names what it needs.
std::vector<perception::LocaleData> LoadSuiteRoles(const perception::ExperimentSuite& suite,
                                                   const std::vector<std::string>& roles,
                                                   const std::string& cache_dir, bool verbose,
                                                   int threads = 0);

/// The locales of `all` with role `role`.
std::vector<const perception::LocaleData*> WithRole(const std::vector<perception::LocaleData>& all,
                                                    const std::string& role);

/// The cache folder name of a scenario file (see above); throws like ResolveLocale.
std::string CacheKey(const std::string& scenario_file);

}  // namespace lagr::pipeline
