#include "tools/experiment_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/progress.h"
#include "perception/experiment_suite.h"
#include "perception/proprio_experiment.h"
#include "pipeline/locale_cache.h"
#include "report/experiment_report.h"

namespace lagr::tools {

namespace fs = std::filesystem;
using perception::LocaleData;

namespace {

struct Loaded {
  perception::ExperimentSuite suite;
  std::vector<LocaleData> locales;  // the suite's train, validation and test locales
  std::vector<const LocaleData*> With(const std::string& role) const {
    std::vector<const LocaleData*> r;
    for (const auto& l : locales)
      if (l.role == role) r.push_back(&l);
    return r;
  }
};

std::string CacheDir(const ExperimentArgs& a, const perception::ExperimentSuite& s) {
  if (!a.cache_dir.empty()) return a.cache_dir;
  if (!s.cache_dir.empty()) return s.cache_dir;
  return (fs::absolute(a.out_dir).lexically_normal().parent_path() / "cache").string();
}

Loaded LoadSuiteLocales(const ExperimentArgs& a, const std::vector<std::string>& roles) {
  Loaded l;
  l.suite = perception::LoadExperimentSuite(a.suite_file);
  const std::string cache = CacheDir(a, l.suite);
  for (const auto& loc : l.suite.locales) {
    if (std::find(roles.begin(), roles.end(), loc.role) == roles.end()) continue;
    const pipeline::ResolvedLocale r = pipeline::ResolveLocale(loc, cache, true, a.threads);
    std::fprintf(stderr, "[%s] %s log %s\n", loc.name.c_str(), r.simulated ? "simulated" : "using",
                 r.dir.c_str());
    l.locales.push_back(
        perception::LoadLocale(loc.name, loc.role, r.dir, l.suite.pipeline, a.threads));
    for (const auto& w : l.locales.back().clocks.warnings)
      std::fprintf(stderr, "[%s] clock sync: %s\n", loc.name.c_str(), w.c_str());
  }
  for (const auto& role : roles)
    if (l.With(role).empty())
      throw std::runtime_error(a.suite_file + ": the suite has no locale with role '" + role + "'");
  return l;
}

}  // namespace

int SelectSensors(const ExperimentArgs& a) {
  core::AtomicDir out(a.out_dir, a.force);
  Loaded l = LoadSuiteLocales(a, {"train", "validation"});
  const auto train = l.With("train");
  const LocaleData& val = *l.With("validation")[0];
  core::Progress prog("select-sensors", "runs");
  const auto r = perception::RunSelection(
      train, val, l.suite, [&](int d, int t) { prog.Update(d, t); }, a.threads);
  prog.Done();
  int with_warnings = 0;
  for (const auto& run : r.runs) with_warnings += !run.warnings.empty();
  for (const auto& w : r.runs[0].warnings)
    std::fprintf(stderr, "[select-sensors] winner: warning: %s\n", w.c_str());
  if (with_warnings > 0)
    std::fprintf(stderr,
                 "[select-sensors] warning: %d of %zu runs dropped constant feature dimensions "
                 "in some node\n",
                 with_warnings, r.runs.size());
  report::WriteSelection(out.path(), r, l.suite, train, val);
  out.Commit();
  std::printf("%s", perception::SelectionTableMarkdown(r, l.suite.selection.top).c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  // The benchmark line: the whole selection against one run alone times the number of runs.
  std::printf(
      "benchmark: %zu runs in %.1f s on %d threads; one run alone %.2f s, x %zu = %.1f s; ratio "
      "%.2f\n",
      r.runs.size(), r.wall_s, r.threads, r.first_run_s, r.runs.size(),
      r.first_run_s * r.runs.size(), r.wall_s / std::max(1e-9, r.first_run_s * r.runs.size()));
  return 0;
}

int ExperimentProprio(const ExperimentArgs& a) {
  core::AtomicDir out(a.out_dir, a.force);
  Loaded l = LoadSuiteLocales(a, {"train", "test"});
  const auto train = l.With("train");
  const LocaleData& test = *l.With("test")[0];
  perception::RunSpec spec{l.suite.proprio.sensors, l.suite.proprio.window_s};
  std::shared_ptr<const perception::DagClassifier> model;
  if (!a.selection_dir.empty()) {
    spec = report::ReadWinner(a.selection_dir);
    model = report::LoadWinnerModel(a.selection_dir);
  }
  if (spec.sensors.empty())
    throw std::runtime_error(a.suite_file +
                             ": proprio.sensors is empty: give sensors or --selection DIR");
  std::fprintf(stderr, "[experiment proprio] %s %s with (%s) at %.2f s\n",
               model ? "testing the selection's model, trained on" : "training on",
               report::LocaleNames(train).c_str(), spec.SensorLabel().c_str(), spec.window_s);
  const auto r = perception::RunProprio(train, test, spec, l.suite, model);
  for (const auto& w : r.filtered.warnings)
    std::fprintf(stderr, "[experiment proprio] warning: %s\n", w.c_str());
  const std::string md = report::WriteProprio(out.path(), r, spec, l.suite, train, test);
  out.Commit();
  std::printf("%s", md.c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
}

}  // namespace lagr::tools
