#include "tools/experiment_commands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "perception/proprio_experiment.h"
#include "scenarios/experiment_spec.h"
#include "tools/confusion_figure.h"
#include "pipeline/locale_cache.h"

namespace lagr::tools {

namespace fs = std::filesystem;
using perception::LocaleData;

namespace {

std::string Num(const char* fmt, double v) {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream o(p, std::ios::binary);
  o << text;
  if (!o) throw std::runtime_error("cannot write " + p.string());
}

// The output folder, built beside its destination and renamed into place when complete.
class AtomicDir {
 public:
  AtomicDir(const std::string& dest, bool force) : dest_(fs::absolute(dest).lexically_normal()) {
    if (fs::exists(dest_) && !force)
      throw std::runtime_error(dest + ": already exists (pass --force to replace it)");
    fs::create_directories(dest_.parent_path());
    std::string n(".");
    n += dest_.filename().string();
    n += ".tmp-";
    n += std::to_string(::getpid());
    tmp_ = dest_.parent_path() / n;
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  ~AtomicDir() {
    if (!committed_) {
      std::error_code ec;
      fs::remove_all(tmp_, ec);
    }
  }
  const fs::path& path() const { return tmp_; }
  void Commit() {
    if (fs::exists(dest_)) fs::remove_all(dest_);
    fs::rename(tmp_, dest_);
    committed_ = true;
  }

 private:
  fs::path dest_, tmp_;
  bool committed_ = false;
};

// One updating line on a terminal, a line every 10 % elsewhere.
class RunProgressLine {
 public:
  explicit RunProgressLine(std::string what) : what_(std::move(what)), tty_(isatty(2)), t0_(Clock::now()) {}
  void operator()(int done, int total) {
    const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
    const double eta = done > 0 ? el * (total - done) / done : 0;
    const int pct = total ? 100 * done / total : 100;
    if (tty_) {
      std::fprintf(stderr, "\r[%s] %d/%d runs (%d%%), %.0f s, about %.0f s left   ", what_.c_str(), done, total, pct,
                   el, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (pct >= next_) {
      std::fprintf(stderr, "[%s] %d/%d runs (%d%%), %.0f s\n", what_.c_str(), done, total, pct, el);
      next_ = pct / 10 * 10 + 10;
    }
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_;
  bool tty_;
  Clock::time_point t0_;
  int next_ = 0;
};

struct Loaded {
  scenarios::ExperimentSuite suite;
  std::vector<LocaleData> locales;  // the suite's train, validation and test locales
  std::vector<const LocaleData*> With(const std::string& role) const {
    std::vector<const LocaleData*> r;
    for (const auto& l : locales)
      if (l.role == role) r.push_back(&l);
    return r;
  }
};

std::string CacheDir(const ExperimentArgs& a, const scenarios::ExperimentSuite& s) {
  if (!a.cache_dir.empty()) return a.cache_dir;
  if (!s.cache_dir.empty()) return s.cache_dir;
  return (fs::absolute(a.out_dir).lexically_normal().parent_path() / "cache").string();
}

Loaded LoadSuiteLocales(const ExperimentArgs& a, const std::vector<std::string>& roles) {
  Loaded l;
  l.suite = scenarios::LoadExperimentSuite(a.suite_file);
  const std::string cache = CacheDir(a, l.suite);
  for (const auto& loc : l.suite.locales) {
    if (std::find(roles.begin(), roles.end(), loc.role) == roles.end()) continue;
    const pipeline::ResolvedLocale r = pipeline::ResolveLocale(loc, cache, true, a.threads);
    std::fprintf(stderr, "[%s] %s log %s\n", loc.name.c_str(), r.simulated ? "simulated" : "using", r.dir.c_str());
    l.locales.push_back(perception::LoadLocale(loc.name, loc.role, r.dir, l.suite.pipeline, a.threads));
    for (const auto& w : l.locales.back().clocks.warnings)
      std::fprintf(stderr, "[%s] clock sync: %s\n", loc.name.c_str(), w.c_str());
  }
  for (const auto& role : roles)
    if (l.With(role).empty())
      throw std::runtime_error(a.suite_file + ": the suite has no locale with role '" + role + "'");
  return l;
}

// Confusion matrix and metrics of one run as CSV, Markdown and PNG: <stem>.{csv,md,png}.
void WriteRun(const fs::path& dir, const std::string& stem, const std::string& title,
              const perception::RunResult& r) {
  std::ostringstream csv, mcsv, md;
  perception::WriteConfusionCsv(csv, r.confusion);
  WriteText(dir / (stem + "_confusion.csv"), csv.str());
  perception::WriteMetricsCsv(mcsv, r.metrics);
  WriteText(dir / (stem + "_metrics.csv"), mcsv.str());
  md << "# " << title << "\n\nConfusion matrix (columns: actual class, rows: predicted class):\n\n";
  perception::WriteConfusionMarkdown(md, r.confusion);
  md << "\nMetrics:\n\n";
  perception::WriteMetricsMarkdown(md, r.metrics);
  WriteText(dir / (stem + ".md"), md.str());
  DrawConfusionPng(r.confusion, title, (dir / (stem + "_confusion.png")).string());
}

std::string TrainCounts(const perception::RunResult& r) {
  std::string s;
  for (int k = 0; k < scenarios::kNumClasses; ++k)
    if (r.train_counts[k]) {
      if (!s.empty()) s += ", ";
      s += scenarios::ClassName(static_cast<scenarios::TerrainClass>(k));
      s += " ";
      s += std::to_string(r.train_counts[k]);
    }
  return s;
}

std::string Names(const std::vector<const LocaleData*>& v) {
  std::string s;
  for (const auto* l : v) {
    if (!s.empty()) s += ", ";
    s += l->name;
  }
  return s;
}

}  // namespace

int SelectSensors(const ExperimentArgs& a) {
  try {
    AtomicDir out(a.out_dir, a.force);
    Loaded l = LoadSuiteLocales(a, {"train", "validation"});
    const auto train = l.With("train");
    const LocaleData& val = *l.With("validation")[0];
    RunProgressLine prog("select-sensors");
    const auto r = perception::RunSelection(train, val, l.suite, [&](int d, int t) { prog(d, t); }, a.threads);
    const fs::path dir = out.path();
    WriteText(dir / "selection.csv", perception::SelectionTableCsv(r));
    std::ostringstream md;
    md << "# Learned sensor selection (" << l.suite.name << ")\n\n"
       << "Trained on " << Names(train) << "; validated on " << val.name << " (min of min over the classes present, "
       << "unsmoothed, like thesis Table 5.9).\n\n"
       << perception::SelectionTableMarkdown(r, l.suite.selection.top) << "\n";
    std::vector<const LocaleData*> all = train;
    all.push_back(&val);
    for (double w : l.suite.selection.window_s)
      md << "Labelled windows per class at " << Num("%.2f", w) << " s (before balancing):\n\n"
         << perception::DataPointTableMarkdown(all, w) << "\n";
    md << "Training points per class after balancing (winner): " << TrainCounts(r.runs[0]) << ".\n";
    WriteText(dir / "selection.md", md.str());
    WriteRun(dir, "winner",
             "Winner (" + r.runs[0].spec.SensorLabel() + ", " + Num("%.2f", r.runs[0].spec.window_s) + " s) on " +
                 val.name,
             r.runs[0]);
    if (r.baseline >= 0)
      WriteRun(dir, "baseline",
               "Baseline (" + r.runs[r.baseline].spec.SensorLabel() + ", " +
                   Num("%.2f", r.runs[r.baseline].spec.window_s) + " s) on " + val.name,
               r.runs[r.baseline]);
    std::ostringstream win;
    win << "# the winner of the sensor selection; read by lagrsim experiment proprio --selection\n"
        << "sensors: [";
    for (size_t i = 0; i < r.runs[0].spec.sensors.size(); ++i) win << (i ? ", " : "") << r.runs[0].spec.sensors[i];
    win << "]\nwindow_s: " << Num("%.17g", r.runs[0].spec.window_s) << "\nmin_of_min: "
        << Num("%.17g", r.runs[0].metrics.min_of_min) << "\n";
    WriteText(dir / "winner.yaml", win.str());
    out.Commit();
    std::printf("%s", perception::SelectionTableMarkdown(r, l.suite.selection.top).c_str());
    std::printf("wrote %s\n", a.out_dir.c_str());
    // The benchmark line: the whole selection against one run alone times the number of runs.
    std::printf("benchmark: %zu runs in %.1f s on %d threads; one run alone %.2f s, x %zu = %.1f s; ratio %.2f\n",
                r.runs.size(), r.wall_s, r.threads, r.first_run_s, r.runs.size(), r.first_run_s * r.runs.size(),
                r.wall_s / std::max(1e-9, r.first_run_s * r.runs.size()));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}

namespace {

perception::RunSpec SpecFromSelection(const std::string& dir) {
  const fs::path p = fs::path(dir) / "winner.yaml";
  if (!fs::exists(p)) throw std::runtime_error(p.string() + ": not found (run lagrsim select-sensors first)");
  const YAML::Node n = scenarios::LoadYamlFile(p.string());
  perception::RunSpec s;
  try {
    for (const auto& x : n["sensors"]) s.sensors.push_back(x.as<std::string>());
    s.window_s = n["window_s"].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(p.string() + ":" + std::to_string(e.mark.line + 1) + ": error: " + e.msg);
  }
  if (s.sensors.empty()) throw std::runtime_error(p.string() + ": error: sensors: empty");
  return s;
}

}  // namespace

int ExperimentProprio(const ExperimentArgs& a) {
  try {
    AtomicDir out(a.out_dir, a.force);
    Loaded l = LoadSuiteLocales(a, {"train", "test"});
    const auto train = l.With("train");
    const LocaleData& test = *l.With("test")[0];
    perception::RunSpec spec{l.suite.proprio.sensors, l.suite.proprio.window_s};
    if (!a.selection_dir.empty()) spec = SpecFromSelection(a.selection_dir);
    if (spec.sensors.empty())
      throw std::runtime_error(a.suite_file + ": proprio.sensors is empty: give sensors or --selection DIR");
    std::fprintf(stderr, "[experiment proprio] training on %s with (%s) at %.2f s\n", Names(train).c_str(),
                 spec.SensorLabel().c_str(), spec.window_s);
    const auto r = perception::RunProprio(train, test, spec, l.suite);
    const fs::path dir = out.path();
    std::string what = "(";
    what += spec.SensorLabel();
    what += ", ";
    what += Num("%.2f", spec.window_s);
    what += " s) on ";
    what += test.name;
    WriteRun(dir, "proprio", "Proprio experiment " + what + ", mode filter " +
                                 std::to_string(l.suite.proprio.mode_filter), r.filtered);
    WriteRun(dir, "proprio_unfiltered", "Proprio experiment " + what + ", unsmoothed", r.raw);
    r.model->Save((dir / "model.yaml").string());
    std::ostringstream pc;
    pc << "move,constant_velocity,t0,t1,predicted,filtered\n";
    for (const auto& p : r.path_predictions)
      pc << p.move_index << "," << (p.constant_velocity ? 1 : 0) << "," << Num("%.4f", p.t0_s) << ","
         << Num("%.4f", p.t1_s) << "," << scenarios::ClassName(p.raw) << "," << scenarios::ClassName(p.filtered)
         << "\n";
    WriteText(dir / "path_predictions.csv", pc.str());
    std::ostringstream md;
    md << "# Proprio experiment (" << l.suite.name << ")\n\nTrained on " << Names(train) << " (inside the path, "
       << "human time labels); tested on " << test.name << " inside the path; sensors " << spec.SensorLabel()
       << ", " << Num("%.2f", spec.window_s) << " s windows, mode filter " << l.suite.proprio.mode_filter
       << ". Training points per class after balancing: " << TrainCounts(r.filtered) << ".\n\n";
    std::vector<const LocaleData*> all = train;
    all.push_back(&test);
    md << "Labelled windows per class (before balancing):\n\n" << perception::DataPointTableMarkdown(all, spec.window_s)
       << "\nMode-filtered:\n\n";
    perception::WriteMetricsMarkdown(md, r.filtered.metrics);
    md << "\nUnsmoothed:\n\n";
    perception::WriteMetricsMarkdown(md, r.raw.metrics);
    WriteText(dir / "report.md", md.str());
    out.Commit();
    std::printf("%s", md.str().c_str());
    std::printf("wrote %s\n", a.out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}

}  // namespace lagr::tools
