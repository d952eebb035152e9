#pragma once
// Labelled data points and prediction windows of one TrialLog (thesis §5.2, SPEC.md §7).
//
// Windows are cut in robot time, the same for every sensor: a sequence [t_start, t_end] gives
// windows [t_start + i hop, t_start + i hop + window_s] for every i whose window ends by t_end,
// hop = window_s (1 - overlap) (1 s at 0.2 s with overlap 0.5: 9 windows). Each window becomes,
// for each sensor, the WindowSamples(window_s, rate_hz) samples starting at the sample nearest
// to its t0 through the sensor's board clock (BoardClock::SampleIndex): windows of boards of
// different rates and offsets cover the same robot-time span to within half a sample, and a
// sensor's windows all have the same length. Feature vectors come from SequenceFeatures, one
// call per sequence, so the spectral flux chains within a sequence; a sequence's first window
// takes its flux against the window one hop earlier in the recording (t0 - hop, which the
// sequence's own windows never include), so it is computed like every other window's (0 only
// when that window would start before the recording).
//
// Two kinds of sequences:
//  - labelled: the rows of labels/intervals.csv, one class each (ground classes over the
//    constant-velocity part of a moving interval, an above-ground class from first contact to
//    rest; ReadTrialLog has checked them);
//  - prediction: every moving interval of trial.yaml from t_start to t_end, boundary intervals
//    and the final drive included (for self-supervision); no label, no truth.
//
// FeatureCache computes a sensor's vectors for a (window length, feature set) once and keeps
// them: the sensor selection combines any 1 or 2 of the 19 sensors at both window lengths.
// Precompute fills it in parallel over sensors; results are identical for any thread count and
// are kept in a fixed order.
//
// Depends on nothing of the simulator (DESIGN.md boundary 1).
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "perception/clock_sync.h"
#include "perception/features.h"
#include "perception/log_types.h"
#include "triallog/terrain_class.h"

namespace lagr::perception {

/// A labelled sequence: one row of labels/intervals.csv.
struct LabelledSequence {
  int row = 0;   ///< index among the file's rows (0 = first data row)
  int line = 0;  ///< its line in labels/intervals.csv (the header is line 1)
  triallog::TerrainClass cls{};
  double t_start_s = 0, t_end_s = 0;  ///< robot time, s
  int first_window = 0;               ///< index of its first window in WindowTable::labelled
  int num_windows = 0;
};

/// A prediction sequence: one moving interval of trial.yaml.
struct PredictionSequence {
  int move_index = 0;                       ///< MovingInterval::index
  int to_waypoint = 0;                      ///< -1: the final drive into the above-ground class
  double t_start_s = 0, t_end_s = 0;        ///< the whole interval, robot time, s
  double t_cv_start_s = 0, t_cv_end_s = 0;  ///< its constant-velocity part, s
  int first_window = 0;  ///< index of its first window in WindowTable::prediction
  int num_windows = 0;
};

/// One labelled window (data point before features).
struct LabelledWindow {
  int sequence = 0;  ///< index in WindowTable::labelled_sequences
  triallog::TerrainClass cls{};
  double t0_s = 0, t1_s = 0;  ///< robot time, s
};

/// One prediction window: everything known about it without truth.
struct PredictionWindow {
  int sequence = 0;                ///< index in WindowTable::prediction_sequences
  int move_index = 0;              ///< the moving interval's index
  int to_waypoint = 0;             ///< -1: final drive
  bool final_drive = false;        ///< to_waypoint == -1
  bool constant_velocity = false;  ///< the window lies inside the interval's constant-velocity part
  double t0_s = 0, t1_s = 0;       ///< robot time, s
};

/// Every window of a log for one window length, in a fixed order (sequences in file order,
/// windows in time order).
struct WindowTable {
  double window_s = 0, hop_s = 0;
  std::vector<LabelledSequence> labelled_sequences;
  std::vector<LabelledWindow> labelled;
  std::vector<PredictionSequence> prediction_sequences;
  std::vector<PredictionWindow> prediction;
};

/// Start times t_start + i hop of the windows of [t_start_s, t_end_s] (see above).
/// Throws std::invalid_argument for window_s <= 0 or overlap outside [0, 1).
std::vector<double> WindowStarts(double t_start_s, double t_end_s, double window_s,
                                 double overlap = 0.5);

/// The windows of a log (the sequences of log.labels and log.moves). The log's
/// labels/intervals.csv is read again only for each labelled sequence's line number (when it
/// cannot be read, line = row + 2). Throws std::invalid_argument as WindowStarts.
WindowTable MakeWindows(const TrialLog& log, double window_s, double overlap = 0.5);

/// Parameters of the data set; the defaults are the thesis's.
struct DatasetOptions {
  double overlap = 0.5;     ///< window overlap fraction (§5.2: 50 %)
  FeatureOptions features;  ///< the feature pipeline (features.h)
  int threads = 0;          ///< worker threads of Precompute (0: hardware concurrency)
};

/// One sensor's feature vectors for one (window length, feature set), aligned with the
/// WindowTable of that window length.
struct SensorFeatures {
  std::string sensor;
  double window_s = 0;
  FeatureSet set{};
  int window_samples = 0;                       ///< N of every window of this sensor
  int dim = 0;                                  ///< length of each vector
  std::vector<std::vector<double>> labelled;    ///< per WindowTable::labelled window
  std::vector<std::vector<double>> prediction;  ///< per WindowTable::prediction window
};

/// The requested sensors' features of one (window length, feature set).
struct Dataset {
  std::shared_ptr<const WindowTable> windows;
  FeatureSet set{};
  std::vector<std::shared_ptr<const SensorFeatures>> sensors;  ///< in the order requested
};

/// Data points of a Dataset combined across its sensors (features.h CombineSensors).
struct Points {
  std::vector<std::vector<double>> x;  ///< the points
  std::vector<int> window;  ///< per point: its window (WindowTable::labelled or ::prediction)
  std::vector<triallog::TerrainClass> cls;  ///< per point its class (labelled points only)
};
/// The labelled windows as data points; kDoubleData gives each window one point per sensor.
/// Throws std::invalid_argument as CombineSensors does (e.g. no sensors).
Points MakeLabelledPoints(const Dataset& d, SensorCombination c);
/// The prediction windows as data points (cls empty).
Points MakePredictionPoints(const Dataset& d, SensorCombination c);

/// Feature vectors of a log's sensors, computed once per (sensor, window length, feature set).
/// Thread-safe: Features, Get and Precompute may be called from several threads.
class FeatureCache {
 public:
  /// `clocks`: a clock for every board of `proprio` (EstimateClocks(...).Clocks(), or the truth
  /// for evaluation). Keeps copies of the three. Throws TrialLogError naming proprio/clocks.yaml
  /// when a board has no clock, std::invalid_argument for bad options.
  FeatureCache(TrialLog log, ProprioLog proprio, std::vector<BoardClock> clocks,
               DatasetOptions options = {});

  /// The windows for window_s (computed once).
  std::shared_ptr<const WindowTable> Windows(double window_s);

  /// The features of one sensor (computed, loading its signal, on first use). Throws
  /// TrialLogError for an unknown sensor, whatever LoadSignal throws, and
  /// "<dir>/labels/intervals.csv:<line>: error: interval [a, b] (class) lies outside the
  /// recording of sensor '<name>' ..." when a labelled sequence maps outside the sensor's
  /// samples (or "<dir>/trial.yaml: error: moving_intervals[i] ..." for a moving interval).
  std::shared_ptr<const SensorFeatures> Features(const std::string& sensor, double window_s,
                                                 FeatureSet set);

  /// Features of `sensors` for one window length and set.
  Dataset Get(const std::vector<std::string>& sensors, double window_s, FeatureSet set);

  /// Computes every (sensor, window length) of the lists for `set` that is not cached yet, in
  /// parallel over sensors with options.threads workers (each signal is loaded once for all
  /// window lengths). Throws the first error in sensor order.
  void Precompute(const std::vector<std::string>& sensors,
                  const std::vector<double>& window_lengths, FeatureSet set);

  /// How many (sensor, window length, set) entries are cached.
  size_t size() const;

  const TrialLog& log() const { return log_; }
  const ProprioLog& proprio() const { return proprio_; }
  /// The clock used for `board`.
  const BoardClock& Clock(const std::string& board) const;

 private:
  struct Key {
    std::string sensor;
    double window_s;
    FeatureSet set;
    bool operator<(const Key& k) const;
  };
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const SensorFeatures> value;
  };
  std::shared_ptr<Entry> EntryFor(const Key& k);
  std::shared_ptr<const SensorFeatures> Compute(const Signal& signal, double window_s,
                                                FeatureSet set);

  TrialLog log_;
  ProprioLog proprio_;
  std::vector<BoardClock> clocks_;
  DatasetOptions opt_;
  mutable std::mutex mu_;
  std::map<Key, std::shared_ptr<Entry>> entries_;
  std::map<double, std::shared_ptr<const WindowTable>> windows_;
};

/// Reads the TrialLog in `dir` (ReadTrialLog, ReadProprio), estimates its clocks from the mallet
/// bangs (EstimateClocks with `sync`) and returns its feature cache; `clocks`, when given,
/// receives the estimate (its warnings included). Throws what those throw.
std::unique_ptr<FeatureCache> OpenFeatureCache(const std::string& dir,
                                               const ClockSyncOptions& sync = {},
                                               const DatasetOptions& options = {},
                                               ClockEstimate* clocks = nullptr);

}  // namespace lagr::perception
