#include "pipeline/locale_cache.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/executable.h"
#include "core/rng.h"
#include "pipeline/simulate.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"

namespace lagr::pipeline {

namespace fs = std::filesystem;

namespace {

struct Loaded {
  scenarios::Scenario sc;
  scenarios::SuiteSpec suite;
  std::string key;
};

Loaded Load(const std::string& file) {
  Loaded l;
  l.sc = scenarios::LoadScenario(file, &l.suite);
  const std::string text = scenarios::ScenarioToYaml(l.sc) + "\n---\n" +
                           (l.sc.suite.empty() ? std::string() : scenarios::ToYaml(l.suite)) +
                           "\n---\n" + core::ExecutableIdentity();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, core::HashName(text));
  l.key = l.sc.name + "-seed" + std::to_string(l.sc.seed) + "-" + hex;
  return l;
}

}  // namespace

std::string CacheKey(const std::string& scenario_file) { return Load(scenario_file).key; }

ResolvedLocale ResolveLocale(const perception::SuiteLocale& loc, const std::string& cache_dir,
                             bool verbose, int threads) {
  ResolvedLocale r{loc.name, loc.role, "", false};
  if (!loc.log.empty()) {
    if (!fs::is_directory(loc.log) || !fs::exists(fs::path(loc.log) / "trial.yaml"))
      throw std::runtime_error("locale '" + loc.name + "': log '" + loc.log +
                               "' is not a TrialLog directory (no trial.yaml)");
    r.dir = loc.log;
    return r;
  }
  Loaded l;
  try {
    l = Load(loc.scenario);
  } catch (const std::exception& e) {
    throw std::runtime_error("locale '" + loc.name + "': " + e.what());
  }
  r.dir = (fs::path(cache_dir) / l.key).string();
  if (fs::exists(fs::path(r.dir) / "trial.yaml")) return r;
  fs::create_directories(cache_dir);
  if (verbose)
    std::fprintf(stderr, "[%s] simulating %s into %s\n", loc.name.c_str(), loc.scenario.c_str(),
                 r.dir.c_str());
  try {
    SimulateToLog(l.sc, l.sc.suite.empty() ? nullptr : &l.suite, r.dir, false, nullptr, threads);
  } catch (const std::exception& e) {
    // Another process may have simulated the same key meanwhile: its complete log is as good.
    if (fs::exists(fs::path(r.dir) / "trial.yaml")) return r;
    throw std::runtime_error("locale '" + loc.name + "': simulating " + loc.scenario + ": " +
                             e.what());
  }
  r.simulated = true;
  return r;
}

std::vector<perception::LocaleData> LoadSuiteRoles(const perception::ExperimentSuite& suite,
                                                   const std::vector<std::string>& roles,
                                                   const std::string& cache_dir, bool verbose,
                                                   int threads) {
  std::vector<perception::LocaleData> out;
  for (const auto& loc : suite.locales) {
    if (std::find(roles.begin(), roles.end(), loc.role) == roles.end()) continue;
    const ResolvedLocale r = ResolveLocale(loc, cache_dir, verbose, threads);
    if (verbose)
      std::fprintf(stderr, "[%s] %s log %s\n", loc.name.c_str(),
                   r.simulated ? "simulated" : "using", r.dir.c_str());
    out.push_back(perception::LoadLocale(loc.name, loc.role, r.dir, suite.pipeline, threads));
    if (verbose)
      for (const auto& w : out.back().clocks.warnings)
        std::fprintf(stderr, "[%s] clock sync: %s\n", loc.name.c_str(), w.c_str());
  }
  return out;
}

std::vector<const perception::LocaleData*> WithRole(const std::vector<perception::LocaleData>& all,
                                                    const std::string& role) {
  std::vector<const perception::LocaleData*> r;
  for (const auto& l : all)
    if (l.role == role) r.push_back(&l);
  return r;
}

}  // namespace lagr::pipeline
