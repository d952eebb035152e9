#pragma once
// Reflection for configuration structs (Drake-style): each struct lists its fields once in a
// `template <class V> void Visit(V& v)` member, and the same list drives YAML reading with
// file:line:col diagnostics, YAML writing, and the generated reference documentation.
//
//   struct Foo {
//     double mass_kg = 70;
//     template <class V> void Visit(V& v) {
//       v.Field("mass_kg", mass_kg, {"total mass", "kg", Positive()});
//       v.Require(mass_kg < 500, "mass_kg", "must be < 500 for a LAGR-sized robot");
//     }
//   };
//
// Reading rejects unknown keys, duplicate keys, wrong types, non-finite numbers and values
// outside the field's range, and reports every problem (not just the first) as
//   file:line:col: error: key.path: message
#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/enum_names.h"
#include "core/format.h"

namespace lagr::core {

/// One problem found in a configuration file. line and col are 1-based; 0 when unknown.
struct Diagnostic {
  std::string file;
  int line = 0;
  int col = 0;
  std::string key;      ///< dotted key path, e.g. "locale.ground[1].class"; may be empty
  std::string message;  ///< what is wrong and what is expected
  /// "file:line:col: error: key: message" (line/col omitted when unknown).
  std::string ToString() const;
};

/// Thrown when a configuration has problems; what() joins every diagnostic, one per line.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// Closed/open numeric interval a field must lie in.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool Contains(double x) const;
  /// "must be > 0", "must be in [0, 1]", ... ; empty for the unbounded range.
  std::string Describe() const;
};
inline Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
inline Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
inline Range Between(double lo, double hi) { return {lo, hi, false, false}; }
inline Range AtLeast(double lo) {
  return {lo, std::numeric_limits<double>::infinity(), false, false};
}

/// Documentation and constraints of one field.
struct Meta {
  const char* doc = "";
  const char* unit = "";
  Range range{};
  bool required = false;
};

/// A list element type whose given list merges by name with the default list (opt in with
/// `static constexpr bool kMergeByName = true;`, a `name` field and a bool `remove` field): an
/// entry naming a default overrides only the keys it gives, a new name adds an entry, and
/// `remove: true` drops the default of that name. Diagnostics name entries by name
/// ("vehicle.mounts[lidar].pos_m").
template <class T>
concept MergedByName = requires(T t) {
  requires T::kMergeByName;
  t.name;
  t.remove;
};

/// Reads a YAML tree into a config struct, collecting diagnostics.
class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  /// Reads `node` (must be a mapping) into `obj`, checking every field.
  template <class T>
  void ReadRoot(const YAML::Node& node, T& obj) {
    ReadStruct(node, "", obj);
  }

  template <class T>
  void Field(const char* key, T& value, const Meta& meta = {}) {
    Frame& f = frames_.back();
    f.known.insert(key);
    const std::string path = Join(f.path, key);
    YAML::Node child;
    bool found = false;
    if (f.node.IsMap()) {
      for (auto it = f.node.begin(); it != f.node.end(); ++it) {
        if (it->first.IsScalar() && it->first.Scalar() == key) {
          child = it->second;
          marks_[path] = it->first.Mark();
          found = true;
          break;
        }
      }
    }
    if (!found) {
      if (meta.required) {
        Error(f.node.Mark(), path, "required key is missing");
        failed_.insert(path);
      }
      return;
    }
    f.present.insert(key);
    ReadValue(child, path, value, meta);
  }

  /// Records an error on `key` (relative to the current struct) unless `ok`. Skipped when the
  /// value of `key` or of anything below it could not be read (its default would be checked).
  void Require(bool ok, const char* key, const std::string& message);
  /// True when `key` was given in the current mapping.
  bool Given(const char* key) const { return frames_.back().present.count(key) > 0; }

  const std::vector<Diagnostic>& diagnostics() const { return diags_; }
  /// Adds a diagnostic at a YAML mark.
  void Error(const YAML::Mark& mark, const std::string& path, const std::string& message);

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> known;
    std::set<std::string> present;
  };
  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
  void CheckUnknownKeys(const Frame& f);
  void ErrorAt(const std::string& path, const std::string& message);
  // A value that could not be read: reported at the value (at its key when the value is empty)
  // and remembered, so that cross-field checks on it do not report follow-on errors.
  void Fail(const YAML::Node& n, const std::string& path, const std::string& message);
  bool FailedAtOrBelow(const std::string& path) const;
  static std::string Describe(const YAML::Node& n);

  template <class T>
  void ReadStruct(const YAML::Node& node, const std::string& path, T& obj) {
    if (!node.IsMap()) {
      Fail(node, path, "expected a mapping, got " + Describe(node));
      return;
    }
    frames_.push_back(Frame{node, path, {}, {}});
    obj.Visit(*this);
    CheckUnknownKeys(frames_.back());
    frames_.pop_back();
  }

  bool ReadNumber(const YAML::Node& n, const std::string& path, double& out, const Meta& meta);
  void ReadValue(const YAML::Node& n, const std::string& path, double& v, const Meta& meta) {
    ReadNumber(n, path, v, meta);
  }
  void ReadValue(const YAML::Node& n, const std::string& path, int& v, const Meta& meta);
  void ReadValue(const YAML::Node& n, const std::string& path, uint64_t& v, const Meta& meta);
  void ReadValue(const YAML::Node& n, const std::string& path, bool& v, const Meta& meta);
  void ReadValue(const YAML::Node& n, const std::string& path, std::string& v, const Meta& meta);
  template <NamedEnum E>
  void ReadValue(const YAML::Node& n, const std::string& path, E& v, const Meta&) {
    if (!n.IsScalar()) {
      Fail(n, path, std::string("expected a ") + EnumNames<E>::kNoun + " name, got " + Describe(n));
      return;
    }
    const std::optional<E> e = EnumNames<E>::Parse(n.Scalar());
    if (!e) {
      Fail(n, path,
           std::string("unknown ") + EnumNames<E>::kNoun + " '" + n.Scalar() +
               "' (expected one of: " + EnumNames<E>::AllNames() + ")");
      return;
    }
    v = *e;
  }
  template <size_t N>
  void ReadValue(const YAML::Node& n, const std::string& path, std::array<double, N>& v,
                 const Meta& meta) {
    if (!n.IsSequence() || n.size() != N) {
      Fail(n, path,
           "expected a list of " + std::to_string(N) + " numbers, got " +
               (n.IsSequence() ? "a list of " + std::to_string(n.size()) : Describe(n)));
      return;
    }
    for (size_t i = 0; i < N; ++i)
      ReadNumber(n[i], path + "[" + std::to_string(i) + "]", v[i], meta);
  }
  template <class T>
  void ReadValue(const YAML::Node& n, const std::string& path, std::vector<T>& v,
                 const Meta& meta) {
    if (!n.IsSequence()) {
      Fail(n, path, "expected a list, got " + Describe(n));
      return;
    }
    v.clear();
    v.resize(n.size());
    for (size_t i = 0; i < n.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      marks_[p] = n[i].Mark();
      ReadValue(n[i], p, v[i], meta);
    }
  }
  template <MergedByName T>
  void ReadValue(const YAML::Node& n, const std::string& path, std::vector<T>& v,
                 const Meta& meta) {
    if (!n.IsSequence()) {
      Fail(n, path, "expected a list, got " + Describe(n));
      return;
    }
    std::map<std::string, size_t> given;  // name -> index in n
    for (size_t j = 0; j < n.size(); ++j) {
      const YAML::Node name = n[j].IsMap() ? n[j]["name"] : YAML::Node();
      if (!name || !name.IsScalar() || name.Scalar().empty()) {  // reported by the struct
        const std::string p = path + "[" + std::to_string(j) + "]";
        marks_[p] = n[j].Mark();
        T added;
        ReadValue(n[j], p, added, meta);
        continue;
      }
      const std::string p = path + "[" + name.Scalar() + "]";
      if (const auto [it, fresh] = given.emplace(name.Scalar(), j); !fresh) {
        Error(name.Mark(), p + ".name",
              "'" + name.Scalar() + "' is given twice (entries " + std::to_string(it->second) +
                  " and " + std::to_string(j) + " of the list)");
        continue;
      }
      size_t i = 0;
      while (i < v.size() && v[i].name != name.Scalar()) ++i;
      const bool is_default = i < v.size();
      T entry = is_default ? v[i] : T{};
      marks_[p] = n[j].Mark();
      ReadValue(n[j], p, entry, meta);
      if (entry.remove && !is_default)
        Error(n[j]["remove"].Mark(), p + ".remove",
              "there is no default '" + name.Scalar() + "' to remove");
      else if (entry.remove)
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
      else if (is_default)
        v[i] = entry;
      else
        v.push_back(entry);
    }
  }
  template <class T>
  requires requires(T& t, YamlReader& r) { t.Visit(r); }
  void ReadValue(const YAML::Node& n, const std::string& path, T& v, const Meta&) {
    ReadStruct(n, path, v);
  }

  std::string file_;
  std::vector<Frame> frames_;
  std::vector<Diagnostic> diags_;
  std::map<std::string, YAML::Mark> marks_;
  std::set<std::string> failed_;
};

/// Writes a config struct as YAML (every field, defaults included).
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void WriteRoot(T& obj) {
    out_ << YAML::BeginMap;
    obj.Visit(*this);
    out_ << YAML::EndMap;
  }
  template <class T>
  void Field(const char* key, T& value, const Meta& = {}) {
    out_ << YAML::Key << key << YAML::Value;
    Write(value);
  }
  void Require(bool, const char*, const std::string&) {}
  bool Given(const char*) const { return true; }

 private:
  void Write(double v);
  void Write(int v) { out_ << v; }
  void Write(uint64_t v) { out_ << v; }
  void Write(bool v) { out_ << (v ? "true" : "false"); }
  void Write(const std::string& v) { out_ << YAML::DoubleQuoted << v; }
  template <NamedEnum E>
  void Write(E v) {
    out_ << std::string(EnumNames<E>::Name(v));
  }
  template <size_t N>
  void Write(const std::array<double, N>& v) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (double x : v) Write(x);
    out_ << YAML::EndSeq;
  }
  template <class T>
  void Write(std::vector<T>& v) {
    out_ << YAML::BeginSeq;
    for (auto& x : v) Write(x);
    out_ << YAML::EndSeq;
  }
  template <class T>
  requires requires(T& t, YamlWriter& w) { t.Visit(w); }
  void Write(T& v) {
    out_ << YAML::BeginMap;
    v.Visit(*this);
    out_ << YAML::EndMap;
  }
  YAML::Emitter& out_;
};

/// Produces the Markdown reference table of a config struct (key, type, default, unit, doc).
class SchemaWriter {
 public:
  template <class T>
  std::string Document(T& obj) {
    rows_.clear();
    obj.Visit(*this);
    std::string s =
        "| key | type | default | unit | range | meaning |\n|---|---|---|---|---|---|\n";
    for (auto& r : rows_) s += r + "\n";
    return s;
  }
  template <class T>
  void Field(const char* key, T& value, const Meta& meta = {}) {
    const std::string path = prefix_.empty() ? key : prefix_ + "." + key;
    Row(path, value, meta);
  }
  void Require(bool, const char*, const std::string&) {}
  bool Given(const char*) const { return true; }

 private:
  void Add(const std::string& path, const char* type, const std::string& def, const Meta& m);
  void Row(const std::string& p, double& v, const Meta& m);
  void Row(const std::string& p, int& v, const Meta& m);
  void Row(const std::string& p, uint64_t& v, const Meta& m);
  void Row(const std::string& p, bool& v, const Meta& m);
  void Row(const std::string& p, std::string& v, const Meta& m);
  template <NamedEnum E>
  void Row(const std::string& p, E& v, const Meta& m) {
    Add(p, EnumNames<E>::kType, std::string(EnumNames<E>::Name(v)), m);
  }
  template <size_t N>
  void Row(const std::string& p, std::array<double, N>& v, const Meta& m) {
    std::string d = "[";
    for (size_t i = 0; i < N; ++i) d += (i ? ", " : "") + Num(v[i]);
    Add(p, "list of numbers", d + "]", m);
  }
  template <class T>
  void Row(const std::string& p, std::vector<T>& v, const Meta& m) {
    Add(p, "list", std::to_string(v.size()) + " items", m);
    T element = v.empty() ? T{} : v.front();
    if constexpr (requires(T & t, SchemaWriter & w) { t.Visit(w); }) {
      const std::string saved = prefix_;
      prefix_ = p + "[]";
      element.Visit(*this);
      prefix_ = saved;
    }
  }
  template <class T>
  requires requires(T& t, SchemaWriter& w) { t.Visit(w); }
  void Row(const std::string& p, T& v, const Meta&) {
    const std::string saved = prefix_;
    prefix_ = p;
    v.Visit(*this);
    prefix_ = saved;
  }
  static std::string Num(double v);
  std::string prefix_;
  std::vector<std::string> rows_;
};

/// Diagnostics ordered by line and column (stable; unknown positions last).
std::vector<Diagnostic> SortedByPosition(std::vector<Diagnostic> d);

/// Reads and parses a YAML file; throws ConfigError for a missing, empty or malformed file.
YAML::Node LoadYamlFile(const std::string& path);

/// "path:line:col" (1-based) of a node's mark, or `path` alone when the mark is unknown.
std::string MarkPosition(const std::string& path, const YAML::Mark& m);

/// "path:line:col" of the n-th entry of the top-level list `key` of a YAML file, for messages
/// about that entry; `path` alone when the file, the list or the entry cannot be found. Never
/// throws (it serves messages about errors already found).
std::string ListEntryPosition(const std::string& path, const std::string& key, size_t n);

/// Loads `path` into `obj`; throws ConfigError with every problem found.
template <class T>
void LoadConfigFile(const std::string& path, T& obj) {
  YAML::Node root = LoadYamlFile(path);
  YamlReader reader(path);
  reader.ReadRoot(root, obj);
  if (!reader.diagnostics().empty()) throw ConfigError(SortedByPosition(reader.diagnostics()));
}

/// Emits `obj` as a YAML string.
template <class T>
std::string ToYaml(T obj) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  YamlWriter w(out);
  w.WriteRoot(obj);
  return out.c_str();
}

}  // namespace lagr::core
