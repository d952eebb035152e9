// Training (TrainDag, TrainNode): per node whitening, stratified splits, the grid search over C
// and the RBF width scored by mean recall, and the final SVM on all the node's points.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "core/rng.h"
#include "perception/classifier.h"
#include "perception/classifier_internal.h"
#include "perception/svm_solver.h"

namespace lagr::perception {

using classifier_detail::Idx;
using classifier_detail::Kernel;
using classifier_detail::LibsvmKernelType;
using classifier_detail::Name;
using classifier_detail::Scratch;
using classifier_detail::SilenceLibsvm;
using classifier_detail::SolveSvm;
using classifier_detail::SvmRows;
using classifier_detail::SvmSolution;
using classifier_detail::ValidClass;
using classifier_detail::WhitenedPoints;
using core::Rng;
using triallog::kNumClasses;
using triallog::TerrainClass;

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

struct NodeJob {
  TerrainClass first{}, second{};
  Whitening whitening;
  WhitenedPoints pts;
  std::vector<double> y;  // +1 first, -1 second
  std::vector<TerrainClass> labels;
  std::vector<std::vector<int>> train, test;  // per split: balanced (repeats), held out (once)
  std::vector<int> final_points;              // the final model's points (balanced)
  int64_t test_first = 0, test_second = 0;    // held-out points per class, pooled over splits
  std::vector<GridCell> cells;                // C-major
  std::vector<int64_t> keys;                  // integer score numerators of the cells
  std::unique_ptr<BinaryNode> node;
  int num_sv = 0;
};

double GammaOf(const TrainOptions& o, int g, int k) {
  return o.kernel == NodeKernel::kRbf ? o.gamma_grid[g] / std::max(k, 1) : 0.0;
}

// Scores every C of gamma_grid[g] (or the single linear column).
void GridColumn(NodeJob& job, int g, const TrainOptions& o, Scratch& scratch) {
  const int num_g = o.kernel == NodeKernel::kRbf ? static_cast<int>(o.gamma_grid.size()) : 1;
  const double gamma = GammaOf(o, g, job.pts.k);
  const bool pre = job.pts.n <= o.kernel_matrix_max_points;
  const SvmRows rows(scratch, o.kernel, gamma, job.pts, pre);
  const int kt = LibsvmKernelType(o.kernel, pre);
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
                 (pre ? rows.K(j, p)
                      : Kernel(o.kernel, gamma, job.pts.point(j), job.pts.point(p), job.pts.k));
        }
        if (job.y[j] > 0 && dec >= 0) ++ok_first;
        if (job.y[j] < 0 && dec < 0) ++ok_second;
      }
    }
    // Mean recall as an exact integer key (a class without held-out points: the other's).
    const int64_t tf = job.test_first, ts = job.test_second;
    job.keys[ci * num_g + g] = tf && ts ? ok_first * ts + ok_second * tf : ok_first + ok_second;
    cell.score =
        tf && ts ? 0.5 * (static_cast<double>(ok_first) / tf + static_cast<double>(ok_second) / ts)
        : tf     ? static_cast<double>(ok_first) / tf
        : ts     ? static_cast<double>(ok_second) / ts
                 : 0.0;
    same_for_larger_c = !any_bounded;
  }
}

void FinalSvm(NodeJob& job, const TrainOptions& o, int best, Scratch& scratch) {
  const GridCell& cell = job.cells[best];
  const bool pre = job.pts.n <= o.kernel_matrix_max_points;
  const SvmRows rows(scratch, o.kernel, cell.gamma, job.pts, pre);
  std::vector<svm_node*> x;
  std::vector<double> y;
  for (int i : job.final_points) x.push_back(rows.row(i)), y.push_back(job.y[i]);
  const SvmSolution sol =
      SolveSvm(x, y, LibsvmKernelType(o.kernel, pre), cell.gamma, cell.c, o.svm_tolerance);
  std::vector<std::vector<double>> sv;
  for (int v : sol.sv) {
    const int i = job.final_points[v];
    sv.emplace_back(job.pts.point(i), job.pts.point(i) + job.pts.k);
  }
  job.num_sv = static_cast<int>(sv.size());
  job.node = std::make_unique<SvmNode>(job.first, job.second, job.whitening, o.kernel, cell.c,
                                       cell.gamma, sol.rho, std::move(sv), sol.coef, cell.score);
}

// The points every split trains on (balanced inside the training part, with repeats) and
// scores (each held-out point once), and those of the final model: indices into the data.
struct SplitPlan {
  std::vector<std::vector<int64_t>> train, test;
  std::vector<int64_t> final_points;
};

std::vector<int64_t> BalancedPart(const LabelledPoints& data, std::vector<int64_t> part,
                                  const TrainOptions& o, bool balance, uint64_t split) {
  if (!balance || o.balance == BalanceRule::kNone || part.empty()) return part;
  return ResampledIndices(data, part, BalancedClassSize(data, part, o.balance), o.seed, split);
}

SplitPlan MakePlan(const LabelledPoints& data, const TrainOptions& o, bool balance) {
  SplitPlan plan;
  std::vector<int64_t> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  plan.final_points = BalancedPart(data, all, o, balance, kAllData);
  if (o.kernel == NodeKernel::kKnn) return plan;
  const bool holdout = o.holdout_fraction > 0;
  const std::vector<int> split = SplitBySourceWindow(data, o.folds, o.holdout_fraction, o.seed);
  const int splits = holdout ? 1 : o.folds;
  for (int s = 0; s < splits; ++s) {
    std::vector<int64_t> train, test;
    for (int64_t i : all) {
      const bool held = split[i] != kAlwaysTrain && (holdout ? split[i] == 0 : split[i] == s);
      (held ? test : train).push_back(i);
    }
    plan.train.push_back(BalancedPart(data, std::move(train), o, balance, s));
    plan.test.push_back(std::move(test));
  }
  return plan;
}

// Refuses pairs with a class without points.
void CheckClassSizes(const LabelledPoints& data,
                     const std::vector<std::pair<TerrainClass, TerrainClass>>& pairs) {
  const auto counts = data.CountByClass();
  for (const auto& [a, b] : pairs)
    for (TerrainClass c : {a, b})
      if (counts[Idx(c)] < 1)
        throw std::invalid_argument("classifier: class " + Name(c) + " has no points");
}

// `idx` (indices into the data) as indices among the node's points (`local`, -1: not the node's).
std::vector<int> Local(const std::vector<int64_t>& idx, const std::vector<int>& local) {
  std::vector<int> out;
  for (int64_t i : idx)
    if (local[i] >= 0) out.push_back(local[i]);
  return out;
}

// The points of one node whitened (the transform fitted on the final model's balanced points),
// and (SVM nodes) its splits. k-NN nodes are complete after this step.
void PrepareNode(NodeJob& job, const LabelledPoints& data, const SplitPlan& plan,
                 const std::pair<TerrainClass, TerrainClass>& pair, const TrainOptions& o,
                 int num_cells) {
  job.first = pair.first;
  job.second = pair.second;
  std::vector<int> local(data.size(), -1);
  for (size_t i = 0; i < data.size(); ++i)
    if (data.y[i] == job.first || data.y[i] == job.second) {
      local[i] = static_cast<int>(job.labels.size());
      job.labels.push_back(data.y[i]);
      job.y.push_back(data.y[i] == job.first ? 1.0 : -1.0);
    }
  job.final_points = Local(plan.final_points, local);
  std::vector<std::vector<double>> fit;
  for (int64_t i : plan.final_points)
    if (local[i] >= 0) fit.push_back(data.x[i]);
  job.whitening = Whitening::Fit(fit, o.eigen_floor);
  if (job.whitening.out_dim() == 0)
    throw std::invalid_argument("classifier: node " + Name(job.first) + "/" + Name(job.second) +
                                ": every one of its " + std::to_string(job.whitening.in_dim()) +
                                " feature dimensions is constant over its training points; "
                                "nothing to classify by");
  job.pts.n = static_cast<int>(job.labels.size());
  job.pts.k = job.whitening.out_dim();
  job.pts.z.resize(static_cast<size_t>(job.pts.n) * job.pts.k);
  for (size_t i = 0; i < data.size(); ++i)
    if (local[i] >= 0)
      job.whitening.Apply(data.x[i].data(), &job.pts.z[static_cast<size_t>(local[i]) * job.pts.k]);
  job.pts.zt.resize(job.pts.z.size());
  for (int i = 0; i < job.pts.n; ++i)
    for (int d = 0; d < job.pts.k; ++d)
      job.pts.zt[static_cast<size_t>(d) * job.pts.n + i] = job.pts.point(i)[d];
  if (o.kernel == NodeKernel::kKnn) {
    std::vector<std::vector<double>> pts;
    std::vector<TerrainClass> labels;
    for (int i : job.final_points) {
      pts.emplace_back(job.pts.point(i), job.pts.point(i) + job.pts.k);
      labels.push_back(job.labels[i]);
    }
    job.node = std::make_unique<KnnNode>(job.first, job.second, job.whitening, o.knn_k,
                                         std::move(pts), std::move(labels));
    return;
  }
  for (size_t s = 0; s < plan.train.size(); ++s) {
    job.train.push_back(Local(plan.train[s], local));
    job.test.push_back(Local(plan.test[s], local));
    for (int i : job.test.back()) ++(job.y[i] > 0 ? job.test_first : job.test_second);
  }
  job.cells.resize(num_cells);
  job.keys.assign(num_cells, 0);
}

// The grid search of every SVM node, then its final SVM with the best cell.
void SearchGrids(std::vector<NodeJob>& jobs, const TrainOptions& o, int threads, int num_g,
                 int num_cells) {
  std::vector<Scratch> scratch(threads);
  // One task per node (its distances computed once) when there are enough nodes to keep the
  // workers busy, else one per node and gamma. Each cell is computed the same way in both.
  if (static_cast<int>(jobs.size()) >= 2 * threads) {
    core::ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int worker) {
      for (int g = 0; g < num_g; ++g) GridColumn(jobs[m], g, o, scratch[worker]);
    });
  } else {
    core::ParallelFor(
        static_cast<int64_t>(jobs.size()) * num_g, threads, [&](int64_t t, int worker) {
          GridColumn(jobs[t / num_g], static_cast<int>(t % num_g), o, scratch[worker]);
        });
  }
  core::ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int worker) {
    NodeJob& job = jobs[m];
    int best = 0;  // C-major order: ties keep the smaller C, then the smaller gamma
    for (int i = 1; i < num_cells; ++i)
      if (job.keys[i] > job.keys[best]) best = i;
    FinalSvm(job, o, best, scratch[worker]);
  });
}

// Trains the nodes of `pairs` on `data`: split by source window, then (when `balance`) each
// training part and the final model's points balanced by o.balance.
std::vector<std::unique_ptr<BinaryNode>> TrainNodes(
    const LabelledPoints& data, const std::vector<std::pair<TerrainClass, TerrainClass>>& pairs,
    const TrainOptions& o, bool balance, std::vector<NodeReport>* reports) {
  SilenceLibsvm();
  const int threads = core::ResolveThreads(o.threads);
  CheckClassSizes(data, pairs);
  const SplitPlan plan = MakePlan(data, o, balance);
  std::vector<NodeJob> jobs(pairs.size());
  const int num_g = o.kernel == NodeKernel::kRbf ? static_cast<int>(o.gamma_grid.size()) : 1;
  const int num_cells = static_cast<int>(o.c_grid.size()) * num_g;
  core::ParallelFor(static_cast<int64_t>(jobs.size()), threads, [&](int64_t m, int) {
    PrepareNode(jobs[m], data, plan, pairs[m], o, num_cells);
  });
  if (o.kernel != NodeKernel::kKnn) SearchGrids(jobs, o, threads, num_g, num_cells);

  std::vector<std::unique_ptr<BinaryNode>> nodes;
  if (reports) reports->clear();
  for (NodeJob& job : jobs) {
    if (reports) {
      NodeReport r;
      r.first = job.first;
      r.second = job.second;
      for (int i : job.final_points) ++(job.y[i] > 0 ? r.first_points : r.second_points);
      r.held_out_first = job.test_first;
      r.held_out_second = job.test_second;
      r.whitened_dim = job.pts.k;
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
  std::vector<std::pair<TerrainClass, TerrainClass>> pairs;
  for (size_t i = 0; i < cls.size(); ++i)
    for (size_t j = i + 1; j < cls.size(); ++j) pairs.emplace_back(cls[i], cls[j]);
  auto nodes = TrainNodes(data, pairs, options, true, reports);
  return DagClassifier(std::move(cls), data.dim(), options, std::move(nodes));
}

}  // namespace lagr::perception
