#pragma once
// Cross-validated proprio experiments over a pool of logs (experiment_suite.h
// `proprio.protocol`): instead of training on the train locales and testing on the test locale,
// the labelled windows of every train locale are pooled and split into k folds; each fold is
// predicted by a DAG trained on the other k - 1 (the same training as RunOne: balancing, grid
// search, Decision DAG), and the k confusion matrices are summed. Two protocols:
//  - stratified-windows: folds over windows, stratified by class (each class's windows shuffled
//    and dealt round-robin), so windows of one log fall in training and in test — the protocol of
//    window-level benchmarks such as the BorealTC paper's;
//  - grouped-locales: folds over whole locales (a log in exactly one fold), stratified by each
//    locale's class, so no log is in both training and test.
// Predictions of a fold are mode-filtered within each labelled sequence in time order (width
// proprio.mode_filter; 1 = off). Deterministic for any thread count (folds from core::Rng keyed
// by the suite's seed). Depends on nothing of the simulator.
#include <string>
#include <vector>

#include "perception/proprio_experiment.h"

namespace lagr::perception {

enum class CvProtocol { kTrainTest, kStratifiedWindows, kGroupedLocales };
/// "train-test", "stratified-windows", "grouped-locales".
std::string_view CvProtocolName(CvProtocol p);
std::optional<CvProtocol> ParseCvProtocol(std::string_view name);

/// One window of the pool (before combination into points).
struct PoolWindow {
  int locale = 0;    ///< index in the pooled locales
  int window = 0;    ///< index in that locale's WindowTable::labelled
  int sequence = 0;  ///< its labelled sequence in that locale
  triallog::TerrainClass cls{};
};

/// The fold (0..k-1) of every window of `pool`. Stratified: per class, the windows are shuffled
/// (core::Rng(seed, "perception.cv.windows", class)) and dealt to folds round-robin, continuing
/// from class to class. Grouped: each locale's class is its most frequent window class; per
/// class the locales are shuffled (core::Rng(seed, "perception.cv.locales", class)) and dealt
/// the same way; every window gets its locale's fold. Throws std::invalid_argument for k < 2,
/// fewer windows (stratified) or locales (grouped) than k.
std::vector<int> AssignFolds(const std::vector<PoolWindow>& pool, int num_locales,
                             CvProtocol protocol, int k, uint64_t seed);

struct CvFold {
  std::vector<std::string> test_locales;  ///< grouped: the locales it tests; stratified: all
  int64_t test_points = 0;
  std::array<int64_t, triallog::kNumClasses> train_counts{};  ///< after balancing
  ConfusionMatrix confusion;
};

struct CvResult {
  CvProtocol protocol{};
  RunSpec spec;
  int mode_filter = 1;
  std::vector<std::string> class_names;  ///< the logs' vocabulary (value i = name i)
  std::vector<CvFold> folds;
  ConfusionMatrix confusion;  ///< sum of the folds'
  Metrics metrics;
  double accuracy = 0;  ///< trace / total
};

/// Runs the protocol over `locales` (all pooled) with the suite's pipeline, classifier and
/// proprio settings. Every locale must have the same class vocabulary (TrialLog::classes).
/// `progress(done, k)` after each fold. Throws std::invalid_argument as AssignFolds, for
/// kTrainTest, or for differing vocabularies; TrialLogError when a locale lacks a sensor.
CvResult RunCrossValidation(const std::vector<const LocaleData*>& locales, const RunSpec& spec,
                            const ExperimentSuite& suite, CvProtocol protocol,
                            const RunProgress& progress = nullptr);

/// The report: settings, accuracy, per-class recall and precision, the summed confusion
/// matrix (rows predicted, columns actual) with class names, and one row per fold.
std::string CvReportMarkdown(const CvResult& r);
/// The summed confusion matrix as CSV: predicted,<actual class names...>.
std::string CvConfusionCsv(const CvResult& r);

}  // namespace lagr::perception
