#pragma once
// Reader of the proprioceptive part of a TrialLog (docs/triallog.md): the `sensors:` list of
// trial.yaml, proprio/clocks.yaml, the signals proprio/<name>.wav, and (simulation only, for
// evaluation and figures) truth/clocks.yaml. Like trial_log.h it depends on nothing of the
// simulator (DESIGN.md boundary 1).
//
// Time: a board's clock reads t_board = clock_offset_s + (1 + clock_drift_ppm * 1e-6) * t_robot,
// and sample k of a signal is taken at t_board = k / rate_hz. Robot time is the time of pose.csv
// and labels/intervals.csv.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/config_io.h"
#include "triallog/trial_log.h"

namespace lagr::triallog {

/// One entry of trial.yaml's `sensors:` list. Every key but `samples` and `clipped` is required;
/// unknown keys are errors.
struct SensorInfo {
  std::string name;    ///< signal name, e.g. "vt500-bumper"
  std::string type;    ///< sensor model, e.g. "VT500Water"
  std::string medium;  ///< "air" or "solid"
  std::string unit;    ///< unit of `range`, e.g. "g", "Pa", "V"
  double range = 1;    ///< full-scale range in `unit`; the WAV holds output / range
  double gain = 1;     ///< gain applied before digitising (uncalibrated sensors: nominal)
  std::string mount;   ///< mount description, e.g. "axle", "bumper", "mast"
  std::array<double, 3> mount_pos_m{};  ///< mount position in the vehicle frame V, m
  std::array<double, 3> axis{0, 0, 1};  ///< sensitive axis in V (unit-less, non-zero)
  double bandwidth_hz = 1;              ///< analogue bandwidth, Hz
  std::string board;                    ///< acquisition board, a name in proprio/clocks.yaml
  double rate_hz = 1;                   ///< the board's nominal sample rate, Hz
  std::string file;                     ///< WAV path relative to the log, e.g. proprio/<name>.wav
  uint64_t samples = 0;  ///< optional: the number of samples in the file (0: not given)
  uint64_t clipped = 0;  ///< optional: how many of them were clipped at full scale

  template <class V>
  void Visit(V& v) {
    using core::Meta;
    using core::Positive;
    const core::Range any{};
    v.Field("name", name, Meta{"signal name", "", any, true});
    v.Field("type", type, Meta{"sensor model", "", any, true});
    v.Field("medium", medium, Meta{"air or solid", "", any, true});
    v.Field("unit", unit, Meta{"unit of range", "", any, true});
    v.Field("range", range, Meta{"full-scale range, in unit", "", Positive(), true});
    v.Field("gain", gain, Meta{"gain before digitising", "", Positive(), true});
    v.Field("mount", mount, Meta{"mount", "", any, true});
    v.Field("mount_pos_m", mount_pos_m, Meta{"mount position in V", "m", any, true});
    v.Field("axis", axis, Meta{"sensitive axis in V", "", any, true});
    v.Field("bandwidth_hz", bandwidth_hz, Meta{"analogue bandwidth", "Hz", Positive(), true});
    v.Field("board", board, Meta{"acquisition board", "", any, true});
    v.Field("rate_hz", rate_hz, Meta{"nominal sample rate", "Hz", Positive(), true});
    v.Field("file", file, Meta{"WAV file in the log", "", any, true});
    v.Field("samples", samples, Meta{"samples in the file (optional)", "", any, false});
    v.Field("clipped", clipped, Meta{"samples clipped at full scale (optional)", "", any, false});
    v.Require(medium == "air" || medium == "solid", "medium",
              "must be 'air' or 'solid', got '" + medium + "'");
    v.Require(axis[0] != 0 || axis[1] != 0 || axis[2] != 0, "axis", "must not be zero");
  }
};

/// One board of proprio/clocks.yaml: what is known on a real robot (no offsets).
struct BoardInfo {
  std::string name;
  double rate_hz = 1;                ///< nominal sample rate, Hz
  std::vector<std::string> signals;  ///< names of the sensors it digitises
  int bits = 0;                      ///< optional: ADC resolution (0: not given)

  template <class V>
  void Visit(V& v) {
    using core::Meta;
    v.Field("name", name, Meta{"board name", "", {}, true});
    v.Field("rate_hz", rate_hz, Meta{"nominal sample rate", "Hz", core::Positive(), true});
    v.Field("signals", signals, Meta{"signals it digitises", "", {}, true});
    v.Field("bits", bits, Meta{"ADC resolution (optional)", "", core::Between(0, 64), false});
  }
};

/// A board's clock relative to robot time. The default (0 s, 0 ppm) is "unknown".
struct BoardClock {
  std::string name;
  double clock_offset_s = 0;   ///< board time at robot time 0, s
  double clock_drift_ppm = 0;  ///< rate error, parts per million (board runs fast when > 0)

  /// Robot time (s) of (possibly fractional) sample index k of a signal sampled at rate_hz.
  double RobotTime(double k, double rate_hz) const {
    return (k / rate_hz - clock_offset_s) / (1 + clock_drift_ppm * 1e-6);
  }
  /// Fractional sample index taken at robot time t_robot_s (inverse of RobotTime).
  double SampleIndex(double t_robot_s, double rate_hz) const {
    return rate_hz * (clock_offset_s + (1 + clock_drift_ppm * 1e-6) * t_robot_s);
  }

  template <class V>
  void Visit(V& v) {
    using core::Meta;
    v.Field("name", name, Meta{"board name", "", {}, true});
    v.Field("clock_offset_s", clock_offset_s, Meta{"board time at robot time 0", "s", {}, true});
    v.Field("clock_drift_ppm", clock_drift_ppm,
            Meta{"clock rate error", "ppm", core::Between(-1e5, 1e5), true});
  }
};

/// What a TrialLog says about its proprioceptive signals.
struct ProprioLog {
  std::string dir;
  std::vector<SensorInfo> sensors;  ///< in trial.yaml order; empty for a log without sensors
  std::vector<BoardInfo> boards;    ///< proprio/clocks.yaml; empty when there are no sensors
  /// proprio/clocks.yaml's optional `robot_clock_board`: the board that runs on the robot's clock
  /// (offset 0, drift 0), the reference of clock synchronisation; empty when not given. When
  /// given it names a board of the file (checked).
  std::string robot_clock_board;
  /// proprio/clocks.yaml's optional `synchronised: true` (version 3): every board already runs on
  /// the robot's clock (a logger that timestamped all channels on one clock, as real datasets
  /// are published), so every offset and drift is 0 and no bang is searched.
  bool boards_synchronised = false;

  /// The sensor called `name`, or nullptr.
  const SensorInfo* FindSensor(const std::string& name) const;
  /// The sensor called `name`; throws TrialLogError listing the known names when there is none.
  const SensorInfo& Sensor(const std::string& name) const;
};

/// Reads trial.yaml's `sensors:` and proprio/clocks.yaml of the TrialLog in `dir`, and checks
/// every signal's WAV header: the file exists and is a complete (not truncated), mono, 32-bit
/// float WAV at the sensor's rate_hz, holding `samples` samples when trial.yaml gives that; each
/// sensor's board is in proprio/clocks.yaml with the same rate and lists it, and every signal a
/// board lists is a sensor; `robot_clock_board`, when given, is one of the boards. A log whose
/// trial.yaml has no `sensors:` key reads as having none
/// (proprio/clocks.yaml is then not required). Throws TrialLogError with every problem found, one
/// "file:line:col: error: ..." per line (YAML problems; WAV problems are "file: error: ...").
ProprioLog ReadProprio(const std::string& dir);

/// A signal: full-scale units (sensor output / range), |v| <= 1.
struct Signal {
  std::string name;
  std::string board;
  double rate_hz = 0;          ///< nominal rate; sample k is at board time k / rate_hz
  std::vector<float> samples;  ///< full-scale units
};

/// Loads the samples of `name`. Throws TrialLogError for an unknown name, an unreadable,
/// truncated or non-mono WAV, a rate other than the sensor's rate_hz, or a non-finite sample or
/// one with |v| > 1 (the message gives the first such sample's index and board time).
Signal LoadSignal(const ProprioLog& log, const std::string& name);

/// Ground-truth board clocks of truth/clocks.yaml (simulation only). For evaluation and figures:
/// perception proper must recover the clocks itself (from the mallet bangs).
struct TrueClocks {
  bool present = false;  ///< false when the log has no truth/clocks.yaml
  std::string file;      ///< the file read; empty when absent
  std::vector<BoardClock> boards;

  /// The clock of `board`: from the file when present (throws TrialLogError when the file is
  /// present but does not list the board), else offset 0 s and drift 0 ppm.
  BoardClock Of(const std::string& board) const;

  template <class V>
  void Visit(V& v) {
    v.Field("boards", boards, core::Meta{"board clocks", "", {}, true});
  }
};

/// Reads truth/clocks.yaml of the log in `dir` if it exists (present == false otherwise).
/// Throws TrialLogError for a malformed file, unknown keys or duplicate boards.
TrueClocks ReadTrueClocks(const std::string& dir);

/// Half-open range [begin, end) of sample indices.
struct SampleRange {
  int64_t begin = 0, end = 0;
  int64_t size() const { return end - begin; }
};

/// The samples of `s` taken at robot times in [t0_s, t1_s) given the board's clock, clipped to
/// the recording (empty when the interval lies outside it or t1_s <= t0_s).
SampleRange IntervalSamples(const Signal& s, const BoardClock& clock, double t0_s, double t1_s);
/// Copy of those samples.
std::vector<float> ExtractInterval(const Signal& s, const BoardClock& clock, double t0_s,
                                   double t1_s);

/// The sample rate a WAV header holds for a signal of nominal rate rate_hz: the rate rounded to
/// whole Hz (a WAV header cannot hold 6.5 Hz; trial.yaml's rate_hz is the authority, version 3);
/// 0 when rate_hz is outside [0.5, 2e9).
int WavHeaderRate(double rate_hz);

/// Writes `samples` (full-scale units) as the format's mono 32-bit float WAV at rate_hz (the
/// header holds WavHeaderRate(rate_hz)). For writers of TrialLogs (simulator, converters of real
/// data) and tests. Throws std::runtime_error naming `path` for a rate outside [0.5, 2e9) Hz, a
/// non-finite sample, |v| > 1, or an I/O error.
void WriteSignalWav(const std::string& path, const std::vector<float>& samples, double rate_hz);

}  // namespace lagr::triallog
