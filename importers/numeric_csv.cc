#include "importers/numeric_csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "core/format.h"

namespace lagr::importers {
namespace {

[[noreturn]] void Fail(const std::string& path, int line, int col, const std::string& msg) {
  std::string where = path;
  if (line > 0) where += ":" + std::to_string(line);
  if (line > 0 && col > 0) where += ":" + std::to_string(col);
  throw ImportError(where + ": error: " + msg);
}

// Splits at commas; a trailing "\r" (Windows line ends) is dropped first.
std::vector<std::string> Split(std::string line, std::vector<int>* starts) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> f;
  size_t b = 0;
  for (;;) {
    const size_t e = line.find(',', b);
    if (starts) starts->push_back(static_cast<int>(b) + 1);
    f.push_back(line.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return f;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

NumericTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, 0, "cannot open file");
  NumericTable t;
  t.path = path;
  t.columns = required;
  std::string line;
  if (!std::getline(in, line) || line.empty() || line == "\r")
    Fail(path, 1, 0, "file is empty (expected a header with columns " + Join(required) + ")");
  const std::vector<std::string> header = Split(line, nullptr);
  std::vector<size_t> index;
  for (const std::string& name : required) {
    size_t i = 0;
    while (i < header.size() && header[i] != name) ++i;
    if (i == header.size()) {
      std::string h = line;
      if (!h.empty() && h.back() == '\r') h.pop_back();
      Fail(path, 1, 0, "missing column '" + name + "' (header: " + h + ")");
    }
    index.push_back(i);
  }
  t.col.assign(required.size(), {});
  int n = 1;
  std::vector<int> starts;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line == "\r") continue;
    starts.clear();
    const std::vector<std::string> f = Split(line, &starts);
    if (f.size() != header.size())
      Fail(
          path, n, 0,
          "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(f.size()));
    for (size_t c = 0; c < required.size(); ++c) {
      const std::string& s = f[index[c]];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
        Fail(path, n, starts[index[c]],
             "column '" + required[c] + "': expected a finite number, got '" + s + "'");
      if (c == 0 && !t.line.empty() && !(v > t.col[0].back()))
        Fail(path, n, 0,
             required[0] + " " + core::FormatNumber(v) + " does not increase (previous row, line " +
                 std::to_string(t.line.back()) + ": " + core::FormatNumber(t.col[0].back()) + ")");
      t.col[c].push_back(v);
    }
    t.line.push_back(n);
  }
  if (t.line.empty()) Fail(path, 2, 0, "no data rows");
  return t;
}

}  // namespace lagr::importers
