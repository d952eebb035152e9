#pragma once
// Experiment suites (SPEC.md §7, §9; thesis Tables 5.5, 5.12): which locales an experiment uses
// and in which role, and the feature and classifier settings of the proprioceptive pipeline.
// A locale is named either by a scenario file (simulated on demand by the command line and cached
// by scenario and seed) or by an existing TrialLog directory, real or simulated.
//
// Paths in a suite file are relative to the file's folder. The language of perception's
// experiments (DESIGN.md perception/), read through the strict reader of core/config_io.h; the
// feature-set, combination and kernel names are checked by perception's own parsers.
#include <string>
#include <vector>

#include "core/config_io.h"
#include "perception/classifier.h"
#include "perception/features.h"

namespace lagr::perception {

/// `p` relative to `base` unless absolute, normalised.
std::string ResolveRelative(const std::string& base, const std::string& p);
/// True when `path` exists (file or directory).
bool PathExists(const std::string& path);

/// One locale of a suite.
struct SuiteLocale {
  std::string name;      ///< how tables and folders call it, e.g. "veg2-1"
  std::string scenario;  ///< a scenario file to simulate (exclusive with `log`)
  std::string log;       ///< an existing TrialLog directory (exclusive with `scenario`)
  /// train: "previous" locale (training data); validation: sensor selection's held-out locale;
  /// test: the "current" locale of the final experiments; vae: image data for the VAE only;
  /// unused: listed but not used.
  std::string role = "train";
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"locale name used in tables and output folders", "", {}, true});
    v.Field("scenario", scenario, {"scenario file to simulate (relative to the suite file)"});
    v.Field("log", log, {"existing TrialLog directory (relative to the suite file)"});
    v.Field("role", role, {"train, validation, test, vae or unused"});
    v.Require(scenario.empty() != log.empty(), "scenario",
              "give exactly one of 'scenario' (simulate) and 'log' (an existing TrialLog)");
    v.Require(role == "train" || role == "validation" || role == "test" || role == "vae" ||
                  role == "unused",
              "role", "must be train, validation, test, vae or unused; got '" + role + "'");
  }
};

/// The binary classifiers of the Decision DAG (thesis §5.4; SPEC.md §7).
struct ClassifierSpec {
  std::string kernel = "rbf";  ///< rbf, linear or knn
  /// Cross-validation folds of each node's grid search (the final experiments); 0 = use
  /// holdout_fraction instead.
  int folds = 5;
  /// Fraction of each node's training data held out to score the grid (used when folds = 0;
  /// the sensor selection holds out half, SPEC.md §7).
  double holdout_fraction = 0.5;
  /// grid of log2(C) (default: classifier.h kDefaultLog2C, the one default)
  std::vector<double> log2_c{kDefaultLog2C.begin(), kDefaultLog2C.end()};
  /// grid of log2(gamma), whitened data (default: classifier.h kDefaultLog2Gamma)
  std::vector<double> log2_gamma{kDefaultLog2Gamma.begin(), kDefaultLog2Gamma.end()};
  int knn_k = 10;  ///< k of the k-NN baseline
  template <class V>
  void Visit(V& v) {
    v.Field("kernel", kernel, {"binary classifier of each DAG node: rbf, linear or knn"});
    v.Field("folds", folds,
            {"cross-validation folds of each node's grid search; 0 = holdout", "",
             core::Between(0, 20)});
    v.Field("holdout_fraction", holdout_fraction,
            {"fraction held out to score the grid when folds = 0", "", core::Between(0.05, 0.95)});
    v.Field("log2_c", log2_c, {"grid of log2(C)", "", core::Between(-20, 20)});
    v.Field("log2_gamma", log2_gamma,
            {"grid of log2(gamma) on whitened data", "", core::Between(-20, 20)});
    v.Field("knn_k", knn_k, {"neighbours of the k-NN baseline", "", core::Between(1, 1000)});
    v.Require(ParseNodeKernel(kernel).has_value(), "kernel",
              "must be rbf, linear or knn; got '" + kernel + "'");
    v.Require(folds != 1, "folds", "must be 0 (holdout) or at least 2");
    v.Require(!log2_c.empty(), "log2_c", "must list at least one value");
    v.Require(!log2_gamma.empty(), "log2_gamma", "must list at least one value");
  }
};

/// Windows and features of the proprioceptive pipeline (thesis §5.2–§5.5).
struct ProprioPipelineSpec {
  std::string features = "gianna+shape";    ///< gianna, shape, gianna+shape, raw400, logbins
  std::string combination = "concatenate";  ///< concatenate, average or double-data
  double overlap = 0.5;                     ///< window overlap fraction
  /// Subtract each window's mean before scaling to [-1, 1] (see perception/features.h; the
  /// DC offset of the DC-coupled ADXLs).
  bool subtract_mean = true;
  template <class V>
  void Visit(V& v) {
    v.Field("features", features, {"feature set: gianna, shape, gianna+shape, raw400 or logbins"});
    v.Field("combination", combination,
            {"how two sensors' vectors combine: concatenate, average or double-data"});
    v.Field("overlap", overlap, {"overlap of consecutive windows", "", core::Between(0, 0.95)});
    v.Field("subtract_mean", subtract_mean, {"remove each window's mean before scaling"});
    v.Require(ParseFeatureSet(features).has_value(), "features",
              "must be gianna, shape, gianna+shape, raw400 or logbins; got '" + features + "'");
    v.Require(ParseSensorCombination(combination).has_value(), "combination",
              "must be concatenate, average or double-data; got '" + combination + "'");
  }
};

/// The learned sensor selection (thesis §5.6.1, Table 5.9): every set of 1 or `max_sensors`
/// sensors of the log for every window length, trained on the train locales and scored by min
/// of min on the validation locale.
struct SelectionSpec {
  std::vector<double> window_s = {0.2, 0.4};  ///< window lengths tried, s
  int max_sensors = 2;                        ///< largest sensor set tried
  std::string baseline = "snowball";          ///< sensor reported beside the winners
  int top = 10;                               ///< rows of the ranked table
  /// Each run's grid search holds out this fraction of the training data instead of the
  /// classifier's folds (SPEC.md §7: half), which keeps 380 runs affordable.
  double holdout_fraction = 0.5;
  template <class V>
  void Visit(V& v) {
    v.Field("window_s", window_s, {"window lengths tried", "s", core::Between(0.01, 10)});
    v.Field("max_sensors", max_sensors,
            {"largest sensor set tried (1 or 2)", "", core::Between(1, 2)});
    v.Field("baseline", baseline, {"single sensor reported as the benchmark row (empty: none)"});
    v.Field("top", top, {"rows of the ranked table", "", core::Between(1, 10000)});
    v.Field("holdout_fraction", holdout_fraction,
            {"fraction of the training data each run's grid search holds out", "",
             core::Between(0.05, 0.95)});
    v.Require(!window_s.empty(), "window_s", "must list at least one window length");
  }
};

/// The proprio experiment (SPEC.md §9): train on the train locales inside the path, test on the
/// test locale inside the path, mode-filtered.
struct ProprioExperimentSpec {
  /// Sensors to use; empty = the winner of a sensor selection (lagrsim experiment proprio
  /// --selection DIR).
  std::vector<std::string> sensors = {"vt500-bumper", "adxl-axle-up"};
  double window_s = 0.2;  ///< window length, s
  int mode_filter = 5;    ///< predictions in the mode filter (1 = none; odd)
  /// train-test (train locales vs the test locale), or a cross-validation over the train
  /// locales pooled (perception/cross_validation.h): stratified-windows, grouped-locales.
  std::string protocol = "train-test";
  int folds = 5;  ///< folds of the cross-validation protocols
  template <class V>
  void Visit(V& v) {
    v.Field("sensors", sensors, {"sensors of the experiment; empty = a selection's winner"});
    v.Field("window_s", window_s, {"window length", "s", core::Between(0.01, 10)});
    v.Field("mode_filter", mode_filter,
            {"width of the mode filter (1 = off)", "", core::Between(1, 99)});
    v.Require(mode_filter % 2 == 1, "mode_filter", "must be odd");
    v.Field("protocol", protocol,
            {"train-test, stratified-windows (k folds over windows) or grouped-locales (k folds "
             "over whole locales)"});
    v.Field("folds", folds, {"folds of the cross-validation protocols", "", core::Between(2, 100)});
    v.Require(protocol == "train-test" || protocol == "stratified-windows" ||
                  protocol == "grouped-locales",
              "protocol",
              "must be train-test, stratified-windows or grouped-locales; got '" + protocol + "'");
  }
};

/// The vision experiments (SPEC.md §6, §8, §9; thesis §4.1-§4.3, §7.2-§7.4): registration,
/// patch features and the classifier of the floor, the ceiling and the self-supervision
/// (perception/vision_experiment.h). The reduced defaults keep the experiment stage to minutes:
/// at most max_train_per_class training patches per class, 3-fold grid search.
struct VisionSpec {
  std::string features = "rgb";  ///< patch features (perception/patch_features.h)
  std::string vae_model;         ///< features: vae — the model file (lagrsim train-vae)
  int patch_px = 28;             ///< patch side, px
  std::string camera = "left";   ///< the camera used (the thesis: left only)
  double min_range_m = 0.8, max_range_m = 50;  ///< lidar points used, m
  double lidar_window_s = 3;                   ///< lidar points centred on the image time, s
  double hard_extension_m = 0.3;  ///< forward extension of bush / treeBig footprints, m
  /// Where the extension starts: "axle" (the pose's origin, the front axle: SPEC.md §6) or
  /// "bumper" (trial.yaml robot.bumper_front_x_m ahead of it, where a hard obstacle stops it).
  std::string hard_extension_from = "bumper";
  /// Training patches kept per class before balancing (random, seeded); 0 = all.
  int max_train_per_class = 1000;
  /// Test patches kept per class (random, seeded); 0 = all.
  int max_test_per_class = 0;
  /// A class with fewer training patches is left out of the model (with a warning): balancing
  /// to the smallest class would shrink every class to it (a stray prediction inside the path).
  int min_train_per_class = 20;
  /// Where the floor is tested: outside (the same test set as ceiling and self-supervision)
  /// or whole (every patch of the test locale, thesis Table 7.6).
  std::string floor_test = "outside";
  int overlay_stops = 3;          ///< test stops drawn with their predictions
  double map_resolution_m = 0.2;  ///< cell size of the semantic terrain map, m
  ClassifierSpec classifier = [] {
    ClassifierSpec c;
    c.folds = 3;
    return c;
  }();
  template <class V>
  void Visit(V& v) {
    v.Field("features", features,
            {"patch features: rgb (mean R, G, B), gabor (144-D bank), gabor_rgb (147-D) or vae "
             "(50-D latent mean of vae_model)"});
    v.Field(
        "vae_model", vae_model,
        {"features: vae — the model file written by lagrsim train-vae (relative to this file)"});
    v.Field("patch_px", patch_px, {"patch side", "px", core::Between(2, 200)});
    v.Field("camera", camera, {"camera of the patches: left or right"});
    v.Field("min_range_m", min_range_m, {"nearest lidar point used", "m", core::Between(0, 100)});
    v.Field("max_range_m", max_range_m, {"farthest lidar point used", "m", core::Between(0, 1000)});
    v.Field("lidar_window_s", lidar_window_s,
            {"lidar window centred on the image time", "s", core::Between(0.01, 100)});
    v.Field("hard_extension_m", hard_extension_m,
            {"forward extension of bush and treeBig footprints", "m", core::Between(0, 5)});
    v.Field("hard_extension_from", hard_extension_from,
            {"where the extension starts: axle (pose origin) or bumper (robot.bumper_front_x_m)"});
    v.Field("max_train_per_class", max_train_per_class,
            {"training patches kept per class before balancing; 0 = all", "",
             core::Between(0, 100000000)});
    v.Field("max_test_per_class", max_test_per_class,
            {"test patches kept per class; 0 = all", "", core::Between(0, 100000000)});
    v.Field("min_train_per_class", min_train_per_class,
            {"a class with fewer training patches is left out (warning)", "",
             core::Between(1, 100000000)});
    v.Field("floor_test", floor_test, {"floor test set: outside (the path) or whole (image)"});
    v.Field("overlay_stops", overlay_stops,
            {"test stops drawn with their predictions", "", core::Between(0, 1000)});
    v.Field("map_resolution_m", map_resolution_m,
            {"cell size of the semantic terrain map", "m", core::Between(0.01, 10)});
    v.Field("classifier", classifier, {"the binary classifiers of the vision DAGs"});
    // The names of perception/patch_features.h MakePatchFeatures (PatchFeatureNames).
    v.Require(
        features == "rgb" || features == "gabor" || features == "gabor_rgb" || features == "vae",
        "features", "must be rgb, gabor, gabor_rgb or vae; got '" + features + "'");
    v.Require(features != "vae" || !vae_model.empty(), "vae_model",
              "features: vae needs the model file (lagrsim train-vae writes one)");
    v.Require(camera == "left" || camera == "right", "camera",
              "must be left or right; got '" + camera + "'");
    v.Require(hard_extension_from == "axle" || hard_extension_from == "bumper",
              "hard_extension_from", "must be axle or bumper; got '" + hard_extension_from + "'");
    v.Require(min_range_m < max_range_m, "max_range_m", "must be greater than min_range_m");
    v.Require(floor_test == "outside" || floor_test == "whole", "floor_test",
              "must be outside or whole; got '" + floor_test + "'");
  }
};

/// Training counts of the VAE (`lagrsim train-vae`, docs/vae.md): reduced defaults; the thesis's
/// full setting is patches 60000, epochs 100. train-vae's --patches, --epochs and --stops
/// override these.
struct VaeTrainingSpec {
  int patches = 12000;
  int epochs = 10;
  int stops = 5;
  template <class V>
  void Visit(V& v) {
    v.Field("patches", patches,
            {"random training patches (thesis: 60000)", "", core::Between(100, 100000000)});
    v.Field("epochs", epochs, {"training epochs (thesis: 100)", "", core::Between(1, 100000)});
    v.Field("stops", stops,
            {"stops per non-test locale the patches come from (thesis: 5)", "",
             core::Between(1, 10000)});
  }
};

/// A whole experiment suite file.
struct ExperimentSuite {
  std::string name;
  uint64_t seed = 1;  ///< seed of balancing and cross-validation folds
  /// Where simulated locales are cached (relative to the suite file); empty = the command
  /// line's choice (lagrsim: <out>/../cache or --cache).
  std::string cache_dir;
  std::vector<SuiteLocale> locales;
  ProprioPipelineSpec pipeline;
  ClassifierSpec classifier;
  SelectionSpec selection;
  ProprioExperimentSpec proprio;
  VisionSpec vision;
  VaeTrainingSpec vae;
  /// Folder of the suite file, set by LoadExperimentSuite before reading (not a YAML key): the
  /// scenario files and logs named relative to it must exist.
  std::string base_dir;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"suite name", "", {}, true});
    v.Field("seed", seed, {"seed of the balancing and the cross-validation folds"});
    v.Field("cache_dir", cache_dir, {"cache of simulated locales (relative to this file)"});
    v.Field("locales", locales, {"the locales and their roles", "", {}, true});
    v.Field("pipeline", pipeline, {"windows and features"});
    v.Field("classifier", classifier, {"the binary classifiers of the DAG"});
    v.Field("selection", selection, {"the learned sensor selection"});
    v.Field("proprio", proprio, {"the proprio experiment"});
    v.Field("vision", vision, {"the vision experiments (floor, ceiling, self-supervision)"});
    v.Field("vae", vae, {"training counts of the VAE (lagrsim train-vae)"});
    if (!base_dir.empty())
      for (size_t i = 0; i < locales.size(); ++i) {
        const SuiteLocale& l = locales[i];
        const std::string what = l.scenario.empty() ? "log" : "scenario";
        const std::string p = l.scenario.empty() ? l.log : l.scenario;
        if (p.empty()) continue;
        const std::string key = "locales[" + std::to_string(i) + "]." + what;
        const std::string full = ResolveRelative(base_dir, p);
        v.Require(PathExists(full), key.c_str(),
                  (what == "log" ? "TrialLog directory '" : "scenario file '") + p + "' not found" +
                      (full == p ? std::string() : " relative to the suite file's folder"));
      }
    if (!base_dir.empty() && !vision.vae_model.empty())
      v.Require(PathExists(ResolveRelative(base_dir, vision.vae_model)), "vision.vae_model",
                "model file '" + vision.vae_model + "' not found");
    for (size_t i = 0; i < locales.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (locales[i].name == locales[j].name) {
          const std::string key = "locales[" + std::to_string(i) + "].name";
          v.Require(false, key.c_str(), "duplicate locale name '" + locales[i].name + "'");
          break;
        }
  }
  /// Locales of `role`, in file order.
  std::vector<const SuiteLocale*> WithRole(const std::string& role) const {
    std::vector<const SuiteLocale*> r;
    for (const auto& l : locales)
      if (l.role == role) r.push_back(&l);
    return r;
  }
};

/// Loads and validates an experiment suite; throws ConfigError listing every problem. Relative
/// `scenario`, `log` and `cache_dir` paths are resolved against the file's folder.
ExperimentSuite LoadExperimentSuite(const std::string& path);
/// Markdown reference of every experiment-suite key.
std::string ExperimentSuiteReferenceMarkdown();

}  // namespace lagr::perception
