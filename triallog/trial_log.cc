#include "triallog/trial_log.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

namespace lagr::triallog {
namespace {

[[noreturn]] void Fail(const std::string& file, int line, const std::string& msg) {
  throw TrialLogError(file + (line > 0 ? ":" + std::to_string(line) : "") + ": error: " + msg);
}

double Num(const std::string& file, int line, const std::string& field, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
    Fail(file, line, field + ": expected a finite number, got '" + s + "'");
  return v;
}

/// Reads a CSV with a fixed header; calls row(fields, line) for each data row.
template <class F>
void ReadCsv(const std::string& path, const std::string& header, F&& row) {
  std::ifstream in(path);
  if (!in) Fail(path, 0, "cannot open file");
  std::string line;
  if (!std::getline(in, line)) Fail(path, 1, "file is empty (expected header '" + header + "')");
  if (line != header) Fail(path, 1, "expected header '" + header + "', got '" + line + "'");
  size_t ncol = 1;
  for (char c : header) ncol += c == ',';
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (f.size() != ncol)
      Fail(path, n,
           "expected " + std::to_string(ncol) + " fields, got " + std::to_string(f.size()));
    row(f, n);
  }
}

template <class T>
T Get(const YAML::Node& n, const char* key, const std::string& file) {
  const YAML::Node v = n[key];
  if (!v) Fail(file, n.Mark().line + 1, std::string("missing key '") + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    Fail(file, v.Mark().line + 1, std::string("key '") + key + "' has the wrong type");
  }
}

// "1 and 2", "1, 2 and 3", ...: the versions this reader knows.
std::string KnownVersions() {
  std::string s;
  for (int v = kTrialLogOldestVersion; v <= kTrialLogVersion; ++v)
    s += (v == kTrialLogOldestVersion ? ""
          : v == kTrialLogVersion     ? " and "
                                      : ", ") +
         std::to_string(v);
  return s;
}

// trial.yaml's optional `extero:` list; a stop index must name a stop of the log.
void ReadExtero(const YAML::Node& list, const std::string& ty, TrialLog* log) {
  if (!list) return;
  if (!list.IsSequence()) Fail(ty, list.Mark().line + 1, "extero: expected a list");
  auto text = [&](const YAML::Node& e, const char* key) {
    return e[key] ? Get<std::string>(e, key, ty) : std::string();
  };
  for (const auto& e : list) {
    ExteroStop x;
    x.stop = Get<int>(e, "stop", ty);
    if (x.stop < 0 || x.stop >= static_cast<int>(log->stops.size()))
      Fail(ty, e.Mark().line + 1,
           "extero: stop " + std::to_string(x.stop) + " is not a stop of the log (" +
               std::to_string(log->stops.size()) + " stops)");
    x.t_image = Get<double>(e, "t_image", ty);
    x.lidar = text(e, "lidar");
    if (!x.lidar.empty()) {
      x.t_lidar_start = Get<double>(e, "t_lidar_start", ty);
      x.t_lidar_end = Get<double>(e, "t_lidar_end", ty);
      x.lidar_points = Get<uint64_t>(e, "lidar_points", ty);
      x.lidar_truth = text(e, "truth_lidar");
    }
    x.left = text(e, "left"), x.right = text(e, "right");
    x.left_label = text(e, "left_label"), x.right_label = text(e, "right_label");
    log->extero.push_back(std::move(x));
  }
}

// trial.yaml's optional `classes:` vocabulary (version 3): distinct, non-empty names without
// commas (they are CSV cells), at most kNumClasses.
void ReadClasses(const YAML::Node& list, const std::string& ty, TrialLog* log) {
  if (!list) return;
  const int line = list.Mark().line + 1;
  if (log->version < 3) Fail(ty, line, "classes: needs TrialLog version 3 or later");
  if (!list.IsSequence() || list.size() == 0) Fail(ty, line, "classes: expected a non-empty list");
  if (list.size() > static_cast<size_t>(kNumClasses))
    Fail(ty, line,
         "classes: at most " + std::to_string(kNumClasses) + " classes, got " +
             std::to_string(list.size()));
  for (const auto& c : list) {
    std::string name;
    try {
      name = c.as<std::string>();
    } catch (const YAML::Exception&) {
      Fail(ty, c.Mark().line + 1, "classes: expected class names");
    }
    if (name.empty() || name.find_first_of(",\n\r") != std::string::npos)
      Fail(ty, c.Mark().line + 1, "classes: bad class name '" + name + "'");
    for (const auto& seen : log->classes)
      if (seen == name) Fail(ty, c.Mark().line + 1, "classes: duplicate class '" + name + "'");
    log->classes.push_back(name);
  }
}

// The class named `name` in the log's vocabulary (the thesis's when it has none).
std::optional<TerrainClass> ParseLogClass(const TrialLog& log, const std::string& name) {
  if (log.classes.empty()) return ParseClass(name);
  for (size_t i = 0; i < log.classes.size(); ++i)
    if (log.classes[i] == name) return static_cast<TerrainClass>(i);
  return std::nullopt;
}

std::string Vocabulary(const TrialLog& log) {
  if (log.classes.empty()) return AllClassNames();
  std::string s;
  for (const auto& c : log.classes) s += (s.empty() ? "" : ", ") + c;
  return s;
}

}  // namespace

std::string ClassLabel(const std::vector<std::string>& classes, TerrainClass c) {
  const int i = static_cast<int>(c);
  if (classes.empty() && i >= 0 && i < kNumClasses) return std::string(ClassName(c));
  if (i >= 0 && i < static_cast<int>(classes.size())) return classes[static_cast<size_t>(i)];
  return "class " + std::to_string(i);
}

TrialLog ReadTrialLog(const std::string& dir) {
  TrialLog log;
  log.dir = dir;
  const std::string ty = dir + "/trial.yaml";
  YAML::Node root;
  try {
    std::ifstream in(ty);
    if (!in) Fail(ty, 0, "cannot open file (is this a TrialLog folder?)");
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    Fail(ty, e.mark.line + 1, "invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(ty, 1, "expected a mapping");
  if (Get<std::string>(root, "format", ty) != kTrialLogFormat)
    Fail(ty, root["format"].Mark().line + 1,
         std::string("format must be '") + kTrialLogFormat + "'");
  log.version = Get<int>(root, "version", ty);
  if (log.version < kTrialLogOldestVersion || log.version > kTrialLogVersion)
    Fail(ty, root["version"].Mark().line + 1,
         "unsupported TrialLog version " + std::to_string(log.version) + " (this reader knows " +
             KnownVersions() + ")");
  const YAML::Node loc = root["locale"];
  if (!loc || !loc.IsMap()) Fail(ty, 0, "missing mapping 'locale'");
  log.locale_id = Get<std::string>(loc, "id", ty);
  log.locale_role = Get<std::string>(loc, "role", ty);
  const YAML::Node robot = root["robot"];
  if (!robot || !robot.IsMap()) Fail(ty, 0, "missing mapping 'robot'");
  log.wheel_track_m = Get<double>(robot, "wheel_track_m", ty);
  log.wheel_radius_m = Get<double>(robot, "wheel_radius_m", ty);
  log.bumper_front_x_m = Get<double>(robot, "bumper_front_x_m", ty);
  if (!(log.wheel_track_m > 0)) Fail(ty, robot.Mark().line + 1, "robot.wheel_track_m must be > 0");
  const YAML::Node proc = root["procedure"];
  if (!proc || !proc.IsMap()) Fail(ty, 0, "missing mapping 'procedure'");
  log.speed_mps = Get<double>(proc, "speed_mps", ty);
  log.waypoint_spacing_m = Get<double>(proc, "waypoint_spacing_m", ty);
  if (proc["stop_duration_s"]) log.stop_duration_s = Get<double>(proc, "stop_duration_s", ty);
  if (proc["final_drive_m"]) log.final_drive_m = Get<double>(proc, "final_drive_m", ty);
  if (root["scenario"]) log.scenario = Get<std::string>(root, "scenario", ty);
  if (root["seed"]) log.seed = Get<uint64_t>(root, "seed", ty);
  log.duration_s = Get<double>(root, "duration_s", ty);
  if (const YAML::Node end = root["end"]) {
    log.end_reason = Get<std::string>(end, "reason", ty);
    if (end["t_rest"]) log.t_rest_s = Get<double>(end, "t_rest", ty);
  }
  for (const auto& s : root["stops"]) {
    Stop st{Get<int>(s, "index", ty),    Get<int>(s, "waypoint", ty), Get<double>(s, "t_start", ty),
            Get<double>(s, "t_end", ty), Get<double>(s, "x", ty),     Get<double>(s, "y", ty),
            Get<double>(s, "yaw", ty)};
    if (!(st.t_start <= st.t_end)) Fail(ty, s.Mark().line + 1, "stop with t_start > t_end");
    log.stops.push_back(st);
  }
  for (const auto& m : root["moving_intervals"]) {
    MovingInterval mv{Get<int>(m, "index", ty),         Get<int>(m, "to_waypoint", ty),
                      Get<double>(m, "t_start", ty),    Get<double>(m, "t_end", ty),
                      Get<double>(m, "t_cv_start", ty), Get<double>(m, "t_cv_end", ty)};
    if (!(mv.t_start <= mv.t_cv_start && mv.t_cv_start <= mv.t_cv_end && mv.t_cv_end <= mv.t_end))
      Fail(ty, m.Mark().line + 1,
           "moving interval times must satisfy t_start <= t_cv_start <= t_cv_end <= t_end");
    log.moves.push_back(mv);
  }
  ReadExtero(root["extero"], ty, &log);
  ReadClasses(root["classes"], ty, &log);

  const std::string pp = dir + "/pose.csv";
  ReadCsv(pp, "t,x,y,yaw,speed", [&](const std::vector<std::string>& f, int n) {
    PoseSample p{Num(pp, n, "t", f[0]), Num(pp, n, "x", f[1]), Num(pp, n, "y", f[2]),
                 Num(pp, n, "yaw", f[3]), Num(pp, n, "speed", f[4])};
    if (!log.pose.empty() && !(p.t > log.pose.back().t)) Fail(pp, n, "t must increase");
    log.pose.push_back(p);
  });
  if (log.pose.empty()) Fail(pp, 2, "no pose samples");

  const std::string lp = dir + "/labels/intervals.csv";
  ReadCsv(lp, "t_start,t_end,class", [&](const std::vector<std::string>& f, int n) {
    const double t0 = Num(lp, n, "t_start", f[0]), t1 = Num(lp, n, "t_end", f[1]);
    const auto cls = ParseLogClass(log, f[2]);
    if (!cls)
      Fail(lp, n, "unknown class '" + f[2] + "' (expected one of: " + Vocabulary(log) + ")");
    if (!(t0 < t1)) Fail(lp, n, "t_start must be < t_end");
    if (t0 < log.pose.front().t - 1e-9 || t1 > log.duration_s + 1e-9)
      Fail(lp, n,
           "interval [" + f[0] + ", " + f[1] + "] lies outside the recording [" +
               std::to_string(log.pose.front().t) + ", " + std::to_string(log.duration_s) + "]");
    log.labels.push_back({t0, t1, *cls});
  });
  return log;
}

std::vector<TruthPoseSample> ReadTruthPose(const std::string& dir) {
  const std::string p = dir + "/truth/pose.csv";
  std::vector<TruthPoseSample> out;
  ReadCsv(p, "t,x,y,z,roll,pitch,yaw,v_forward", [&](const std::vector<std::string>& f, int n) {
    static const char* const kNames[] = {"t", "x", "y", "z", "roll", "pitch", "yaw", "v_forward"};
    double v[8];
    for (int k = 0; k < 8; ++k) v[k] = Num(p, n, kNames[k], f[k]);
    if (!out.empty() && !(v[0] > out.back().t)) Fail(p, n, "t must increase");
    out.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
  });
  if (out.empty()) Fail(p, 2, "no pose samples");
  return out;
}

}  // namespace lagr::triallog
