#include "triallog/proprio_io.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <system_error>

#include "core/config_io.h"
#include "triallog/wav.h"

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;
using core::ConfigError;
using core::Diagnostic;
using core::FormatNumber;

std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (size_t i = 0; i < lines.size(); ++i) s += (i ? "\n" : "") + lines[i];
  return s;
}

// trial.yaml holds many other keys (read by ReadTrialLog); only `sensors:` is read here.
struct SensorsSection {
  std::vector<SensorInfo> sensors;
  template <class V>
  void Visit(V& v) {
    v.Field("sensors", sensors, core::Meta{"proprioceptive sensors", "", {}, true});
  }
};
struct ClocksFile {
  std::vector<BoardInfo> boards;
  std::string robot_clock_board;
  bool synchronised = false;
  template <class V>
  void Visit(V& v) {
    v.Field("boards", boards, core::Meta{"acquisition boards", "", {}, true});
    v.Field(
        "synchronised", synchronised,
        core::Meta{
            "every board already runs on the robot's clock (optional, version 3)", "", {}, false});
    v.Field("robot_clock_board", robot_clock_board,
            core::Meta{"the board that runs on the robot's clock (optional)", "", {}, false});
    std::string names;
    bool listed = false;
    for (const BoardInfo& b : boards) {
      names += (names.empty() ? "" : ", ") + b.name;
      listed = listed || b.name == robot_clock_board;
    }
    v.Require(robot_clock_board.empty() || listed, "robot_clock_board",
              "'" + robot_clock_board + "' is not a board of this file (boards: " +
                  (names.empty() ? "none" : names) + ")");
  }
};

// Loads a YAML file and reads `obj` from it; appends the diagnostics as text to `errors`.
// `only_key`: read just this top-level key of the file (absent: nothing to read, returns false).
template <class T>
bool ReadYaml(const std::string& path, T& obj, std::vector<std::string>& errors,
              const char* only_key = nullptr) {
  YAML::Node root;
  try {
    root = core::LoadYamlFile(path);
  } catch (const ConfigError& e) {
    errors.push_back(e.what());
    return false;
  }
  if (!root.IsMap()) {
    errors.push_back(path + ":1:1: error: expected a mapping");
    return false;
  }
  if (only_key) {
    YAML::Node sub(YAML::NodeType::Map);
    bool found = false;
    for (auto it = root.begin(); it != root.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == only_key) {
        sub.force_insert(it->first, it->second);
        found = true;
      }
    }
    if (!found) return false;
    root = sub;
  }
  core::YamlReader reader(path);
  reader.ReadRoot(root, obj);
  for (const Diagnostic& d : core::SortedByPosition(reader.diagnostics()))
    errors.push_back(d.ToString());
  return reader.diagnostics().empty();
}

// Opens a signal WAV and checks its header against the sensor; appends problems to `errors`.
// `where` gives the sensor's position in trial.yaml (only needed for a message).
template <class Where>
std::unique_ptr<WavReader> OpenSignal(const std::string& path, const SensorInfo& s, Where&& where,
                                      std::vector<std::string>& errors) {
  const size_t before = errors.size();
  auto fail = [&](const std::string& msg) { errors.push_back(path + ": error: " + msg); };
  std::unique_ptr<WavReader> f;
  try {
    f = std::make_unique<WavReader>(path);
  } catch (const std::runtime_error& e) {
    errors.push_back(e.what());
    return nullptr;
  }
  const WavHeader& h = f->header();
  if (!h.is_wav)
    fail("not a WAV file (libsndfile format 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%x", h.major_format);
      return std::string(b);
    }() + ")");
  if (!h.is_float32) fail("samples must be 32-bit float (SF_FORMAT_FLOAT)");
  if (h.channels != 1)
    fail("expected a mono file, got " + std::to_string(h.channels) + " channels");
  if (h.rate_hz != WavHeaderRate(s.rate_hz))
    fail("sample rate " + std::to_string(h.rate_hz) + " Hz differs from sensors '" + s.name +
         "' rate_hz " + FormatNumber(s.rate_hz) + " (" + where() + ")");
  if (h.promised_frames >= 0)
    fail("truncated WAV: its header promises " + std::to_string(h.promised_frames) +
         " samples, the file holds " + std::to_string(h.held_frames));
  if (h.frames == 0) fail("no samples");
  if (s.samples > 0 && static_cast<uint64_t>(h.frames) != s.samples)
    fail("holds " + std::to_string(h.frames) + " samples, but sensors '" + s.name +
         "' says samples: " + std::to_string(s.samples) + " (" + where() + ")");
  if (errors.size() != before) return nullptr;
  return f;
}

std::string SensorWhere(const std::string& dir, size_t index) {
  std::string w = core::ListEntryPosition(dir + "/trial.yaml", "sensors", index);
  const std::string prefix = dir + "/";
  if (w.rfind(prefix, 0) == 0) w = w.substr(prefix.size());
  return w;
}

}  // namespace

const SensorInfo* ProprioLog::FindSensor(const std::string& name) const {
  for (const SensorInfo& s : sensors)
    if (s.name == name) return &s;
  return nullptr;
}

const SensorInfo& ProprioLog::Sensor(const std::string& name) const {
  if (const SensorInfo* s = FindSensor(name)) return *s;
  std::string known;
  for (const SensorInfo& s : sensors) known += (known.empty() ? "" : ", ") + s.name;
  throw TrialLogError(dir + "/trial.yaml: error: no sensor '" + name +
                      "' (sensors: " + (known.empty() ? "none" : known) + ")");
}

ProprioLog ReadProprio(const std::string& dir) {
  ProprioLog log;
  log.dir = dir;
  std::vector<std::string> errors;
  const std::string ty = dir + "/trial.yaml";
  SensorsSection section;
  const size_t e0 = errors.size();
  ReadYaml(ty, section, errors, "sensors");
  if (errors.size() != e0) throw TrialLogError(Join(errors));
  log.sensors = std::move(section.sensors);
  if (log.sensors.empty()) {
    // A log without sensors may still carry a clocks file; read it when it is there.
    if (fs::exists(dir + "/proprio/clocks.yaml")) {
      ClocksFile clocks;
      if (!ReadYaml(dir + "/proprio/clocks.yaml", clocks, errors))
        throw TrialLogError(Join(errors));
      log.boards = std::move(clocks.boards);
      log.robot_clock_board = std::move(clocks.robot_clock_board);
      log.boards_synchronised = clocks.synchronised;
    }
    return log;
  }

  // Per-sensor checks: unique names, a file inside the log, and its WAV header.
  std::set<std::string> names;
  for (size_t i = 0; i < log.sensors.size(); ++i) {
    const SensorInfo& s = log.sensors[i];
    const std::string where = SensorWhere(dir, i);
    const std::string at = dir + "/" + where + ": error: sensors[" + std::to_string(i) + "]";
    if (!names.insert(s.name).second)
      errors.push_back(at + ".name: duplicate sensor '" + s.name + "'");
    const fs::path rel(s.file);
    if (rel.is_absolute() ||
        std::any_of(rel.begin(), rel.end(), [](const fs::path& p) { return p == ".."; })) {
      errors.push_back(at + ".file: must be a path inside the log, got '" + s.file + "'");
      continue;
    }
    const std::string path = dir + "/" + s.file;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      errors.push_back(at + ".file: signal '" + s.name + "' has no file ('" + s.file +
                       "' does not exist)");
      continue;
    }
    OpenSignal(
        path, s, [&] { return where; }, errors);
  }

  // Boards: proprio/clocks.yaml must describe every sensor's board consistently.
  const std::string cp = dir + "/proprio/clocks.yaml";
  ClocksFile clocks;
  if (!fs::exists(cp)) {
    errors.push_back(
        cp + ": error: missing (trial.yaml lists sensors; their boards are described here)");
  } else if (ReadYaml(cp, clocks, errors)) {
    std::map<std::string, size_t> board_index;
    for (size_t b = 0; b < clocks.boards.size(); ++b) {
      const BoardInfo& bd = clocks.boards[b];
      const std::string at =
          core::ListEntryPosition(cp, "boards", b) + ": error: boards[" + std::to_string(b) + "]";
      if (!board_index.emplace(bd.name, b).second)
        errors.push_back(at + ".name: duplicate board '" + bd.name + "'");
      for (const std::string& sig : bd.signals) {
        const SensorInfo* s = log.FindSensor(sig);
        if (!s) {
          errors.push_back(at + ".signals: '" + sig + "' is not a sensor of trial.yaml");
        } else if (s->board != bd.name) {
          errors.push_back(at + ".signals: '" + sig + "' is on board '" + s->board +
                           "' in trial.yaml");
        }
      }
    }
    for (size_t i = 0; i < log.sensors.size(); ++i) {
      const SensorInfo& s = log.sensors[i];
      const std::string at =
          dir + "/" + SensorWhere(dir, i) + ": error: sensors[" + std::to_string(i) + "]";
      auto it = board_index.find(s.board);
      if (it == board_index.end()) {
        errors.push_back(at + ".board: board '" + s.board + "' is not in proprio/clocks.yaml");
        continue;
      }
      const BoardInfo& bd = clocks.boards[it->second];
      if (bd.rate_hz != s.rate_hz)
        errors.push_back(at + ".rate_hz: " + FormatNumber(s.rate_hz) + " differs from board '" +
                         bd.name + "' rate_hz " + FormatNumber(bd.rate_hz) +
                         " in proprio/clocks.yaml");
      if (std::find(bd.signals.begin(), bd.signals.end(), s.name) == bd.signals.end())
        errors.push_back(at + ".board: board '" + bd.name +
                         "' in proprio/clocks.yaml does not list '" + s.name + "' in its signals");
    }
    log.boards = std::move(clocks.boards);
    log.robot_clock_board = std::move(clocks.robot_clock_board);
    log.boards_synchronised = clocks.synchronised;
  }
  if (!errors.empty()) throw TrialLogError(Join(errors));
  return log;
}

Signal LoadSignal(const ProprioLog& log, const std::string& name) {
  const SensorInfo& s = log.Sensor(name);
  const std::string path = log.dir + "/" + s.file;
  std::vector<std::string> errors;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    throw TrialLogError(path + ": error: cannot read WAV: no such file (signal '" + name + "')");
  size_t index = 0;
  for (; index < log.sensors.size() && &log.sensors[index] != &s; ++index) {
  }
  std::unique_ptr<WavReader> f = OpenSignal(
      path, s, [&] { return SensorWhere(log.dir, index); }, errors);
  if (!f) throw TrialLogError(Join(errors));
  Signal sig;
  sig.name = s.name;
  sig.board = s.board;
  sig.rate_hz = s.rate_hz;
  try {
    sig.samples = f->ReadAll();
  } catch (const std::runtime_error& e) {
    throw TrialLogError(e.what());
  }
  int64_t bad = 0, first = -1;
  for (size_t k = 0; k < sig.samples.size(); ++k) {
    const float v = sig.samples[k];
    if (!std::isfinite(v) || std::fabs(v) > 1.0f) {
      if (first < 0) first = static_cast<int64_t>(k);
      ++bad;
    }
  }
  if (first >= 0) {
    const float v = sig.samples[static_cast<size_t>(first)];
    char t[64];
    std::snprintf(t, sizeof t, "%.6f", static_cast<double>(first) / sig.rate_hz);
    const std::string what = std::isnan(v) ? "is NaN"
                             : std::isinf(v)
                                 ? "is infinite"
                                 : "is " + FormatNumber(v) + ", beyond full scale (|v| <= 1)";
    throw TrialLogError(path + ": error: sample " + std::to_string(first) + " (board time " + t +
                        " s) " + what + " (" + std::to_string(bad) + " bad samples in all)");
  }
  return sig;
}

BoardClock TrueClocks::Of(const std::string& board) const {
  if (!present) return BoardClock{board, 0, 0};
  for (const BoardClock& c : boards)
    if (c.name == board) return c;
  throw TrialLogError(file + ": error: no clock for board '" + board + "'");
}

TrueClocks ReadTrueClocks(const std::string& dir) {
  TrueClocks t;
  const std::string path = dir + "/truth/clocks.yaml";
  if (!fs::exists(path)) return t;
  std::vector<std::string> errors;
  if (!ReadYaml(path, t, errors)) throw TrialLogError(Join(errors));
  std::set<std::string> names;
  for (size_t b = 0; b < t.boards.size(); ++b)
    if (!names.insert(t.boards[b].name).second)
      errors.push_back(core::ListEntryPosition(path, "boards", b) + ": error: boards[" +
                       std::to_string(b) + "].name: duplicate board '" + t.boards[b].name + "'");
  if (!errors.empty()) throw TrialLogError(Join(errors));
  t.present = true;
  t.file = path;
  return t;
}

SampleRange IntervalSamples(const Signal& s, const BoardClock& clock, double t0_s, double t1_s) {
  const auto n = static_cast<int64_t>(s.samples.size());
  if (!(t1_s > t0_s) || n == 0) return {};
  // Sample k is inside when RobotTime(k) >= t0, i.e. k >= SampleIndex(t0) (time is increasing).
  const double k0 = std::ceil(clock.SampleIndex(t0_s, s.rate_hz) - 1e-9);
  const double k1 = std::ceil(clock.SampleIndex(t1_s, s.rate_hz) - 1e-9);
  SampleRange r;
  r.begin = static_cast<int64_t>(std::clamp(k0, 0.0, static_cast<double>(n)));
  r.end = static_cast<int64_t>(std::clamp(k1, 0.0, static_cast<double>(n)));
  if (r.end < r.begin) r.end = r.begin;
  return r;
}

std::vector<float> ExtractInterval(const Signal& s, const BoardClock& clock, double t0_s,
                                   double t1_s) {
  const SampleRange r = IntervalSamples(s, clock, t0_s, t1_s);
  return std::vector<float>(s.samples.begin() + r.begin, s.samples.begin() + r.end);
}

int WavHeaderRate(double rate_hz) {
  return rate_hz >= 0.5 && rate_hz < 2e9 ? static_cast<int>(std::lround(rate_hz)) : 0;
}

void WriteSignalWav(const std::string& path, const std::vector<float>& samples, double rate_hz) {
  if (WavHeaderRate(rate_hz) < 1)
    throw std::runtime_error(path + ": error: rate_hz must be in [0.5, 2e9) Hz, got " +
                             FormatNumber(rate_hz));
  for (size_t k = 0; k < samples.size(); ++k)
    if (!std::isfinite(samples[k]) || std::fabs(samples[k]) > 1.0f)
      throw std::runtime_error(path + ": error: sample " + std::to_string(k) + " is " +
                               FormatNumber(samples[k]) + " (must be finite with |v| <= 1)");
  WavWriter w(path, WavHeaderRate(rate_hz));
  w.Write(samples);
  w.Close();
}

}  // namespace lagr::triallog
