#pragma once
// Import of the BorealTC dataset (LaRocque et al., "Proprioception Is All You Need: Terrain
// Classification for Boreal Forests", IROS 2024; CC0) into TrialLogs (docs/borealtc.md). A copy
// holds one folder per terrain (ASPHALT, FLOORING, ICE, SANDY_LOAM, SNOW), each with one pair of
// CSVs per run: imu_NN.csv (time s, wx wy wz rad/s, ax ay az m/s^2; 100 Hz) and pro_NN.csv
// (time s, curL curR A, velL velR m/s; the wheel service at 6.5 Hz). Every run becomes one
// TrialLog written through triallog::TrialLogWriter:
//  - ten proprio signals on two boards on the robot's clock (`synchronised`: the dataset's
//    timestamps are on one clock): board "imu" (imu-wx ... imu-az) and board "wheels" (cur-left,
//    cur-right, vel-left, vel-right), each at its own rate;
//  - the class vocabulary: the terrain folders, lower case, '_' as '-' (asphalt, flooring, ice,
//    sandy-loam, snow), the same for every run of the copy;
//  - one moving interval from the first to the last moving wheel sample, its constant-velocity
//    part cut from the wheel speeds (CutConstantVelocity), labelled with the run's terrain;
//  - the pose estimate integrated from the wheel speeds (differential drive).
// No truth/. Depends on lagr_core and lagr_triallog only (checked in importers/CMakeLists.txt).
#include <functional>
#include <string>
#include <vector>

#include "importers/numeric_csv.h"

namespace lagr::importers {

/// One run of a copy: its terrain folder and the pair of CSVs.
struct BorealRun {
  std::string folder;  ///< terrain folder, e.g. "SANDY_LOAM"
  std::string cls;     ///< its class name in the logs, e.g. "sandy-loam"
  std::string number;  ///< the run's NN, e.g. "03"
  std::string imu_csv, pro_csv;
  std::string name() const { return cls + "-" + number; }  ///< the log's folder name
};

/// The runs under `dir` (one folder per terrain; other files ignored), sorted by folder and run
/// number. Throws ImportError for a missing folder, a run with only one of its two CSVs
/// ("dir/ICE/imu_04.csv: error: no matching pro_04.csv"), or no runs at all.
std::vector<BorealRun> FindBorealRuns(const std::string& dir);

/// The constant-velocity part of a run, cut from its wheel speed (|velL| + |velR|) / 2, so that
/// turns on the spot count as motion (some runs, e.g. ICE 04, only spin), as a person would cut
/// it: the robot moves where the speed >= kMovingMps; its cruise speed is the median speed of
/// the moving samples (trial.yaml's speed_mps); the robot is settled over kSettleS from a sample
/// when every sample of that stretch moves and lies within 20 % (+ 0.02 m/s) of the stretch's
/// mean speed, whatever that speed is (runs drive at several speeds one after the other). The
/// part runs from the first settled stretch's first sample to the last one's last sample: the
/// start-up and the final slow-down are cut, speed changes, stops and turns inside are kept (the
/// run is one labelled interval of one terrain).
struct CvCut {
  double t_move_start = 0, t_move_end = 0;  ///< first and last moving sample, s
  double t_cv_start = 0, t_cv_end = 0;      ///< the constant-velocity part, s
  double cruise_mps = 0;
  bool settled = false;  ///< false: no settled stretch, the cut is the whole moving part
};
inline constexpr double kMovingMps = 0.05;
inline constexpr double kSettleS = 1.0;
/// Throws ImportError naming `what` when the robot never moves.
CvCut CutConstantVelocity(const std::vector<double>& t, const std::vector<double>& speed,
                          double rate_hz, const std::string& what);

struct BorealImportOptions {
  int threads = 0;       ///< worker threads over runs (0: hardware concurrency)
  bool replace = false;  ///< replace an existing output folder
};

/// What an import wrote: one row per run.
struct BorealImportRow {
  std::string name, cls;
  double duration_s = 0;
  CvCut cut;
  int imu_rows = 0, pro_rows = 0;
  int64_t clipped = 0;  ///< samples at full scale over the run's signals
};
struct BorealImportResult {
  std::vector<BorealImportRow> runs;  ///< FindBorealRuns order
  std::vector<std::string> classes;   ///< the vocabulary
};

/// Imports every run of the copy in `dir` into `out`/<class>-<NN>/ and writes `out`/runs.csv
/// (one row per run). `out` is written as one folder (core::AtomicDir): after any error nothing
/// is left. Runs are parsed and written in parallel; the bytes do not depend on the thread count.
/// `progress(done, total)` is called from the calling thread. Throws ImportError naming the
/// file and line for malformed CSVs (numeric_csv.h; a time off the regular sample grid: "P:N:
/// error: time 0.53 is off the 100 Hz sample grid by 0.0200 s"), core::IoError for I/O.
BorealImportResult ImportBorealTc(const std::string& dir, const std::string& out,
                                  const BorealImportOptions& options = {},
                                  const std::function<void(int, int)>& progress = nullptr);

}  // namespace lagr::importers
