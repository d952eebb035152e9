#pragma once
// Proprioceptive sensor suites (SPEC.md §4): DAQ boards, sensor types and sensors. A suite is
// its own YAML file (scenarios/suites/), referenced by a scenario's `suite` key; the thesis's 19
// signals are scenarios/suites/thesis19.yaml. Types are defined in the suite file too, so a user
// can add a type, move a sensor to another mount site, or add a sensor in YAML alone.
//
// Units: air sensors measure sound pressure in Pa, solid sensors acceleration in g along their
// axis (a unit vector in the vehicle frame V). A sensor's output is `gain` times the measured
// quantity, in the sensor's output unit; `range` is its full scale in that unit (output clips
// there, and the WAV file stores output / range).
#include <array>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "scenarios/config_io.h"

namespace lagr::scenarios {

struct VehicleSpec;

/// A data-acquisition board with its own clock.
struct BoardSpec {
  std::string name;
  double rate_hz = 44100;
  double clock_offset_s = 0;
  double clock_drift_ppm = 0;
  int bits = 24;
  /// Whether the suite file set the clock's offset / drift; a value it leaves out is drawn per
  /// trial seed (DrawBoardClocks). Not YAML fields; a board built in code keeps its values.
  bool offset_given = true, drift_given = true;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"board name", "", {}, true});
    v.Field("rate_hz", rate_hz, {"sample rate", "Hz", {0, 1e6, true, false}});
    v.Field("clock_offset_s", clock_offset_s,
            {"board clock minus robot clock at the trial start; left out = drawn per seed from "
             "the suite's clock_offset_range_s",
             "s", Between(-100, 100)});
    v.Field("clock_drift_ppm", clock_drift_ppm,
            {"board clock rate error; left out = drawn per seed from the suite's "
             "clock_drift_range_ppm",
             "ppm", Between(-1000, 1000)});
    v.Field("bits", bits, {"ADC resolution over the sensor's full range", "", Between(4, 32)});
    if constexpr (std::is_same_v<V, YamlReader>) {  // only reading tells what the file gave
      offset_given = v.Given("clock_offset_s");
      drift_given = v.Given("clock_drift_ppm");
    }
  }
};

/// A kind of transducer.
struct SensorTypeSpec {
  std::string name;
  std::string medium = "solid";
  double bandwidth_hz = 1000;
  int lowpass_order = 2;
  double highpass_hz = 0;
  double resonance_hz = 0;
  double resonance_q = 5;
  double noise_density = 1e-4;
  double range = 3;
  double gain = 1;
  std::string unit = "g";
  bool remove_gravity = false;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"type name, referenced by sensors", "", {}, true});
    v.Field("medium", medium, {"air (measures sound pressure, Pa) or solid (acceleration, g)"});
    v.Field("bandwidth_hz", bandwidth_hz, {"upper -3 dB frequency", "Hz", Positive()});
    v.Field("lowpass_order", lowpass_order,
            {"order of the Butterworth roll-off above the bandwidth", "", Between(1, 8)});
    v.Field("highpass_hz", highpass_hz,
            {"lower -3 dB frequency (AC coupling, piezo load); 0 = DC", "Hz", NonNegative()});
    v.Field("resonance_hz", resonance_hz,
            {"element resonance inside the band (piezo disc); 0 = none", "Hz", NonNegative()});
    v.Field("resonance_q", resonance_q,
            {"quality factor of that resonance", "", Between(0.5, 100)});
    v.Field("noise_density", noise_density,
            {"input-referred white noise density, in Pa or g per sqrt(Hz)", "unit/sqrt(Hz)",
             NonNegative()});
    v.Field("range", range, {"full scale of the output, in the output unit", "", Positive()});
    v.Field("gain", gain, {"output per measured unit (1 for calibrated sensors)", "", Positive()});
    v.Field("unit", unit, {"output unit written to trial.yaml (g, Pa, V)"});
    v.Field("remove_gravity", remove_gravity, {"subtract gravity's static part (the IMU's z)"});
    v.Require(medium == "air" || medium == "solid", "medium",
              "must be air or solid; got '" + medium + "'");
    // On bandwidth_hz: an unreadable highpass_hz defaults to 0 and passes; an unreadable
    // bandwidth_hz skips the check.
    v.Require(highpass_hz < bandwidth_hz, "bandwidth_hz",
              "must be above highpass_hz (" + FormatNumber(highpass_hz) + " Hz), got " +
                  FormatNumber(bandwidth_hz) + " Hz");
  }
};

/// One signal of the suite.
struct SensorSpec {
  std::string name;
  std::string type;
  std::string mount;
  std::string board;
  std::array<double, 3> axis = {0, 0, 1};
  double bandwidth_hz = 0;
  double range = 0;
  double gain = 0;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"signal name, e.g. adxl-axle-up (the WAV file's name)", "", {}, true});
    v.Field("type", type, {"a type of the suite's `types`", "", {}, true});
    v.Field("mount", mount, {"a mount site of the vehicle (vehicle.mounts)", "", {}, true});
    v.Field("board", board, {"a board of the suite's `boards`", "", {}, true});
    v.Field("axis", axis, {"sensing axis in the vehicle frame V (solid sensors; normalised)"});
    v.Field("bandwidth_hz", bandwidth_hz,
            {"overrides the type's bandwidth; 0 = the type's", "Hz", NonNegative()});
    v.Field("range", range, {"overrides the type's range; 0 = the type's", "", NonNegative()});
    v.Field("gain", gain, {"overrides the type's gain; 0 = the type's", "", NonNegative()});
    bool file_name_ok = !name.empty() && name[0] != '.';
    for (char c : name)
      file_name_ok &= (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '-' || c == '_' || c == '.';
    v.Require(file_name_ok, "name",
              "must be usable as a file name (letters, digits, '-', '_', '.'; not starting with "
              "'.'), got '" +
                  name + "'");
  }
};

/// A whole suite file.
struct SuiteSpec {
  std::string name;
  std::vector<BoardSpec> boards;
  std::array<double, 2> clock_offset_range_s = {0.1, 1.5};
  std::array<double, 2> clock_drift_range_ppm = {-50, 50};
  std::vector<SensorTypeSpec> types;
  std::vector<SensorSpec> sensors;
  /// Mount sites the sensors may use, checked when `check_mounts` (set before reading; not YAML
  /// fields).
  std::vector<std::string> mount_names;
  bool check_mounts = false;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"suite name"});
    v.Field("boards", boards, {"data-acquisition boards", "", {}, true});
    v.Field("clock_offset_range_s", clock_offset_range_s,
            {"[min, max] of a free-running board's clock offset drawn per seed (docs/"
             "sensor_suites.md: boards started by hand before the trial)",
             "s", Between(-100, 100)});
    v.Field("clock_drift_range_ppm", clock_drift_range_ppm,
            {"[min, max] of a board's clock drift drawn per seed (quartz crystals: +-20 to +-50 "
             "ppm)",
             "ppm", Between(-1000, 1000)});
    v.Require(clock_offset_range_s[0] <= clock_offset_range_s[1], "clock_offset_range_s",
              "min must be <= max");
    v.Require(clock_drift_range_ppm[0] <= clock_drift_range_ppm[1], "clock_drift_range_ppm",
              "min must be <= max");
    v.Field("types", types, {"sensor types", "", {}, true});
    v.Field("sensors", sensors, {"the signals", "", {}, true});
    CheckReferences(v);
  }
  const BoardSpec& Board(const std::string& n) const;
  const SensorTypeSpec& Type(const std::string& n) const;

 private:
  template <class V>
  void CheckReferences(V& v);
  // True when the reader reported `key` itself (e.g. a value it could not read, which then
  // holds its default): checks against it would only report follow-on errors.
  template <class V>
  static bool Reported(const V& v, const std::string& key) {
    if constexpr (requires { v.diagnostics(); })
      for (const auto& d : v.diagnostics())
        if (d.key == key) return true;
    return false;
  }
  template <class T>
  static const std::string& Name(const T& x) {
    if constexpr (std::is_same_v<T, std::string>)
      return x;
    else
      return x.name;
  }
};

/// Loads a suite file; sensors must use one of `mount_names` (an empty list admits none).
/// Throws ConfigError naming `path`.
SuiteSpec LoadSuite(const std::string& path, const std::vector<std::string>& mount_names);

/// `suite` with every clock offset and drift its file left out drawn for trial `seed`: uniform
/// in clock_offset_range_s and clock_drift_range_ppm, from the stream "clock.<board name>".
SuiteSpec DrawBoardClocks(SuiteSpec suite, uint64_t seed);

template <class V>
void SuiteSpec::CheckReferences(V& v) {
  auto dup = [&](const auto& list, const char* what) {
    for (size_t i = 0; i < list.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (list[i].name == list[j].name)
          v.Require(false, (std::string(what) + "[" + std::to_string(i) + "].name").c_str(),
                    "duplicate name '" + list[i].name + "' (also " + what + "[" +
                        std::to_string(j) + "])");
  };
  dup(boards, "boards");
  dup(types, "types");
  dup(sensors, "sensors");
  // A list that could not be read, or an entry without a name (names are required and must
  // not be empty), may hold the name a sensor refers to: do not call that name unknown.
  auto incomplete = [&](const auto& list, const char* what) {
    if (Reported(v, what)) return true;
    for (const auto& x : list)
      if (x.name.empty()) return true;
    return false;
  };
  const bool types_incomplete = incomplete(types, "types");
  const bool boards_incomplete = incomplete(boards, "boards");
  for (size_t i = 0; i < sensors.size(); ++i) {
    const auto& s = sensors[i];
    const std::string p = "sensors[" + std::to_string(i) + "].";
    const SensorTypeSpec* t = nullptr;
    std::string tp;  // key path of the type
    for (size_t k = 0; k < types.size(); ++k)
      if (types[k].name == s.type) t = &types[k], tp = "types[" + std::to_string(k) + "].";
    const BoardSpec* b = nullptr;
    std::string bp;
    for (size_t k = 0; k < boards.size(); ++k)
      if (boards[k].name == s.board) b = &boards[k], bp = "boards[" + std::to_string(k) + "].";
    auto names = [](const auto& list, const char* what) {
      std::string r;
      for (const auto& x : list) r += (r.empty() ? std::string(what) + ": " : ", ") + Name(x);
      return r.empty() ? std::string(what) + " is empty" : r;
    };
    v.Require(t != nullptr || types_incomplete, (p + "type").c_str(),
              "unknown sensor type '" + s.type + "' (" + names(types, "types") + ")");
    v.Require(b != nullptr || boards_incomplete, (p + "board").c_str(),
              "unknown board '" + s.board + "' (" + names(boards, "boards") + ")");
    bool mount_ok = !check_mounts;
    for (const auto& m : mount_names) mount_ok |= m == s.mount;
    v.Require(
        mount_ok, (p + "mount").c_str(),
        "unknown mount site '" + s.mount + "' (" + names(mount_names, "vehicle.mounts") + ")");
    const double n2 = s.axis[0] * s.axis[0] + s.axis[1] * s.axis[1] + s.axis[2] * s.axis[2];
    v.Require(n2 > 1e-12, (p + "axis").c_str(), "must not be the zero vector");
    if (t && s.bandwidth_hz > 0)
      v.Require(s.bandwidth_hz > t->highpass_hz, (p + "bandwidth_hz").c_str(),
                "must be above the highpass_hz " + FormatNumber(t->highpass_hz) + " Hz of type '" +
                    t->name + "', got " + FormatNumber(s.bandwidth_hz) + " Hz");
    if (t && b && (s.bandwidth_hz > 0 || !Reported(v, tp + "bandwidth_hz")) &&
        !Reported(v, bp + "rate_hz")) {
      const double bw = s.bandwidth_hz > 0 ? s.bandwidth_hz : t->bandwidth_hz;
      v.Require(bw < b->rate_hz / 2, (p + "bandwidth_hz").c_str(),
                "bandwidth " + FormatNumber(bw) + " Hz is not below the Nyquist frequency " +
                    FormatNumber(b->rate_hz / 2) + " Hz of board '" + b->name + "'");
    }
  }
}

}  // namespace lagr::scenarios
