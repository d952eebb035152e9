#include "tools/experiment_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/progress.h"
#include "perception/cross_validation.h"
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

// proprio.protocol stratified-windows or grouped-locales: k folds over the train locales.
int ExperimentCv(const ExperimentArgs& a, const perception::ExperimentSuite& suite) {
  const auto protocol = perception::ParseCvProtocol(suite.proprio.protocol);
  if (!protocol) throw std::runtime_error(a.suite_file + ": unknown proprio.protocol");
  core::AtomicDir out(a.out_dir, a.force);
  Loaded l = LoadSuiteLocales(a, {"train"});
  const auto pool = l.With("train");
  perception::RunSpec spec{l.suite.proprio.sensors, l.suite.proprio.window_s};
  if (!a.selection_dir.empty()) spec = report::ReadWinner(a.selection_dir);
  if (spec.sensors.empty())
    throw std::runtime_error(a.suite_file + ": proprio.sensors is empty: give sensors");
  std::fprintf(stderr, "[experiment proprio] %s, %d folds over %zu locales with (%s) at %.2f s\n",
               suite.proprio.protocol.c_str(), suite.proprio.folds, pool.size(),
               spec.SensorLabel().c_str(), spec.window_s);
  core::Progress prog("experiment proprio " + suite.proprio.protocol, "folds");
  const auto r = perception::RunCrossValidation(pool, spec, l.suite, *protocol,
                                                [&](int d, int t) { prog.Update(d, t); });
  prog.Done();
  const std::string md = perception::CvReportMarkdown(r);
  core::WriteFileAtomic(out.path() / "report.md", md);
  core::WriteFileAtomic(out.path() / "confusion.csv", perception::CvConfusionCsv(r));
  out.Commit();
  std::printf("%s", md.c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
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
  {
    const perception::ExperimentSuite suite = perception::LoadExperimentSuite(a.suite_file);
    if (suite.proprio.protocol != "train-test") return ExperimentCv(a, suite);
  }
  core::AtomicDir out(a.out_dir, a.force);
  Loaded l = LoadSuiteLocales(a, {"train", "test"});
  const auto train = l.With("train");
  const LocaleData& test = *l.With("test")[0];
  perception::RunSpec spec{l.suite.proprio.sensors, l.suite.proprio.window_s};
  if (!a.selection_dir.empty()) spec = report::ReadWinner(a.selection_dir);
  if (spec.sensors.empty())
    throw std::runtime_error(a.suite_file +
                             ": proprio.sensors is empty: give sensors or --selection DIR");
  std::fprintf(stderr, "[experiment proprio] training on %s with (%s) at %.2f s\n",
               report::LocaleNames(train).c_str(), spec.SensorLabel().c_str(), spec.window_s);
  const auto r = perception::RunProprio(train, test, spec, l.suite);
  const std::string md = report::WriteProprio(out.path(), r, spec, l.suite, train, test);
  out.Commit();
  std::printf("%s", md.c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
}

}  // namespace lagr::tools
