// The binary nodes of the DAG: SVM (rbf, linear) and k-NN decisions in the whitened space.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "perception/classifier.h"
#include "perception/classifier_internal.h"

namespace lagr::perception {

using classifier_detail::CheckFinite;
using classifier_detail::Dot;
using classifier_detail::ExpNeg;
using classifier_detail::Idx;
using classifier_detail::Name;
using classifier_detail::SqDist;
using classifier_detail::ValidClass;
using triallog::TerrainClass;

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

}  // namespace lagr::perception
