// The classifier's model file (DagClassifier::ToYaml / FromYaml): hand-written YAML, read back
// with "source:line:col: error: key: message" diagnostics.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <utility>

#include "core/atomic_file.h"
#include "core/config_io.h"
#include "core/format.h"
#include "perception/classifier.h"
#include "perception/classifier_internal.h"

namespace lagr::perception {

using classifier_detail::Name;
using core::Full;
using triallog::ClassName;
using triallog::TerrainClass;

namespace {

constexpr const char* kFormat = "lagrsim-dag-classifier";
constexpr int kVersion = 1;

// The model text is written by hand (yaml-cpp's emitter tests every scalar with regular
// expressions: seconds for a model of 10^5 numbers); numbers printed by "%.17g" and class names
// are plain YAML scalars.
class Writer {
 public:
  void Line(int indent, const std::string& text) {
    out_.append(indent, ' ');
    out_ += text;
    out_ += '\n';
  }
  static std::string Numbers(const double* v, size_t n) {
    std::string s = "[";
    for (size_t i = 0; i < n; ++i) {
      if (i) s += ", ";
      s += Full(v[i]);
    }
    return s + "]";
  }
  static std::string Numbers(const std::vector<double>& v) { return Numbers(v.data(), v.size()); }
  static std::string Classes(const std::vector<TerrainClass>& cls) {
    std::string s = "[";
    for (size_t i = 0; i < cls.size(); ++i) {
      if (i) s += ", ";
      s += ClassName(cls[i]);
    }
    return s + "]";
  }
  // key: followed by one "- [...]" line per row ("key: []" when there is none).
  void Rows(int indent, const std::string& key, size_t n,
            const std::function<std::string(size_t)>& row) {
    if (n == 0) return Line(indent, key + ": []");
    Line(indent, key + ":");
    for (size_t i = 0; i < n; ++i) Line(indent + 2, "- " + row(i));
  }
  std::string& text() { return out_; }

 private:
  std::string out_;
};

// Reads the model file's YAML with "source:line:col: error: key: message" errors.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key,
                         const std::string& msg) const {
    throw ClassifierFileError(core::MarkPosition(source_, at.Mark()) +
                              ": error: " + (key.empty() ? "" : key + ": ") + msg);
  }

  // Checks that `n` is a map with exactly the keys `keys`.
  void Map(const YAML::Node& n, const std::string& key,
           std::initializer_list<const char*> keys) const {
    if (!n.IsMap()) Fail(n, key, "expected a map");
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      if (std::find_if(keys.begin(), keys.end(), [&](const char* s) { return k == s; }) ==
          keys.end())
        Fail(kv.first, Join(key, k), "unknown key");
    }
    for (const char* k : keys)
      if (!n[k]) Fail(n, Join(key, k), "missing key");
  }
  static std::string Join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

  std::string Scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) Fail(n, key, "expected a scalar");
    return n.Scalar();
  }
  double Number(const YAML::Node& n, const std::string& key) const {
    const std::string s = Scalar(n, key);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || errno == ERANGE)
      Fail(n, key, "expected a finite number, got '" + s + "'");
    return v;
  }
  int64_t Integer(const YAML::Node& n, const std::string& key, int64_t lo, int64_t hi) const {
    const std::string s = Scalar(n, key);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(s.c_str(), &end, 10);
    if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || v < lo || v > hi)
      Fail(n, key,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
               "], got '" + s + "'");
    return v;
  }
  uint64_t Unsigned(const YAML::Node& n, const std::string& key) const {
    const std::string s = Scalar(n, key);
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || s[0] == '-' || end != s.c_str() + s.size() || errno == ERANGE)
      Fail(n, key, "expected an unsigned integer, got '" + s + "'");
    return v;
  }
  TerrainClass Class(const YAML::Node& n, const std::string& key) const {
    const std::string s = Scalar(n, key);
    const auto c = triallog::ParseClass(s);
    if (!c)
      Fail(n, key, "unknown class '" + s + "' (expected one of " + triallog::AllClassNames() + ")");
    return *c;
  }
  void Seq(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence()) Fail(n, key, "expected a sequence");
  }
  std::vector<double> Numbers(const YAML::Node& n, const std::string& key,
                              int64_t size = -1) const {
    Seq(n, key);
    if (size >= 0 && static_cast<int64_t>(n.size()) != size)
      Fail(n, key,
           "expected " + std::to_string(size) + " numbers, got " + std::to_string(n.size()));
    std::vector<double> v;
    v.reserve(n.size());
    for (size_t i = 0; i < n.size(); ++i)
      v.push_back(Number(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::vector<std::vector<double>> Rows(const YAML::Node& n, const std::string& key,
                                        int cols) const {
    Seq(n, key);
    std::vector<std::vector<double>> rows;
    rows.reserve(n.size());
    for (size_t i = 0; i < n.size(); ++i)
      rows.push_back(Numbers(n[i], key + "[" + std::to_string(i) + "]", cols));
    return rows;
  }
  std::vector<TerrainClass> Classes(const YAML::Node& n, const std::string& key) const {
    Seq(n, key);
    std::vector<TerrainClass> v;
    for (size_t i = 0; i < n.size(); ++i)
      v.push_back(Class(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }

 private:
  std::string source_;
};

TrainOptions ReadOptions(const Reader& r, const YAML::Node& n) {
  r.Map(n, "options",
        {"kernel", "balance", "c_grid", "gamma_grid", "folds", "holdout_fraction", "seed", "knn_k",
         "eigen_floor", "svm_tolerance", "kernel_matrix_max_points"});
  TrainOptions o;
  const std::string kernel = r.Scalar(n["kernel"], "options.kernel");
  const auto k = ParseNodeKernel(kernel);
  if (!k)
    r.Fail(n["kernel"], "options.kernel", "unknown kernel '" + kernel + "' (rbf, linear, knn)");
  o.kernel = *k;
  const std::string balance = r.Scalar(n["balance"], "options.balance");
  const auto b = ParseBalanceRule(balance);
  if (!b)
    r.Fail(n["balance"], "options.balance",
           "unknown rule '" + balance + "' (none, smallest-ground, smallest-class)");
  o.balance = *b;
  o.c_grid = r.Numbers(n["c_grid"], "options.c_grid");
  o.gamma_grid = r.Numbers(n["gamma_grid"], "options.gamma_grid");
  const int64_t kMaxInt = std::numeric_limits<int>::max();
  o.folds = static_cast<int>(r.Integer(n["folds"], "options.folds", 2, kMaxInt));
  o.holdout_fraction = r.Number(n["holdout_fraction"], "options.holdout_fraction");
  o.seed = r.Unsigned(n["seed"], "options.seed");
  o.knn_k = static_cast<int>(r.Integer(n["knn_k"], "options.knn_k", 1, kMaxInt));
  o.eigen_floor = r.Number(n["eigen_floor"], "options.eigen_floor");
  o.svm_tolerance = r.Number(n["svm_tolerance"], "options.svm_tolerance");
  o.kernel_matrix_max_points = static_cast<int>(
      r.Integer(n["kernel_matrix_max_points"], "options.kernel_matrix_max_points", 0, kMaxInt));
  o.threads = 0;
  try {
    o.ValidateOrThrow();
  } catch (const std::invalid_argument& e) {
    r.Fail(n, "options", e.what());
  }
  return o;
}

std::unique_ptr<BinaryNode> ReadNode(const Reader& r, const YAML::Node& n, const std::string& key,
                                     int dim, NodeKernel kernel) {
  const bool knn = kernel == NodeKernel::kKnn;
  r.Map(n, key, {"classes", "whitening", knn ? "knn" : "svm"});
  const auto cls = r.Classes(n["classes"], key + ".classes");
  if (cls.size() != 2) r.Fail(n["classes"], key + ".classes", "expected two classes");
  const YAML::Node& wn = n["whitening"];
  const std::string wk = key + ".whitening";
  r.Map(wn, wk, {"mean", "matrix"});
  const std::vector<double> mean = r.Numbers(wn["mean"], wk + ".mean", dim);
  const auto rows = r.Rows(wn["matrix"], wk + ".matrix", dim);
  std::vector<double> flat;
  for (const auto& row : rows) flat.insert(flat.end(), row.begin(), row.end());
  const int out = static_cast<int>(rows.size());
  try {
    Whitening w(mean, std::move(flat), out);
    if (knn) {
      const YAML::Node& kn = n["knn"];
      const std::string kk = key + ".knn";
      r.Map(kn, kk, {"k", "labels", "points"});
      const int k =
          static_cast<int>(r.Integer(kn["k"], kk + ".k", 1, std::numeric_limits<int>::max()));
      auto labels = r.Classes(kn["labels"], kk + ".labels");
      auto points = r.Rows(kn["points"], kk + ".points", out);
      if (labels.size() != points.size())
        r.Fail(kn, kk,
               std::to_string(labels.size()) + " labels for " + std::to_string(points.size()) +
                   " points");
      return std::make_unique<KnnNode>(cls[0], cls[1], std::move(w), k, std::move(points),
                                       std::move(labels));
    }
    const YAML::Node& sn = n["svm"];
    const std::string sk = key + ".svm";
    r.Map(sn, sk, {"kernel", "c", "gamma", "score", "rho", "coefficients", "support_vectors"});
    const std::string kname = r.Scalar(sn["kernel"], sk + ".kernel");
    if (kname != NodeKernelName(kernel))
      r.Fail(sn["kernel"], sk + ".kernel",
             "'" + kname + "' differs from options.kernel '" + std::string(NodeKernelName(kernel)) +
                 "'");
    auto coef = r.Numbers(sn["coefficients"], sk + ".coefficients");
    auto sv = r.Rows(sn["support_vectors"], sk + ".support_vectors", out);
    if (coef.size() != sv.size())
      r.Fail(sn, sk,
             std::to_string(coef.size()) + " coefficients for " + std::to_string(sv.size()) +
                 " support vectors");
    return std::make_unique<SvmNode>(
        cls[0], cls[1], std::move(w), kernel, r.Number(sn["c"], sk + ".c"),
        r.Number(sn["gamma"], sk + ".gamma"), r.Number(sn["rho"], sk + ".rho"), std::move(sv),
        std::move(coef), r.Number(sn["score"], sk + ".score"));
  } catch (const std::invalid_argument& e) {
    r.Fail(n, key, e.what());
  }
}

}  // namespace

std::string DagClassifier::ToYaml() const {
  Writer w;
  w.Line(0, std::string("format: ") + kFormat);
  w.Line(0, "version: " + std::to_string(kVersion));
  w.Line(0, "dim: " + std::to_string(dim_));
  w.Line(0, "classes: " + Writer::Classes(classes_));
  const TrainOptions& o = options_;
  w.Line(0, "options:");
  w.Line(2, "kernel: " + std::string(NodeKernelName(o.kernel)));
  w.Line(2, "balance: " + std::string(BalanceRuleName(o.balance)));
  w.Line(2, "c_grid: " + Writer::Numbers(o.c_grid));
  w.Line(2, "gamma_grid: " + Writer::Numbers(o.gamma_grid));
  w.Line(2, "folds: " + std::to_string(o.folds));
  w.Line(2, "holdout_fraction: " + Full(o.holdout_fraction));
  w.Line(2, "seed: " + std::to_string(o.seed));
  w.Line(2, "knn_k: " + std::to_string(o.knn_k));
  w.Line(2, "eigen_floor: " + Full(o.eigen_floor));
  w.Line(2, "svm_tolerance: " + Full(o.svm_tolerance));
  w.Line(2, "kernel_matrix_max_points: " + std::to_string(o.kernel_matrix_max_points));
  w.Line(0, "nodes:");
  for (const auto& node : nodes_) {
    w.Line(2, "- classes: " + Writer::Classes({node->first(), node->second()}));
    const Whitening& wh = node->whitening();
    w.Line(4, "whitening:");
    w.Line(6, "mean: " + Writer::Numbers(wh.mean()));
    w.Rows(6, "matrix", wh.out_dim(), [&](size_t i) {
      return Writer::Numbers(wh.matrix().data() + i * wh.in_dim(), wh.in_dim());
    });
    if (const auto* s = dynamic_cast<const SvmNode*>(node.get())) {
      w.Line(4, "svm:");
      w.Line(6, "kernel: " + std::string(NodeKernelName(s->kernel())));
      w.Line(6, "c: " + Full(s->c()));
      w.Line(6, "gamma: " + Full(s->gamma()));
      w.Line(6, "score: " + Full(s->score()));
      w.Line(6, "rho: " + Full(s->rho()));
      w.Line(6, "coefficients: " + Writer::Numbers(s->coefficients()));
      w.Rows(6, "support_vectors", s->support_vectors().size(),
             [&](size_t i) { return Writer::Numbers(s->support_vectors()[i]); });
    } else {
      const auto& k = dynamic_cast<const KnnNode&>(*node);
      w.Line(4, "knn:");
      w.Line(6, "k: " + std::to_string(k.k()));
      w.Line(6, "labels: " + Writer::Classes(k.labels()));
      w.Rows(6, "points", k.points().size(),
             [&](size_t i) { return Writer::Numbers(k.points()[i]); });
    }
  }
  return std::move(w.text());
}

void DagClassifier::Save(const std::string& path) const {
  // Unlike WriteFileAtomic, a model is never written into a folder that does not exist yet.
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw ClassifierFileError(path + ": error: cannot write the classifier: no folder " +
                              parent.string());
  try {
    core::WriteFileAtomic(path, ToYaml());
  } catch (const core::IoError& e) {
    throw ClassifierFileError(path + ": error: cannot write the classifier (" + e.what() + ")");
  }
}

DagClassifier DagClassifier::FromYaml(const std::string& text, const std::string& source) {
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ClassifierFileError(core::MarkPosition(source, e.mark) +
                              ": error: invalid YAML: " + e.msg);
  }
  r.Map(root, "", {"format", "version", "dim", "classes", "options", "nodes"});
  if (r.Scalar(root["format"], "format") != kFormat)
    r.Fail(root["format"], "format", std::string("expected '") + kFormat + "'");
  r.Integer(root["version"], "version", kVersion, kVersion);
  const int dim =
      static_cast<int>(r.Integer(root["dim"], "dim", 1, std::numeric_limits<int>::max()));
  auto classes = r.Classes(root["classes"], "classes");
  if (classes.size() < 2) r.Fail(root["classes"], "classes", "expected at least 2 classes");
  for (size_t i = 1; i < classes.size(); ++i)
    if (!(classes[i - 1] < classes[i]))
      r.Fail(root["classes"], "classes", "classes must be sorted and distinct");
  TrainOptions options = ReadOptions(r, root["options"]);
  const YAML::Node nn = root["nodes"];
  r.Seq(nn, "nodes");
  const size_t nc = classes.size();
  if (nn.size() != nc * (nc - 1) / 2)
    r.Fail(nn, "nodes",
           "expected " + std::to_string(nc * (nc - 1) / 2) + " nodes for " + std::to_string(nc) +
               " classes, got " + std::to_string(nn.size()));
  std::vector<std::unique_ptr<BinaryNode>> nodes;
  size_t m = 0;
  for (size_t i = 0; i < nc; ++i)
    for (size_t j = i + 1; j < nc; ++j, ++m) {
      const std::string key = "nodes[" + std::to_string(m) + "]";
      auto node = ReadNode(r, nn[m], key, dim, options.kernel);
      if (node->first() != classes[i] || node->second() != classes[j])
        r.Fail(nn[m]["classes"], key + ".classes",
               "expected [" + Name(classes[i]) + ", " + Name(classes[j]) + "]");
      nodes.push_back(std::move(node));
    }
  try {
    return DagClassifier(std::move(classes), dim, std::move(options), std::move(nodes));
  } catch (const std::invalid_argument& e) {
    r.Fail(root, "", e.what());
  }
}

DagClassifier DagClassifier::Load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ClassifierFileError(path + ": error: cannot read: " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ClassifierFileError(path + ": error: cannot read");
  return FromYaml(ss.str(), path);
}

}  // namespace lagr::perception
