#include "core/config_io.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace lagr::core {
namespace {

std::string JoinDiagnostics(const std::vector<Diagnostic>& d) {
  std::string s;
  for (size_t i = 0; i < d.size(); ++i) {
    if (i) s += "\n";
    s += d[i].ToString();
  }
  return s;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// YAML 1.2 spells infinity and NaN .inf, -.inf, .nan (strtod does not know these).
bool IsYamlNonFinite(const std::string& s) {
  static const std::set<std::string> kNames = {".nan",  ".NaN",  ".NAN",  ".inf",
                                               ".Inf",  ".INF",  "+.inf", "+.Inf",
                                               "+.INF", "-.inf", "-.Inf", "-.INF"};
  return kNames.count(s) > 0;
}

// Records where each YAML document starts; ignores everything else.
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

std::string Diagnostic::ToString() const {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line << ":" << col;
  s << ": error: ";
  if (!key.empty()) s << key << ": ";
  s << message;
  return s.str();
}

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(JoinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

bool Range::Contains(double x) const {
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  auto num = FormatNumber;
  if (has_lo && has_hi)
    return "must be in " + std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + num(lo);
  if (has_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + num(hi);
  return "";
}

void YamlReader::Error(const YAML::Mark& mark, const std::string& path,
                       const std::string& message) {
  Diagnostic d;
  d.file = file_;
  if (mark.line >= 0) {
    d.line = mark.line + 1;
    d.col = mark.column + 1;
  }
  d.key = path;
  d.message = message;
  diags_.push_back(std::move(d));
}

void YamlReader::ErrorAt(const std::string& path, const std::string& message) {
  // Point at the key when it was written, else at the closest enclosing key that was.
  std::string p = path;
  while (true) {
    auto it = marks_.find(p);
    if (it != marks_.end()) return Error(it->second, path, message);
    const size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p = p.substr(0, cut);
  }
  Error(frames_.empty() ? YAML::Mark() : frames_.front().node.Mark(), path, message);
}

void YamlReader::Require(bool ok, const char* key, const std::string& message) {
  if (ok) return;
  const std::string path = Join(frames_.back().path, key);
  if (FailedAtOrBelow(path)) return;
  ErrorAt(path, message);
}

void YamlReader::Fail(const YAML::Node& n, const std::string& path, const std::string& message) {
  failed_.insert(path);
  // An empty value ("key:" at the end of a line) has its mark at the next token; use the key's.
  if (n.IsNull() && marks_.count(path)) return Error(marks_[path], path, message);
  Error(n.Mark(), path, message);
}

bool YamlReader::FailedAtOrBelow(const std::string& path) const {
  for (auto it = failed_.lower_bound(path); it != failed_.end(); ++it) {
    if (it->compare(0, path.size(), path) != 0) break;
    if (it->size() == path.size() || (*it)[path.size()] == '.' || (*it)[path.size()] == '[')
      return true;
  }
  return false;
}

std::string YamlReader::Describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

void YamlReader::CheckUnknownKeys(const Frame& f) {
  std::set<std::string> seen;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    if (!it->first.IsScalar()) {
      Error(it->first.Mark(), f.path, "keys must be plain names");
      continue;
    }
    const std::string k = it->first.Scalar();
    const std::string path = Join(f.path, k);
    if (!seen.insert(k).second) {
      Error(it->first.Mark(), path, "duplicate key");
      continue;
    }
    if (f.known.count(k)) continue;
    std::string best;
    size_t best_d = 3;
    for (const auto& cand : f.known) {
      const size_t d = EditDistance(k, cand);
      if (d < best_d) best_d = d, best = cand;
    }
    std::string msg = "unknown key";
    if (!best.empty()) {
      msg += " (did you mean '" + best + "'?)";
    } else {
      msg += " (expected one of:";
      const char* sep = " ";
      for (const auto& cand : f.known) msg += sep + cand, sep = ", ";
      msg += ")";
    }
    Error(it->first.Mark(), path, msg);
  }
}

bool YamlReader::ReadNumber(const YAML::Node& n, const std::string& path, double& out,
                            const Meta& meta) {
  if (!n.IsScalar()) {
    Fail(n, path, "expected a number, got " + Describe(n));
    return false;
  }
  const std::string& s = n.Scalar();
  if (IsYamlNonFinite(s)) {
    Fail(n, path, "must be a finite number, got '" + s + "'");
    return false;
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) {
    Fail(n, path, "expected a number, got '" + s + "'");
    return false;
  }
  if (errno == ERANGE && std::isinf(v)) {
    Fail(n, path, "does not fit in a double, got '" + s + "'");
    return false;
  }
  if (!std::isfinite(v)) {
    Fail(n, path, "must be a finite number, got '" + s + "'");
    return false;
  }
  if (!meta.range.Contains(v)) {
    std::ostringstream m;
    m << meta.range.Describe() << ", got " << s;
    if (*meta.unit) m << " " << meta.unit;
    Fail(n, path, m.str());
    return false;
  }
  out = v;
  return true;
}

void YamlReader::ReadValue(const YAML::Node& n, const std::string& path, int& v, const Meta& meta) {
  if (!n.IsScalar()) {
    Fail(n, path, "expected an integer, got " + Describe(n));
    return;
  }
  const std::string& s = n.Scalar();
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || end != s.c_str() + s.size()) {
    Fail(n, path, "expected an integer, got '" + s + "'");
    return;
  }
  const bool too_big =
      errno == ERANGE || x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max();
  if (too_big && meta.range.Describe().empty()) {
    Fail(n, path, "does not fit in a 32-bit integer, got " + s);
    return;
  }
  if (too_big || !meta.range.Contains(static_cast<double>(x))) {
    Fail(n, path, meta.range.Describe() + ", got " + s);
    return;
  }
  v = static_cast<int>(x);
}

void YamlReader::ReadValue(const YAML::Node& n, const std::string& path, uint64_t& v,
                           const Meta& meta) {
  if (!n.IsScalar() || n.Scalar().empty() ||
      n.Scalar().find_first_not_of("0123456789") != std::string::npos) {
    Fail(n, path, "expected a non-negative integer, got " + Describe(n));
    return;
  }
  errno = 0;
  const uint64_t u = std::strtoull(n.Scalar().c_str(), nullptr, 10);
  if (errno == ERANGE) {
    Fail(n, path, "does not fit in a 64-bit integer, got " + n.Scalar());
    return;
  }
  if (!meta.range.Contains(static_cast<double>(u))) {
    Fail(n, path, meta.range.Describe() + ", got " + n.Scalar());
    return;
  }
  v = u;
}

void YamlReader::ReadValue(const YAML::Node& n, const std::string& path, bool& v, const Meta&) {
  bool b;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, b)) {
    Fail(n, path, "expected true or false, got " + Describe(n));
    return;
  }
  v = b;
}

void YamlReader::ReadValue(const YAML::Node& n, const std::string& path, std::string& v,
                           const Meta& meta) {
  if (!n.IsScalar()) {
    Fail(n, path, "expected a string, got " + Describe(n));
    return;
  }
  if (meta.required && n.Scalar().empty()) {
    Fail(n, path, "must not be empty");
    return;
  }
  v = n.Scalar();
}

void YamlWriter::Write(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  std::string t = s.str();
  if (t.find_first_of(".eE") == std::string::npos && t.find("inf") == std::string::npos) t += ".0";
  out_ << t;
}

std::string SchemaWriter::Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void SchemaWriter::Add(const std::string& path, const char* type, const std::string& def,
                       const Meta& m) {
  std::string doc = m.doc;
  std::replace(doc.begin(), doc.end(), '|', '/');
  rows_.push_back("| `" + path + "` | " + type + " | " + (m.required ? "(required)" : def) + " | " +
                  m.unit + " | " + m.range.Describe() + " | " + doc + " |");
}
void SchemaWriter::Row(const std::string& p, double& v, const Meta& m) {
  Add(p, "number", Num(v), m);
}
void SchemaWriter::Row(const std::string& p, int& v, const Meta& m) {
  Add(p, "integer", std::to_string(v), m);
}
void SchemaWriter::Row(const std::string& p, uint64_t& v, const Meta& m) {
  Add(p, "integer", std::to_string(v), m);
}
void SchemaWriter::Row(const std::string& p, bool& v, const Meta& m) {
  Add(p, "bool", v ? "true" : "false", m);
}
void SchemaWriter::Row(const std::string& p, std::string& v, const Meta& m) {
  Add(p, "string", "\"" + v + "\"", m);
}
std::vector<Diagnostic> SortedByPosition(std::vector<Diagnostic> d) {
  std::stable_sort(d.begin(), d.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const int la = a.line > 0 ? a.line : 1 << 30, lb = b.line > 0 ? b.line : 1 << 30;
    return la != lb ? la < lb : a.col < b.col;
  });
  return d;
}

std::string MarkPosition(const std::string& path, const YAML::Mark& m) {
  if (m.line < 0) return path;
  return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string ListEntryPosition(const std::string& path, const std::string& key, size_t n) {
  try {
    const YAML::Node root = LoadYamlFile(path);
    const YAML::Node list = root[key];
    if (list && list.IsSequence() && n < list.size()) return MarkPosition(path, list[n].Mark());
  } catch (const std::exception&) {
  }
  return path;
}

YAML::Node LoadYamlFile(const std::string& path) {
  auto fail = [&path](int line, int col, const std::string& message) {
    throw ConfigError({Diagnostic{path, line, col, "", message}});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(0, 0, "cannot open file: Is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(0, 0, std::string("cannot open file: ") + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  // yaml-cpp stops at a NUL byte with a misleading message; report it plainly.
  if (const size_t nul = text.find('\0'); nul != std::string::npos) {
    const size_t bol = text.rfind('\n', nul);
    fail(1 + static_cast<int>(std::count(text.begin(), text.begin() + nul, '\n')),
         static_cast<int>(nul - (bol == std::string::npos ? 0 : bol + 1)) + 1,
         "file contains a NUL byte (not a text file)");
  }
  YAML::Node root;
  try {
    // Find where the documents start. Not with YAML::LoadAll: yaml-cpp 0.7 loops forever,
    // allocating, on a stray ',' outside a flow collection (e.g. "[a],"): it starts empty
    // documents at the same place again and again.
    DocumentStarts starts;
    std::istringstream in_text(text);
    YAML::Parser parser(in_text);
    for (int i = 0; i < 3 && parser.HandleNextDocument(starts); ++i) {
    }
    for (size_t i = 1; i < starts.marks.size(); ++i) {
      const YAML::Mark& m = starts.marks[i];
      if (m.pos != starts.marks[i - 1].pos) continue;
      const bool inside = m.pos >= 0 && static_cast<size_t>(m.pos) < text.size();
      fail(m.line + 1, m.column + 1,
           "invalid YAML: unexpected " + (inside ? "'" + text.substr(m.pos, 1) + "'" : "end"));
    }
    // A second document would otherwise be silently ignored.
    if (starts.marks.size() > 1)
      fail(starts.marks[1].line + 1, starts.marks[1].column + 1,
           "a scenario file holds one YAML document; found a second one");
    root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    fail(e.mark.line + 1, e.mark.column + 1, "invalid YAML: nested too deeply");
  } catch (const YAML::Exception& e) {
    // yaml-cpp's message for a tab in the indentation is "illegal map value"; name the tab.
    size_t bol = 0;
    for (int l = 0; l < e.mark.line && bol != std::string::npos; ++l) {
      bol = text.find('\n', bol);
      if (bol != std::string::npos) ++bol;
    }
    if (bol != std::string::npos && e.mark.line >= 0) {
      const size_t first = text.find_first_not_of(' ', bol);
      if (first != std::string::npos && text[first] == '\t')
        fail(e.mark.line + 1, static_cast<int>(first - bol) + 1,
             "invalid YAML: tab in indentation (indent with spaces)");
    }
    fail(e.mark.line + 1, e.mark.column + 1, "invalid YAML: " + e.msg);
  }
  if (root.IsNull() || !root.IsDefined()) fail(1, 1, "file is empty (expected a mapping)");
  if (!root.IsMap())
    fail(root.Mark().line + 1, root.Mark().column + 1,
         std::string("expected a mapping at the top level, got ") +
             (root.IsSequence() ? "a list" : "'" + root.Scalar() + "'"));
  return root;
}

}  // namespace lagr::core
