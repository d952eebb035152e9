#include "sweep/spec.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/atomic_file.h"
#include "core/executable.h"
#include "core/format.h"
#include "core/rng.h"
#include "perception/experiment_suite.h"
#include "scenarios/scenario.h"

namespace lagr::sweep {
namespace fs = std::filesystem;
namespace {

using core::Diagnostic;

// A value of the spec for one key, with where it was written.
struct RawOverride {
  std::string key;
  YAML::Node value;
  YAML::Mark key_mark, value_mark;
  std::string spec_key;      ///< "grid.trial.speed_mps[1]", "points[0].trial.speed_mps"
  std::string key_spec_key;  ///< the key's own: "grid.trial.speed_mps"
};

Diagnostic At(const std::string& file, const YAML::Mark& m, const std::string& key,
              const std::string& msg) {
  Diagnostic d{file, 0, 0, key, msg};
  if (m.line >= 0) d.line = m.line + 1, d.col = m.column + 1;
  return d;
}

// "a.b[2].c": names of letters, digits, '_' and '-', each with optional [index]es.
bool ValidKeyPath(const std::string& k) {
  if (k.empty()) return false;
  bool need_name = true;
  for (size_t i = 0; i < k.size(); ++i) {
    const char c = k[i];
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') {
      need_name = false;
    } else if (c == '.' && !need_name) {
      need_name = true;
    } else if (c == '[' && !need_name) {
      const size_t close = k.find(']', i);
      if (close == std::string::npos || close == i + 1) return false;
      for (size_t j = i + 1; j < close; ++j)
        if (!std::isdigit(static_cast<unsigned char>(k[j]))) return false;
      i = close;
    } else {
      return false;
    }
  }
  return !need_name;
}

std::string FlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

// Checks one key of the grid or of a point; returns false (with a diagnostic) when it is bad.
bool CheckKey(const std::string& file, const YAML::Node& key, const std::string& spec_key,
              std::vector<Diagnostic>& diags) {
  if (!key.IsScalar() || !ValidKeyPath(key.Scalar())) {
    diags.push_back(At(file, key.Mark(), spec_key,
                       "expected a scenario key path like trial.speed_mps or "
                       "vehicle.mounts[2].pos_m"));
    return false;
  }
  if (key.Scalar() == "seed") {
    diags.push_back(At(file, key.Mark(), spec_key, "give the seeds in 'seeds:', not as a key"));
    return false;
  }
  return true;
}

bool SeenKey(std::set<std::string>& seen, const std::string& file, const YAML::Node& key,
             const std::string& spec_key, std::vector<Diagnostic>& diags) {
  if (seen.insert(key.Scalar()).second) return false;
  diags.push_back(At(file, key.Mark(), spec_key, "duplicate key"));
  return true;
}

// grid: {key: [values...], ...} -> one list of candidate overrides per key.
std::vector<std::vector<RawOverride>> ParseGrid(const std::string& file, const YAML::Node& grid,
                                                std::vector<Diagnostic>& diags) {
  std::vector<std::vector<RawOverride>> axes;
  if (!grid.IsMap() || grid.size() == 0) {
    diags.push_back(At(file, grid.Mark(), "grid", "expected a mapping of scenario keys to lists"));
    return axes;
  }
  std::set<std::string> seen;
  for (auto it = grid.begin(); it != grid.end(); ++it) {
    const std::string sk = "grid." + (it->first.IsScalar() ? it->first.Scalar() : "?");
    if (!CheckKey(file, it->first, sk, diags) || SeenKey(seen, file, it->first, sk, diags))
      continue;
    if (!it->second.IsSequence() || it->second.size() == 0) {
      diags.push_back(At(file, it->second.Mark(), sk, "expected a non-empty list of values"));
      continue;
    }
    std::vector<RawOverride> axis;
    for (size_t i = 0; i < it->second.size(); ++i)
      axis.push_back({it->first.Scalar(), it->second[i], it->first.Mark(), it->second[i].Mark(),
                      sk + "[" + std::to_string(i) + "]", sk});
    axes.push_back(axis);
  }
  return axes;
}

// points: [{key: value, ...}, ...] -> one list of overrides per point.
std::vector<std::vector<RawOverride>> ParsePoints(const std::string& file, const YAML::Node& pts,
                                                  std::vector<Diagnostic>& diags) {
  std::vector<std::vector<RawOverride>> out;
  if (!pts.IsSequence() || pts.size() == 0) {
    diags.push_back(At(file, pts.Mark(), "points", "expected a non-empty list of mappings"));
    return out;
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    const std::string pk = "points[" + std::to_string(i) + "]";
    if (!pts[i].IsMap() || pts[i].size() == 0) {
      diags.push_back(At(file, pts[i].Mark(), pk, "expected a mapping of scenario keys to values"));
      continue;
    }
    std::vector<RawOverride> point;
    std::set<std::string> seen;
    for (auto it = pts[i].begin(); it != pts[i].end(); ++it) {
      const std::string sk = pk + "." + (it->first.IsScalar() ? it->first.Scalar() : "?");
      if (!CheckKey(file, it->first, sk, diags) || SeenKey(seen, file, it->first, sk, diags))
        continue;
      point.push_back(
          {it->first.Scalar(), it->second, it->first.Mark(), it->second.Mark(), sk, sk});
    }
    out.push_back(point);
  }
  return out;
}

// Every combination of the grid's axes, the first axis varying slowest.
std::vector<std::vector<RawOverride>> Combine(const std::vector<std::vector<RawOverride>>& axes) {
  std::vector<std::vector<RawOverride>> out{{}};
  for (const auto& axis : axes) {
    std::vector<std::vector<RawOverride>> next;
    for (const auto& prefix : out)
      for (const auto& v : axis) {
        next.push_back(prefix);
        next.back().push_back(v);
      }
    out = next;
  }
  return out;
}

struct Segment {
  std::string name;  ///< a mapping key, or empty for an index
  size_t index = 0;
};

std::vector<Segment> SplitPath(const std::string& key) {
  std::vector<Segment> segs;
  std::string name;
  for (size_t i = 0; i < key.size(); ++i) {
    if (key[i] == '.' || key[i] == '[') {
      if (!name.empty()) segs.push_back({name, 0});
      name.clear();
      if (key[i] == '[') {
        const size_t close = key.find(']', i);
        segs.push_back({"", static_cast<size_t>(std::stoull(key.substr(i + 1, close - i - 1)))});
        i = close;
      }
    } else {
      name += key[i];
    }
  }
  if (!name.empty()) segs.push_back({name, 0});
  return segs;
}

// Sets `key` of the scenario tree to `value`; returns why it cannot ("" when it could). A missing
// mapping key is created, so that the scenario loader names it as unknown.
std::string Apply(YAML::Node root, const std::string& key, const YAML::Node& value) {
  const std::vector<Segment> segs = SplitPath(key);
  YAML::Node cur = root;
  std::string at;  // the path walked so far
  for (size_t s = 0; s < segs.size(); ++s) {
    const Segment& g = segs[s];
    const bool last = s + 1 == segs.size();
    YAML::Node next;
    if (g.name.empty()) {
      if (!cur.IsSequence()) return "'" + at + "' is not a list";
      if (g.index >= cur.size())
        return "index " + std::to_string(g.index) + " is out of range: '" + at + "' has " +
               std::to_string(cur.size()) + " items";
      if (last) {
        cur[g.index] = YAML::Clone(value);
        return "";
      }
      next.reset(cur[g.index]);
      at += "[" + std::to_string(g.index) + "]";
    } else {
      if (!cur.IsMap()) return "'" + at + "' is not a mapping";
      if (last) {
        cur[g.name] = YAML::Clone(value);
        return "";
      }
      if (!cur[g.name].IsDefined()) cur[g.name] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[g.name]);
      at += (at.empty() ? "" : ".") + g.name;
    }
    cur.reset(next);
  }
  return "";
}

bool Below(const std::string& k, const std::string& base) {
  return k == base || k.rfind(base + ".", 0) == 0 || k.rfind(base + "[", 0) == 0;
}

// A problem the scenario loader found in a point, placed at the spec's override it comes from: a
// problem at or below the override's key at its value, one above it (an unknown key on the way)
// at its key, anything else (a check across keys) at the grid or point list, naming the point.
// Where the grid or the point list starts (problems of a whole combination go there).
struct Section {
  std::string key;
  YAML::Mark mark;
};

Diagnostic Place(const std::string& file, const Diagnostic& d, const std::vector<RawOverride>& ov,
                 const std::string& point_id, const Section& section) {
  const std::string what = (d.key.empty() ? "" : d.key + ": ") + d.message;
  const bool unknown = d.message.rfind("unknown key", 0) == 0;
  for (const auto& o : ov)
    if (!d.key.empty() && Below(d.key, o.key)) {
      if (unknown && d.key == o.key) return At(file, o.key_mark, o.key_spec_key, what);
      return At(file, o.value_mark, o.spec_key, what);
    }
  for (const auto& o : ov)
    if (!d.key.empty() && Below(o.key, d.key)) return At(file, o.key_mark, o.key_spec_key, what);
  std::string combo;
  for (const auto& o : ov) {
    combo += combo.empty() ? " (" : ", ";
    combo += o.key + "=" + FlowText(o.value);
  }
  if (!combo.empty()) combo += ")";
  return At(file, section.mark, section.key, "point " + point_id + combo + ": " + what);
}

// A temporary folder for the points' scenario files while they are checked.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> n{0};
    path_ = fs::temp_directory_path() /
            ("lagrsim-sweep-" + std::to_string(::getpid()) + "-" + std::to_string(n++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// What a point is built from.
struct Base {
  std::string yaml;         ///< the base scenario, every field, its suite an absolute path
  std::string suite_bytes;  ///< its sensor suite file (for the points' hash)
};

Base LoadBase(const std::string& base_file) {
  scenarios::Scenario s = scenarios::LoadScenario(base_file);
  Base b;
  const std::string sp = scenarios::ResolveSuitePath(base_file, s.suite);
  if (!sp.empty()) {
    s.suite = fs::absolute(sp).lexically_normal().string();
    b.suite_bytes = core::ReadFileBytes(s.suite);
  }
  b.yaml = scenarios::ScenarioToYaml(s);
  return b;
}

}  // namespace
}  // namespace lagr::sweep

namespace lagr::sweep {
namespace {

// Resolves the base (a scenario file or a regression-suite case) into `spec`; problems of the
// spec's own keys go to `diags`.
void ResolveBase(const std::string& path, const YAML::Node& root, const SpecFields& f,
                 SweepSpec& spec, std::vector<Diagnostic>& diags) {
  std::string dir = fs::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  spec.seeds = f.seeds;
  spec.metrics = f.metrics;
  if (!f.has_case) {
    spec.base_file = perception::ResolveRelative(dir, f.scenario);
    if (!perception::PathExists(spec.base_file))
      diags.push_back(At(path, root["scenario"].Mark(), "scenario",
                         "scenario file '" + f.scenario + "' not found relative to the spec"));
    return;
  }
  const std::string suite = perception::ResolveRelative(dir, f.case_ref.suite);
  if (!perception::PathExists(suite)) {
    diags.push_back(
        At(path, root["case"]["suite"].Mark(), "case.suite",
           "regression suite '" + f.case_ref.suite + "' not found relative to the spec"));
    return;
  }
  const regress::RegressionSuite rs = regress::LoadRegressionSuite(suite);
  std::string names;
  for (const auto& c : rs.cases) {
    names += (names.empty() ? "" : ", ") + c.name;
    if (c.name != f.case_ref.name) continue;
    if (c.scenario.empty()) {
      diags.push_back(At(path, root["case"]["name"].Mark(), "case.name",
                         "case '" + c.name + "' measures a log; a sweep needs a scenario case"));
      return;
    }
    spec.base_file = c.scenario;
    spec.no_extero = spec.no_extero || c.no_extero;
    if (!f.has_seeds) spec.seeds = c.seeds;
    if (!f.has_metrics)
      for (const auto& e : c.expect)
        if (std::find(spec.metrics.begin(), spec.metrics.end(), e.metric) == spec.metrics.end())
          spec.metrics.push_back(e.metric);
    return;
  }
  diags.push_back(
      At(path, root["case"]["name"].Mark(), "case.name",
         "no case '" + f.case_ref.name + "' in " + f.case_ref.suite + " (cases: " + names + ")"));
}

// The combinations of overrides the spec asks for (one empty combination without grid/points).
std::vector<std::vector<RawOverride>> Combinations(const std::string& path, const YAML::Node& grid,
                                                   const YAML::Node& points,
                                                   std::vector<Diagnostic>& diags) {
  if (grid.IsDefined() && points.IsDefined())
    diags.push_back(At(path, points.Mark(), "points", "give 'grid' or 'points', not both"));
  if (grid.IsDefined()) return Combine(ParseGrid(path, grid, diags));
  if (points.IsDefined()) return ParsePoints(path, points, diags);
  return {{}};
}

// Builds one point's scenario text; problems go to `diags` at the spec's lines.
std::string BuildPoint(const std::string& path, const Base& base,
                       const std::vector<RawOverride>& ov, uint64_t seed, const SweepSpec& spec,
                       const std::string& id, const Section& section, bool check,
                       const fs::path& tmp, std::vector<Diagnostic>& diags) {
  YAML::Node root = YAML::Load(base.yaml);
  if (spec.no_extero) {
    root["lidar"]["enabled"] = false;
    root["cameras"]["enabled"] = false;
  }
  bool ok = true;
  for (const auto& o : ov)
    if (const std::string err = Apply(root, o.key, o.value); !err.empty()) {
      diags.push_back(At(path, o.key_mark, o.key_spec_key, err));
      ok = false;
    }
  root["seed"] = seed;
  YAML::Emitter e;
  e << root;
  const std::string text = std::string(e.c_str()) + "\n";
  if (!ok || !check) return text;
  const fs::path file = tmp / (id + ".yaml");
  std::ofstream(file) << text;
  try {
    scenarios::LoadScenario(file.string());
  } catch (const core::ConfigError& err) {
    for (const auto& d : err.diagnostics()) diags.push_back(Place(path, d, ov, id, section));
  }
  return text;
}

// Every combination x seed as a point of `spec`, its scenario built (and checked, all or `only`).
void MakePoints(const std::string& path, const std::vector<std::vector<RawOverride>>& combos,
                const Section& section, std::optional<size_t> only, SweepSpec& spec,
                std::vector<Diagnostic>& diags) {
  const Base base = LoadBase(spec.base_file);
  const size_t n = combos.size() * spec.seeds.size();
  const int width = std::max<int>(3, static_cast<int>(std::to_string(n - 1).size()));
  const TempDir tmp;
  std::string metrics;
  for (const auto& m : spec.metrics) metrics += m + "\n";
  const std::string simulator = core::ExecutableIdentity();  // a rebuilt simulator redoes points
  std::set<std::string> seen;  // one diagnostic for a bad value shared by many points
  for (const auto& combo : combos)
    for (uint64_t seed : spec.seeds) {
      Point p;
      char id[32];
      std::snprintf(id, sizeof id, "p%0*zu", width, spec.points.size());
      p.id = id;
      p.seed = seed;
      for (const auto& o : combo) {
        p.overrides.push_back({o.key, FlowText(o.value)});
        if (std::find(spec.keys.begin(), spec.keys.end(), o.key) == spec.keys.end())
          spec.keys.push_back(o.key);
      }
      std::vector<Diagnostic> d;
      const bool check = !only || *only == spec.points.size();
      p.scenario_yaml =
          BuildPoint(path, base, combo, seed, spec, p.id, section, check, tmp.path(), d);
      for (const auto& x : d)
        if (seen.insert(x.ToString()).second) diags.push_back(x);
      p.hash = core::Hex64(core::HashName(
          p.scenario_yaml + "\n--suite--\n" + base.suite_bytes + "\n--metrics--\n" + metrics +
          (spec.keep_logs ? "keep_logs\n" : "") + "\n--simulator--\n" + simulator));
      spec.points.push_back(p);
    }
}

}  // namespace

SweepSpec LoadSweepSpec(const std::string& path, std::optional<size_t> only) {
  YAML::Node root = core::LoadYamlFile(path);
  YAML::Node grid, points;
  if (root.IsMap()) {
    grid.reset(root["grid"]);
    points.reset(root["points"]);
    root.remove("grid");
    root.remove("points");
  }
  SpecFields f;
  core::YamlReader reader(path);
  reader.ReadRoot(root, f);
  std::vector<Diagnostic> diags = reader.diagnostics();
  const auto combos = Combinations(path, grid, points, diags);
  SweepSpec spec;
  spec.name = f.name;
  spec.file = path;
  spec.no_extero = f.no_extero;
  spec.keep_logs = f.keep_logs;
  if (diags.empty()) ResolveBase(path, root, f, spec, diags);
  if (!diags.empty()) throw core::ConfigError(core::SortedByPosition(diags));
  const Section section = grid.IsDefined()     ? Section{"grid", grid.Mark()}
                          : points.IsDefined() ? Section{"points", points.Mark()}
                                               : Section{"", YAML::Mark::null_mark()};
  std::vector<Diagnostic> point_diags;
  MakePoints(path, combos, section, only, spec, point_diags);
  if (!point_diags.empty()) throw core::ConfigError(core::SortedByPosition(point_diags));
  return spec;
}

}  // namespace lagr::sweep
