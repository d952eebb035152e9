#pragma once
// The one libsvm wrapper of the classifier (private to perception/): C-SVC solutions on a node's
// whitened points, given as a precomputed kernel matrix or as the vectors themselves. Nothing
// else in the project includes <libsvm/svm.h>.
#include <libsvm/svm.h>

#include <cstddef>
#include <vector>

#include "perception/classifier.h"

namespace lagr::perception::classifier_detail {

/// Stops libsvm printing its progress (once per process).
void SilenceLibsvm();

/// One libsvm solution, normalised to y = +1 for the node's first class.
struct SvmSolution {
  std::vector<int> sv;  // indices into the problem's rows
  std::vector<double> coef;
  double rho = 0;
  bool any_bounded = false;  // some |coef| reached C
};

/// The libsvm kernel type for `kernel` (PRECOMPUTED when the rows hold a kernel matrix).
int LibsvmKernelType(NodeKernel kernel, bool precomputed);

/// Solves the C-SVC problem of `rows` (from SvmRows) with labels `y` (+1 / -1).
SvmSolution SolveSvm(std::vector<svm_node*>& rows, std::vector<double>& y, int kernel_type,
                     double gamma, double c, double eps);

/// A node's whitened points: n x k point-major (`z`) and the same dimension-major (`zt`).
struct WhitenedPoints {
  int n = 0, k = 0;
  std::vector<double> z, zt;
  const double* point(int i) const { return &z[static_cast<size_t>(i) * k]; }
};

/// Memory a worker reuses from task to task (up to 100 MB at 2048 points).
struct Scratch {
  const WhitenedPoints* pairs_of = nullptr;  // the points whose `pairs` are stored
  std::vector<double> pairs;   // n x n squared distances (rbf) or dot products (linear)
  std::vector<double> kernel;  // one row of kernel values
  std::vector<svm_node> nodes;
  std::vector<svm_node*> rows;
};

/// The libsvm rows of a node's points, in `scratch`: a precomputed kernel matrix (row i:
/// {0, i + 1}, {j + 1, K(i, j)} for every j, {-1}) or the whitened vectors. The distances are
/// computed once per node and worker and shared by every gamma.
class SvmRows {
 public:
  SvmRows(Scratch& scratch, NodeKernel kernel, double gamma, const WhitenedPoints& pts,
          bool precompute);
  svm_node* row(int i) const { return s_.rows[i]; }
  /// K(i, j) from the matrix (precomputed only).
  double K(int i, int j) const { return s_.nodes[w_ * i + j + 1].value; }

 private:
  Scratch& s_;
  size_t w_ = 0;
};

}  // namespace lagr::perception::classifier_detail
