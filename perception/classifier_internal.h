#pragma once
// Private helpers shared by the classifier's files: class checks, distances and the one kernel
// function of training and prediction. Not part of the public API (perception/classifier.h).
// Every file that includes it is compiled with -fno-trapping-math (perception/CMakeLists.txt) so
// the kernel loops vectorise the same way everywhere.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "perception/classifier.h"

namespace lagr::perception::classifier_detail {

inline int Idx(triallog::TerrainClass c) { return static_cast<int>(c); }
inline bool ValidClass(triallog::TerrainClass c) {
  return Idx(c) >= 0 && Idx(c) < triallog::kNumClasses;
}
inline std::string Name(triallog::TerrainClass c) {
  return ValidClass(c) ? std::string(triallog::ClassName(c)) : "class " + std::to_string(Idx(c));
}

inline double SqDist(const double* a, const double* b, int k) {
  double s = 0;
  for (int i = 0; i < k; ++i) {
    const double d = a[i] - b[i];
    s += d * d;
  }
  return s;
}
inline double Dot(const double* a, const double* b, int k) {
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
inline double Kernel(NodeKernel kernel, double gamma, const double* a, const double* b, int k) {
  return kernel == NodeKernel::kRbf ? ExpNeg(-gamma * SqDist(a, b, k)) : Dot(a, b, k);
}

// Squared distances (rbf) or dot products (linear) between point zi and every point
// j = 0..n-1 of a node, from the points stored dimension-major (zt[d * n + j]), into
// out[0..n-1]: the sums of SqDist and Dot in the same order, one point j per vector lane.
inline void PairRow(NodeKernel kernel, const std::vector<double>& zt, int n, int k,
                    const double* zi, double* out) {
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

inline void CheckFinite(std::span<const double> v, const char* what) {
  for (double x : v)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": value not finite");
}

}  // namespace lagr::perception::classifier_detail
