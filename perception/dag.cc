// Prediction by the Decision DAG (and by one-vs-one voting, for comparison).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/parallel.h"
#include "perception/classifier.h"
#include "perception/classifier_internal.h"

namespace lagr::perception {

using classifier_detail::Name;
using classifier_detail::ValidClass;
using triallog::TerrainClass;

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
  core::ParallelFor(blocks, threads, [&](int64_t b, int) {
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

}  // namespace lagr::perception
