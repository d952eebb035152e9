#include "report/experiment_report.h"

#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/config_io.h"
#include "core/format.h"
#include "perception/experiment_suite.h"
#include "report/confusion_figure.h"

namespace lagr::report {

namespace fs = std::filesystem;
using core::Fixed;
using core::Full;
using perception::LocaleData;

namespace {

std::string TrainCounts(const perception::RunResult& r) {
  std::string s;
  for (int k = 0; k < triallog::kNumClasses; ++k)
    if (r.train_counts[k]) {
      if (!s.empty()) s += ", ";
      s += triallog::ClassName(static_cast<triallog::TerrainClass>(k));
      s += " ";
      s += std::to_string(r.train_counts[k]);
    }
  return s;
}

}  // namespace

std::string LocaleNames(const std::vector<const LocaleData*>& v) {
  std::string s;
  for (const auto* l : v) {
    if (!s.empty()) s += ", ";
    s += l->name;
  }
  return s;
}

void WriteRun(const fs::path& dir, const std::string& stem, const std::string& title,
              const perception::RunResult& r) {
  std::ostringstream csv, mcsv, md;
  perception::WriteConfusionCsv(csv, r.confusion);
  core::WriteFileAtomic(dir / (stem + "_confusion.csv"), csv.str());
  perception::WriteMetricsCsv(mcsv, r.metrics);
  core::WriteFileAtomic(dir / (stem + "_metrics.csv"), mcsv.str());
  md << "# " << title << "\n\nConfusion matrix (columns: actual class, rows: predicted class):\n\n";
  perception::WriteConfusionMarkdown(md, r.confusion);
  md << "\nMetrics:\n\n";
  perception::WriteMetricsMarkdown(md, r.metrics);
  core::WriteFileAtomic(dir / (stem + ".md"), md.str());
  DrawConfusionPng(r.confusion, title, (dir / (stem + "_confusion.png")).string());
}

void WriteSelection(const fs::path& dir, const perception::SelectionResult& r,
                    const perception::ExperimentSuite& suite,
                    const std::vector<const LocaleData*>& train, const LocaleData& val) {
  core::WriteFileAtomic(dir / "selection.csv", perception::SelectionTableCsv(r));
  std::ostringstream md;
  md << "# Learned sensor selection (" << suite.name << ")\n\n"
     << "Trained on " << LocaleNames(train) << "; validated on " << val.name
     << " (min of min over the classes present, "
     << "unsmoothed, like thesis Table 5.9).\n\n"
     << perception::SelectionTableMarkdown(r, suite.selection.top) << "\n";
  std::vector<const LocaleData*> all = train;
  all.push_back(&val);
  for (double w : suite.selection.window_s)
    md << "Labelled windows per class at " << Fixed(w, 2) << " s (before balancing):\n\n"
       << perception::DataPointTableMarkdown(all, w) << "\n";
  md << "Training points per class after balancing (winner): " << TrainCounts(r.runs[0]) << ".\n";
  core::WriteFileAtomic(dir / "selection.md", md.str());
  WriteRun(dir, "winner",
           "Winner (" + r.runs[0].spec.SensorLabel() + ", " + Fixed(r.runs[0].spec.window_s, 2) +
               " s) on " + val.name,
           r.runs[0]);
  if (r.baseline >= 0)
    WriteRun(dir, "baseline",
             "Baseline (" + r.runs[r.baseline].spec.SensorLabel() + ", " +
                 Fixed(r.runs[r.baseline].spec.window_s, 2) + " s) on " + val.name,
             r.runs[r.baseline]);
  std::ostringstream win;
  win << "# the winner of the sensor selection; read by lagrsim experiment proprio --selection\n"
      << "sensors: [";
  for (size_t i = 0; i < r.runs[0].spec.sensors.size(); ++i)
    win << (i ? ", " : "") << r.runs[0].spec.sensors[i];
  win << "]\nwindow_s: " << Full(r.runs[0].spec.window_s)
      << "\nmin_of_min: " << Full(r.runs[0].metrics.min_of_min) << "\n";
  core::WriteFileAtomic(dir / "winner.yaml", win.str());
  if (r.winner_model) r.winner_model->Save((dir / "winner_model.yaml").string());
}

std::shared_ptr<const perception::DagClassifier> LoadWinnerModel(const std::string& selection_dir) {
  const fs::path p = fs::path(selection_dir) / "winner_model.yaml";
  if (!fs::exists(p))
    throw std::runtime_error(p.string() +
                             ": not found (a selection folder written by lagrsim select-sensors "
                             "saves its winner's model there)");
  return std::make_shared<const perception::DagClassifier>(
      perception::DagClassifier::Load(p.string()));
}

perception::RunSpec ReadWinner(const std::string& selection_dir) {
  const fs::path p = fs::path(selection_dir) / "winner.yaml";
  if (!fs::exists(p))
    throw std::runtime_error(p.string() + ": not found (run lagrsim select-sensors first)");
  const YAML::Node n = core::LoadYamlFile(p.string());
  perception::RunSpec s;
  try {
    for (const auto& x : n["sensors"]) s.sensors.push_back(x.as<std::string>());
    s.window_s = n["window_s"].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(p.string() + ":" + std::to_string(e.mark.line + 1) +
                             ": error: " + e.msg);
  }
  if (s.sensors.empty()) throw std::runtime_error(p.string() + ": error: sensors: empty");
  return s;
}

std::string WriteProprio(const fs::path& dir, const perception::ProprioResult& r,
                         const perception::RunSpec& spec, const perception::ExperimentSuite& suite,
                         const std::vector<const LocaleData*>& train, const LocaleData& test) {
  std::string what = "(";
  what += spec.SensorLabel();
  what += ", ";
  what += Fixed(spec.window_s, 2);
  what += " s) on ";
  what += test.name;
  WriteRun(
      dir, "proprio",
      "Proprio experiment " + what + ", mode filter " + std::to_string(suite.proprio.mode_filter),
      r.filtered);
  WriteRun(dir, "proprio_unfiltered", "Proprio experiment " + what + ", unsmoothed", r.raw);
  WriteRun(dir, "proprio_by_move",
           "Proprio experiment " + what + ", mode filter " +
               std::to_string(suite.proprio.mode_filter) + " per moving interval",
           r.by_move);
  r.model->Save((dir / "model.yaml").string());
  std::ostringstream pc;
  pc << "move,constant_velocity,t0,t1,predicted,filtered\n";
  for (const auto& p : r.path_predictions)
    pc << p.move_index << "," << (p.constant_velocity ? 1 : 0) << "," << Fixed(p.t0_s, 4) << ","
       << Fixed(p.t1_s, 4) << "," << triallog::ClassName(p.raw) << ","
       << triallog::ClassName(p.filtered) << "\n";
  core::WriteFileAtomic(dir / "path_predictions.csv", pc.str());
  std::ostringstream md;
  md << "# Proprio experiment (" << suite.name << ")\n\nTrained on " << LocaleNames(train)
     << " (inside the path, "
     << "human time labels); tested on " << test.name << " inside the path; sensors "
     << spec.SensorLabel() << ", " << Fixed(spec.window_s, 2) << " s windows, mode filter "
     << suite.proprio.mode_filter
     << ". Training points per class after balancing: " << TrainCounts(r.filtered) << ".\n\n"
     << (r.reused_model
             ? "The model is the sensor selection's own winner (trained with its holdout grid "
               "search), tested unchanged as the thesis does (§5.6.2).\n\n"
             : "The model was trained here (no selection model given), with the suite's "
               "classifier folds.\n\n");
  for (const auto& w : r.filtered.warnings) md << "- warning: " << w << "\n";
  if (!r.filtered.warnings.empty()) md << "\n";
  std::vector<const LocaleData*> all = train;
  all.push_back(&test);
  md << "Labelled windows per class (before balancing):\n\n"
     << perception::DataPointTableMarkdown(all, spec.window_s) << "\nMode-filtered:\n\n";
  perception::WriteMetricsMarkdown(md, r.filtered.metrics);
  md << "\nMode-filtered per moving interval (the predictions self-supervision uses; the "
     << r.by_move.test_points << " prediction windows that lie inside a labelled interval):\n\n";
  perception::WriteMetricsMarkdown(md, r.by_move.metrics);
  md << "\nUnsmoothed:\n\n";
  perception::WriteMetricsMarkdown(md, r.raw.metrics);
  core::WriteFileAtomic(dir / "report.md", md.str());
  return md.str();
}

}  // namespace lagr::report
