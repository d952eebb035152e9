#pragma once
// The vision experiments of the thesis (§4.3, §7.2-§7.4; SPEC.md §9): image patches centred on
// the projected lidar points of every stop (perception/registration.h), their features
// (perception/patch_features.h), the Decision DAG of binary SVMs balanced to the smallest class
// (BalanceRule::kSmallestClass), and three experiments:
//   - floor: trained on the train ("previous") locales, whole image, painted labels
//     (labels/<camera>/stop_NNN.png), every class there;
//   - ceiling: trained on the test ("current") locale inside the path, human time labels
//     (labels/intervals.csv windows) through footprints, the classes truly inside the path;
//   - self-supervision: the same points, labelled by the proprio model's mode-filtered
//     predictions of the test trial's windows through footprints, the classes predicted there.
// All three are tested on the test locale outside the path (the floor also on the whole image
// when asked) against the painted labels; patches whose centre pixel is painted "no class"
// (sky, backdrop) are not data points. Predictions use every patch of the test set.
//
// Self-supervision uses the prediction windows of the constant-velocity part of every moving
// interval (boundary intervals included: they are predicted, SPEC.md §3) and every window of the
// final drive (the above-ground contact happens while it slows down), matching the human labels'
// extent (dataset.h).
//
// Determinism: random subsampling comes from core::Rng(seed, "perception.vision.*", class);
// registration and features run in parallel over stops and points into fixed slots; the tables
// are identical for any thread count. Never reads truth/ (DESIGN.md boundary 1).
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "perception/experiment_suite.h"
#include "perception/metrics.h"
#include "perception/patch_features.h"
#include "perception/proprio_experiment.h"
#include "perception/registration.h"

namespace lagr::perception {

/// The patch features of the suite's `vision.features` (rgb only on this branch; the VAE and
/// Gabor extractors join here). Throws std::invalid_argument for another name.
std::unique_ptr<PatchFeatures> MakeSuitePatchFeatures(const VisionSpec& spec);

/// Which labelling of a registered point (RegisteredPoint::labels).
enum VisionLabelling : int { kHumanLabels = 0, kProprioLabels = 1 };

/// A locale registered for the vision experiments.
struct VisionLocale {
  std::string name, role;
  std::string camera;  ///< the camera of the patches (VisionSpec::camera)
  triallog::TrialLog log;
  std::vector<StopRegistration> stops;
  /// Per stop, per registered point: the painted class index at the patch centre
  /// (triallog::kNoClassIndex: no class).
  std::vector<std::vector<uint8_t>> painted;
  /// The footprints of the labellings (human, proprio when given), for figures.
  std::vector<std::vector<Footprint>> labellings;
  std::vector<Footprint> path;
};

/// The windows of the log's human labels (labels/intervals.csv, dataset.h MakeWindows).
std::vector<LabelledSpan> HumanSpans(const triallog::TrialLog& log, double window_s,
                                     double overlap);
/// The self-supervision windows of a proprio experiment's path predictions (see above).
std::vector<LabelledSpan> PredictedSpans(const triallog::TrialLog& log, const ProprioResult& r);

/// Throws triallog::TrialLogError naming the file when `log` cannot be registered for the
/// vision experiments (no `extero:` entries, a stop without the camera's image or mask or without
/// lidar, no camera calibration): a check before any long work.
void CheckVisionLog(const triallog::TrialLog& log, const VisionSpec& spec);

/// Reads the TrialLog in `dir`, registers every stop (human labels and, when `predicted` is
/// given, the predicted ones) and reads the painted masks. Throws triallog::TrialLogError
/// naming the file for a log without calibration, lidar, images or masks.
VisionLocale LoadVisionLocale(const std::string& name, const std::string& role,
                              const std::string& dir, const VisionSpec& spec, double window_s,
                              double overlap, const std::vector<LabelledSpan>* predicted,
                              int threads);

/// One patch of a locale: (stop slot, point) and its class for the experiment.
struct PatchRef {
  int stop = 0, point = 0;
  triallog::TerrainClass cls{};
};

/// One vision experiment's result.
struct VisionRun {
  std::string name;   ///< floor, ceiling, selfsup
  std::string title;  ///< for tables and figures
  RunResult result;   ///< confusion (test set), metrics over the present classes, train counts
  std::vector<triallog::TerrainClass> classes;                   ///< the model's classes
  std::array<int64_t, triallog::kNumClasses> train_available{};  ///< before subsampling
  std::array<int64_t, triallog::kNumClasses> test_counts{};
  std::vector<PatchRef> test;                       ///< the test patches (test locale)
  std::vector<triallog::TerrainClass> predictions;  ///< per test patch
  /// Classes left out for having fewer than min_train_per_class training patches.
  std::vector<std::string> warnings;
  std::shared_ptr<const DagClassifier> model;  ///< the trained model (terrain map)
};

/// The experiments' inputs: train locales registered without predictions, the test locale with
/// them.
struct VisionInputs {
  std::vector<const VisionLocale*> train;
  const VisionLocale* test = nullptr;
};

/// Runs one experiment: "floor", "ceiling" or "selfsup". Throws std::invalid_argument when its
/// training set has fewer than two classes or its test set is empty, naming the locale.
VisionRun RunVisionExperiment(const std::string& which, const VisionInputs& in,
                              const ExperimentSuite& suite, int threads = 0);

/// Tables 7.14 (recall), 7.15 (normalised precision) and 7.16 (normalised precision, treeBig's
/// column ignored for the self-supervision and the ceiling) over the classes truly inside the
/// path, averages as the thesis prints them (means of the rounded per-class values). `which`:
/// "recall", "precision" or "precision-without-treeBig".
struct ComparisonTable {
  std::vector<std::string> columns;  ///< proprio, floor, self-sup, ceiling
  std::vector<triallog::TerrainClass> classes;
  /// values[class][column]; nullopt: NA.
  std::vector<std::vector<std::optional<double>>> values;
  std::vector<std::optional<double>> average;
  std::string Markdown() const;
  std::string Csv() const;
};
ComparisonTable MakeComparisonTable(const std::string& which, const RunResult& proprio,
                                    const VisionRun& floor, const VisionRun& selfsup,
                                    const VisionRun& ceiling,
                                    const std::vector<triallog::TerrainClass>& classes);

/// Data-point counts like Tables 7.6, 7.9, 7.12 (training after balancing / available, test).
std::string VisionDataPointsMarkdown(const std::vector<const VisionRun*>& runs);

}  // namespace lagr::perception
