#include "perception/classifier.h"

#include <libsvm/svm.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>
#include <utility>

#include "core/rng.h"

namespace lagr::perception {
namespace {

using scenarios::ClassName;
using scenarios::kNumClasses;
using core::Rng;
using scenarios::TerrainClass;

int Idx(TerrainClass c) { return static_cast<int>(c); }
bool ValidClass(TerrainClass c) { return Idx(c) >= 0 && Idx(c) < kNumClasses; }
std::string Name(TerrainClass c) {
  return ValidClass(c) ? std::string(ClassName(c)) : "class " + std::to_string(Idx(c));
}

std::string Full(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// Runs fn(task, worker) for task = 0..n-1 on up to `threads` workers (worker in
// [0, threads)); tasks are claimed in index order. Rethrows the exception of the lowest failing
// task (the one a sequential run would throw).
void ParallelFor(int64_t n, int threads, const std::function<void(int64_t, int)>& fn) {
  const int t = static_cast<int>(std::min<int64_t>(std::max(threads, 1), n));
  if (t <= 1) {
    for (int64_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<int64_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  int64_t err_index = n;
  std::exception_ptr err;
  auto work = [&](int worker) {
    for (;;) {
      if (failed.load()) return;
      const int64_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        fn(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (i < err_index) err_index = i, err = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (int i = 1; i < t; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& th : pool) th.join();
  if (err) std::rethrow_exception(err);
}

double SqDist(const double* a, const double* b, int k) {
  double s = 0;
  for (int i = 0; i < k; ++i) {
    const double d = a[i] - b[i];
    s += d * d;
  }
  return s;
}
double Dot(const double* a, const double* b, int k) {
  double s = 0;
  for (int i = 0; i < k; ++i) s += a[i] * b[i];
  return s;
}
// e^x for x <= 0 (below -708, e^-708): Cody-Waite reduction by ln 2 and a degree-13 Taylor
// polynomial on |r| <= ln(2) / 2 (truncation error < 5e-18, a few ulp in all). Branch-free, so
// loops over it vectorise, and the same on every CPU (libm picks an FMA or a plain variant at run
// time), so training and prediction evaluate the very same kernel.
inline double ExpNeg(double x) {
  constexpr double kShift = 0x1.8p52;  // adding it rounds to an integer kept in the low bits
  x = x < -708.0 ? -708.0 : x;
  const double m = x * 1.4426950408889634 + kShift;
  const double kd = m - kShift;
  const double r = (x - kd * 0.693147180369123816490) - kd * 1.90821492927058770002e-10;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  // 2^k from the low bits of m: (k + 1023) << 52, k in [-1022, 1].
  const uint64_t two_k = (std::bit_cast<uint64_t>(m) + 1023) << 52;
  return p * std::bit_cast<double>(two_k);
}

// The kernel of SVM nodes, the same function in training and prediction.
double Kernel(NodeKernel kernel, double gamma, const double* a, const double* b, int k) {
  return kernel == NodeKernel::kRbf ? ExpNeg(-gamma * SqDist(a, b, k)) : Dot(a, b, k);
}

// Squared distances (rbf) or dot products (linear) between point zi and every point
// j = 0..n-1 of a node, from the points stored dimension-major (zt[d * n + j]), into
// out[0..n-1]: the sums of SqDist and Dot in the same order, one point j per vector lane.
void PairRow(NodeKernel kernel, const std::vector<double>& zt, int n, int k, const double* zi,
             double* out) {
  std::fill(out, out + n, 0.0);
  for (int d = 0; d < k; ++d) {
    const double a = zi[d];
    const double* col = &zt[static_cast<size_t>(d) * n];
    if (kernel == NodeKernel::kRbf) {
      for (int j = 0; j < n; ++j) {
        const double t = a - col[j];
        out[j] += t * t;
      }
    } else {
      for (int j = 0; j < n; ++j) out[j] += a * col[j];
    }
  }
}

void CheckFinite(std::span<const double> v, const char* what) {
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": value not finite");
}

// Uniformly random subset of `count` of 0..n-1 without replacement, sorted.
std::vector<int64_t> ChooseSorted(int64_t n, int64_t count, Rng& rng) {
  std::vector<int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  for (int64_t i = 0; i < count; ++i) {
    const int64_t j = i + static_cast<int64_t>(rng.Below(static_cast<uint64_t>(n - i)));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(count);
  std::sort(idx.begin(), idx.end());
  return idx;
}

// Eigen-decomposition of the symmetric k x k matrix a (row-major) by cyclic Jacobi rotations:
// eigenvalues in descending order (ties by index), eigenvectors as the rows of `vectors`.
void SymmetricEigen(std::vector<double> a, int k, std::vector<double>& values,
                    std::vector<double>& vectors) {
  std::vector<double> v(static_cast<size_t>(k) * k, 0.0);
  for (int i = 0; i < k; ++i) v[static_cast<size_t>(i) * k + i] = 1;
  auto A = [&](int i, int j) -> double& { return a[static_cast<size_t>(i) * k + j]; };
  double total = 0;
  for (double x : a) total += x * x;
  for (int sweep = 0; sweep < 100; ++sweep) {
    double off = 0;
    for (int p = 0; p < k; ++p)
      for (int q = p + 1; q < k; ++q) off += A(p, q) * A(p, q);
    if (off <= 1e-30 * total || off == 0) break;
    for (int p = 0; p < k; ++p)
      for (int q = p + 1; q < k; ++q) {
        const double apq = A(p, q);
        if (apq == 0) continue;
        const double theta = (A(q, q) - A(p, p)) / (2 * apq);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const double c = 1 / std::sqrt(t * t + 1), s = t * c;
        for (int r = 0; r < k; ++r) {  // columns p and q
          const double arp = A(r, p), arq = A(r, q);
          A(r, p) = c * arp - s * arq;
          A(r, q) = s * arp + c * arq;
        }
        for (int r = 0; r < k; ++r) {  // rows p and q
          const double apr = A(p, r), aqr = A(q, r);
          A(p, r) = c * apr - s * aqr;
          A(q, r) = s * apr + c * aqr;
        }
        for (int r = 0; r < k; ++r) {
          double* vr = &v[static_cast<size_t>(r) * k];
          const double vp = vr[p], vq = vr[q];
          vr[p] = c * vp - s * vq;
          vr[q] = s * vp + c * vq;
        }
      }
  }
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return A(x, x) > A(y, y); });
  values.resize(k);
  vectors.resize(static_cast<size_t>(k) * k);
  for (int i = 0; i < k; ++i) {
    values[i] = A(order[i], order[i]);
    for (int r = 0; r < k; ++r)
      vectors[static_cast<size_t>(i) * k + r] = v[static_cast<size_t>(r) * k + order[i]];
  }
}

void SilenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function([](const char*) {}); });
}

}  // namespace

// ---- LabelledPoints ----

void LabelledPoints::Add(std::vector<double> point, TerrainClass cls) {
  x.push_back(std::move(point));
  y.push_back(cls);
}

std::array<int64_t, kNumClasses> LabelledPoints::CountByClass() const {
  std::array<int64_t, kNumClasses> n{};
  for (TerrainClass c : y)
    if (ValidClass(c)) ++n[Idx(c)];
  return n;
}

void LabelledPoints::ValidateOrThrow() const {
  auto fail = [](size_t i, const std::string& msg) {
    throw std::invalid_argument("LabelledPoints: point " + std::to_string(i) + ": " + msg);
  };
  if (x.size() != y.size())
    throw std::invalid_argument("LabelledPoints: " + std::to_string(x.size()) +
                                " feature vectors but " + std::to_string(y.size()) + " labels");
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i].empty()) fail(i, "dimension 0");
    if (x[i].size() != x[0].size())
      fail(i, "dimension " + std::to_string(x[i].size()) + ", but point 0 has dimension " +
                  std::to_string(x[0].size()));
    for (size_t j = 0; j < x[i].size(); ++j)
      if (!std::isfinite(x[i][j]))
        fail(i, "component " + std::to_string(j) + " is " + Full(x[i][j]) + " (not finite)");
    if (!ValidClass(y[i])) fail(i, "invalid terrain class " + std::to_string(Idx(y[i])));
  }
}

// ---- balancing ----

std::string_view BalanceRuleName(BalanceRule r) {
  switch (r) {
    case BalanceRule::kNone:
      return "none";
    case BalanceRule::kSmallestGround:
      return "smallest-ground";
    case BalanceRule::kSmallestClass:
      return "smallest-class";
  }
  return "?";
}

std::optional<BalanceRule> ParseBalanceRule(std::string_view name) {
  for (BalanceRule r :
       {BalanceRule::kNone, BalanceRule::kSmallestGround, BalanceRule::kSmallestClass})
    if (BalanceRuleName(r) == name) return r;
  return std::nullopt;
}

int64_t BalancedClassSize(const LabelledPoints& data, BalanceRule rule) {
  if (rule == BalanceRule::kNone) return -1;
  if (data.empty()) throw std::invalid_argument("Balance: no data points");
  const auto n = data.CountByClass();
  int64_t ground = 0, any = 0;
  for (int c = 0; c < kNumClasses; ++c) {
    if (n[c] == 0) continue;
    if (any == 0 || n[c] < any) any = n[c];
    if (scenarios::IsGround(static_cast<TerrainClass>(c)) && (ground == 0 || n[c] < ground))
      ground = n[c];
  }
  if (any == 0) throw std::invalid_argument("Balance: no point has a valid class");
  return rule == BalanceRule::kSmallestGround && ground > 0 ? ground : any;
}

LabelledPoints ResampleClasses(const LabelledPoints& data, int64_t per_class, uint64_t seed) {
  data.ValidateOrThrow();
  if (per_class < 1)
    throw std::invalid_argument("Balance: points per class must be >= 1, got " +
                                std::to_string(per_class));
  std::array<std::vector<int64_t>, kNumClasses> members;
  for (size_t i = 0; i < data.size(); ++i)
    members[Idx(data.y[i])].push_back(static_cast<int64_t>(i));
  LabelledPoints out;
  for (int c = 0; c < kNumClasses; ++c) {
    const auto& m = members[c];
    const int64_t n = static_cast<int64_t>(m.size());
    if (n == 0) continue;
    Rng rng(seed, "perception.balance", static_cast<uint64_t>(c));
    auto take = [&](int64_t local) { out.Add(data.x[m[local]], data.y[m[local]]); };
    if (n >= per_class) {
      for (int64_t l : ChooseSorted(n, per_class, rng)) take(l);
      continue;
    }
    for (int64_t q = 0; q < per_class / n; ++q)
      for (int64_t l = 0; l < n; ++l) take(l);
    for (int64_t l : ChooseSorted(n, per_class % n, rng)) take(l);
  }
  return out;
}

LabelledPoints Balance(const LabelledPoints& data, BalanceRule rule, uint64_t seed) {
  if (rule == BalanceRule::kNone) {
    data.ValidateOrThrow();
    return data;
  }
  data.ValidateOrThrow();
  return ResampleClasses(data, BalancedClassSize(data, rule), seed);
}

// ---- whitening ----

Whitening::Whitening(std::vector<double> mean, std::vector<double> matrix, int out_dim)
    : mean_(std::move(mean)), matrix_(std::move(matrix)), out_dim_(out_dim) {
  if (out_dim_ < 0 || matrix_.size() != static_cast<size_t>(out_dim_) * mean_.size())
    throw std::invalid_argument("Whitening: matrix has " + std::to_string(matrix_.size()) +
                                " values, expected out_dim " + std::to_string(out_dim_) + " x " +
                                std::to_string(mean_.size()));
  CheckFinite(mean_, "Whitening: mean");
  CheckFinite(matrix_, "Whitening: matrix");
}

Whitening Whitening::Fit(std::span<const std::vector<double>> points, double eigen_floor) {
  if (points.empty()) throw std::invalid_argument("Whitening: no points to fit");
  if (!(eigen_floor > 0 && eigen_floor <= 1))
    throw std::invalid_argument("Whitening: eigen_floor must be in (0, 1], got " +
                                Full(eigen_floor));
  const size_t d = points[0].size();
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].size() != d)
      throw std::invalid_argument("Whitening: point " + std::to_string(i) + " has dimension " +
                                  std::to_string(points[i].size()) + ", expected " +
                                  std::to_string(d));
    CheckFinite(points[i], "Whitening: point");
  }
  const double n = static_cast<double>(points.size());
  std::vector<double> mean(d, 0.0), sd(d, 0.0);
  for (const auto& p : points)
    for (size_t j = 0; j < d; ++j) mean[j] += p[j];
  for (double& m : mean) m /= n;
  for (const auto& p : points)
    for (size_t j = 0; j < d; ++j) sd[j] += (p[j] - mean[j]) * (p[j] - mean[j]);
  std::vector<int> keep;  // non-constant dimensions
  for (size_t j = 0; j < d; ++j) {
    sd[j] = std::sqrt(sd[j] / n);
    if (sd[j] > 1e-12 * std::abs(mean[j])) keep.push_back(static_cast<int>(j));
  }
  const int k = static_cast<int>(keep.size());
  std::vector<double> w(static_cast<size_t>(k) * d, 0.0);
  if (k > 0) {
    std::vector<double> r(static_cast<size_t>(k) * k, 0.0);
    std::vector<double> u(k);
    for (const auto& p : points) {
      for (int a = 0; a < k; ++a) u[a] = (p[keep[a]] - mean[keep[a]]) / sd[keep[a]];
      for (int a = 0; a < k; ++a)
        for (int b = a; b < k; ++b) r[static_cast<size_t>(a) * k + b] += u[a] * u[b];
    }
    for (int a = 0; a < k; ++a)
      for (int b = a; b < k; ++b) {
        r[static_cast<size_t>(a) * k + b] /= n;
        r[static_cast<size_t>(b) * k + a] = r[static_cast<size_t>(a) * k + b];
      }
    std::vector<double> evals, evecs;  // descending eigenvalues; eigenvectors as rows
    SymmetricEigen(std::move(r), k, evals, evecs);
    for (int i = 0; i < k; ++i) {
      const double scale = 1.0 / std::sqrt(std::max(evals[i], eigen_floor));
      for (int a = 0; a < k; ++a)
        w[static_cast<size_t>(i) * d + keep[a]] =
            evecs[static_cast<size_t>(i) * k + a] * scale / sd[keep[a]];
    }
  }
  return Whitening(std::move(mean), std::move(w), k);
}

void Whitening::Apply(const double* x, double* z) const {
  const size_t d = mean_.size();
  for (int i = 0; i < out_dim_; ++i) {
    const double* row = matrix_.data() + static_cast<size_t>(i) * d;
    double s = 0;
    for (size_t j = 0; j < d; ++j) s += row[j] * (x[j] - mean_[j]);
    z[i] = s;
  }
}

std::vector<double> Whitening::Apply(std::span<const double> x) const {
  if (x.size() != mean_.size())
    throw std::invalid_argument("Whitening: point of dimension " + std::to_string(x.size()) +
                                ", expected " + std::to_string(mean_.size()));
  std::vector<double> z(out_dim_);
  Apply(x.data(), z.data());
  return z;
}

// ---- nodes ----

std::string_view NodeKernelName(NodeKernel k) {
  switch (k) {
    case NodeKernel::kRbf:
      return "rbf";
    case NodeKernel::kLinear:
      return "linear";
    case NodeKernel::kKnn:
      return "knn";
  }
  return "?";
}

std::optional<NodeKernel> ParseNodeKernel(std::string_view name) {
  for (NodeKernel k : {NodeKernel::kRbf, NodeKernel::kLinear, NodeKernel::kKnn})
    if (NodeKernelName(k) == name) return k;
  return std::nullopt;
}

BinaryNode::BinaryNode(TerrainClass first, TerrainClass second, Whitening whitening)
    : first_(first), second_(second), whitening_(std::move(whitening)) {
  if (!ValidClass(first) || !ValidClass(second) || Idx(first) >= Idx(second))
    throw std::invalid_argument(
        "BinaryNode: classes must be two valid classes in increasing "
        "order, got " +
        Name(first) + ", " + Name(second));
}

double BinaryNode::Decision(std::span<const double> x) const {
  if (static_cast<int>(x.size()) != whitening_.in_dim())
    throw std::invalid_argument("BinaryNode: point of dimension " + std::to_string(x.size()) +
                                ", expected " + std::to_string(whitening_.in_dim()));
  std::vector<double> z(whitening_.out_dim());
  whitening_.Apply(x.data(), z.data());
  return DecisionWhitened(z.data());
}

TerrainClass BinaryNode::Predict(std::span<const double> x) const {
  return Decision(x) >= 0 ? first_ : second_;
}

SvmNode::SvmNode(TerrainClass first, TerrainClass second, Whitening whitening, NodeKernel kernel,
                 double c, double gamma, double rho,
                 std::vector<std::vector<double>> support_vectors, std::vector<double> coefficients,
                 double score)
    : BinaryNode(first, second, std::move(whitening)),
      kernel_(kernel),
      c_(c),
      gamma_(gamma),
      rho_(rho),
      score_(score),
      sv_(std::move(support_vectors)),
      coef_(std::move(coefficients)) {
  const std::string where = "SvmNode " + Name(first) + "/" + Name(second) + ": ";
  if (kernel_ == NodeKernel::kKnn) throw std::invalid_argument(where + "kernel knn is not an SVM");
  if (!(c_ > 0 && std::isfinite(c_))) throw std::invalid_argument(where + "C must be > 0");
  if (!(std::isfinite(gamma_) && (kernel_ == NodeKernel::kRbf ? gamma_ > 0 : gamma_ >= 0)))
    throw std::invalid_argument(where + "gamma must be > 0 (rbf) or >= 0 (linear)");
  if (!std::isfinite(rho_) || !std::isfinite(score_))
    throw std::invalid_argument(where + "rho and score must be finite");
  if (coef_.size() != sv_.size())
    throw std::invalid_argument(where + std::to_string(coef_.size()) + " coefficients for " +
                                std::to_string(sv_.size()) + " support vectors");
  CheckFinite(coef_, (where + "coefficients").c_str());
  const int k = this->whitening().out_dim();
  for (size_t i = 0; i < sv_.size(); ++i) {
    if (static_cast<int>(sv_[i].size()) != k)
      throw std::invalid_argument(where + "support vector " + std::to_string(i) + " has " +
                                  std::to_string(sv_[i].size()) + " values, expected " +
                                  std::to_string(k));
    CheckFinite(sv_[i], (where + "support vector").c_str());
  }
  if (kernel_ == NodeKernel::kLinear) {
    w_.assign(k, 0.0);
    for (size_t i = 0; i < sv_.size(); ++i)
      for (int j = 0; j < k; ++j) w_[j] += coef_[i] * sv_[i][j];
  }
}

double SvmNode::DecisionWhitened(const double* z) const {
  const int k = whitening().out_dim();
  if (kernel_ == NodeKernel::kLinear) return Dot(w_.data(), z, k) - rho_;
  double s = 0;
  for (size_t i = 0; i < sv_.size(); ++i)
    s += coef_[i] * ExpNeg(-gamma_ * SqDist(sv_[i].data(), z, k));
  return s - rho_;
}

KnnNode::KnnNode(TerrainClass first, TerrainClass second, Whitening whitening, int k,
                 std::vector<std::vector<double>> points, std::vector<TerrainClass> labels)
    : BinaryNode(first, second, std::move(whitening)),
      k_(k),
      points_(std::move(points)),
      labels_(std::move(labels)) {
  const std::string where = "KnnNode " + Name(first) + "/" + Name(second) + ": ";
  if (k_ < 1) throw std::invalid_argument(where + "k must be >= 1");
  if (points_.empty()) throw std::invalid_argument(where + "no points");
  if (labels_.size() != points_.size())
    throw std::invalid_argument(where + std::to_string(labels_.size()) + " labels for " +
                                std::to_string(points_.size()) + " points");
  const int dim = this->whitening().out_dim();
  for (size_t i = 0; i < points_.size(); ++i) {
    if (static_cast<int>(points_[i].size()) != dim)
      throw std::invalid_argument(where + "point " + std::to_string(i) + " has " +
                                  std::to_string(points_[i].size()) + " values, expected " +
                                  std::to_string(dim));
    CheckFinite(points_[i], (where + "point").c_str());
    if (labels_[i] != first && labels_[i] != second)
      throw std::invalid_argument(where + "point " + std::to_string(i) + " has label " +
                                  Name(labels_[i]));
  }
}

double KnnNode::DecisionWhitened(const double* z) const {
  const int dim = whitening().out_dim();
  const size_t k = std::min<size_t>(k_, points_.size());
  // The k nearest by (squared distance, index), kept sorted by insertion.
  std::vector<std::pair<double, size_t>> best;
  best.reserve(k + 1);
  for (size_t i = 0; i < points_.size(); ++i) {
    const double d2 = SqDist(points_[i].data(), z, dim);
    if (best.size() == k && !(d2 < best.back().first)) continue;
    auto pos = std::upper_bound(best.begin(), best.end(), std::make_pair(d2, i));
    best.insert(pos, {d2, i});
    if (best.size() > k) best.pop_back();
  }
  double w1 = 0, w2 = 0;
  const bool exact = best.front().first == 0;
  for (const auto& [d2, i] : best) {
    if (exact && d2 != 0) break;
    const double w = exact ? 1.0 : 1.0 / std::sqrt(d2);
    (labels_[i] == first() ? w1 : w2) += w;
  }
  return (w1 - w2) / (w1 + w2);
}

// ---- options ----

void TrainOptions::ValidateOrThrow() const {
  std::vector<std::string> bad;
  auto grid_ok = [](const std::vector<double>& g) {
    if (g.empty()) return false;
    for (size_t i = 0; i < g.size(); ++i)
      if (!(std::isfinite(g[i]) && g[i] > 0) || (i > 0 && !(g[i] > g[i - 1]))) return false;
    return true;
  };
  if (kernel != NodeKernel::kKnn && !grid_ok(c_grid))
    bad.push_back("c_grid must be non-empty, finite, > 0 and strictly increasing");
  if (kernel == NodeKernel::kRbf && !grid_ok(gamma_grid))
    bad.push_back("gamma_grid must be non-empty, finite, > 0 and strictly increasing");
  if (folds < 2) bad.push_back("folds must be >= 2");
  if (!(holdout_fraction >= 0 && holdout_fraction < 1))
    bad.push_back("holdout_fraction must be in [0, 1) (0: k-fold)");
  if (knn_k < 1) bad.push_back("knn_k must be >= 1");
  if (!(eigen_floor > 0 && eigen_floor <= 1)) bad.push_back("eigen_floor must be in (0, 1]");
  if (!(svm_tolerance > 0 && std::isfinite(svm_tolerance)))
    bad.push_back("svm_tolerance must be > 0");
  if (kernel_matrix_max_points < 0) bad.push_back("kernel_matrix_max_points must be >= 0");
  if (threads < 0) bad.push_back("threads must be >= 0");
  if (bad.empty()) return;
  std::string s = "TrainOptions:";
  for (const auto& b : bad) s += " " + b + ";";
  s.pop_back();
  throw std::invalid_argument(s);
}

// ---- training ----
namespace {

// One libsvm solution, normalised to y = +1 for the node's first class.
struct SvmSolution {
  std::vector<int> sv;  // indices into the problem's rows
  std::vector<double> coef;
  double rho = 0;
  bool any_bounded = false;  // some |coef| reached C
};

SvmSolution SolveSvm(std::vector<svm_node*>& rows, std::vector<double>& y, int kernel_type,
                     double gamma, double c, double eps) {
  svm_problem prob{};
  prob.l = static_cast<int>(rows.size());
  prob.y = y.data();
  prob.x = rows.data();
  svm_parameter p{};
  p.svm_type = C_SVC;
  p.kernel_type = kernel_type;
  p.degree = 3;
  p.gamma = gamma;
  p.coef0 = 0;
  p.cache_size = 64;
  p.eps = eps;
  p.C = c;
  p.nr_weight = 0;
  p.weight_label = nullptr;
  p.weight = nullptr;
  p.nu = 0.5;
  p.p = 0.1;
  p.shrinking = 1;
  p.probability = 0;
  if (const char* err = svm_check_parameter(&prob, &p))
    throw std::logic_error(std::string("classifier: libsvm rejected its parameters: ") + err);
  svm_model* m = svm_train(&prob, &p);
  SvmSolution s;
  const double sign = m->nr_class == 2 && m->label[0] == -1 ? -1.0 : 1.0;
  s.rho = sign * m->rho[0];
  s.sv.resize(m->l);
  s.coef.resize(m->l);
  for (int i = 0; i < m->l; ++i) {
    s.sv[i] = m->sv_indices[i] - 1;
    s.coef[i] = sign * m->sv_coef[0][i];
    if (std::abs(s.coef[i]) >= c * (1 - 1e-12)) s.any_bounded = true;
  }
  svm_free_and_destroy_model(&m);
  return s;
}

struct NodeJob {
  TerrainClass first{}, second{};
  Whitening whitening;
  int n = 0, k = 0;
  std::vector<double> z;   // n x k whitened points, point-major
  std::vector<double> zt;  // the same, dimension-major (k x n)
  std::vector<double> y;   // +1 first, -1 second
  std::vector<TerrainClass> labels;
  std::vector<std::vector<int>> train, test;  // per split, ascending point indices
  int64_t test_first = 0, test_second = 0;    // held-out points per class, pooled over splits
  std::vector<GridCell> cells;                // C-major
  std::vector<int64_t> keys;                  // integer score numerators of the cells
  std::unique_ptr<BinaryNode> node;
  int num_sv = 0;

  const double* point(int i) const { return &z[static_cast<size_t>(i) * k]; }
};

// Memory a worker reuses from task to task (up to 100 MB at 2048 points).
struct Scratch {
  const NodeJob* pairs_of = nullptr;  // the node whose `pairs` are stored
  std::vector<double> pairs;          // n x n squared distances (rbf) or dot products (linear)
  std::vector<double> kernel;         // one row of kernel values
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
};

// The libsvm rows of a node's points, in `scratch`: a precomputed kernel matrix (row i:
// {0, i + 1}, {j + 1, K(i, j)} for every j, {-1}) or the whitened vectors. The distances are
// computed once per node and worker and shared by every gamma.
class SvmRows {
 public:
  SvmRows(Scratch& scratch, NodeKernel kernel, double gamma, const NodeJob& job, bool precompute)
      : s_(scratch) {
    const int n = job.n, k = job.k;
    s_.rows.resize(n);
    if (precompute) {
      if (s_.pairs_of != &job) {
        s_.pairs.resize(static_cast<size_t>(n) * n);
        for (int i = 0; i < n; ++i)
          PairRow(kernel, job.zt, n, k, job.point(i), &s_.pairs[static_cast<size_t>(i) * n]);
        s_.pairs_of = &job;
      }
      w_ = static_cast<size_t>(n) + 2;
      s_.nodes.resize(w_ * n);
      const bool rbf = kernel == NodeKernel::kRbf;
      s_.kernel.resize(n);
      for (int i = 0; i < n; ++i) {
        // K is symmetric: the values left of the diagonal are those of the rows above.
        const double* p = &s_.pairs[static_cast<size_t>(i) * n];
        double* kr = s_.kernel.data();
        for (int j = i; j < n; ++j) kr[j] = rbf ? ExpNeg(-gamma * p[j]) : p[j];
        svm_node* r = &s_.nodes[w_ * i];
        r[0] = {0, static_cast<double>(i + 1)};
        for (int j = 0; j < i; ++j) r[j + 1] = {j + 1, s_.nodes[w_ * j + i + 1].value};
        for (int j = i; j < n; ++j) r[j + 1] = {j + 1, kr[j]};
        r[n + 1] = {-1, 0};
        s_.rows[i] = r;
      }
    } else {
      w_ = static_cast<size_t>(k) + 1;
      s_.nodes.resize(w_ * n);
      for (int i = 0; i < n; ++i) {
        svm_node* r = &s_.nodes[w_ * i];
        for (int j = 0; j < k; ++j) r[j] = {j + 1, job.point(i)[j]};
        r[k] = {-1, 0};
        s_.rows[i] = r;
      }
    }
  }
  svm_node* row(int i) const { return s_.rows[i]; }
  // K(i, j) from the matrix (precomputed only).
  double K(int i, int j) const { return s_.nodes[w_ * i + j + 1].value; }

 private:
  Scratch& s_;
  size_t w_ = 0;
};

int KernelType(NodeKernel k) { return k == NodeKernel::kRbf ? RBF : LINEAR; }

double GammaOf(const TrainOptions& o, int g, int k) {
  return o.kernel == NodeKernel::kRbf ? o.gamma_grid[g] / std::max(k, 1) : 0.0;
}

// Scores every C of gamma_grid[g] (or the single linear column).
void GridColumn(NodeJob& job, int g, const TrainOptions& o, Scratch& scratch) {
  const int num_g = o.kernel == NodeKernel::kRbf ? static_cast<int>(o.gamma_grid.size()) : 1;
  const double gamma = GammaOf(o, g, job.k);
  const bool pre = job.n <= o.kernel_matrix_max_points;
  const SvmRows rows(scratch, o.kernel, gamma, job, pre);
  const int kt = pre ? PRECOMPUTED : KernelType(o.kernel);
  bool same_for_larger_c = false;
  std::vector<svm_node*> x;
  std::vector<double> y;
  for (size_t ci = 0; ci < o.c_grid.size(); ++ci) {
    GridCell& cell = job.cells[ci * num_g + g];
    cell.c = o.c_grid[ci];
    cell.gamma_d = o.kernel == NodeKernel::kRbf ? o.gamma_grid[g] : 0.0;
    cell.gamma = gamma;
    if (same_for_larger_c) {
      const size_t prev = (ci - 1) * num_g + g;
      cell.score = job.cells[prev].score;
      job.keys[ci * num_g + g] = job.keys[prev];
      cell.inferred = true;
      continue;
    }
    int64_t ok_first = 0, ok_second = 0;
    bool any_bounded = false;
    for (size_t s = 0; s < job.train.size(); ++s) {
      x.clear();
      y.clear();
      for (int i : job.train[s]) x.push_back(rows.row(i)), y.push_back(job.y[i]);
      const SvmSolution sol = SolveSvm(x, y, kt, gamma, o.c_grid[ci], o.svm_tolerance);
      any_bounded = any_bounded || sol.any_bounded;
      for (int j : job.test[s]) {
        double dec = -sol.rho;
        for (size_t v = 0; v < sol.sv.size(); ++v) {
          const int p = job.train[s][sol.sv[v]];
          dec += sol.coef[v] *
                 (pre ? rows.K(j, p) : Kernel(o.kernel, gamma, job.point(j), job.point(p), job.k));
        }
        if (job.y[j] > 0 && dec >= 0) ++ok_first;
        if (job.y[j] < 0 && dec < 0) ++ok_second;
      }
    }
    job.keys[ci * num_g + g] = ok_first * job.test_second + ok_second * job.test_first;
    cell.score = 0.5 * (static_cast<double>(ok_first) / job.test_first +
                        static_cast<double>(ok_second) / job.test_second);
    same_for_larger_c = !any_bounded;
  }
}

void FinalSvm(NodeJob& job, const TrainOptions& o, int best, Scratch& scratch) {
  const GridCell& cell = job.cells[best];
  const bool pre = job.n <= o.kernel_matrix_max_points;
  const SvmRows rows(scratch, o.kernel, cell.gamma, job, pre);
  std::vector<svm_node*> x;
  for (int i = 0; i < job.n; ++i) x.push_back(rows.row(i));
  std::vector<double> y = job.y;
  const SvmSolution sol =
      SolveSvm(x, y, pre ? PRECOMPUTED : KernelType(o.kernel), cell.gamma, cell.c, o.svm_tolerance);
  std::vector<std::vector<double>> sv;
  for (int i : sol.sv) sv.emplace_back(job.point(i), job.point(i) + job.k);
  job.num_sv = static_cast<int>(sv.size());
  job.node = std::make_unique<SvmNode>(job.first, job.second, job.whitening, o.kernel, cell.c,
                                       cell.gamma, sol.rho, std::move(sv), sol.coef, cell.score);
}

// Trains the nodes of `pairs` on `data` (already balanced as wanted).
std::vector<std::unique_ptr<BinaryNode>> TrainNodes(
    const LabelledPoints& data, const std::vector<std::pair<TerrainClass, TerrainClass>>& pairs,
    const TrainOptions& o, bool balanced, std::vector<NodeReport>* reports) {
  SilenceLibsvm();
  const int threads = ResolveThreads(o.threads);
  const bool holdout = o.holdout_fraction > 0;
  const auto counts = data.CountByClass();
  for (const auto& [a, b] : pairs)
    for (TerrainClass c : {a, b}) {
      const int64_t n = counts[Idx(c)];
      const std::string has = "class " + Name(c) + " has " + std::to_string(n) +
                              (n == 1 ? " point" : " points") +
                              (balanced ? " after balancing" : "");
      if (o.kernel == NodeKernel::kKnn) {
        if (n < 1) throw std::invalid_argument("classifier: " + has);
      } else if (holdout) {
        if (n < 2)
          throw std::invalid_argument("classifier: " + has +
                                      ", fewer than the 2 a holdout split needs");
      } else if (n < o.folds) {
        throw std::invalid_argument("classifier: " + has + ", fewer than the " +
                                    std::to_string(o.folds) + " cross-validation folds");
      }
    }

  std::vector<NodeJob> jobs(pairs.size());
  const int num_g = o.kernel == NodeKernel::kRbf ? static_cast<int>(o.gamma_grid.size()) : 1;
  const int num_cells = static_cast<int>(o.c_grid.size()) * num_g;
  ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int) {
    NodeJob& job = jobs[m];
    job.first = pairs[m].first;
    job.second = pairs[m].second;
    std::vector<std::vector<double>> raw;
    for (size_t i = 0; i < data.size(); ++i)
      if (data.y[i] == job.first || data.y[i] == job.second) {
        raw.push_back(data.x[i]);
        job.labels.push_back(data.y[i]);
        job.y.push_back(data.y[i] == job.first ? 1.0 : -1.0);
      }
    job.n = static_cast<int>(raw.size());
    job.whitening = Whitening::Fit(raw, o.eigen_floor);
    job.k = job.whitening.out_dim();
    job.z.resize(static_cast<size_t>(job.n) * job.k);
    for (int i = 0; i < job.n; ++i)
      job.whitening.Apply(raw[i].data(), &job.z[static_cast<size_t>(i) * job.k]);
    job.zt.resize(job.z.size());
    for (int i = 0; i < job.n; ++i)
      for (int d = 0; d < job.k; ++d) job.zt[static_cast<size_t>(d) * job.n + i] = job.point(i)[d];
    if (o.kernel == NodeKernel::kKnn) {
      std::vector<std::vector<double>> pts;
      for (int i = 0; i < job.n; ++i)
        pts.emplace_back(job.z.begin() + static_cast<ptrdiff_t>(i) * job.k,
                         job.z.begin() + static_cast<ptrdiff_t>(i + 1) * job.k);
      job.node = std::make_unique<KnnNode>(job.first, job.second, job.whitening, o.knn_k,
                                           std::move(pts), job.labels);
      return;
    }
    // Stratified splits: each class's points shuffled by their own stream.
    const int splits = holdout ? 1 : o.folds;
    std::vector<int> fold(job.n);
    for (TerrainClass c : {job.first, job.second}) {
      std::vector<int> members;
      for (int i = 0; i < job.n; ++i)
        if (job.labels[i] == c) members.push_back(i);
      const int64_t nc = static_cast<int64_t>(members.size());
      Rng rng(o.seed, "perception.classifier.folds",
              static_cast<uint64_t>(49 * Idx(job.first) + 7 * Idx(job.second) + Idx(c)));
      const std::vector<int64_t> order = [&] {
        std::vector<int64_t> idx(nc);
        std::iota(idx.begin(), idx.end(), 0);
        for (int64_t i = 0; i + 1 < nc; ++i)
          std::swap(idx[i],
                    idx[i + static_cast<int64_t>(rng.Below(static_cast<uint64_t>(nc - i)))]);
        return idx;
      }();
      const int64_t held = std::clamp<int64_t>(std::llround(o.holdout_fraction * nc), 1, nc - 1);
      for (int64_t p = 0; p < nc; ++p)
        fold[members[order[p]]] = holdout ? (p < held ? 0 : 1) : static_cast<int>(p % o.folds);
      (c == job.first ? job.test_first : job.test_second) = holdout ? held : nc;
    }
    job.train.resize(splits);
    job.test.resize(splits);
    for (int s = 0; s < splits; ++s)
      for (int i = 0; i < job.n; ++i) (fold[i] == s ? job.test : job.train)[s].push_back(i);
    job.cells.resize(num_cells);
    job.keys.assign(num_cells, 0);
  });

  if (o.kernel != NodeKernel::kKnn) {
    std::vector<Scratch> scratch(threads);
    // One task per node (its distances computed once) when there are enough nodes to keep the
    // workers busy, else one per node and gamma. Each cell is computed the same way in both.
    if (static_cast<int>(jobs.size()) >= 2 * threads) {
      ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int worker) {
        for (int g = 0; g < num_g; ++g) GridColumn(jobs[m], g, o, scratch[worker]);
      });
    } else {
      ParallelFor(static_cast<int64_t>(jobs.size()) * num_g, threads, [&](int64_t t, int worker) {
        GridColumn(jobs[t / num_g], static_cast<int>(t % num_g), o, scratch[worker]);
      });
    }
    ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int worker) {
      NodeJob& job = jobs[m];
      int best = 0;  // C-major order: ties keep the smaller C, then the smaller gamma
      for (int i = 1; i < num_cells; ++i)
        if (job.keys[i] > job.keys[best]) best = i;
      FinalSvm(job, o, best, scratch[worker]);
    });
  }

  std::vector<std::unique_ptr<BinaryNode>> nodes;
  if (reports) reports->clear();
  for (NodeJob& job : jobs) {
    if (reports) {
      NodeReport r;
      r.first = job.first;
      r.second = job.second;
      for (TerrainClass c : job.labels) ++(c == job.first ? r.first_points : r.second_points);
      r.whitened_dim = job.k;
      r.grid = job.cells;
      if (!job.cells.empty()) {
        r.best = 0;
        for (int i = 1; i < num_cells; ++i)
          if (job.keys[i] > job.keys[r.best]) r.best = i;
      }
      r.num_support_vectors = job.num_sv;
      reports->push_back(std::move(r));
    }
    nodes.push_back(std::move(job.node));
  }
  return nodes;
}

}  // namespace

std::unique_ptr<BinaryNode> TrainNode(const LabelledPoints& data, TerrainClass first,
                                      TerrainClass second, const TrainOptions& options,
                                      NodeReport* report) {
  options.ValidateOrThrow();
  data.ValidateOrThrow();
  if (!ValidClass(first) || !ValidClass(second) || Idx(first) >= Idx(second))
    throw std::invalid_argument("TrainNode: classes must be valid and in increasing order, got " +
                                Name(first) + ", " + Name(second));
  std::vector<NodeReport> reports;
  auto nodes = TrainNodes(data, {{first, second}}, options, false, report ? &reports : nullptr);
  if (report) *report = std::move(reports[0]);
  return std::move(nodes[0]);
}

DagClassifier TrainDag(const LabelledPoints& data, const TrainOptions& options,
                       std::span<const TerrainClass> classes, std::vector<NodeReport>* reports) {
  options.ValidateOrThrow();
  data.ValidateOrThrow();
  if (data.empty()) throw std::invalid_argument("TrainDag: no data points");
  const auto counts = data.CountByClass();
  std::vector<TerrainClass> cls;
  if (classes.empty()) {
    for (int c = 0; c < kNumClasses; ++c)
      if (counts[c] > 0) cls.push_back(static_cast<TerrainClass>(c));
  } else {
    cls.assign(classes.begin(), classes.end());
    for (TerrainClass c : cls)
      if (!ValidClass(c)) throw std::invalid_argument("TrainDag: invalid class " + Name(c));
    std::sort(cls.begin(), cls.end());
    for (size_t i = 1; i < cls.size(); ++i)
      if (cls[i] == cls[i - 1])
        throw std::invalid_argument("TrainDag: class " + Name(cls[i]) + " listed twice");
    for (TerrainClass c : cls)
      if (counts[Idx(c)] == 0)
        throw std::invalid_argument("TrainDag: class " + Name(c) + " has no training points");
    for (size_t i = 0; i < data.size(); ++i)
      if (!std::binary_search(cls.begin(), cls.end(), data.y[i]))
        throw std::invalid_argument("TrainDag: point " + std::to_string(i) + " has class " +
                                    Name(data.y[i]) + ", which is not in the class list");
  }
  if (cls.size() < 2) {
    std::string names;
    for (TerrainClass c : cls) names += (names.empty() ? "" : ", ") + Name(c);
    throw std::invalid_argument("TrainDag: needs at least 2 classes, got " +
                                std::to_string(cls.size()) +
                                (names.empty() ? "" : " (" + names + ")"));
  }
  const LabelledPoints balanced = Balance(data, options.balance, options.seed);
  std::vector<std::pair<TerrainClass, TerrainClass>> pairs;
  for (size_t i = 0; i < cls.size(); ++i)
    for (size_t j = i + 1; j < cls.size(); ++j) pairs.emplace_back(cls[i], cls[j]);
  auto nodes = TrainNodes(balanced, pairs, options, options.balance != BalanceRule::kNone, reports);
  return DagClassifier(std::move(cls), data.dim(), options, std::move(nodes));
}

// ---- DAG ----

DagClassifier::DagClassifier(std::vector<TerrainClass> classes, int dim, TrainOptions options,
                             std::vector<std::unique_ptr<BinaryNode>> nodes)
    : classes_(std::move(classes)),
      dim_(dim),
      options_(std::move(options)),
      nodes_(std::move(nodes)) {
  const int n = static_cast<int>(classes_.size());
  if (n < 2) throw std::invalid_argument("DagClassifier: needs at least 2 classes");
  for (int i = 0; i < n; ++i) {
    if (!ValidClass(classes_[i])) throw std::invalid_argument("DagClassifier: invalid class");
    if (i > 0 && !(classes_[i - 1] < classes_[i]))
      throw std::invalid_argument("DagClassifier: classes must be sorted and distinct");
  }
  if (dim_ < 1) throw std::invalid_argument("DagClassifier: dimension must be >= 1");
  if (static_cast<int>(nodes_.size()) != n * (n - 1) / 2)
    throw std::invalid_argument("DagClassifier: " + std::to_string(nodes_.size()) + " nodes for " +
                                std::to_string(n) + " classes, expected " +
                                std::to_string(n * (n - 1) / 2));
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const BinaryNode* node = nodes_[NodeIndex(i, j)].get();
      if (!node || node->first() != classes_[i] || node->second() != classes_[j])
        throw std::invalid_argument("DagClassifier: node " + std::to_string(NodeIndex(i, j)) +
                                    " must be " + Name(classes_[i]) + "/" + Name(classes_[j]));
      if (node->whitening().in_dim() != dim_)
        throw std::invalid_argument("DagClassifier: node " + std::to_string(NodeIndex(i, j)) +
                                    " takes " + std::to_string(node->whitening().in_dim()) +
                                    " inputs, expected " + std::to_string(dim_));
    }
}

int DagClassifier::NodeIndex(int i, int j) const {
  const int n = static_cast<int>(classes_.size());
  return i * n - i * (i + 1) / 2 + (j - i - 1);
}

const BinaryNode& DagClassifier::node(TerrainClass a, TerrainClass b) const {
  auto find = [&](TerrainClass c) {
    const auto it = std::lower_bound(classes_.begin(), classes_.end(), c);
    if (it == classes_.end() || *it != c)
      throw std::out_of_range("DagClassifier: class " + Name(c) + " is not in the model");
    return static_cast<int>(it - classes_.begin());
  };
  int i = find(a), j = find(b);
  if (i == j) throw std::out_of_range("DagClassifier: a node needs two different classes");
  if (i > j) std::swap(i, j);
  return *nodes_[NodeIndex(i, j)];
}

namespace {
void CheckPoint(std::span<const double> x, int dim, const std::string& what) {
  if (static_cast<int>(x.size()) != dim)
    throw std::invalid_argument("DagClassifier: " + what + "has dimension " +
                                std::to_string(x.size()) + ", expected " + std::to_string(dim));
  for (size_t j = 0; j < x.size(); ++j)
    if (!std::isfinite(x[j]))
      throw std::invalid_argument("DagClassifier: " + what + "component " + std::to_string(j) +
                                  " is not finite");
}
}  // namespace

TerrainClass DagClassifier::Predict(std::span<const double> x) const {
  CheckPoint(x, dim_, "point ");
  int lo = 0, hi = static_cast<int>(classes_.size()) - 1;
  // The candidates are always a contiguous range: removing the first or the last keeps it so.
  while (lo < hi) {
    if (nodes_[NodeIndex(lo, hi)]->Decision(x) >= 0)
      --hi;
    else
      ++lo;
  }
  return classes_[lo];
}

TerrainClass DagClassifier::PredictByVoting(std::span<const double> x) const {
  CheckPoint(x, dim_, "point ");
  const int n = static_cast<int>(classes_.size());
  std::vector<int> votes(n, 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) ++votes[nodes_[NodeIndex(i, j)]->Decision(x) >= 0 ? i : j];
  return classes_[std::max_element(votes.begin(), votes.end()) - votes.begin()];
}

namespace {
template <typename F>
std::vector<TerrainClass> PredictBatch(const std::vector<std::vector<double>>& x, int dim,
                                       int threads, F&& one) {
  for (size_t i = 0; i < x.size(); ++i) CheckPoint(x[i], dim, "point " + std::to_string(i) + ": ");
  std::vector<TerrainClass> out(x.size());
  constexpr int64_t kBlock = 64;
  const int64_t blocks = (static_cast<int64_t>(x.size()) + kBlock - 1) / kBlock;
  ParallelFor(blocks, ResolveThreads(threads), [&](int64_t b, int) {
    const size_t end = std::min(x.size(), static_cast<size_t>((b + 1) * kBlock));
    for (size_t i = static_cast<size_t>(b * kBlock); i < end; ++i) out[i] = one(x[i]);
  });
  return out;
}
}  // namespace

std::vector<TerrainClass> DagClassifier::Predict(const std::vector<std::vector<double>>& x,
                                                 int threads) const {
  return PredictBatch(x, dim_, threads, [&](const std::vector<double>& p) { return Predict(p); });
}

std::vector<TerrainClass> DagClassifier::PredictByVoting(const std::vector<std::vector<double>>& x,
                                                         int threads) const {
  return PredictBatch(x, dim_, threads,
                      [&](const std::vector<double>& p) { return PredictByVoting(p); });
}

// ---- save / load ----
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
    const YAML::Mark m = at.Mark();
    std::string pos = source_;
    if (m.line >= 0) pos += ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
    throw ClassifierFileError(pos + ": error: " + (key.empty() ? "" : key + ": ") + msg);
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
    const auto c = scenarios::ParseClass(s);
    if (!c)
      Fail(n, key,
           "unknown class '" + s + "' (expected one of " + scenarios::AllClassNames() + ")");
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
  namespace fs = std::filesystem;
  const std::string text = ToYaml();
  const fs::path p(path);
  std::string name = ".";
  name += p.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  const std::string tmp = (p.parent_path() / name).string();
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw ClassifierFileError(path + ": error: cannot write the classifier");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw ClassifierFileError(path + ": error: cannot write the classifier: " + ec.message());
  }
}

DagClassifier DagClassifier::FromYaml(const std::string& text, const std::string& source) {
  const Reader r(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ClassifierFileError(source + ":" + std::to_string(e.mark.line + 1) + ":" +
                              std::to_string(e.mark.column + 1) +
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
