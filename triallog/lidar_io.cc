#include "triallog/lidar_io.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace lagr::triallog {
namespace {

[[noreturn]] void Fail(const std::string& file, int line, const std::string& msg) {
  throw TrialLogError(file + (line > 0 ? ":" + std::to_string(line) : "") + ": error: " + msg);
}

enum class Type { kUchar, kUshort, kUint, kFloat, kDouble };

bool ParseType(const std::string& s, Type* t) {
  static const std::map<std::string, Type> kTypes = {
      {"uchar", Type::kUchar},   {"uint8", Type::kUchar},   {"ushort", Type::kUshort},
      {"uint16", Type::kUshort}, {"uint", Type::kUint},     {"uint32", Type::kUint},
      {"float", Type::kFloat},   {"float32", Type::kFloat}, {"double", Type::kDouble},
      {"float64", Type::kDouble}};
  auto it = kTypes.find(s);
  if (it == kTypes.end()) return false;
  *t = it->second;
  return true;
}
size_t Size(Type t) {
  switch (t) {
    case Type::kUchar:
      return 1;
    case Type::kUshort:
      return 2;
    case Type::kUint:
      return 4;
    case Type::kFloat:
      return 4;
    case Type::kDouble:
      return 8;
  }
  return 0;
}
const char* Name(Type t) {
  switch (t) {
    case Type::kUchar:
      return "uchar";
    case Type::kUshort:
      return "ushort";
    case Type::kUint:
      return "uint";
    case Type::kFloat:
      return "float";
    case Type::kDouble:
      return "double";
  }
  return "?";
}

// What a file may hold: name -> (type, required).
struct Expected {
  const char* name;
  Type type;
  bool required;
};

struct Layout {
  size_t count = 0;
  size_t record = 0;
  std::map<std::string, size_t> offset;  // property -> byte offset in a record
  std::string body;                      // the bytes after end_header
};

Layout ReadLayout(const std::string& path, const std::vector<Expected>& expected) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, 0, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string all = ss.str();
  Layout L;
  size_t pos = 0;
  int line_no = 0;
  auto next_line = [&](std::string* line) {
    const size_t nl = all.find('\n', pos);
    if (nl == std::string::npos) return false;
    *line = all.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string line;
  if (!next_line(&line) || line != "ply") Fail(path, 1, "not a PLY file (expected 'ply')");
  if (!next_line(&line) || line != "format binary_little_endian 1.0")
    Fail(path, line_no, "expected 'format binary_little_endian 1.0', got '" + line + "'");
  bool have_element = false, done = false;
  std::map<std::string, Type> seen;
  while (next_line(&line)) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "comment" || word == "obj_info") continue;
    if (word == "end_header") {
      done = true;
      break;
    }
    if (word == "element") {
      std::string name;
      long long n = -1;
      ls >> name >> n;
      if (have_element)
        Fail(path, line_no, "a second element ('" + name + "'); only 'vertex' is allowed");
      if (name != "vertex" || n < 0 || ls.fail())
        Fail(path, line_no, "expected 'element vertex <count>', got '" + line + "'");
      L.count = static_cast<size_t>(n);
      have_element = true;
      continue;
    }
    if (word == "property") {
      if (!have_element) Fail(path, line_no, "property before 'element vertex'");
      std::string type, name, extra;
      ls >> type >> name;
      if (type == "list") Fail(path, line_no, "list properties are not allowed");
      Type t;
      if (!ParseType(type, &t) || name.empty() || (ls >> extra))
        Fail(path, line_no, "expected 'property <type> <name>', got '" + line + "'");
      const Expected* e = nullptr;
      for (const auto& x : expected)
        if (name == x.name) e = &x;
      if (!e) {
        std::string names;
        for (const auto& x : expected) names += (names.empty() ? "" : ", ") + std::string(x.name);
        Fail(path, line_no, "unknown property '" + name + "' (expected: " + names + ")");
      }
      if (t != e->type)
        Fail(path, line_no, "property '" + name + "' must be " + Name(e->type) + ", got " + type);
      if (!seen.emplace(name, t).second) Fail(path, line_no, "duplicate property '" + name + "'");
      L.offset[name] = L.record;
      L.record += Size(t);
      continue;
    }
    Fail(path, line_no, "unexpected header line '" + line + "'");
  }
  if (!done) Fail(path, line_no, "header has no end_header");
  if (!have_element) Fail(path, line_no, "header has no 'element vertex'");
  for (const auto& x : expected)
    if (x.required && !seen.count(x.name))
      Fail(path, line_no, std::string("missing property '") + x.name + "'");
  const size_t want = L.count * L.record;
  const size_t have = all.size() - pos;
  if (have != want)
    Fail(path, 0,
         "body holds " + std::to_string(have) + " bytes, expected " + std::to_string(want) + " (" +
             std::to_string(L.count) + " vertices of " + std::to_string(L.record) + " bytes)" +
             (have < want ? ": truncated" : ""));
  L.body = all.substr(pos);
  return L;
}

template <class T>
T Get(const Layout& L, size_t i, const char* name, T fallback = T{}) {
  auto it = L.offset.find(name);
  if (it == L.offset.end()) return fallback;
  unsigned char b[sizeof(T)];
  std::memcpy(b, L.body.data() + i * L.record + it->second, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

void CheckFinite(const std::string& path, size_t i, const char* name, double v) {
  if (!std::isfinite(v))
    Fail(path, 0, "vertex " + std::to_string(i) + ": " + name + " is not finite");
}

}  // namespace

std::vector<LidarPoint> ReadLidarPly(const std::string& path) {
  const Layout L = ReadLayout(path, {{"x", Type::kFloat, true},
                                     {"y", Type::kFloat, true},
                                     {"z", Type::kFloat, true},
                                     {"t", Type::kDouble, true},
                                     {"range", Type::kFloat, false},
                                     {"intensity", Type::kFloat, true},
                                     {"return", Type::kUchar, true},
                                     {"returns", Type::kUchar, false},
                                     {"roll", Type::kFloat, true},
                                     {"pitch", Type::kFloat, true},
                                     {"beam", Type::kFloat, true},
                                     {"scan", Type::kUint, false},
                                     {"beam_index", Type::kUshort, false}});
  std::vector<LidarPoint> out(L.count);
  for (size_t i = 0; i < L.count; ++i) {
    LidarPoint& p = out[i];
    p.x = Get<float>(L, i, "x"), p.y = Get<float>(L, i, "y"), p.z = Get<float>(L, i, "z");
    p.t = Get<double>(L, i, "t");
    p.range = Get<float>(L, i, "range");
    p.intensity = Get<float>(L, i, "intensity");
    p.ret = Get<uint8_t>(L, i, "return");
    p.returns = Get<uint8_t>(L, i, "returns");
    p.roll = Get<float>(L, i, "roll"), p.pitch = Get<float>(L, i, "pitch");
    p.beam = Get<float>(L, i, "beam");
    p.scan = Get<uint32_t>(L, i, "scan");
    p.beam_index = Get<uint16_t>(L, i, "beam_index");
    for (auto [name, v] : {std::pair<const char*, double>{"x", p.x},
                           {"y", p.y},
                           {"z", p.z},
                           {"t", p.t},
                           {"range", p.range},
                           {"intensity", p.intensity},
                           {"roll", p.roll},
                           {"pitch", p.pitch},
                           {"beam", p.beam}})
      CheckFinite(path, i, name, v);
    if (p.ret != 1 && p.ret != 2)
      Fail(path, 0,
           "vertex " + std::to_string(i) + ": return must be 1 or 2, got " + std::to_string(p.ret));
  }
  return out;
}

void ReadLidarTruthPly(const std::string& path, std::vector<LidarPoint>* points) {
  const Layout L = ReadLayout(path, {{"class", Type::kUchar, true},
                                     {"part", Type::kUchar, true},
                                     {"object", Type::kUint, true},
                                     {"true_range", Type::kFloat, true},
                                     {"true_x", Type::kFloat, true},
                                     {"true_y", Type::kFloat, true},
                                     {"true_z", Type::kFloat, true}});
  if (L.count != points->size())
    Fail(path, 0,
         "holds the truth of " + std::to_string(L.count) + " points, but its cloud has " +
             std::to_string(points->size()) + " (one vertex per point of the cloud, same order)");
  for (size_t i = 0; i < L.count; ++i) {
    LidarPoint& p = (*points)[i];
    const uint8_t c = Get<uint8_t>(L, i, "class");
    if (c >= kNumClasses)
      Fail(path, 0,
           "vertex " + std::to_string(i) + ": class " + std::to_string(c) +
               " is not a terrain class (0-6)");
    p.cls = c;
    p.part = Get<uint8_t>(L, i, "part");
    if (p.part > 5)
      Fail(path, 0,
           "vertex " + std::to_string(i) + ": part " + std::to_string(p.part) + " is not 0-5");
    p.object = Get<uint32_t>(L, i, "object");
    p.true_range = Get<float>(L, i, "true_range");
    p.true_w = {Get<float>(L, i, "true_x"), Get<float>(L, i, "true_y"), Get<float>(L, i, "true_z")};
    for (auto [name, v] : {std::pair<const char*, double>{"true_range", p.true_range},
                           {"true_x", p.true_w[0]},
                           {"true_y", p.true_w[1]},
                           {"true_z", p.true_w[2]}})
      CheckFinite(path, i, name, v);
  }
}

LidarCloud ReadStopCloud(const std::string& dir, int stop, bool with_truth) {
  LidarCloud c;
  c.stop = stop;
  c.points = ReadLidarPly(LidarPlyPath(dir, stop));
  if (with_truth) ReadLidarTruthPly(LidarTruthPlyPath(dir, stop), &c.points);
  return c;
}

std::string StopCloudFileName(int stop) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "stop_%03d.ply", stop);
  return buf;
}

std::string LidarPlyPath(const std::string& dir, int stop) {
  return dir + "/lidar/" + StopCloudFileName(stop);
}

std::string LidarTruthPlyPath(const std::string& dir, int stop) {
  return dir + "/truth/lidar/" + StopCloudFileName(stop);
}

}  // namespace lagr::triallog
