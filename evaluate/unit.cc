#include "evaluate/unit.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/format.h"
#include "core/rng.h"

namespace lagr::evaluate {
namespace fs = std::filesystem;

std::string UnitId(const Unit& u) {
  char b[32];
  std::snprintf(b, sizeof b, "seed%03d", u.seed);
  return u.variant + "/" + b;
}

fs::path UnitDir(const fs::path& out, const Unit& u) { return out / UnitId(u); }

std::string ResultText(const Metrics& m) {
  std::string s;
  for (const auto& [k, v] : m) {
    if (k.find_first_of("\t\n") != std::string::npos ||
        v.find_first_of("\t\n") != std::string::npos)
      throw std::logic_error("metric " + k + ": a tab or newline in its name or value");
    s += k + "\t" + v + "\n";
  }
  return s;
}

Metrics ParseResult(const std::string& text, const std::string& file) {
  Metrics m;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t tab = line.find('\t');
    if (tab == std::string::npos || tab == 0)
      throw std::runtime_error(file + ":" + std::to_string(n) +
                               ": error: expected 'metric<TAB>value'");
    m.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return m;
}

namespace {

std::string Marker(const std::string& id, const std::string& config_hash,
                   const std::string& result) {
  return "{\"unit\": \"" + id + "\", \"config\": \"" + config_hash + "\", \"result\": \"" +
         core::Hex64(core::HashName(result)) + "\"}\n";
}

}  // namespace

void WriteUnitResult(const fs::path& dir, const std::string& id, const std::string& config_hash,
                     const Metrics& m) {
  const std::string text = ResultText(m);
  core::WriteFileAtomic(dir / "result.txt", text);
  core::WriteFileAtomic(dir / "done.json", Marker(id, config_hash, text));
}

std::string UnitNotDone(const fs::path& dir, const std::string& id,
                        const std::string& config_hash) {
  if (!fs::exists(dir / "done.json")) return "no completion marker";
  const std::string marker = core::ReadFileBytes(dir / "done.json");
  const std::string result = core::ReadFileBytes(dir / "result.txt");
  if (marker == Marker(id, config_hash, result)) return "";
  if (marker.find("\"config\": \"" + config_hash + "\"") == std::string::npos)
    return "its configuration changed";
  return "completion marker corrupt or not matching result.txt";
}

Metrics ReadUnitResult(const fs::path& dir) {
  const fs::path p = dir / "result.txt";
  return ParseResult(core::ReadFileBytes(p), p.string());
}

}  // namespace lagr::evaluate
