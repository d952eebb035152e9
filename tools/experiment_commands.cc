#include "tools/experiment_commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/progress.h"
#include "perception/cross_validation.h"
#include "perception/experiment_suite.h"
#include "perception/proprio_experiment.h"
#include "perception/terrain_map.h"
#include "perception/vae_plugin.h"
#include "perception/vision_experiment.h"
#include "pipeline/locale_cache.h"
#include "regress/registration_quality.h"
#include "report/experiment_report.h"
#include "report/registration_figures.h"
#include "report/terrain_map_io.h"
#include "report/vision_report.h"

namespace lagr::tools {

namespace fs = std::filesystem;
using perception::LocaleData;

namespace {

struct Loaded {
  perception::ExperimentSuite suite;
  std::vector<LocaleData> locales;  // the suite's train, validation and test locales
  std::vector<const LocaleData*> With(const std::string& role) const {
    return pipeline::WithRole(locales, role);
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
  l.locales = pipeline::LoadSuiteRoles(l.suite, roles, CacheDir(a, l.suite), true, a.threads);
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
  {
    const perception::ExperimentSuite suite = perception::LoadExperimentSuite(a.suite_file);
    if (suite.proprio.protocol != "train-test") return ExperimentCv(a, suite);
  }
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

namespace {

// The settings of registration: a suite's, or the defaults.
struct RegSettings {
  perception::VisionSpec vision;
  double window_s = 0.2, overlap = 0.5;
};

RegSettings SettingsOf(const std::string& suite_file) {
  RegSettings s;
  if (suite_file.empty()) return s;
  const auto suite = perception::LoadExperimentSuite(suite_file);
  s.vision = suite.vision;
  s.window_s = suite.proprio.window_s;
  s.overlap = suite.pipeline.overlap;
  return s;
}

std::string LogName(const std::string& dir) {
  const fs::path p = fs::path(dir).lexically_normal();
  return p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
}

std::string Stem(int stop) {
  char b[32];
  std::snprintf(b, sizeof b, "stop_%03d", stop);
  return b;
}

// `k` stop slots spread evenly over `n` (first and last included).
std::vector<int> SpreadSlots(int n, int k) {
  k = std::min(k, n);
  std::vector<int> out;
  for (int i = 0; i < k; ++i) out.push_back(k == 1 ? n / 2 : i * (n - 1) / (k - 1));
  return out;
}

}  // namespace

int Register(const RegistrationArgs& a) {
  const RegSettings s = SettingsOf(a.suite_file);
  if (a.logs.size() != 1) throw std::runtime_error("register: give exactly one TrialLog folder");
  const auto l = perception::LoadVisionLocale(LogName(a.logs[0]), "", a.logs[0], s.vision,
                                              s.window_s, s.overlap, nullptr, a.threads);
  if (a.stop < 0 || a.stop >= static_cast<int>(l.stops.size()))
    throw std::runtime_error(a.logs[0] + ": no stop slot " + std::to_string(a.stop) +
                             " (the log has " + std::to_string(l.stops.size()) + " stops)");
  std::printf(
      "| stop | cloud | in window | in range | in front | patch in image | inside |\n"
      "|---|---|---|---|---|---|---|\n");
  for (const auto& r : l.stops)
    std::printf("| %d | %lld | %lld | %lld | %lld | %lld | %lld |\n", r.stop,
                static_cast<long long>(r.cloud_points), static_cast<long long>(r.in_window),
                static_cast<long long>(r.in_range), static_cast<long long>(r.in_front),
                static_cast<long long>(r.in_image), static_cast<long long>(r.Inside()));
  if (!a.out.empty()) {
    report::WritePng(report::DrawRegistration(l, a.stop, perception::kHumanLabels), a.out);
    std::printf("wrote %s\n", a.out.c_str());
  }
  return 0;
}

int RegistrationQualityCommand(const RegistrationArgs& a) {
  const RegSettings s = SettingsOf(a.suite_file);
  if (a.logs.empty()) throw std::runtime_error("registration-quality: give TrialLog folders");
  if (!a.out.empty() && !fs::is_directory(a.out))
    throw std::runtime_error(a.out + ": the figures folder does not exist");
  std::vector<regress::RegistrationQuality> qs;
  core::Progress prog("registration-quality", "logs");
  for (size_t i = 0; i < a.logs.size(); ++i) {
    const auto l = perception::LoadVisionLocale(LogName(a.logs[i]), "", a.logs[i], s.vision,
                                                s.window_s, s.overlap, nullptr, a.threads);
    qs.push_back(regress::MeasureRegistration(l));
    if (!a.out.empty()) {
      const int slot = std::clamp(a.stop, 0, static_cast<int>(l.stops.size()) - 1);
      report::WritePng(report::DrawRegistration(l, slot, perception::kHumanLabels),
                       (fs::path(a.out) / ("registration_" + l.name + ".png")).string());
    }
    prog.Update(static_cast<double>(i + 1), static_cast<double>(a.logs.size()));
  }
  prog.Done();
  std::printf("%s", regress::RegistrationQualityMarkdown(qs).c_str());
  return 0;
}

int TerrainMapQualityCommand(const RegistrationArgs& a) {
  const RegSettings s = SettingsOf(a.suite_file);
  if (a.logs.size() != 1)
    throw std::runtime_error("terrain-map-quality: give the map's TrialLog folder");
  const auto l = perception::LoadVisionLocale(LogName(a.logs[0]), "", a.logs[0], s.vision,
                                              s.window_s, s.overlap, nullptr, a.threads);
  std::printf(
      "## Against the true classes of the log's lidar points\n\n%s\n"
      "## Against the scene's class map (the map carried into the locale frame by the "
      "true start pose)\n\n%s",
      regress::TerrainMapQualityMarkdown(regress::MeasureTerrainMap(l, a.out)).c_str(),
      regress::TerrainMapQualityMarkdown(regress::MeasureTerrainMapAgainstScene(a.logs[0], a.out))
          .c_str());
  return 0;
}

namespace {

// What the vision experiments need, loaded once: the proprio result (self-supervision), the
// registered train locales (floor) and the test locale.
struct VisionData {
  perception::RunSpec spec;
  std::optional<perception::ProprioResult> proprio;
  std::vector<perception::VisionLocale> train;
  perception::VisionLocale test;
  perception::VisionInputs Inputs() const {
    perception::VisionInputs in;
    for (const auto& v : train) in.train.push_back(&v);
    in.test = &test;
    return in;
  }
};

perception::RunSpec ProprioSpec(const ExperimentArgs& a, const Loaded& l) {
  perception::RunSpec spec{l.suite.proprio.sensors, l.suite.proprio.window_s};
  if (!a.selection_dir.empty()) spec = report::ReadWinner(a.selection_dir);
  if (spec.sensors.empty())
    throw std::runtime_error(a.suite_file +
                             ": proprio.sensors is empty: give sensors or --selection DIR");
  return spec;
}

// Runs the proprio experiment when `with_proprio` (self-supervision), registers the train
// locales when `with_train` (floor) and the test locale, with the proprio predictions if any.
VisionData LoadVision(const ExperimentArgs& a, const Loaded& l, bool with_proprio,
                      bool with_train) {
  VisionData d;
  const auto train = l.With("train");
  const LocaleData& test = *l.With("test")[0];
  const auto& vs = l.suite.vision;
  const double overlap = l.suite.pipeline.overlap;
  for (const LocaleData* t : with_train ? l.With("train") : std::vector<const LocaleData*>{})
    perception::CheckVisionLog(t->cache->log(), vs);
  perception::CheckVisionLog(test.cache->log(), vs);
  d.spec = with_proprio ? ProprioSpec(a, l)
                        : perception::RunSpec{l.suite.proprio.sensors, l.suite.proprio.window_s};
  if (with_proprio) {
    // The selection's own winner model, tested unchanged (as `experiment proprio` does).
    std::shared_ptr<const perception::DagClassifier> model;
    if (!a.selection_dir.empty()) model = report::LoadWinnerModel(a.selection_dir);
    std::fprintf(stderr, "[experiment] proprio: %s %s with (%s) at %.2f s\n",
                 model ? "testing the selection's model, trained on" : "training on",
                 report::LocaleNames(train).c_str(), d.spec.SensorLabel().c_str(), d.spec.window_s);
    d.proprio = perception::RunProprio(train, test, d.spec, l.suite, model);
  }
  if (with_train)
    for (const LocaleData* t : train) {
      std::fprintf(stderr, "[experiment] registering %s\n", t->name.c_str());
      d.train.push_back(perception::LoadVisionLocale(t->name, t->role, t->dir, vs, d.spec.window_s,
                                                     overlap, nullptr, a.threads));
    }
  std::fprintf(stderr, "[experiment] registering %s\n", test.name.c_str());
  std::vector<perception::LabelledSpan> predicted;
  if (d.proprio) predicted = perception::PredictedSpans(test.cache->log(), *d.proprio);
  d.test = perception::LoadVisionLocale(test.name, test.role, test.dir, vs, d.spec.window_s,
                                        overlap, d.proprio ? &predicted : nullptr, a.threads);
  return d;
}

// One vision experiment into dir/<which>/: its run (confusion, metrics) and overlays.
perception::VisionRun RunAndWriteVision(const std::string& which, const VisionData& d,
                                        const Loaded& l, const fs::path& dir, int threads) {
  std::fprintf(stderr, "[experiment] vision %s\n", which.c_str());
  const auto& vs = l.suite.vision;
  perception::VisionRun r = perception::RunVisionExperiment(which, d.Inputs(), l.suite, threads);
  for (const auto& w : r.warnings) std::fprintf(stderr, "[experiment] warning: %s\n", w.c_str());
  const fs::path sub = dir / which;
  fs::create_directories(sub);
  report::WriteRun(sub, which, r.title + " (" + vs.features + ") on " + d.test.name, r.result);
  const int n = static_cast<int>(d.test.stops.size());
  for (int slot : SpreadSlots(n, vs.overlay_stops))
    report::WritePng(report::DrawPredictions(d.test, r, slot),
                     (sub / ("overlay_" + Stem(d.test.stops[slot].stop) + ".png")).string());
  return r;
}

// The registration figures of the test locale: human and (when predicted) proprio labels.
void WriteRegistrationFigures(const VisionData& d, int stops, const fs::path& dir) {
  fs::create_directories(dir);
  for (int slot : SpreadSlots(static_cast<int>(d.test.stops.size()), stops)) {
    const std::string stem = Stem(d.test.stops[slot].stop);
    report::WritePng(report::DrawRegistration(d.test, slot, perception::kHumanLabels),
                     (dir / ("human_" + stem + ".png")).string());
    if (d.proprio)
      report::WritePng(report::DrawRegistration(d.test, slot, perception::kProprioLabels),
                       (dir / ("proprio_" + stem + ".png")).string());
  }
}

// VAE features: a missing libtorch plugin fails before anything is simulated or written.
void RequireFeatures(const ExperimentArgs& a) {
  if (perception::LoadExperimentSuite(a.suite_file).vision.features == "vae")
    perception::VaePlugin();
}

}  // namespace

int ExperimentVision(const ExperimentArgs& a, const std::string& which) {
  RequireFeatures(a);
  core::AtomicDir out(a.out_dir, a.force);
  const Loaded l = LoadSuiteLocales(a, {"train", "test"});
  const VisionData d = LoadVision(a, l, which == "selfsup", which == "floor");
  const auto r = RunAndWriteVision(which, d, l, out.path(), a.threads);
  WriteRegistrationFigures(d, l.suite.vision.overlay_stops, out.path() / "registration");
  const std::string dp = perception::VisionDataPointsMarkdown({&r});
  core::WriteFileAtomic(out.path() / "data_points.md", dp);
  out.Commit();
  std::printf("%s", dp.c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
}

int ExperimentAll(const ExperimentArgs& a) {
  RequireFeatures(a);
  core::AtomicDir out(a.out_dir, a.force);
  const Loaded l = LoadSuiteLocales(a, {"train", "test"});
  const VisionData d = LoadVision(a, l, true, true);
  const auto train = l.With("train");
  const LocaleData& test = *l.With("test")[0];
  fs::create_directories(out.path() / "proprio");
  report::WriteProprio(out.path() / "proprio", *d.proprio, d.spec, l.suite, train, test);
  std::map<std::string, perception::VisionRun> runs;
  for (const std::string which : {"floor", "ceiling", "selfsup"})
    runs[which] = RunAndWriteVision(which, d, l, out.path(), a.threads);
  WriteRegistrationFigures(d, l.suite.vision.overlay_stops, out.path() / "registration");
  // The semantic terrain map of the test trial from the self-supervised model.
  const auto fx = perception::MakeSuitePatchFeatures(l.suite.vision);
  const auto map = perception::BuildTerrainMap(d.test, *runs.at("selfsup").model, *fx,
                                               l.suite.vision.map_resolution_m, a.threads);
  fs::create_directories(out.path() / "terrain_map");
  report::WriteTerrainMap(out.path() / "terrain_map", "selfsup", map);
  const std::string md =
      report::WriteComparison(out.path(), l.suite, d.spec, *d.proprio, runs.at("floor"),
                              runs.at("selfsup"), runs.at("ceiling"), train, test);
  out.Commit();
  std::printf("%s", md.c_str());
  std::printf("wrote %s\n", a.out_dir.c_str());
  return 0;
}

}  // namespace lagr::tools
