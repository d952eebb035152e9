#include "perception/svm_solver.h"

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>

#include "perception/classifier_internal.h"

namespace lagr::perception::classifier_detail {

void SilenceLibsvm() {
  static std::once_flag once;
  std::call_once(once, [] { svm_set_print_string_function([](const char*) {}); });
}

int LibsvmKernelType(NodeKernel kernel, bool precomputed) {
  if (precomputed) return PRECOMPUTED;
  return kernel == NodeKernel::kRbf ? RBF : LINEAR;
}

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

SvmRows::SvmRows(Scratch& scratch, NodeKernel kernel, double gamma, const WhitenedPoints& pts,
                 bool precompute)
    : s_(scratch) {
  const int n = pts.n, k = pts.k;
  s_.rows.resize(n);
  if (precompute) {
    if (s_.pairs_of != &pts) {
      s_.pairs.resize(static_cast<size_t>(n) * n);
      for (int i = 0; i < n; ++i)
        PairRow(kernel, pts.zt, n, k, pts.point(i), &s_.pairs[static_cast<size_t>(i) * n]);
      s_.pairs_of = &pts;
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
      for (int j = 0; j < k; ++j) r[j] = {j + 1, pts.point(i)[j]};
      r[k] = {-1, 0};
      s_.rows[i] = r;
    }
  }
}

}  // namespace lagr::perception::classifier_detail
