// Training (TrainDag, TrainNode): per node whitening, stratified splits, the grid search over C
// and the RBF width scored by mean recall, and the final SVM on all the node's points.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numeric>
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
  std::vector<std::vector<int>> train, test;  // per split, ascending point indices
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
    job.keys[ci * num_g + g] = ok_first * job.test_second + ok_second * job.test_first;
    cell.score = 0.5 * (static_cast<double>(ok_first) / job.test_first +
                        static_cast<double>(ok_second) / job.test_second);
    same_for_larger_c = !any_bounded;
  }
}

void FinalSvm(NodeJob& job, const TrainOptions& o, int best, Scratch& scratch) {
  const GridCell& cell = job.cells[best];
  const bool pre = job.pts.n <= o.kernel_matrix_max_points;
  const SvmRows rows(scratch, o.kernel, cell.gamma, job.pts, pre);
  std::vector<svm_node*> x;
  for (int i = 0; i < job.pts.n; ++i) x.push_back(rows.row(i));
  std::vector<double> y = job.y;
  const SvmSolution sol =
      SolveSvm(x, y, LibsvmKernelType(o.kernel, pre), cell.gamma, cell.c, o.svm_tolerance);
  std::vector<std::vector<double>> sv;
  for (int i : sol.sv) sv.emplace_back(job.pts.point(i), job.pts.point(i) + job.pts.k);
  job.num_sv = static_cast<int>(sv.size());
  job.node = std::make_unique<SvmNode>(job.first, job.second, job.whitening, o.kernel, cell.c,
                                       cell.gamma, sol.rho, std::move(sv), sol.coef, cell.score);
}

// Refuses pairs whose classes have too few points for the chosen validation.
void CheckClassSizes(const LabelledPoints& data,
                     const std::vector<std::pair<TerrainClass, TerrainClass>>& pairs,
                     const TrainOptions& o, bool balanced) {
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
}

// The points of one node whitened, and (SVM nodes) its stratified splits: each class's points
// shuffled by their own stream. k-NN nodes are complete after this step.
void PrepareNode(NodeJob& job, const LabelledPoints& data,
                 const std::pair<TerrainClass, TerrainClass>& pair, const TrainOptions& o,
                 int num_cells) {
  const bool holdout = o.holdout_fraction > 0;
  job.first = pair.first;
  job.second = pair.second;
  std::vector<std::vector<double>> raw;
  for (size_t i = 0; i < data.size(); ++i)
    if (data.y[i] == job.first || data.y[i] == job.second) {
      raw.push_back(data.x[i]);
      job.labels.push_back(data.y[i]);
      job.y.push_back(data.y[i] == job.first ? 1.0 : -1.0);
    }
  job.pts.n = static_cast<int>(raw.size());
  job.whitening = Whitening::Fit(raw, o.eigen_floor);
  job.pts.k = job.whitening.out_dim();
  job.pts.z.resize(static_cast<size_t>(job.pts.n) * job.pts.k);
  for (int i = 0; i < job.pts.n; ++i)
    job.whitening.Apply(raw[i].data(), &job.pts.z[static_cast<size_t>(i) * job.pts.k]);
  job.pts.zt.resize(job.pts.z.size());
  for (int i = 0; i < job.pts.n; ++i)
    for (int d = 0; d < job.pts.k; ++d)
      job.pts.zt[static_cast<size_t>(d) * job.pts.n + i] = job.pts.point(i)[d];
  if (o.kernel == NodeKernel::kKnn) {
    std::vector<std::vector<double>> pts;
    for (int i = 0; i < job.pts.n; ++i)
      pts.emplace_back(job.pts.z.begin() + static_cast<ptrdiff_t>(i) * job.pts.k,
                       job.pts.z.begin() + static_cast<ptrdiff_t>(i + 1) * job.pts.k);
    job.node = std::make_unique<KnnNode>(job.first, job.second, job.whitening, o.knn_k,
                                         std::move(pts), job.labels);
    return;
  }
  // Stratified splits.
  const int splits = holdout ? 1 : o.folds;
  std::vector<int> fold(job.pts.n);
  for (TerrainClass c : {job.first, job.second}) {
    std::vector<int> members;
    for (int i = 0; i < job.pts.n; ++i)
      if (job.labels[i] == c) members.push_back(i);
    const int64_t nc = static_cast<int64_t>(members.size());
    Rng rng(o.seed, "perception.classifier.folds",
            static_cast<uint64_t>(49 * Idx(job.first) + 7 * Idx(job.second) + Idx(c)));
    const std::vector<int64_t> order = [&] {
      std::vector<int64_t> idx(nc);
      std::iota(idx.begin(), idx.end(), 0);
      for (int64_t i = 0; i + 1 < nc; ++i)
        std::swap(idx[i], idx[i + static_cast<int64_t>(rng.Below(static_cast<uint64_t>(nc - i)))]);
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
    for (int i = 0; i < job.pts.n; ++i) (fold[i] == s ? job.test : job.train)[s].push_back(i);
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

// Trains the nodes of `pairs` on `data` (already balanced as wanted).
std::vector<std::unique_ptr<BinaryNode>> TrainNodes(
    const LabelledPoints& data, const std::vector<std::pair<TerrainClass, TerrainClass>>& pairs,
    const TrainOptions& o, bool balanced, std::vector<NodeReport>* reports) {
  SilenceLibsvm();
  const int threads = core::ResolveThreads(o.threads);
  CheckClassSizes(data, pairs, o, balanced);
  std::vector<NodeJob> jobs(pairs.size());
  const int num_g = o.kernel == NodeKernel::kRbf ? static_cast<int>(o.gamma_grid.size()) : 1;
  const int num_cells = static_cast<int>(o.c_grid.size()) * num_g;
  core::ParallelFor(static_cast<int64_t>(jobs.size()), threads,
                    [&](int64_t m, int) { PrepareNode(jobs[m], data, pairs[m], o, num_cells); });
  if (o.kernel != NodeKernel::kKnn) SearchGrids(jobs, o, threads, num_g, num_cells);

  std::vector<std::unique_ptr<BinaryNode>> nodes;
  if (reports) reports->clear();
  for (NodeJob& job : jobs) {
    if (reports) {
      NodeReport r;
      r.first = job.first;
      r.second = job.second;
      for (TerrainClass c : job.labels) ++(c == job.first ? r.first_points : r.second_points);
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
  const LabelledPoints balanced = Balance(data, options.balance, options.seed);
  std::vector<std::pair<TerrainClass, TerrainClass>> pairs;
  for (size_t i = 0; i < cls.size(); ++i)
    for (size_t j = i + 1; j < cls.size(); ++j) pairs.emplace_back(cls[i], cls[j]);
  auto nodes = TrainNodes(balanced, pairs, options, options.balance != BalanceRule::kNone, reports);
  return DagClassifier(std::move(cls), data.dim(), options, std::move(nodes));
}

}  // namespace lagr::perception
