#include "sweep/point.h"

#include <sys/resource.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/rng.h"
#include "pipeline/simulate.h"
#include "regress/metrics.h"
#include "scenarios/scenario.h"
#include "scenarios/suite.h"

namespace lagr::sweep {
namespace fs = std::filesystem;
namespace {

std::string Marker(const Point& p, const std::string& result_bytes) {
  return "{\"point\": \"" + p.id + "\", \"spec_hash\": \"" + p.hash + "\", \"result_hash\": \"" +
         core::Hex64(core::HashName(result_bytes)) + "\"}\n";
}

// The value of "key": "..." in a marker ("" when absent).
std::string MarkerField(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const size_t a = text.find(k);
  if (a == std::string::npos) return "";
  const size_t b = text.find('"', a + k.size());
  return b == std::string::npos ? "" : text.substr(a + k.size(), b - a - k.size());
}

// The fault LAGRSIM_SWEEP_FAULT asks of point `id` ("kill", "fail", "fsize:BYTES" or "").
std::string FaultFor(const std::string& id) {
  const char* env = std::getenv("LAGRSIM_SWEEP_FAULT");
  if (!env) return "";
  std::stringstream all(env);
  std::string item;
  while (std::getline(all, item, ',')) {
    const size_t c = item.find(':');
    if (c == std::string::npos) continue;
    const std::string kind = item.substr(0, c), rest = item.substr(c + 1);
    const size_t c2 = rest.find(':');
    if (rest.substr(0, c2) != id) continue;
    return c2 == std::string::npos ? kind : kind + ":" + rest.substr(c2 + 1);
  }
  return "";
}

void LimitFileSize(const std::string& fault) {
  const rlim_t bytes = std::strtoull(fault.substr(6).c_str(), nullptr, 10);
  const rlimit lim{bytes, bytes};
  if (setrlimit(RLIMIT_FSIZE, &lim) != 0) throw std::runtime_error("setrlimit failed");
  std::signal(SIGXFSZ, SIG_IGN);  // writes past the limit fail (EFBIG), like a full disk
}

std::string ResultText(const SweepSpec& spec, const std::map<std::string, regress::Measured>& m) {
  std::string s;
  for (const auto& name : spec.metrics) {
    std::string v = m.at(name).Show();
    for (auto& ch : v)
      if (ch == '\n' || ch == '\t') ch = ' ';
    s += name + "\t" + v + "\n";
  }
  return s;
}

// Simulates and measures the point whose scenario.yaml is in `dir`.
std::string SimulateAndMeasure(const SweepSpec& spec, const fs::path& dir, int threads,
                               bool kill_half_way) {
  scenarios::SuiteSpec suite;
  const scenarios::Scenario sc = scenarios::LoadScenario((dir / "scenario.yaml").string(), &suite);
  const fs::path log = dir / "log";
  auto progress = [&](double t, double total) {
    if (kill_half_way && t >= 0.5 * total) std::raise(SIGKILL);
  };
  const auto r = pipeline::SimulateToLog(sc, sc.suite.empty() ? nullptr : &suite, log.string(),
                                         true, progress, threads);
  const auto measured =
      regress::MeasureLog(log.string(), spec.metrics, regress::SimFacts{r.summary.final_drive_m});
  if (!spec.keep_logs) fs::remove_all(log);
  return ResultText(spec, measured);
}

}  // namespace

std::string PointDir(const std::string& out_dir, const Point& p) {
  return (fs::path(out_dir) / "points" / p.id).string();
}

PointStatus CheckPoint(const Point& p, const std::string& out_dir) {
  const fs::path dir = PointDir(out_dir, p);
  std::error_code ec;
  if (!fs::exists(dir, ec)) return {PointState::kNew, ""};
  bool have_marker = false, have_result = false;
  const std::string marker = core::ReadFileBytes(dir / "done.json", &have_marker);
  const std::string result = core::ReadFileBytes(dir / "result.txt", &have_result);
  if (!have_marker) {
    if (fs::exists(dir / "error.txt", ec))
      return {PointState::kFailed, "failed: " + PointError(p, out_dir)};
    return {PointState::kIncomplete, "killed or half-written (no completion marker)"};
  }
  if (have_result && marker == Marker(p, result)) return {PointState::kDone, ""};
  const std::string hash = MarkerField(marker, "spec_hash");
  if (MarkerField(marker, "point") == p.id && hash.size() == 16 && hash != p.hash &&
      marker.size() > 2 && marker.substr(marker.size() - 2) == "}\n")
    return {PointState::kStale, "its spec changed (hash " + hash + ", now " + p.hash + ")"};
  if (!have_result) return {PointState::kCorrupt, "completion marker without result.txt"};
  return {PointState::kCorrupt, "completion marker corrupt or not matching result.txt"};
}

void RunPoint(const SweepSpec& spec, size_t index, const std::string& out_dir, int threads) {
  if (index >= spec.points.size())
    throw std::runtime_error("--index " + std::to_string(index) +
                             " is out of range: the sweep has " +
                             std::to_string(spec.points.size()) + " points");
  const auto t0 = std::chrono::steady_clock::now();
  const Point& p = spec.points[index];
  const fs::path dir = PointDir(out_dir, p);
  fs::remove_all(dir);  // the marker goes first: nothing of an earlier attempt counts
  fs::create_directories(dir);
  const std::string fault = FaultFor(p.id);
  try {
    if (fault.rfind("fsize:", 0) == 0) LimitFileSize(fault);
    core::WriteFileAtomic(dir / "scenario.yaml", p.scenario_yaml);
    if (fault == "fail")
      throw std::runtime_error("fault injected (LAGRSIM_SWEEP_FAULT fail:" + p.id + ")");
    const std::string result = SimulateAndMeasure(spec, dir, threads, fault == "kill");
    core::WriteFileAtomic(dir / "result.txt", result);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    core::WriteFileAtomic(dir / "timing.txt", "wall_s " + core::Fixed(wall, 3) + "\n");
    core::WriteFileAtomic(dir / "done.json", Marker(p, result));
  } catch (const std::exception& e) {
    std::string msg = e.what();
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    try {
      core::WriteFileAtomic(dir / "error.txt", msg + "\n");
    } catch (const std::exception&) {
    }
    throw std::runtime_error(p.id + ": " + msg);
  }
}

std::vector<std::string> ReadPointResult(const SweepSpec& spec, const Point& p,
                                         const std::string& out_dir) {
  std::stringstream in(core::ReadFileBytes(fs::path(PointDir(out_dir, p)) / "result.txt"));
  std::vector<std::string> values;
  std::string line;
  for (const auto& name : spec.metrics) {
    if (!std::getline(in, line) || line.rfind(name + "\t", 0) != 0)
      throw std::runtime_error(p.id + ": result.txt does not list metric '" + name + "'");
    values.push_back(line.substr(name.size() + 1));
  }
  return values;
}

double PointWallSeconds(const Point& p, const std::string& out_dir) {
  const std::string t = core::ReadFileBytes(fs::path(PointDir(out_dir, p)) / "timing.txt");
  return t.rfind("wall_s ", 0) == 0 ? std::strtod(t.c_str() + 7, nullptr) : 0;
}

std::string PointError(const Point& p, const std::string& out_dir) {
  std::stringstream in(core::ReadFileBytes(fs::path(PointDir(out_dir, p)) / "error.txt"));
  std::string line;
  std::getline(in, line);
  return line;
}

}  // namespace lagr::sweep
