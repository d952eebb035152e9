#include "perception/proprio_experiment.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "core/format.h"
#include "core/parallel.h"
#include "perception/mode_filter.h"

namespace lagr::perception {

using triallog::TerrainClass;

namespace {

FeatureSet SetOf(const ProprioPipelineSpec& p) {
  const auto s = ParseFeatureSet(p.features);
  if (!s)
    throw std::invalid_argument("unknown feature set '" + p.features +
                                "'; known: " + AllFeatureSetNames());
  return *s;
}

SensorCombination CombinationOf(const ProprioPipelineSpec& p) {
  const auto c = ParseSensorCombination(p.combination);
  if (!c) throw std::invalid_argument("unknown sensor combination '" + p.combination + "'");
  return *c;
}

}  // namespace

LocaleData LoadLocale(const std::string& name, const std::string& role, const std::string& dir,
                      const ProprioPipelineSpec& pipeline, int threads) {
  LocaleData d;
  d.name = name;
  d.role = role;
  d.dir = dir;
  TrialLog log = ReadTrialLog(dir);
  ProprioLog proprio = ReadProprio(dir);
  ClockSyncOptions so;
  so.threads = threads;
  d.clocks = EstimateClocks(log, proprio, so);
  DatasetOptions opt;
  opt.overlap = pipeline.overlap;
  opt.features.subtract_mean = pipeline.subtract_mean;
  opt.threads = threads;
  d.cache =
      std::make_shared<FeatureCache>(std::move(log), std::move(proprio), d.clocks.Clocks(), opt);
  return d;
}

TrainOptions MakeTrainOptions(const ClassifierSpec& c, uint64_t seed, double holdout_fraction,
                              int threads) {
  TrainOptions o;
  const auto k = ParseNodeKernel(c.kernel);
  if (!k) throw std::invalid_argument("unknown classifier kernel '" + c.kernel + "'");
  o.kernel = *k;
  o.c_grid.clear();
  for (double e : c.log2_c) o.c_grid.push_back(std::exp2(e));
  o.gamma_grid.clear();
  for (double e : c.log2_gamma) o.gamma_grid.push_back(std::exp2(e));
  std::sort(o.c_grid.begin(), o.c_grid.end());
  o.c_grid.erase(std::unique(o.c_grid.begin(), o.c_grid.end()), o.c_grid.end());
  std::sort(o.gamma_grid.begin(), o.gamma_grid.end());
  o.gamma_grid.erase(std::unique(o.gamma_grid.begin(), o.gamma_grid.end()), o.gamma_grid.end());
  o.folds = c.folds >= 2 ? c.folds : 5;
  o.holdout_fraction =
      holdout_fraction > 0 ? holdout_fraction : (c.folds == 0 ? c.holdout_fraction : 0);
  o.seed = seed;
  o.knn_k = c.knn_k;
  o.threads = threads;
  o.ValidateOrThrow();
  return o;
}

std::string RunSpec::SensorLabel() const {
  std::string s;
  for (size_t i = 0; i < sensors.size(); ++i) s += (i ? ", " : "") + sensors[i];
  return s;
}

perception::LabelledPoints TrainingPoints(const std::vector<const LocaleData*>& train,
                                          const RunSpec& spec, FeatureSet set,
                                          SensorCombination combination) {
  perception::LabelledPoints out;
  // Source window and labelled sequence of every point, unique across the locales, so the grid
  // search splits by window in blocks of each sequence (classifier.h SplitBySourceWindow).
  for (size_t li = 0; li < train.size(); ++li) {
    const Dataset d = train[li]->cache->Get(spec.sensors, spec.window_s, set);
    Points p = MakeLabelledPoints(d, combination);
    const int64_t base = static_cast<int64_t>(li) << 32;
    for (size_t i = 0; i < p.x.size(); ++i)
      out.Add(std::move(p.x[i]), p.cls[i], base + d.windows->labelled[p.window[i]].sequence,
              base + p.window[i]);
  }
  return out;
}

namespace {

// Predictions of the windows of `d` (labelled or prediction windows), smoothed within each
// sequence (`sequence_of_window`) and, for double-data, within each sensor's stream.
struct Predicted {
  std::vector<TerrainClass> raw, filtered;
  std::vector<int> window;
};

Predicted PredictAndFilter(const DagClassifier& model, Points p,
                           const std::vector<int>& sequence_of_window, int points_per_window,
                           int mode_filter) {
  Predicted r;
  r.raw = model.Predict(p.x, 1);
  r.window = p.window;
  r.filtered = r.raw;
  if (mode_filter > 1) {
    // Points of one sequence and one sensor stream are consecutive every points_per_window.
    size_t i = 0;
    while (i < r.raw.size()) {
      size_t j = i;
      while (j < r.raw.size() && sequence_of_window[p.window[j]] == sequence_of_window[p.window[i]])
        ++j;
      for (int k = 0; k < points_per_window; ++k) {
        std::vector<TerrainClass> stream;
        for (size_t q = i + k; q < j; q += points_per_window) stream.push_back(r.raw[q]);
        const auto f = ModeFilter(stream, mode_filter);
        size_t n = 0;
        for (size_t q = i + k; q < j; q += points_per_window) r.filtered[q] = f[n++];
      }
      i = j;
    }
  }
  return r;
}

}  // namespace

std::vector<std::string> ModelWarnings(const DagClassifier& model) {
  std::vector<std::string> w;
  for (int i = 0; i < model.num_nodes(); ++i) {
    const BinaryNode& n = model.node(i);
    const std::vector<int> dropped = n.whitening().DroppedDimensions();
    if (dropped.empty()) continue;
    std::string dims;
    for (int d : dropped) dims += (dims.empty() ? "" : ", ") + std::to_string(d);
    w.push_back("node " + std::string(triallog::ClassName(n.first())) + "/" +
                std::string(triallog::ClassName(n.second())) + ": dropped " +
                std::to_string(dropped.size()) + " of " + std::to_string(model.dim()) +
                " feature dimensions, constant over its training points (" + dims + ")");
  }
  return w;
}

RunResult Evaluate(const DagClassifier& model, const LocaleData& eval, const RunSpec& spec,
                   FeatureSet set, SensorCombination combination, int mode_filter) {
  RunResult r;
  r.spec = spec;
  const Dataset d = eval.cache->Get(spec.sensors, spec.window_s, set);
  Points p = MakeLabelledPoints(d, combination);
  std::vector<int> seq_of_window;
  for (const auto& w : d.windows->labelled) seq_of_window.push_back(w.sequence);
  const std::vector<TerrainClass> actual = p.cls;
  const int ppw = PointsPerWindow(combination, static_cast<int>(spec.sensors.size()));
  const Predicted pr = PredictAndFilter(model, std::move(p), seq_of_window, ppw, mode_filter);
  r.confusion = MakeConfusionMatrix(actual, pr.filtered);
  r.test_points = static_cast<int64_t>(actual.size());
  r.metrics = ComputeMetrics(r.confusion);
  r.warnings = ModelWarnings(model);
  return r;
}

std::array<int64_t, triallog::kNumClasses> BalancedCounts(const LabelledPoints& pts,
                                                          const TrainOptions& o) {
  return Balance(pts, o.balance, o.seed).CountByClass();
}

RunResult RunOne(const std::vector<const LocaleData*>& train, const LocaleData& eval,
                 const RunSpec& spec, FeatureSet set, SensorCombination combination,
                 const TrainOptions& options, int mode_filter,
                 std::unique_ptr<DagClassifier>* model_out) {
  const perception::LabelledPoints pts = TrainingPoints(train, spec, set, combination);
  auto model = std::make_unique<DagClassifier>(TrainDag(pts, options));
  RunResult r = Evaluate(*model, eval, spec, set, combination, mode_filter);
  // The final model's balanced counts (TrainDag balances all the data the same way).
  r.train_counts = BalancedCounts(pts, options);
  if (model_out) *model_out = std::move(model);
  return r;
}

std::vector<std::string> CommonSensors(const std::vector<const LocaleData*>& locales) {
  std::vector<std::string> out;
  if (locales.empty()) return out;
  for (const auto& s : locales[0]->cache->proprio().sensors) {
    bool all = true;
    for (const LocaleData* l : locales)
      all = all && l->cache->proprio().FindSensor(s.name) != nullptr;
    if (all) out.push_back(s.name);
  }
  return out;
}

std::vector<RunSpec> SelectionRuns(const std::vector<std::string>& sensors,
                                   const SelectionSpec& sel) {
  std::vector<RunSpec> runs;
  for (double w : sel.window_s) {
    for (const auto& s : sensors) runs.push_back({{s}, w});
    if (sel.max_sensors >= 2)
      for (size_t i = 0; i < sensors.size(); ++i)
        for (size_t j = i + 1; j < sensors.size(); ++j)
          runs.push_back({{sensors[i], sensors[j]}, w});
  }
  return runs;
}

namespace {

// The runs ranked by min of min (descending, ties in run order) into r.runs, and the baseline.
void RankRuns(SelectionResult& r, std::vector<RunResult> results, const SelectionSpec& sel) {
  std::vector<int> order(results.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return results[a].metrics.min_of_min > results[b].metrics.min_of_min;
  });
  for (int i : order) r.runs.push_back(std::move(results[i]));
  if (sel.baseline.empty() || sel.window_s.empty()) return;
  for (size_t i = 0; i < r.runs.size(); ++i)
    if (r.runs[i].spec.sensors == std::vector<std::string>{sel.baseline} &&
        r.runs[i].spec.window_s == sel.window_s[0]) {
      r.baseline = static_cast<int>(i);
      return;
    }
}

}  // namespace

SelectionResult RunSelection(const std::vector<const LocaleData*>& train,
                             const LocaleData& validation, const ExperimentSuite& suite,
                             const RunProgress& progress, int threads) {
  if (train.empty()) throw std::invalid_argument("sensor selection: no train locale");
  std::vector<const LocaleData*> all = train;
  all.push_back(&validation);
  const auto sensors = CommonSensors(all);
  if (sensors.empty()) throw std::invalid_argument("sensor selection: the locales share no sensor");
  const auto runs = SelectionRuns(sensors, suite.selection);
  const FeatureSet set = SetOf(suite.pipeline);
  const SensorCombination comb = CombinationOf(suite.pipeline);
  const TrainOptions opt =
      MakeTrainOptions(suite.classifier, suite.seed, suite.selection.holdout_fraction, 1);
  // Features first (parallel over sensors inside each cache), so the runs only train.
  for (const LocaleData* l : all) l->cache->Precompute(sensors, suite.selection.window_s, set);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<RunResult> results(runs.size());
  std::atomic<int> done{0};
  std::mutex progress_mu, best_mu;
  // The winner's model (the ranking's first: highest min of min, then the first run), kept so
  // the proprio experiment tests this very model (thesis §5.6.2).
  std::unique_ptr<DagClassifier> best;
  size_t best_index = 0;
  auto keep = [&](size_t i, std::unique_ptr<DagClassifier> m) {
    std::lock_guard<std::mutex> lock(best_mu);
    const double s = results[i].metrics.min_of_min, b = results[best_index].metrics.min_of_min;
    if (!best || s > b || (s == b && i < best_index)) best = std::move(m), best_index = i;
  };
  {
    std::unique_ptr<DagClassifier> m;
    results[0] = RunOne(train, validation, runs[0], set, comb, opt, 1, &m);
    keep(0, std::move(m));
  }
  const double first_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++done;
  if (progress) progress(1, static_cast<int>(runs.size()));
  threads = core::ResolveThreads(threads);
  core::ParallelFor(static_cast<int64_t>(runs.size()) - 1, threads, [&](int64_t j, int) {
    const auto i = static_cast<size_t>(j + 1);
    std::unique_ptr<DagClassifier> m;
    RunResult res = RunOne(train, validation, runs[i], set, comb, opt, 1, &m);
    {
      std::lock_guard<std::mutex> lock(best_mu);
      results[i] = std::move(res);
    }
    keep(i, std::move(m));
    const int d = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mu);
      progress(d, static_cast<int>(runs.size()));
    }
  });
  SelectionResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.first_run_s = first_s;
  r.threads = threads;
  RankRuns(r, std::move(results), suite.selection);
  r.winner_model = std::move(best);
  return r;
}

std::string SelectionTableMarkdown(const SelectionResult& r, int top) {
  std::ostringstream o;
  o << "| rank | sensor signal | window length (s) | min of min | min recall | min normalized "
       "precision |\n"
       "|---|---|---|---|---|---|\n";
  auto row = [&](size_t i) {
    const auto& m = r.runs[i].metrics;
    o << "| " << i + 1 << " | " << r.runs[i].spec.SensorLabel() << " | "
      << core::Fixed(r.runs[i].spec.window_s, 2) << " | " << core::Fixed(m.min_of_min, 2) << " | "
      << core::Fixed(m.min_recall, 2) << " | "
      << (m.min_normalised_precision ? core::Fixed(*m.min_normalised_precision, 2)
                                     : std::string("NA"))
      << " |\n";
  };
  const size_t n = std::min(r.runs.size(), static_cast<size_t>(std::max(0, top)));
  for (size_t i = 0; i < n; ++i) row(i);
  if (r.baseline >= static_cast<int>(n)) row(static_cast<size_t>(r.baseline));
  return o.str();
}

std::string SelectionTableCsv(const SelectionResult& r) {
  std::ostringstream o;
  o << "rank,sensors,window_s,min_of_min,min_recall,min_normalised_precision,mean_recall,"
       "mean_normalised_precision,test_points\n";
  for (size_t i = 0; i < r.runs.size(); ++i) {
    const auto& m = r.runs[i].metrics;
    std::string sensors;
    for (size_t k = 0; k < r.runs[i].spec.sensors.size(); ++k)
      sensors += (k ? "+" : "") + r.runs[i].spec.sensors[k];
    o << i + 1 << "," << sensors << "," << core::Full(r.runs[i].spec.window_s) << ","
      << core::Full(m.min_of_min) << "," << core::Full(m.min_recall) << ","
      << (m.min_normalised_precision ? core::Full(*m.min_normalised_precision) : std::string("NA"))
      << "," << core::Full(m.mean_recall) << ","
      << (m.mean_normalised_precision ? core::Full(*m.mean_normalised_precision)
                                      : std::string("NA"))
      << "," << r.runs[i].test_points << "\n";
  }
  return o.str();
}

namespace {

// The label of each prediction window: the class of the labelled sequence that contains it
// (robot time), nullopt for a window that no labelled interval covers whole.
std::vector<std::optional<TerrainClass>> LabelsOfPredictionWindows(const WindowTable& w) {
  std::vector<std::optional<TerrainClass>> out(w.prediction.size());
  constexpr double kEps = 1e-9;
  for (size_t i = 0; i < w.prediction.size(); ++i)
    for (const LabelledSequence& s : w.labelled_sequences)
      if (w.prediction[i].t0_s >= s.t_start_s - kEps && w.prediction[i].t1_s <= s.t_end_s + kEps) {
        out[i] = s.cls;
        break;
      }
  return out;
}

// Every prediction window of the test trial, mode-filtered within its moving interval, and the
// score of those that lie inside a labelled interval.
void PredictPath(ProprioResult& r, const Dataset& d, SensorCombination comb, int ppw,
                 int mode_filter) {
  Points p = MakePredictionPoints(d, comb);
  std::vector<int> seq_of_window;
  for (const auto& w : d.windows->prediction) seq_of_window.push_back(w.sequence);
  const Predicted pr = PredictAndFilter(*r.model, std::move(p), seq_of_window, ppw, mode_filter);
  const auto labels = LabelsOfPredictionWindows(*d.windows);
  std::vector<TerrainClass> actual, predicted;
  for (size_t i = 0; i < pr.raw.size(); ++i) {
    const auto& w = d.windows->prediction[pr.window[i]];
    r.path_predictions.push_back(
        {w.move_index, w.constant_velocity, w.t0_s, w.t1_s, pr.raw[i], pr.filtered[i]});
    if (labels[pr.window[i]]) {
      actual.push_back(*labels[pr.window[i]]);
      predicted.push_back(pr.filtered[i]);
    }
  }
  r.by_move = r.filtered;
  r.by_move.confusion = MakeConfusionMatrix(actual, predicted);
  r.by_move.metrics = ComputeMetrics(r.by_move.confusion);
  r.by_move.test_points = static_cast<int64_t>(actual.size());
}

}  // namespace

ProprioResult RunProprio(const std::vector<const LocaleData*>& train, const LocaleData& test,
                         const RunSpec& spec, const ExperimentSuite& suite,
                         std::shared_ptr<const DagClassifier> model) {
  ProprioResult r;
  const FeatureSet set = SetOf(suite.pipeline);
  const SensorCombination comb = CombinationOf(suite.pipeline);
  const perception::LabelledPoints pts = TrainingPoints(train, spec, set, comb);
  if (model) {
    // The selection's own model (thesis §5.6.2: "the same trained model").
    if (model->dim() != pts.dim())
      throw std::invalid_argument("proprio experiment: the selection's model takes " +
                                  std::to_string(model->dim()) + " features, but (" +
                                  spec.SensorLabel() + ") with the suite's pipeline gives " +
                                  std::to_string(pts.dim()));
    r.model = std::move(model);
    r.reused_model = true;
  } else {
    const TrainOptions opt = MakeTrainOptions(suite.classifier, suite.seed, 0, 0);
    r.model = std::make_shared<const DagClassifier>(TrainDag(pts, opt));
  }
  r.filtered = Evaluate(*r.model, test, spec, set, comb, suite.proprio.mode_filter);
  r.filtered.train_counts = BalancedCounts(pts, r.model->options());
  r.raw = Evaluate(*r.model, test, spec, set, comb, 1);
  r.raw.train_counts = r.filtered.train_counts;
  const Dataset d = test.cache->Get(spec.sensors, spec.window_s, set);
  PredictPath(r, d, comb, PointsPerWindow(comb, static_cast<int>(spec.sensors.size())),
              suite.proprio.mode_filter);
  return r;
}

std::string DataPointTableMarkdown(const std::vector<const LocaleData*>& locales, double window_s) {
  std::ostringstream o;
  o << "| class |";
  for (const auto* l : locales) o << " " << l->name << " (" << l->role << ") |";
  o << "\n|---|";
  for (size_t i = 0; i < locales.size(); ++i) o << "---|";
  o << "\n";
  std::vector<std::array<int64_t, triallog::kNumClasses>> counts;
  for (const auto* l : locales) {
    std::array<int64_t, triallog::kNumClasses> c{};
    for (const auto& w : l->cache->Windows(window_s)->labelled) ++c[static_cast<int>(w.cls)];
    counts.push_back(c);
  }
  for (int k = 0; k < triallog::kNumClasses; ++k) {
    o << "| " << triallog::ClassName(static_cast<TerrainClass>(k)) << " |";
    for (const auto& c : counts)
      o << " " << (c[k] ? std::to_string(c[k]) : std::string("NA")) << " |";
    o << "\n";
  }
  return o.str();
}

}  // namespace lagr::perception
