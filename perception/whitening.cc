// The zero-mean + whitening transform fitted per node (thesis §5.5).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/format.h"
#include "perception/classifier.h"
#include "perception/classifier_internal.h"

namespace lagr::perception {

using classifier_detail::CheckFinite;
using core::Full;

namespace {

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

}  // namespace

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

}  // namespace lagr::perception

namespace lagr::perception {

std::vector<int> Whitening::DroppedDimensions() const {
  std::vector<int> out;
  const int n = in_dim();
  for (int j = 0; j < n; ++j) {
    bool zero = true;
    for (int r = 0; r < out_dim_ && zero; ++r) zero = matrix_[static_cast<size_t>(r) * n + j] == 0;
    if (zero) out.push_back(j);
  }
  return out;
}

}  // namespace lagr::perception
