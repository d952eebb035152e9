#pragma once
// The proprioceptive experiments of the thesis (chapter 5; SPEC.md §7, §9): the learned sensor
// selection (§5.6.1, Table 5.9) and the proprio experiment (§5.6.2, §7.1, Tables 7.14–7.16).
//
// Both read TrialLogs only (real or simulated), through the same steps:
//   1. each locale's board clocks are estimated from its mallet bangs (clock_sync.h);
//   2. its labelled sequences (labels/intervals.csv) are cut into windows in robot time and each
//      sensor's features are computed once (dataset.h FeatureCache);
//   3. a run takes one or two sensors and a window length: the training points are the labelled
//      windows of every train locale (their sensors' vectors combined, features.h
//      SensorCombination), balanced and fed to a Decision DAG of binary classifiers
//      (classifier.h); it predicts every labelled window of the evaluated locale;
//   4. the confusion matrix (columns actual, rows predicted) and the metrics over the classes
//      present (metrics.h) score it; the selection ranks by min of min, unsmoothed (§5.6.1); the
//      proprio experiment smooths each labelled sequence's predictions with the mode filter
//      (§5.5) first, and also predicts every moving interval of the test trial (boundary
//      intervals and the final drive included) for the self-supervision that follows.
//
// Runs are independent: the selection trains them on `threads` workers, each single-threaded,
// and reports them in a fixed order, so every number is the same for any thread count.
//
// Depends on nothing of the simulator (DESIGN.md boundary 1).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "perception/classifier.h"
#include "perception/clock_sync.h"
#include "perception/dataset.h"
#include "perception/experiment_suite.h"
#include "perception/metrics.h"

namespace lagr::perception {

/// One locale's log, clocks and feature cache.
struct LocaleData {
  std::string name;
  std::string role;  ///< train, validation, test (perception/experiment_suite.h)
  std::string dir;
  ClockEstimate clocks;
  std::shared_ptr<FeatureCache> cache;
};

/// Reads the TrialLog in `dir`, estimates its clocks from the mallet bangs and prepares its
/// feature cache with the suite's pipeline settings. Throws TrialLogError for a bad log.
LocaleData LoadLocale(const std::string& name, const std::string& role, const std::string& dir,
                      const ProprioPipelineSpec& pipeline, int threads = 0);

/// The classifier options of a suite: `holdout_fraction` > 0 overrides the folds (sensor
/// selection). Throws std::invalid_argument for an unknown kernel.
TrainOptions MakeTrainOptions(const ClassifierSpec& c, uint64_t seed, double holdout_fraction = 0,
                              int threads = 1);

/// One run: a sensor set and a window length.
struct RunSpec {
  std::vector<std::string> sensors;
  double window_s = 0.2;
  /// "vt500-bumper, adxl-axle-up" (the thesis's spelling).
  std::string SensorLabel() const;
};

struct RunResult {
  RunSpec spec;
  ConfusionMatrix confusion;  ///< evaluated locale's labelled windows (smoothed if asked)
  Metrics metrics;
  /// Training points per class after balancing, indexed by TerrainClass.
  std::array<int64_t, triallog::kNumClasses> train_counts{};
  int64_t test_points = 0;
  /// The model's nodes that dropped constant feature dimensions (Whitening), one line each.
  std::vector<std::string> warnings;
};

/// One line per node of `model` whose whitening dropped feature dimensions constant over its
/// training points: "node grass/bramble: dropped 2 of 18 feature dimensions, constant over its
/// training points (0, 9)".
std::vector<std::string> ModelWarnings(const DagClassifier& model);

/// Predicts the labelled windows of `eval` with `model`, mode-filters each labelled sequence
/// with `mode_filter` predictions (1: none) and scores them (train_counts left 0).
RunResult Evaluate(const DagClassifier& model, const LocaleData& eval, const RunSpec& spec,
                   FeatureSet set, SensorCombination combination, int mode_filter);

/// The training points of `spec`: every train locale's labelled windows, combined across its
/// sensors, with their source windows and labelled sequences (LabelledPoints::source, sequence).
/// Throws TrialLogError when a locale lacks a sensor.
perception::LabelledPoints TrainingPoints(const std::vector<const LocaleData*>& train,
                                          const RunSpec& spec, FeatureSet set,
                                          SensorCombination combination);

/// Trains on `train`, predicts the labelled windows of `eval`, smooths each labelled sequence
/// with a mode filter of `mode_filter` predictions (1: none) and scores them. With
/// kDoubleData, each window is predicted once per sensor and the sensors' predictions are
/// pooled as separate points (thesis §5.5). `model_out`, when given, receives the classifier.
RunResult RunOne(const std::vector<const LocaleData*>& train, const LocaleData& eval,
                 const RunSpec& spec, FeatureSet set, SensorCombination combination,
                 const TrainOptions& options, int mode_filter = 1,
                 std::unique_ptr<DagClassifier>* model_out = nullptr);

/// Progress of long work: (runs done, runs in all).
using RunProgress = std::function<void(int done, int total)>;

/// The sensors every locale records, in the first locale's trial.yaml order.
std::vector<std::string> CommonSensors(const std::vector<const LocaleData*>& locales);

/// Every run of the selection: for each window length of `sel`, each single sensor, then each
/// pair (i < j in sensor order) when max_sensors is 2. 19 sensors, 2 windows: 380 runs.
std::vector<RunSpec> SelectionRuns(const std::vector<std::string>& sensors,
                                   const SelectionSpec& sel);

struct SelectionResult {
  std::vector<RunResult> runs;  ///< ranked: min of min descending, then the run order
  double wall_s = 0;            ///< wall-clock time of all runs (excl. loading the logs), s
  double first_run_s = 0;       ///< wall-clock time of the first run alone, single-threaded, s
  int threads = 1;              ///< workers the runs used
  /// Index in `runs` of the baseline sensor alone at the first window length; -1 if absent.
  int baseline = -1;
  /// The model of runs[0], the winner, as trained by its run (saved with the selection and
  /// tested by the proprio experiment).
  std::shared_ptr<const DagClassifier> winner_model;
};

/// Runs every selection run, trained on `train` and scored on `validation` without smoothing,
/// on `threads` workers (0: hardware concurrency). The first run is run alone first and timed
/// (the reference of the benchmark: its time x the number of runs is what a serial selection
/// would take). Throws what the runs throw.
SelectionResult RunSelection(const std::vector<const LocaleData*>& train,
                             const LocaleData& validation, const ExperimentSuite& suite,
                             const RunProgress& progress = nullptr, int threads = 0);

/// The ranked table like Table 5.9: "| sensor signal | window length | min of min |", the
/// first `top` runs, then the baseline row (when not among them already, as the thesis's
/// eleventh row).
std::string SelectionTableMarkdown(const SelectionResult& r, int top);
/// Every run as CSV: rank,sensors,window_s,min_of_min,min_recall,min_normalised_precision,
/// mean_recall,mean_normalised_precision,test_points, full precision.
std::string SelectionTableCsv(const SelectionResult& r);

/// The proprio experiment's outputs.
struct ProprioResult {
  RunResult raw;       ///< unsmoothed predictions of the test locale's labelled windows
  RunResult filtered;  ///< mode-filtered within each labelled sequence (the experiment's result)
  /// The prediction windows of the moving intervals that lie inside a labelled interval, with
  /// the predictions mode-filtered within each moving interval (what self-supervision uses),
  /// scored against that interval's class.
  RunResult by_move;
  std::shared_ptr<const DagClassifier> model;
  /// True when `model` is the selection's winner passed in, false when trained here.
  bool reused_model = false;
  /// Every prediction window of the test trial (dataset.h WindowTable::prediction): its time,
  /// the raw prediction and the mode-filtered one (filtered within each moving interval).
  struct Prediction {
    int move_index = 0;
    bool constant_velocity = false;
    double t0_s = 0, t1_s = 0;
    triallog::TerrainClass raw{}, filtered{};
  };
  std::vector<Prediction> path_predictions;
};

/// Tests `model` (the selection's winner, thesis §5.6.2 "the same trained model"; when null,
/// a model trained here on `train` with the suite's classifier and 5-fold CV) on `test`:
/// labelled windows unsmoothed and mode-filtered per labelled sequence with the suite's width,
/// and every moving interval of the test trial, mode-filtered per moving interval. Throws
/// std::invalid_argument when the model's input dimension does not fit `spec`.
ProprioResult RunProprio(const std::vector<const LocaleData*>& train, const LocaleData& test,
                         const RunSpec& spec, const ExperimentSuite& suite,
                         std::shared_ptr<const DagClassifier> model = nullptr);

/// Labelled-window counts per class and locale as Markdown (like Tables 5.6, 5.13).
std::string DataPointTableMarkdown(const std::vector<const LocaleData*>& locales, double window_s);

}  // namespace lagr::perception
