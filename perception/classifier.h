#pragma once
// The multiclass terrain classifier of the thesis (SPEC.md §7, thesis §5.4, §5.6.1, §6.2):
// one-vs-one binary nodes arranged in a Decision DAG (Platt, Cristianini and Shawe-Taylor, "Large
// Margin DAGs for Multiclass Classification", NIPS 2000).
//
// Training (TrainDag):
//   1. the grid search's folds (or holdout) are drawn by source window, in contiguous blocks of
//      each labelled sequence (SplitBySourceWindow), before any balancing; then each training
//      part, and the whole data for the final model, is balanced on its own (by default the
//      thesis's proprioceptive rule: every class gets as many points as the smallest ground
//      class, §5.6.1). The held-out points are scored once each, never as balanced copies, and
//      no copy of a held-out window is trained on;
//   2. for every pair of classes (a, b), a < b in TerrainClass order, one binary node is trained
//      on the points of a and b only:
//      - a zero-mean + whitening transform (Whitening) is fitted on those points and stored in the
//        node; everything below happens in the whitened space;
//      - SVM nodes (RBF or linear kernel, C-SVC solved by libsvm) tune C and the RBF width by a
//        grid search scored by the mean recall of the node's two classes (§5.4), with the
//        k-fold cross-validation or the holdout split of step 1 (sensor selection holds out
//        half, §5.6.1), then are retrained on all the node's balanced points with the best cell;
//      - k-NN nodes (the thesis baseline: k = 10, inverse-distance weights, L2) store the
//        whitened points; there is nothing to tune (§5.4: k was chosen empirically);
//   3. prediction walks the DAG: a list of candidate classes, the first tested against the last by
//      their node, the loser removed, N - 1 node evaluations for N classes.
//
// Whitening happens before the grid search, on all the node's balanced points, as the thesis
// describes it (§5.5: "First, we zero mean shifted and whitened the training data ... We then
// used ... cross validation on the training data"); the folds are not re-whitened.
//
// Determinism: every random choice (balancing, folds) comes from core::Rng streams keyed by
// (TrainOptions::seed, a component name, an index derived from the classes involved), never from
// rand() (libsvm's probability estimates and svm_cross_validation use rand() and are never
// called). Training runs its nodes and grid cells as independent tasks on a fixed number of
// threads and reduces their results in a fixed order, so a model (and its saved text) is
// byte-identical for any thread count.
//
// Depends on libsvm and yaml-cpp only (DESIGN.md boundary 1).
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "triallog/terrain_class.h"

namespace lagr::perception {

/// Labelled feature vectors: point i is x[i] with class y[i]. Units are those of the features;
/// the classifier is invariant to affine changes of them (each node whitens its data).
///
/// Where the points come from (optional; both empty or both of size()): `source[i]` identifies
/// the window point i was computed from (points of one window, e.g. one per sensor with
/// double-data, share it) and `sequence[i]` the labelled sequence of that window (unique across
/// locales); a sequence's windows come in time order. Without them every point is its own
/// window and sequence. Training splits by source window (SplitBySourceWindow), so copies and
/// overlapping neighbours of a window never land on both sides of a split.
struct LabelledPoints {
  std::vector<std::vector<double>> x;
  std::vector<triallog::TerrainClass> y;
  std::vector<int64_t> sequence, source;

  /// Appends one point (its own window and sequence when the set has no sources yet).
  void Add(std::vector<double> point, triallog::TerrainClass cls);
  /// Appends one point of window `source_id` of labelled sequence `sequence_id` (points added
  /// before without sources become their own window and sequence).
  void Add(std::vector<double> point, triallog::TerrainClass cls, int64_t sequence_id,
           int64_t source_id);
  /// True when sequence and source are given.
  bool HasSources() const { return !source.empty(); }
  /// The number of points.
  size_t size() const { return y.size(); }
  bool empty() const { return y.empty(); }
  /// The dimension of x[0]; 0 when there is no point.
  int dim() const { return x.empty() ? 0 : static_cast<int>(x[0].size()); }
  /// The number of points of each class, indexed by static_cast<int>(TerrainClass).
  std::array<int64_t, triallog::kNumClasses> CountByClass() const;
  /// Throws std::invalid_argument naming the first bad point, e.g.
  /// "LabelledPoints: point 12: dimension 8, but point 0 has dimension 9", for: x and y of
  /// different sizes, a point of dimension 0, a dimension different from x[0]'s, a component
  /// that is not finite, a class outside the seven of terrain_class.h, sequence or source of
  /// another size than y (when given), points of one source window with different classes or
  /// sequences. An empty set is valid.
  void ValidateOrThrow() const;
};

// ---- splitting ----

/// The split of every point of `data` for the grid search, drawn by source window before any
/// balancing (thesis §5.6.1 balances the training data; the held-out part is scored as it is):
/// 1. each class's source windows are cut into contiguous blocks of each labelled sequence, of
///    L = max(1, floor(n_c / (4 * parts))) windows (n_c: the class's windows; parts: `folds`, or
///    2 for a holdout; a sequence's last block may be shorter), so windows that share samples
///    (50 % overlap) stay together but for the blocks' borders;
/// 2. the blocks are shuffled by core::Rng(seed, "perception.classifier.blocks", class);
/// 3. k-fold (holdout_fraction = 0): each block in turn goes to the fold with the fewest windows
///    of the class so far (ties: the lowest fold); holdout: blocks go to the held-out part
///    (split 0) until it holds at least clamp(round(fraction * n_c), 1, n_c - 1) windows, the
///    rest to the training part (1).
/// A class with a single window cannot be held out: its points get kAlwaysTrain (trained on in
/// every split; the grid search then scores its nodes by the other class's recall alone).
/// Returns per point its fold (k-fold: 0..folds-1, the held-out part of split f is fold f) or
/// 0 / 1 (holdout), or kAlwaysTrain. Every point of a window gets its window's split. Throws
/// std::invalid_argument for an invalid `data`, folds < 2, or a fraction outside [0, 1).
inline constexpr int kAlwaysTrain = -1;
std::vector<int> SplitBySourceWindow(const LabelledPoints& data, int folds, double holdout_fraction,
                                     uint64_t seed);

// ---- balancing ----

/// How TrainDag balances the classes before training.
enum class BalanceRule {
  kNone,            ///< use every point as given
  kSmallestGround,  ///< thesis §5.6.1 (proprioception): the size of the smallest ground class
                    ///< present (grass, grass-leaves, pavement), else of the smallest class
  kSmallestClass,   ///< thesis §6.2, §6.4 (vision): the size of the smallest class present
};
/// "none", "smallest-ground", "smallest-class".
std::string_view BalanceRuleName(BalanceRule r);
/// Parses a name of BalanceRuleName (exact); nullopt when unknown.
std::optional<BalanceRule> ParseBalanceRule(std::string_view name);

/// The number of points per class that `rule` gives for `data` (a class is present when it has
/// at least one point); -1 for kNone. Throws std::invalid_argument when `data` is empty (and
/// the rule is not kNone).
int64_t BalancedClassSize(const LabelledPoints& data, BalanceRule rule);

/// Resamples every class present in `data` to exactly `per_class` >= 1 points:
/// - a class with n >= per_class points keeps per_class of them chosen uniformly at random
///   without replacement;
/// - a class with n < per_class points is repeated: floor(per_class / n) whole copies, then a
///   remainder of per_class mod n distinct points chosen at random without replacement.
/// The random choices of class c come from core::Rng(seed, "perception.balance", c), so
/// they do not depend on the other classes. Output order: classes in TerrainClass order; within
/// a class the whole copies one after the other, each in input order, then the chosen points in
/// input order. Classes absent from `data` stay absent. Throws std::invalid_argument for an
/// invalid `data` (see LabelledPoints::ValidateOrThrow) or per_class < 1.
LabelledPoints ResampleClasses(const LabelledPoints& data, int64_t per_class, uint64_t seed);

/// Split index of ResampledIndices for the whole data set (the streams of ResampleClasses).
inline constexpr uint64_t kAllData = ~uint64_t{0};
/// The indices into `data` of ResampleClasses applied to the points `subset` (indices into
/// `data`, ascending), in the same order. With split = kAllData the random choices are those of
/// ResampleClasses(data restricted to subset, per_class, seed); the training part of split s
/// draws from core::Rng(seed, "perception.balance.split", s * 7 + class). Throws
/// std::invalid_argument for per_class < 1.
std::vector<int64_t> ResampledIndices(const LabelledPoints& data, std::span<const int64_t> subset,
                                      int64_t per_class, uint64_t seed, uint64_t split);
/// BalancedClassSize of the points `subset` of `data`.
int64_t BalancedClassSize(const LabelledPoints& data, std::span<const int64_t> subset,
                          BalanceRule rule);

/// ResampleClasses(data, BalancedClassSize(data, rule), seed); kNone returns `data` unchanged.
/// An already balanced set comes back in TerrainClass order with every point once. Throws as
/// ResampleClasses and BalancedClassSize.
LabelledPoints Balance(const LabelledPoints& data, BalanceRule rule, uint64_t seed);

// ---- whitening ----

/// Default relative eigenvalue floor of Whitening::Fit.
inline constexpr double kDefaultEigenFloor = 1e-6;

/// A zero-mean whitening transform z = W (x - mean), W of out_dim() rows and in_dim() columns.
///
/// Fit (PCA whitening of the standardised data):
/// 1. mean m and population standard deviation s_j = sqrt(sum_i (x_ij - m_j)^2 / n) of each
///    input dimension j;
/// 2. a dimension with s_j <= 1e-12 * |m_j| (constant up to rounding, e.g. a zero-crossing rate
///    that is 0 for every point of the node) carries no information about the node's two
///    classes and is dropped: it gets a zero column in W and does not count in out_dim();
/// 3. the other k dimensions are standardised, u_j = (x_j - m_j) / s_j, and the eigenvectors v_i
///    and eigenvalues l_i of their correlation matrix R = sum_i u_i u_i^T / n (mean eigenvalue 1)
///    give the rows of W: row i is v_i^T / sqrt(max(l_i, floor)) composed with the
///    standardisation, in descending order of l_i, so out_dim() = k;
/// 4. the floor (`eigen_floor`, default kDefaultEigenFloor = 1e-6, relative to the mean
///    eigenvalue 1) keeps directions the training data do not span (collinear features, fewer
///    points than dimensions) from being scaled by 1 / sqrt(rounding error): along them the
///    training points' whitened spread is sqrt(l_i / floor) < 1 instead of 1, and a test point
///    that leaves the training subspace is magnified at most 1 / sqrt(floor) = 1000 times more
///    than along the principal directions.
/// Without floored directions the whitened training points have zero mean and identity
/// population covariance. Standardising first makes the floor independent of the features'
/// units (a spectral flux of 1e-3 next to a zero-crossing rate of 1e3 Hz).
class Whitening {
 public:
  /// The transform of dimension 0 (in and out).
  Whitening() = default;
  /// From stored parts (a loaded model): `matrix` row-major, out_dim rows of mean.size()
  /// columns. Throws std::invalid_argument when the sizes disagree or a value is not finite.
  Whitening(std::vector<double> mean, std::vector<double> matrix, int out_dim);

  /// Fits the transform described above to `points` (all of one dimension, finite; checked).
  /// Throws std::invalid_argument for no point, unequal dimensions, non-finite values, or
  /// eigen_floor not in (0, 1].
  static Whitening Fit(std::span<const std::vector<double>> points,
                       double eigen_floor = kDefaultEigenFloor);

  int in_dim() const { return static_cast<int>(mean_.size()); }
  int out_dim() const { return out_dim_; }
  const std::vector<double>& mean() const { return mean_; }
  /// W, row-major (out_dim() rows of in_dim() values).
  const std::vector<double>& matrix() const { return matrix_; }
  /// The input dimensions Fit dropped as constant (an all-zero column of W), ascending; every
  /// dimension when out_dim() is 0.
  std::vector<int> DroppedDimensions() const;

  /// z = W (x - mean) into z (out_dim() values); x has in_dim() values (not checked).
  void Apply(const double* x, double* z) const;
  /// The same; throws std::invalid_argument when x.size() != in_dim().
  std::vector<double> Apply(std::span<const double> x) const;

 private:
  std::vector<double> mean_, matrix_;
  int out_dim_ = 0;
};

// ---- binary nodes ----

/// The kind of binary node (the thesis's three classifier variants, §5.5).
enum class NodeKernel {
  kRbf,     ///< SVM, K(a, b) = exp(-gamma |a - b|^2) on whitened data (exp by our own
            ///< polynomial, within a few ulp of libm and the same on every CPU; arguments
            ///< below -708 give e^-708)
  kLinear,  ///< SVM, K(a, b) = a . b on whitened data
  kKnn,     ///< k nearest neighbours, inverse-distance weights, L2 on whitened data
};
/// "rbf", "linear", "knn".
std::string_view NodeKernelName(NodeKernel k);
/// Parses a name of NodeKernelName (exact); nullopt when unknown.
std::optional<NodeKernel> ParseNodeKernel(std::string_view name);

/// A binary classifier between two classes first() < second() (TerrainClass order) of raw
/// feature vectors. Immutable; safe to use from several threads.
class BinaryNode {
 public:
  virtual ~BinaryNode() = default;
  BinaryNode(const BinaryNode&) = delete;
  BinaryNode& operator=(const BinaryNode&) = delete;

  triallog::TerrainClass first() const { return first_; }
  triallog::TerrainClass second() const { return second_; }
  const Whitening& whitening() const { return whitening_; }
  virtual NodeKernel kernel() const = 0;

  /// The decision value of a raw feature vector x (whitening().in_dim() values): > 0 votes for
  /// first(), < 0 for second(); exactly 0 counts for first(). Throws std::invalid_argument for
  /// a wrong dimension.
  double Decision(std::span<const double> x) const;
  /// The decision value of an already whitened point (whitening().out_dim() values, unchecked).
  virtual double DecisionWhitened(const double* z) const = 0;
  /// first() when Decision(x) >= 0, else second().
  triallog::TerrainClass Predict(std::span<const double> x) const;

 protected:
  BinaryNode(triallog::TerrainClass first, triallog::TerrainClass second, Whitening whitening);

 private:
  triallog::TerrainClass first_, second_;
  Whitening whitening_;
};

/// A C-SVC node. Decision(z) = sum_i coefficients[i] K(support_vectors[i], z) - rho on whitened
/// z, where coefficients[i] = y_i alpha_i with y = +1 for first() and -1 for second() (libsvm's
/// own sign depends on which label it met first; it is normalised to this convention).
class SvmNode final : public BinaryNode {
 public:
  /// Throws std::invalid_argument for kernel kKnn, c <= 0, gamma < 0 (rbf: <= 0), non-finite
  /// values, or sizes that disagree with the whitening.
  SvmNode(triallog::TerrainClass first, triallog::TerrainClass second, Whitening whitening,
          NodeKernel kernel, double c, double gamma, double rho,
          std::vector<std::vector<double>> support_vectors, std::vector<double> coefficients,
          double score);

  NodeKernel kernel() const override { return kernel_; }
  double DecisionWhitened(const double* z) const override;

  double c() const { return c_; }
  /// The RBF gamma on whitened data (absolute, 1 / length^2 in whitened units); 0 for linear.
  double gamma() const { return gamma_; }
  double rho() const { return rho_; }
  /// Whitened support vectors (whitening().out_dim() values each).
  const std::vector<std::vector<double>>& support_vectors() const { return sv_; }
  const std::vector<double>& coefficients() const { return coef_; }
  /// The grid search's score of the chosen (C, gamma): mean recall of the two classes on the
  /// held-out points, in [0, 1].
  double score() const { return score_; }

 private:
  NodeKernel kernel_;
  double c_, gamma_, rho_, score_;
  std::vector<std::vector<double>> sv_;
  std::vector<double> coef_;
  std::vector<double> w_;  // linear: sum_i coef_i sv_i
};

/// A k-NN node (thesis §5.4 baseline). Decision(z) = (W1 - W2) / (W1 + W2) in [-1, 1], where
/// W1, W2 are the summed weights 1 / |z - p| of the k nearest stored points (L2 in the whitened
/// space; ties in distance go to the earlier stored point) of first() and second(). When the
/// nearest point is at distance 0 (an exact duplicate, common with repeated balanced data), only
/// the neighbours among the k at distance 0 vote, with equal weights.
class KnnNode final : public BinaryNode {
 public:
  /// `points` are whitened (whitening().out_dim() values each); labels[i] is first() or
  /// second(). Throws std::invalid_argument for k < 1, no point, sizes that disagree, non-finite
  /// values or a label of another class.
  KnnNode(triallog::TerrainClass first, triallog::TerrainClass second, Whitening whitening, int k,
          std::vector<std::vector<double>> points, std::vector<triallog::TerrainClass> labels);

  NodeKernel kernel() const override { return NodeKernel::kKnn; }
  double DecisionWhitened(const double* z) const override;

  int k() const { return k_; }
  const std::vector<std::vector<double>>& points() const { return points_; }
  const std::vector<triallog::TerrainClass>& labels() const { return labels_; }

 private:
  int k_;
  std::vector<std::vector<double>> points_;
  std::vector<triallog::TerrainClass> labels_;
};

// ---- training ----

/// The one default grid of the SVM nodes' search (TrainOptions and the experiment suites'
/// classifier.log2_c, log2_gamma): log2(C) = -1, 1, ..., 9 and log2(g) = -7, -5, ..., 1 (the
/// thesis gives no values).
inline constexpr std::array<double, 6> kDefaultLog2C = {-1, 1, 3, 5, 7, 9};
inline constexpr std::array<double, 5> kDefaultLog2Gamma = {-7, -5, -3, -1, 1};
/// 2^e of each e.
template <size_t N>
std::vector<double> Exp2Grid(const std::array<double, N>& log2) {
  std::vector<double> g;
  for (double e : log2) g.push_back(std::exp2(e));
  return g;
}

/// Training parameters. The defaults are the thesis's proprioceptive classifier (§5.6.1) with
/// 5-fold cross-validation; sensor selection sets holdout_fraction = 0.5.
struct TrainOptions {
  NodeKernel kernel = NodeKernel::kRbf;
  BalanceRule balance = BalanceRule::kSmallestGround;
  /// SVM slack penalties C tried by the grid search; strictly increasing, > 0.
  /// Default 2^kDefaultLog2C: 2^-1, 2^1, ..., 2^9 (6 values).
  std::vector<double> c_grid = Exp2Grid(kDefaultLog2C);
  /// RBF widths tried, as multiples of 1 / d where d = the node's whitened dimension
  /// (gamma = g / d; libsvm's default gamma is 1 / d): on whitened data the mean squared
  /// distance between two points is 2 d, so g sets the kernel's reach independently of the
  /// feature count (from almost linear at g = 2^-7 to a few neighbours at g = 8). Strictly
  /// increasing, > 0; ignored by linear and k-NN nodes. Default 2^kDefaultLog2Gamma: 2^-7,
  /// 2^-5, ..., 2^1 (5 values).
  std::vector<double> gamma_grid = Exp2Grid(kDefaultLog2Gamma);
  /// Stratified cross-validation folds (>= 2) when holdout_fraction is 0.
  int folds = 5;
  /// In (0, 1): instead of k-fold, one split holding out round(fraction * n) of each class's n
  /// points of the node (at least 1, at most n - 1). 0: k-fold.
  double holdout_fraction = 0;
  /// Seed of the balancing and the folds.
  uint64_t seed = 1;
  int knn_k = 10;                           ///< k of k-NN nodes (thesis §5.4: 10), >= 1
  double eigen_floor = kDefaultEigenFloor;  ///< see Whitening; in (0, 1]
  double svm_tolerance = 1e-3;              ///< libsvm's stopping tolerance (eps), > 0
  /// Nodes with at most this many points give libsvm a precomputed kernel matrix (distances
  /// computed once per node, the matrix once per gamma, shared by every C and fold; n^2 * 24
  /// bytes per worker thread, 100 MB at the default); larger nodes let libsvm evaluate the
  /// kernel itself. 0: never precompute. Both give the same model up to the solver's tolerance,
  /// not bit for bit.
  int kernel_matrix_max_points = 2048;
  /// Worker threads of training (0: std::thread::hardware_concurrency()). Does not change the
  /// result and is not saved.
  int threads = 0;

  /// Throws std::invalid_argument listing every bad field.
  void ValidateOrThrow() const;
};

/// One cell of a node's grid search.
struct GridCell {
  double c = 0;
  double gamma_d = 0;  ///< the gamma_grid value (0 for linear)
  double gamma = 0;    ///< gamma_d / d, the gamma used (0 for linear)
  /// Mean recall of the two classes over the held-out points, pooled (of the one class with
  /// held-out points when the other has a single window; 0 when neither has).
  double score = 0;
  /// True when the cell was not trained: a smaller C of the same gamma left every support
  /// vector below its bound in every split, so the dual solution (and the score) is the same
  /// for any larger C. Such a cell never wins: ties go to the smaller C.
  bool inferred = false;
};

/// What training did for one node.
struct NodeReport {
  triallog::TerrainClass first{}, second{};
  int64_t first_points = 0, second_points = 0;  ///< the node's training points per class
  /// SVM nodes: the held-out points per class pooled over the splits, each point once (never
  /// a balanced copy); 0 for k-NN.
  int64_t held_out_first = 0, held_out_second = 0;
  int whitened_dim = 0;
  /// SVM nodes: the grid in order C-major (c_grid[0] with every gamma, then c_grid[1], ...);
  /// empty for k-NN. The chosen cell has the highest score; ties go to the smaller C, then the
  /// smaller gamma.
  std::vector<GridCell> grid;
  int best = -1;  ///< index into grid of the chosen cell; -1 for k-NN
  int num_support_vectors = 0;
};

/// Trains the binary node between first < second on the points of `data` of those two classes
/// (other points are ignored; no balancing; split by SplitBySourceWindow). Throws
/// std::invalid_argument for invalid options or data, first >= second, or a class without
/// points.
std::unique_ptr<BinaryNode> TrainNode(const LabelledPoints& data, triallog::TerrainClass first,
                                      triallog::TerrainClass second, const TrainOptions& options,
                                      NodeReport* report = nullptr);

// ---- the DAG ----

/// A trained multiclass classifier: classes() sorted by TerrainClass value, one node for every
/// pair, stored in the order (0,1), (0,2), ..., (0,N-1), (1,2), ..., (N-2,N-1) of class indices.
/// Immutable after construction; safe to use from several threads.
class DagClassifier {
 public:
  /// Assembles a classifier (as TrainDag and Load do). Throws std::invalid_argument when the
  /// classes are fewer than 2, unsorted or repeated, the nodes are not exactly the pairs in the
  /// order above, or a node's whitening does not take `dim` inputs.
  DagClassifier(std::vector<triallog::TerrainClass> classes, int dim, TrainOptions options,
                std::vector<std::unique_ptr<BinaryNode>> nodes);
  DagClassifier(DagClassifier&&) = default;
  DagClassifier& operator=(DagClassifier&&) = default;

  const std::vector<triallog::TerrainClass>& classes() const { return classes_; }
  /// The input dimension.
  int dim() const { return dim_; }
  /// The options it was trained with (threads as given to training; not saved).
  const TrainOptions& options() const { return options_; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  const BinaryNode& node(int i) const { return *nodes_.at(i); }
  /// The node between classes a != b (either order). Throws std::out_of_range when a class is
  /// not in classes().
  const BinaryNode& node(triallog::TerrainClass a, triallog::TerrainClass b) const;

  /// Decision DAG (Platt et al. 2000): candidates = classes(); while more than one is left, the
  /// node of the first and the last candidate decides and its loser is removed. N - 1 node
  /// evaluations. Throws std::invalid_argument for a wrong dimension or a non-finite value.
  triallog::TerrainClass Predict(std::span<const double> x) const;
  /// Exhaustive one-vs-one voting: every node votes for its winner; the class with the most
  /// votes wins, ties going to the tied class with the smallest TerrainClass value. Throws as
  /// Predict.
  triallog::TerrainClass PredictByVoting(std::span<const double> x) const;
  /// Predict of each point, on `threads` threads (0: hardware concurrency); the result does not
  /// depend on the thread count. Throws as Predict, naming the first bad point.
  std::vector<triallog::TerrainClass> Predict(const std::vector<std::vector<double>>& x,
                                              int threads = 0) const;
  /// PredictByVoting of each point, as the batch Predict.
  std::vector<triallog::TerrainClass> PredictByVoting(const std::vector<std::vector<double>>& x,
                                                      int threads = 0) const;

  /// The model as text (format below; written without yaml-cpp's emitter, which is slow on 10^5
  /// numbers). Every number is written with 17 significant digits ("%.17g"), so
  /// FromYaml(ToYaml()) predicts exactly as this model and writes the same text again.
  ///
  ///   format: lagrsim-dag-classifier
  ///   version: 1
  ///   dim: 18                          # input dimension
  ///   classes: [grass, bramble]        # sorted by TerrainClass value
  ///   options:                         # TrainOptions without threads
  ///     kernel: rbf                    # rbf | linear | knn
  ///     balance: smallest-ground       # none | smallest-ground | smallest-class
  ///     c_grid: [0.5, 2, ...]
  ///     gamma_grid: [0.0078125, ...]
  ///     folds: 5
  ///     holdout_fraction: 0
  ///     seed: 1
  ///     knn_k: 10
  ///     eigen_floor: 9.9999999999999995e-07
  ///     svm_tolerance: 0.001
  ///     kernel_matrix_max_points: 2048
  ///   nodes:                           # N (N - 1) / 2, pairs in the order of the class
  ///     - classes: [grass, bramble]    # first, second; decision > 0 means first
  ///       whitening:
  ///         mean: [...]                # dim values
  ///         matrix:                    # out_dim rows of dim values: z = matrix (x - mean)
  ///           - [...]                  # ("matrix: []" when out_dim is 0)
  ///       svm:                         # SVM nodes (kernel rbf or linear) ...
  ///         kernel: rbf
  ///         c: 8
  ///         gamma: 0.069               # on whitened data; 0 for linear
  ///         score: 0.95                # grid-search mean recall of the chosen cell
  ///         rho: 0.12
  ///         coefficients: [...]        # y_i alpha_i, y = +1 for first
  ///         support_vectors:           # whitened, one row of out_dim values each
  ///           - [...]
  ///       knn:                         # ... or k-NN nodes (exactly one of svm, knn)
  ///         k: 10
  ///         labels: [grass, bramble, ...]
  ///         points:                    # whitened, one row of out_dim values each
  ///           - [...]
  std::string ToYaml() const;
  /// Writes ToYaml() to `path` through a temporary file in the same folder renamed into place.
  /// Throws ClassifierFileError naming the path when it cannot be written.
  void Save(const std::string& path) const;
  /// Parses ToYaml text; `source` names it in errors. Throws ClassifierFileError
  /// "source:line:col: error: key.path: message" for invalid YAML, a missing, unknown or
  /// ill-typed key, a non-finite number, or sizes that disagree.
  static DagClassifier FromYaml(const std::string& text, const std::string& source);
  /// FromYaml of a file's contents. Throws ClassifierFileError naming the file.
  static DagClassifier Load(const std::string& path);

 private:
  int NodeIndex(int i, int j) const;  // class indices i < j

  std::vector<triallog::TerrainClass> classes_;
  int dim_ = 0;
  TrainOptions options_;
  std::vector<std::unique_ptr<BinaryNode>> nodes_;
};

/// A model file that cannot be read, parsed or written.
class ClassifierFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Trains a DAG on `data`: splits it by source window for the grid search, balances each
/// training part and the final model's points (options.balance, options.seed; step 1 above),
/// then trains every node in parallel over nodes and grid cells on options.threads threads. The
/// classes are
/// those present in `data`, or `classes` when not empty (every listed class must have points and
/// every point must be of a listed class). When `reports` is not null it receives one NodeReport
/// per node in node order. Throws std::invalid_argument for invalid options or data (see
/// LabelledPoints::ValidateOrThrow), fewer than 2 classes, a repeated class in `classes`, or a
/// class with too few source windows (see TrainNode).
DagClassifier TrainDag(const LabelledPoints& data, const TrainOptions& options,
                       std::span<const triallog::TerrainClass> classes = {},
                       std::vector<NodeReport>* reports = nullptr);

}  // namespace lagr::perception
