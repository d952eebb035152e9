#include "sweep/merge.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "sweep/point.h"

namespace lagr::sweep {
namespace fs = std::filesystem;
namespace {

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string MdCell(std::string s) {
  for (auto& c : s)
    if (c == '|' || c == '\n') c = ' ';
  return s;
}

// The value of `key` in point `p` ("" when the point does not set it).
std::string OverrideOf(const Point& p, const std::string& key) {
  for (const auto& o : p.overrides)
    if (o.key == key) return o.value;
  return "";
}

// Header and rows as cells: point, keys..., seed, metrics...
std::vector<std::vector<std::string>> Table(const SweepSpec& spec, const std::string& out_dir) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header{"point"};
  header.insert(header.end(), spec.keys.begin(), spec.keys.end());
  header.push_back("seed");
  header.insert(header.end(), spec.metrics.begin(), spec.metrics.end());
  rows.push_back(header);
  for (const auto& p : spec.points) {
    std::vector<std::string> row{p.id};
    for (const auto& k : spec.keys) row.push_back(OverrideOf(p, k));
    row.push_back(std::to_string(p.seed));
    const auto values = ReadPointResult(spec, p, out_dir);
    row.insert(row.end(), values.begin(), values.end());
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

std::vector<NotDone> PointsNotDone(const SweepSpec& spec, const std::string& out_dir) {
  std::vector<NotDone> out;
  for (const auto& p : spec.points) {
    const PointStatus s = CheckPoint(p, out_dir);
    if (s.state != PointState::kDone)
      out.push_back({p.id, s.state == PointState::kNew ? "not run" : s.reason});
  }
  return out;
}

std::string ResultsCsv(const SweepSpec& spec, const std::string& out_dir) {
  std::string s;
  for (const auto& row : Table(spec, out_dir)) {
    for (size_t i = 0; i < row.size(); ++i) {
      if (i) s += ',';
      s += CsvField(row[i]);
    }
    s += '\n';
  }
  return s;
}

std::string ResultsMarkdown(const SweepSpec& spec, const std::string& out_dir) {
  const auto rows = Table(spec, out_dir);
  std::string s = "# Sweep " + spec.name + "\n\nBase scenario `" +
                  fs::path(spec.base_file).filename().string() + "`" +
                  (spec.no_extero ? " without lidar and cameras" : "") + "; " +
                  std::to_string(spec.points.size()) + " points.\n\n";
  for (size_t r = 0; r < rows.size(); ++r) {
    s += "|";
    for (const auto& c : rows[r]) {
      s += ' ';
      s += MdCell(c);
      s += " |";
    }
    s += "\n";
    if (r == 0) {
      s += "|";
      for (size_t i = 0; i < rows[r].size(); ++i) s += "---|";
      s += "\n";
    }
  }
  return s;
}

void RemoveResults(const std::string& out_dir) {
  std::error_code ec;
  fs::remove(fs::path(out_dir) / "results.csv", ec);
  fs::remove(fs::path(out_dir) / "results.md", ec);
}

std::vector<NotDone> MergeResults(const SweepSpec& spec, const std::string& out_dir) {
  std::vector<NotDone> missing = PointsNotDone(spec, out_dir);
  if (!missing.empty()) {
    RemoveResults(out_dir);
    return missing;
  }
  const std::string md = ResultsMarkdown(spec, out_dir), csv = ResultsCsv(spec, out_dir);
  core::WriteFileAtomic(fs::path(out_dir) / "results.md", md);
  core::WriteFileAtomic(fs::path(out_dir) / "results.csv", csv);
  return {};
}

}  // namespace lagr::sweep
