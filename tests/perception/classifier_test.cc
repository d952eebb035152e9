#include "perception/classifier.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/rng.h"
#include "perception/experiment_suite.h"
#include "perception/proprio_experiment.h"

namespace lagr::perception {
namespace {

using core::Rng;
using triallog::TerrainClass;
constexpr TerrainClass kGrass = TerrainClass::kGrass, kLeaves = TerrainClass::kGrassLeaves,
                       kPavement = TerrainClass::kPavement, kVegSoft = TerrainClass::kVegSoft,
                       kBramble = TerrainClass::kBramble, kBush = TerrainClass::kBush,
                       kTree = TerrainClass::kTreeBig;
constexpr int kNumClassesForTest = triallog::kNumClasses;

// Isotropic Gaussian blobs, one per class, centres on a scaled simplex-like layout: centre of
// class c has coordinate `sep` in dimension c % dim (and -sep in dimension (c + 1) % dim for
// c >= dim), so blobs are `sep * sqrt(2)` or more apart for unit spread.
LabelledPoints Blobs(const std::vector<TerrainClass>& classes, int per_class, int dim, double sep,
                     uint64_t seed, const std::string& stream = "test.blobs") {
  LabelledPoints d;
  Rng rng(seed, stream);
  for (int i = 0; i < per_class; ++i)
    for (size_t c = 0; c < classes.size(); ++c) {
      std::vector<double> x(dim);
      for (double& v : x) v = rng.Normal();
      x[c % dim] += sep;
      if (static_cast<int>(c) >= dim) x[(c + 1) % dim] -= sep;
      // Different scales per dimension: whitening must not care.
      for (int j = 0; j < dim; ++j) x[j] = x[j] * (1 + 10 * j) + 100 * j;
      d.Add(std::move(x), classes[c]);
    }
  return d;
}

// XOR: four clusters at (+-1, +-1), class by the sign of x * y.
LabelledPoints Xor(int per_cluster, uint64_t seed, const std::string& stream) {
  LabelledPoints d;
  Rng rng(seed, stream);
  for (int i = 0; i < per_cluster; ++i)
    for (int q = 0; q < 4; ++q) {
      const double sx = q & 1 ? 1 : -1, sy = q & 2 ? 1 : -1;
      d.Add({sx + 0.25 * rng.Normal(), sy + 0.25 * rng.Normal()}, sx * sy > 0 ? kGrass : kBramble);
    }
  return d;
}

double Accuracy(const DagClassifier& dag, const LabelledPoints& test) {
  const auto p = dag.Predict(test.x);
  int ok = 0;
  for (size_t i = 0; i < p.size(); ++i) ok += p[i] == test.y[i];
  return static_cast<double>(ok) / p.size();
}

TrainOptions Fast() {
  TrainOptions o;
  o.c_grid = {0.5, 8, 128};
  o.gamma_grid = {0.125, 0.5, 2};
  o.folds = 3;
  o.threads = 2;
  return o;
}

std::string TempFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("lagr_classifier_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// ---- data, balancing ----

TEST(LabelledPointsTest, ValidationNamesTheFirstBadPoint) {
  LabelledPoints d;
  d.Add({1, 2, 3}, kGrass);
  d.Add({1, 2, 3}, kBush);
  EXPECT_NO_THROW(d.ValidateOrThrow());
  d.Add({1, 2}, kGrass);
  d.Add({1, NAN, 3}, kGrass);
  try {
    d.ValidateOrThrow();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LabelledPoints: point 2: dimension 2, but point 0 has dimension 3");
  }
  d.x[2] = {1, 2, 3};
  try {
    d.ValidateOrThrow();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "LabelledPoints: point 3: component 1 is nan (not finite)");
  }
  d.x[3][1] = 0;
  d.y[1] = static_cast<TerrainClass>(9);
  EXPECT_THROW(d.ValidateOrThrow(), std::invalid_argument);
  d.y.pop_back();
  EXPECT_THROW(d.ValidateOrThrow(), std::invalid_argument);
  d = {};
  d.Add({}, kGrass);
  EXPECT_THROW(d.ValidateOrThrow(), std::invalid_argument);
}

LabelledPoints Counts(const std::vector<std::pair<TerrainClass, int>>& counts) {
  LabelledPoints d;
  for (const auto& [c, n] : counts)
    for (int i = 0; i < n; ++i)
      d.Add({static_cast<double>(static_cast<int>(c)), static_cast<double>(i)}, c);
  return d;
}

TEST(BalanceTest, EveryClassGetsTheSizeOfTheSmallestGroundClass) {
  // Table 5.6 of the thesis: pavement (24) is the smallest ground class.
  const LabelledPoints d = Counts({{kGrass, 619},
                                   {kLeaves, 102},
                                   {kPavement, 24},
                                   {kVegSoft, 132},
                                   {kBramble, 94},
                                   {kBush, 11},
                                   {kTree, 2}});
  EXPECT_EQ(BalancedClassSize(d, BalanceRule::kSmallestGround), 24);
  EXPECT_EQ(BalancedClassSize(d, BalanceRule::kSmallestClass), 2);
  EXPECT_EQ(BalancedClassSize(d, BalanceRule::kNone), -1);
  const LabelledPoints b = Balance(d, BalanceRule::kSmallestGround, 7);
  ASSERT_EQ(b.size(), 7u * 24);
  for (int64_t n : b.CountByClass()) EXPECT_EQ(n, 24);
  // Classes in enum order; subsampled points distinct and in input order.
  for (size_t i = 1; i < b.size(); ++i) EXPECT_LE(b.y[i - 1], b.y[i]);
  for (size_t i = 1; i < 24; ++i) EXPECT_LT(b.x[i - 1][1], b.x[i][1]);
  // treeBig (2 points): 12 whole copies, in input order.
  for (int i = 0; i < 24; ++i) EXPECT_EQ(b.x[6 * 24 + i][1], i % 2);
  // bush (11 points): 2 whole copies, then 2 distinct random points in input order.
  for (int i = 0; i < 22; ++i) EXPECT_EQ(b.x[5 * 24 + i][1], i % 11);
  EXPECT_LT(b.x[5 * 24 + 22][1], b.x[5 * 24 + 23][1]);
  // Deterministic for a seed; another seed chooses other points.
  const LabelledPoints again = Balance(d, BalanceRule::kSmallestGround, 7);
  EXPECT_EQ(again.x, b.x);
  EXPECT_EQ(again.y, b.y);
  EXPECT_NE(Balance(d, BalanceRule::kSmallestGround, 8).x, b.x);
}

TEST(BalanceTest, WithoutGroundClassesTheSmallestClassSetsTheSize) {
  const LabelledPoints d = Counts({{kBramble, 30}, {kBush, 9}, {kVegSoft, 12}});
  EXPECT_EQ(BalancedClassSize(d, BalanceRule::kSmallestGround), 9);
  const LabelledPoints b = Balance(d, BalanceRule::kSmallestGround, 1);
  EXPECT_EQ(b.CountByClass()[static_cast<int>(kBramble)], 9);
  EXPECT_EQ(b.CountByClass()[static_cast<int>(kGrass)], 0);
  // Balanced data come back unchanged (in class order).
  const LabelledPoints bb = Balance(b, BalanceRule::kSmallestGround, 99);
  EXPECT_EQ(bb.x, b.x);
  EXPECT_EQ(Balance(d, BalanceRule::kNone, 1).x, d.x);
  EXPECT_THROW(Balance(LabelledPoints{}, BalanceRule::kSmallestClass, 1), std::invalid_argument);
  EXPECT_THROW(ResampleClasses(d, 0, 1), std::invalid_argument);
  // The remainder of a repeated class is a random subset: 3 points to 7 = 2 copies + 1.
  const LabelledPoints r = ResampleClasses(Counts({{kTree, 3}}), 7, 5);
  ASSERT_EQ(r.size(), 7u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r.x[i][1], i % 3);
}

// ---- whitening ----

TEST(WhiteningTest, GivesZeroMeanAndIdentityCovariance) {
  Rng rng(3, "test.whitening");
  std::vector<std::vector<double>> pts;
  for (int i = 0; i < 500; ++i) {
    const double a = rng.Normal(), b = rng.Normal(), c = rng.Normal(), e = rng.Uniform();
    // Correlated, offset, wildly different scales.
    pts.push_back({1000 + 300 * a, 1e-3 * (a + 0.5 * b), -5 + 2 * c + a, 0.1 * b - c + e});
  }
  const Whitening w = Whitening::Fit(pts);
  ASSERT_EQ(w.out_dim(), 4);
  std::vector<double> mean(4, 0);
  std::vector<std::vector<double>> cov(4, std::vector<double>(4, 0));
  std::vector<std::vector<double>> z;
  for (const auto& p : pts) z.push_back(w.Apply(p));
  for (const auto& v : z)
    for (int i = 0; i < 4; ++i) mean[i] += v[i] / z.size();
  for (const auto& v : z)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) cov[i][j] += (v[i] - mean[i]) * (v[j] - mean[j]) / z.size();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(mean[i], 0, 1e-9);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(cov[i][j], i == j ? 1 : 0, 1e-9) << i << "," << j;
  }
  EXPECT_THROW(w.Apply(std::vector<double>{1, 2}), std::invalid_argument);
}

TEST(WhiteningTest, ConstantDimensionsAreDroppedAndCollinearOnesDoNotBlowUp) {
  Rng rng(4, "test.whitening");
  std::vector<std::vector<double>> pts;
  for (int i = 0; i < 50; ++i) {
    const double a = rng.Normal(), b = rng.Normal();
    pts.push_back({a, 7.25, b, 2 * a - 3 * b, 0.0});  // constant, constant, collinear
  }
  const Whitening w = Whitening::Fit(pts);
  EXPECT_EQ(w.in_dim(), 5);
  EXPECT_EQ(w.out_dim(), 3);  // the collinear direction is floored, not dropped
  for (int i = 0; i < w.out_dim(); ++i) {
    EXPECT_EQ(w.matrix()[i * 5 + 1], 0.0);
    EXPECT_EQ(w.matrix()[i * 5 + 4], 0.0);
  }
  double max_abs = 0;
  for (const auto& p : pts)
    for (double v : w.Apply(p)) max_abs = std::max(max_abs, std::abs(v));
  EXPECT_LT(max_abs, 10);  // rounding noise along the floored direction is not magnified
  EXPECT_EQ(w.DroppedDimensions(), (std::vector<int>{1, 4}));
  // A single point, or all points equal: everything is constant.
  const Whitening one = Whitening::Fit(std::vector<std::vector<double>>{{1, 2}});
  EXPECT_EQ(one.out_dim(), 0);
  EXPECT_EQ(one.DroppedDimensions(), (std::vector<int>{0, 1}));
  EXPECT_THROW(Whitening::Fit(std::vector<std::vector<double>>{}), std::invalid_argument);
  EXPECT_THROW(Whitening::Fit(pts, 0), std::invalid_argument);
}

// ---- nodes and grid search ----

TEST(GridSearchTest, PicksAWidthThatSeparatesConcentricRings) {
  // Inner disc (grass) inside a ring (bramble): no linear boundary, an RBF of the right width.
  LabelledPoints d;
  Rng rng(5, "test.rings");
  for (int i = 0; i < 60; ++i) {
    const double t = rng.Uniform(0, 2 * M_PI), u = rng.Uniform(0, 2 * M_PI);
    const double r0 = 0.7 * std::sqrt(rng.Uniform()), r1 = rng.Uniform(2, 2.5);
    d.Add({r0 * std::cos(t), r0 * std::sin(t)}, kGrass);
    d.Add({r1 * std::cos(u), r1 * std::sin(u)}, kBramble);
  }
  TrainOptions o;
  o.threads = 2;
  NodeReport rep;
  const auto node = TrainNode(d, kGrass, kBramble, o, &rep);
  ASSERT_EQ(rep.grid.size(), o.c_grid.size() * o.gamma_grid.size());
  ASSERT_GE(rep.best, 0);
  const GridCell& best = rep.grid[rep.best];
  EXPECT_EQ(best.score, 1.0);
  // The chosen cell is the first (smallest C, then smallest gamma) of the best score.
  for (int i = 0; i < rep.best; ++i) EXPECT_LT(rep.grid[i].score, best.score) << i;
  // An almost linear kernel (gamma * d = 1/128) cannot separate rings with a small C.
  EXPECT_LT(rep.grid[0].score, 0.9);
  EXPECT_GT(best.gamma_d, o.gamma_grid[0]);
  EXPECT_EQ(best.gamma, best.gamma_d / 2);
  EXPECT_EQ(rep.whitened_dim, 2);
  EXPECT_EQ(rep.first_points, 60);
  const auto* svm = dynamic_cast<const SvmNode*>(node.get());
  ASSERT_NE(svm, nullptr);
  EXPECT_EQ(svm->c(), best.c);
  EXPECT_EQ(svm->score(), best.score);
  EXPECT_EQ(static_cast<int>(svm->support_vectors().size()), rep.num_support_vectors);
  EXPECT_EQ(node->Predict(std::vector<double>{0.1, -0.2}), kGrass);
  EXPECT_EQ(node->Predict(std::vector<double>{-2.2, 0.3}), kBramble);
  // Inferred cells (larger C, no bounded support vector) copy the score of the next smaller C
  // of their gamma and never win. Some cell must be inferred here, or this checks nothing.
  const size_t num_g = o.gamma_grid.size();
  int inferred = 0;
  for (size_t i = 0; i < rep.grid.size(); ++i) {
    if (!rep.grid[i].inferred) continue;
    ++inferred;
    EXPECT_NE(static_cast<int>(i), rep.best);
    ASSERT_GE(i, num_g) << "the smallest C is always trained";
    EXPECT_EQ(rep.grid[i].score, rep.grid[i - num_g].score) << i;
    EXPECT_EQ(rep.grid[i].gamma_d, rep.grid[i - num_g].gamma_d) << i;
    EXPECT_GT(rep.grid[i].c, rep.grid[i - num_g].c) << i;
  }
  EXPECT_GT(inferred, 0) << "no grid cell was inferred";
}

TEST(GridSearchTest, HoldoutSplitAndSignConventionWhenTheSecondClassComesFirst) {
  // Bramble points first: libsvm meets label -1 first; decisions must still be > 0 for grass.
  LabelledPoints d;
  Rng rng(6, "test.sign");
  for (int i = 0; i < 40; ++i) d.Add({3 + rng.Normal(), rng.Normal()}, kBramble);
  for (int i = 0; i < 40; ++i) d.Add({-3 + rng.Normal(), rng.Normal()}, kGrass);
  for (NodeKernel k : {NodeKernel::kRbf, NodeKernel::kLinear, NodeKernel::kKnn}) {
    TrainOptions o;
    o.kernel = k;
    o.holdout_fraction = 0.5;
    NodeReport rep;
    const auto node = TrainNode(d, kGrass, kBramble, o, &rep);
    EXPECT_EQ(node->kernel(), k);
    EXPECT_GT(node->Decision(std::vector<double>{-3, 0}), 0) << NodeKernelName(k);
    EXPECT_LT(node->Decision(std::vector<double>{3, 0}), 0) << NodeKernelName(k);
    if (k != NodeKernel::kKnn) {
      EXPECT_EQ(rep.grid[rep.best].score, 1.0);
    } else {
      EXPECT_TRUE(rep.grid.empty());
    }
  }
  EXPECT_THROW(TrainNode(d, kBramble, kGrass, TrainOptions{}), std::invalid_argument);
}

TEST(DagTest, ANodeWithEveryDimensionConstantIsRefusedAndDroppedOnesAreListed) {
  // grass and bramble differ only in dimension 0; treeBig and bush are the same constant point.
  LabelledPoints d;
  Rng rng(8, "test.constant");
  for (int i = 0; i < 20; ++i) {
    d.Add({rng.Normal() - 3, 5.0}, kGrass);
    d.Add({rng.Normal() + 3, 5.0}, kBramble);
  }
  TrainOptions o = Fast();
  const DagClassifier dag = TrainDag(d, o);
  const std::vector<std::string> w = ModelWarnings(dag);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0],
            "node grass/bramble: dropped 1 of 2 feature dimensions, constant over its training "
            "points (1)");
  for (int i = 0; i < 3; ++i) {
    d.Add({1.0, 5.0}, kTree);
    d.Add({1.0, 5.0}, kBush);
  }
  try {
    TrainDag(d, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "classifier: node bush/treeBig: every one of its 2 feature dimensions is "
                 "constant over its training points; nothing to classify by");
  }
}

TEST(DagTest, OneGridDefault) {
  // TrainOptions and the experiment suites' classifier share one default grid.
  const TrainOptions o;
  const TrainOptions s = MakeTrainOptions(ClassifierSpec{}, 1);
  EXPECT_EQ(o.c_grid, s.c_grid);
  EXPECT_EQ(o.gamma_grid, s.gamma_grid);
  EXPECT_EQ(o.c_grid.front(), 0.5);
  EXPECT_EQ(o.gamma_grid.back(), 2.0);
}

// ---- splitting before balancing ----

// `sequences` labelled sequences of `windows` windows of class `cls`, two points per window
// (double-data), ids continuing from the points already in `d`.
void AddSequences(LabelledPoints& d, TerrainClass cls, int sequences, int windows, Rng& rng) {
  const int64_t base = d.HasSources() ? d.source.back() + 1 : 0;
  const int64_t seq0 = d.HasSources() ? d.sequence.back() + 1 : 0;
  for (int s = 0; s < sequences; ++s)
    for (int w = 0; w < windows; ++w)
      for (int k = 0; k < 2; ++k)
        d.Add({rng.Normal() + 3 * static_cast<int>(cls), rng.Normal()}, cls, seq0 + s,
              base + s * windows + w);
}

TEST(SplitTest, WholeWindowsInContiguousBlocksOfEachSequence) {
  LabelledPoints d;
  Rng rng(3, "test.split");
  AddSequences(d, kGrass, 4, 50, rng);  // 200 windows: blocks of 200 / (4 * 5) = 10
  AddSequences(d, kTree, 1, 3, rng);    // 3 windows: blocks of 1
  const std::vector<int> f = SplitBySourceWindow(d, 5, 0, 9);
  ASSERT_EQ(f.size(), d.size());
  std::map<int64_t, int> fold_of_window;
  std::array<std::array<int, 5>, kNumClassesForTest> per_fold{};
  for (size_t i = 0; i < d.size(); ++i) {
    ASSERT_GE(f[i], 0);
    ASSERT_LT(f[i], 5);
    const auto [it, fresh] = fold_of_window.emplace(d.source[i], f[i]);
    EXPECT_EQ(it->second, f[i]) << "the points of window " << d.source[i] << " are split";
    if (fresh) ++per_fold[static_cast<int>(d.y[i])][f[i]];
  }
  for (int k = 0; k < 5; ++k) EXPECT_EQ(per_fold[0][k], 40) << k;
  // Grass: every block of 10 consecutive windows of a sequence lies in one fold.
  for (int64_t w = 0; w < 200; w += 10)
    for (int64_t v = w; v < w + 10; ++v) EXPECT_EQ(fold_of_window[v], fold_of_window[w]) << v;
  // treeBig's 3 windows go to 3 different folds.
  std::set<int> tree_folds;
  for (int64_t v = 200; v < 203; ++v) tree_folds.insert(fold_of_window[v]);
  EXPECT_EQ(tree_folds.size(), 3u);
  // Holdout: half of each class's windows held out (split 0), whole blocks.
  const std::vector<int> h = SplitBySourceWindow(d, 5, 0.5, 9);
  std::array<int, 2> grass{}, tree{};
  std::map<int64_t, int> seen;
  for (size_t i = 0; i < d.size(); ++i)
    if (seen.emplace(d.source[i], h[i]).second) ++(d.y[i] == kGrass ? grass : tree)[h[i]];
  EXPECT_EQ(grass[0], 100);
  EXPECT_EQ(tree[0], 2);  // round(1.5)
  EXPECT_EQ(tree[1], 1);
  EXPECT_EQ(SplitBySourceWindow(d, 5, 0.5, 9), h);  // deterministic
  EXPECT_NE(SplitBySourceWindow(d, 5, 0.5, 10), h);
  EXPECT_THROW(SplitBySourceWindow(d, 1, 0, 9), std::invalid_argument);
}

TEST(SplitTest, HeldOutWindowsAreNeverBalancedCopies) {
  // treeBig has 2 windows against 60 of grass: the old order (balance, then split) repeated it
  // to 60 copies and held out 30 of them, each also trained on. Now one window is held out,
  // once, and the training part repeats only the other.
  LabelledPoints d;
  Rng rng(4, "test.split");
  AddSequences(d, kGrass, 2, 30, rng);
  AddSequences(d, kTree, 1, 2, rng);
  TrainOptions o = Fast();
  o.holdout_fraction = 0.5;
  std::vector<NodeReport> reps;
  TrainDag(d, o, {}, &reps);
  ASSERT_EQ(reps.size(), 1u);
  const std::vector<int> split = SplitBySourceWindow(d, o.folds, o.holdout_fraction, o.seed);
  int64_t held_grass = 0;
  for (size_t i = 0; i < d.size(); ++i) held_grass += d.y[i] == kGrass && split[i] == 0;
  EXPECT_GE(held_grass, 60);  // at least 30 grass windows, 2 points each
  EXPECT_EQ(reps[0].held_out_first, held_grass);
  EXPECT_EQ(reps[0].held_out_second, 2);  // 1 treeBig window, 2 points
  // The final model balances all the data: 120 points each.
  EXPECT_EQ(reps[0].first_points, 120);
  EXPECT_EQ(reps[0].second_points, 120);
  // 5-fold: every point held out exactly once.
  o.holdout_fraction = 0;
  o.folds = 5;
  TrainDag(d, o, {}, &reps);
  EXPECT_EQ(reps[0].held_out_first, 120);
  EXPECT_EQ(reps[0].held_out_second, 4);
}

TEST(KnnNodeTest, InverseDistanceWeightsAndExactDuplicates) {
  // Whitening of dimension 1 that is the identity.
  const Whitening id({0.0}, {1.0}, 1);
  const KnnNode n(kGrass, kBush, id, 3, {{0}, {1}, {1}, {4}, {5}},
                  {kGrass, kBush, kGrass, kBush, kBush});
  // At 0.9: neighbours 1 (bush), 1 (grass), 0 (grass): weights 10, 10, 1/0.9.
  const double w = 1 / 0.9;
  EXPECT_NEAR(n.Decision(std::vector<double>{0.9}), (10 + w - 10) / (20 + w), 1e-12);
  // Exactly on the duplicated point 1: only the two at distance 0 vote, one each: a tie -> 0.
  EXPECT_EQ(n.Decision(std::vector<double>{1}), 0.0);
  EXPECT_EQ(n.Predict(std::vector<double>{1}), kGrass);
  EXPECT_EQ(n.Decision(std::vector<double>{5}), -1.0);
  EXPECT_EQ(n.Predict(std::vector<double>{4.6}), kBush);
  EXPECT_THROW(KnnNode(kGrass, kBush, id, 3, {{0}}, {kBramble}), std::invalid_argument);
  EXPECT_THROW(KnnNode(kGrass, kBush, id, 0, {{0}}, {kGrass}), std::invalid_argument);
}

TEST(SvmNodeTest, DecisionFunctionsOfBothKernels) {
  const Whitening id({0.0, 0.0}, {1.0, 0.0, 0.0, 1.0}, 2);
  // RBF: one support vector at the origin, coefficient 1: exp(-0.5 |z|^2) - rho.
  const SvmNode k(kGrass, kBush, id, NodeKernel::kRbf, 1, 0.5, 0, {{0, 0}}, {1}, 1);
  for (double x : {0.0, 1e-8, 0.3, 1.0, 2.5, 7.0, 30.0}) {
    const double want = std::exp(-0.5 * x * x);
    EXPECT_NEAR(k.Decision(std::vector<double>{x, 0}), want, 4e-16 * want) << x;
  }
  const SvmNode rbf(kGrass, kBush, id, NodeKernel::kRbf, 1, 0.5, 0.25, {{0, 0}}, {1}, 1);
  EXPECT_EQ(rbf.Decision(std::vector<double>{100, 0}), -0.25);  // e^-5000 underflows to 0
  EXPECT_EQ(rbf.Predict(std::vector<double>{0.5, 0.5}), kGrass);
  EXPECT_EQ(rbf.Predict(std::vector<double>{2, 0}), kBush);
  // Linear: w = 2 * (1, 0) - 1 * (0, 1) = (2, -1), rho 1.
  const SvmNode lin(kGrass, kBush, id, NodeKernel::kLinear, 1, 0, 1, {{1, 0}, {0, 1}}, {2, -1}, 1);
  EXPECT_EQ(lin.Decision(std::vector<double>{3, 1}), 4.0);
  EXPECT_THROW(SvmNode(kGrass, kBush, id, NodeKernel::kRbf, 1, 0, 0, {{0, 0}}, {1}, 1),
               std::invalid_argument);
  EXPECT_THROW(SvmNode(kGrass, kBush, id, NodeKernel::kRbf, 1, 1, 0, {{0}}, {1}, 1),
               std::invalid_argument);
  EXPECT_THROW(SvmNode(kBush, kGrass, id, NodeKernel::kRbf, 1, 1, 0, {{0, 0}}, {1}, 1),
               std::invalid_argument);
  EXPECT_THROW(rbf.Decision(std::vector<double>{1}), std::invalid_argument);
}

// ---- the DAG ----

TEST(DagTest, EqualsExhaustiveVotingOnSeparableBlobs) {
  const std::vector<TerrainClass> all(triallog::kAllClasses.begin(), triallog::kAllClasses.end());
  for (int num : {5, 7}) {
    const std::vector<TerrainClass> cls(all.begin(), all.begin() + num);
    const LabelledPoints train = Blobs(cls, 30, 4, 8, 10 + num);
    const LabelledPoints test = Blobs(cls, 40, 4, 8, 10 + num, "test.blobs.test");
    const DagClassifier dag = TrainDag(train, Fast());
    EXPECT_EQ(dag.classes(), cls);
    EXPECT_EQ(dag.num_nodes(), num * (num - 1) / 2);
    EXPECT_EQ(dag.dim(), 4);
    const auto p = dag.Predict(test.x);
    EXPECT_EQ(p, dag.PredictByVoting(test.x));
    EXPECT_GE(Accuracy(dag, test), 0.99) << num;
    for (size_t i = 0; i < 20; ++i) EXPECT_EQ(dag.Predict(test.x[i]), p[i]);
  }
}

TEST(DagTest, KnnBaselineAndLinearNodes) {
  const std::vector<TerrainClass> cls = {kGrass, kPavement, kBramble, kBush, kTree};
  const LabelledPoints train = Blobs(cls, 30, 3, 8, 21);
  const LabelledPoints test = Blobs(cls, 30, 3, 8, 21, "test.blobs.test");
  for (NodeKernel k : {NodeKernel::kKnn, NodeKernel::kLinear}) {
    TrainOptions o = Fast();
    o.kernel = k;
    const DagClassifier dag = TrainDag(train, o);
    EXPECT_GE(Accuracy(dag, test), 0.97) << NodeKernelName(k);
    EXPECT_EQ(dag.Predict(test.x), dag.PredictByVoting(test.x));
    EXPECT_EQ(dag.node(0).kernel(), k);
  }
  // k-NN: a training point is predicted as its class.
  TrainOptions o = Fast();
  o.kernel = NodeKernel::kKnn;
  const DagClassifier knn = TrainDag(train, o);
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(knn.Predict(train.x[i]), train.y[i]);
}

TEST(DagTest, RbfSolvesXorThatLinearCannot) {
  const LabelledPoints train = Xor(40, 30, "test.xor");
  const LabelledPoints test = Xor(50, 31, "test.xor.test");
  TrainOptions o;
  o.threads = 2;
  const DagClassifier rbf = TrainDag(train, o);
  EXPECT_GE(Accuracy(rbf, test), 0.97);
  o.kernel = NodeKernel::kLinear;
  const DagClassifier lin = TrainDag(train, o);
  EXPECT_LE(Accuracy(lin, test), 0.75);
}

TEST(DagTest, ClassListAndNodeLookup) {
  const LabelledPoints train = Blobs({kGrass, kBramble, kTree}, 20, 3, 8, 40);
  const std::vector<TerrainClass> list = {kTree, kGrass, kBramble};
  const DagClassifier dag = TrainDag(train, Fast(), list);
  EXPECT_EQ(dag.classes(), (std::vector<TerrainClass>{kGrass, kBramble, kTree}));
  EXPECT_EQ(dag.node(kTree, kGrass).first(), kGrass);
  EXPECT_EQ(dag.node(kTree, kGrass).second(), kTree);
  EXPECT_EQ(&dag.node(1), &dag.node(kGrass, kTree));  // order (0,1), (0,2), (1,2)
  EXPECT_THROW(dag.node(kGrass, kBush), std::out_of_range);
  EXPECT_THROW(dag.node(kGrass, kGrass), std::out_of_range);
  const std::vector<TerrainClass> missing = {kGrass, kBramble, kTree, kBush};
  EXPECT_THROW(TrainDag(train, Fast(), missing), std::invalid_argument);
  const std::vector<TerrainClass> partial = {kGrass, kBramble};
  EXPECT_THROW(TrainDag(train, Fast(), partial), std::invalid_argument);
  const std::vector<TerrainClass> twice = {kGrass, kGrass, kBramble, kTree};
  EXPECT_THROW(TrainDag(train, Fast(), twice), std::invalid_argument);
}

TEST(DagTest, BadInputsThrowClearMessages) {
  const LabelledPoints one = Blobs({kGrass}, 20, 3, 8, 50);
  try {
    TrainDag(one, Fast());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "TrainDag: needs at least 2 classes, got 1 (grass)");
  }
  EXPECT_THROW(TrainDag(LabelledPoints{}, Fast()), std::invalid_argument);
  // treeBig has 2 source windows: one to train on and one to hold out, for any balancing (the
  // split is drawn before it); a single window is trained on in every split and its nodes are
  // scored by the other class's recall.
  LabelledPoints few = Blobs({kGrass, kBramble}, 20, 3, 8, 51);
  few.Add({0, 0, 0}, kTree);
  few.Add({1, 0, 0}, kTree);
  TrainOptions o = Fast();
  for (BalanceRule r :
       {BalanceRule::kSmallestClass, BalanceRule::kSmallestGround, BalanceRule::kNone}) {
    o.balance = r;
    EXPECT_NO_THROW(TrainDag(few, o)) << BalanceRuleName(r);
  }
  LabelledPoints single = few;
  single.x.pop_back();
  single.y.pop_back();
  std::vector<NodeReport> reps;
  TrainDag(single, o, {}, &reps);
  ASSERT_EQ(reps.size(), 3u);
  EXPECT_EQ(reps[1].second, kTree);
  EXPECT_EQ(reps[1].held_out_second, 0);
  EXPECT_EQ(reps[1].held_out_first, 20);
  EXPECT_EQ(SplitBySourceWindow(single, 3, 0, 1).back(), kAlwaysTrain);
  o.holdout_fraction = 0.5;
  EXPECT_NO_THROW(TrainDag(few, o));
  LabelledPoints nan = few;
  nan.x[3][2] = INFINITY;
  EXPECT_THROW(TrainDag(nan, o), std::invalid_argument);
  // Options: every bad field listed.
  TrainOptions bad;
  bad.c_grid = {2, 1};
  bad.folds = 1;
  bad.holdout_fraction = 1;
  try {
    bad.ValidateOrThrow();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "TrainOptions: c_grid must be non-empty, finite, > 0 and strictly increasing; "
                 "folds must be >= 2; holdout_fraction must be in [0, 1) (0: k-fold)");
  }
  EXPECT_THROW(TrainDag(few, bad), std::invalid_argument);
  // Prediction of a point of the wrong dimension or with a non-finite value.
  const DagClassifier dag = TrainDag(few, o);
  EXPECT_THROW(dag.Predict(std::vector<double>{1, 2}), std::invalid_argument);
  EXPECT_THROW(dag.Predict(std::vector<double>{1, NAN, 2}), std::invalid_argument);
  try {
    dag.Predict(std::vector<std::vector<double>>{{1, 2, 3}, {1, 2}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "DagClassifier: point 1: has dimension 2, expected 3");
  }
}

// ---- determinism, save / load ----

TEST(DagTest, ModelsAreIdenticalForAnyThreadCount) {
  const std::vector<TerrainClass> cls = {kGrass, kLeaves, kPavement, kBramble};
  const LabelledPoints train = Blobs(cls, 25, 5, 3, 60);  // overlapping: bounded SVs, real search
  const LabelledPoints test = Blobs(cls, 25, 5, 3, 60, "test.blobs.test");
  std::string text;
  std::vector<TerrainClass> pred;
  for (int threads : {1, 2, 4}) {
    TrainOptions o = Fast();
    o.threads = threads;
    const DagClassifier dag = TrainDag(train, o);
    const auto p = dag.Predict(test.x, threads);
    if (text.empty()) {
      text = dag.ToYaml();
      pred = p;
      continue;
    }
    EXPECT_EQ(dag.ToYaml(), text) << threads << " threads";
    EXPECT_EQ(p, pred) << threads << " threads";
  }
  // The seed matters.
  TrainOptions o = Fast();
  o.seed = 2;
  EXPECT_NE(TrainDag(train, o).ToYaml(), text);
}

TEST(DagTest, SaveLoadRoundTripPredictsIdentically) {
  const std::vector<TerrainClass> cls = {kGrass, kVegSoft, kBramble, kBush};
  const LabelledPoints train = Blobs(cls, 25, 6, 3, 70);
  const LabelledPoints test = Blobs(cls, 60, 6, 3, 70, "test.blobs.test");
  for (NodeKernel k : {NodeKernel::kRbf, NodeKernel::kLinear, NodeKernel::kKnn}) {
    TrainOptions o = Fast();
    o.kernel = k;
    o.holdout_fraction = 0.5;
    o.seed = 12345678901234567890ull;
    const DagClassifier dag = TrainDag(train, o);
    const std::string path = TempFile(std::string(NodeKernelName(k)) + ".yaml");
    dag.Save(path);
    const DagClassifier back = DagClassifier::Load(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.ToYaml(), dag.ToYaml());
    EXPECT_EQ(back.options().seed, o.seed);
    EXPECT_EQ(back.options().holdout_fraction, 0.5);
    EXPECT_EQ(back.Predict(test.x), dag.Predict(test.x));
    EXPECT_EQ(back.PredictByVoting(test.x), dag.PredictByVoting(test.x));
    for (int n = 0; n < dag.num_nodes(); ++n)
      for (size_t i = 0; i < 10; ++i)
        EXPECT_EQ(back.node(n).Decision(test.x[i]), dag.node(n).Decision(test.x[i]));
  }
}

// Replaces the first occurrence of `from` in the model text by `to` and returns the error.
std::string LoadError(const std::string& text, const std::string& from, const std::string& to) {
  std::string t = text;
  const size_t at = t.find(from);
  if (at == std::string::npos) return "(pattern not found: " + from + ")";
  t.replace(at, from.size(), to);
  try {
    DagClassifier::FromYaml(t, "model.yaml");
  } catch (const ClassifierFileError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DagTest, CorruptFilesThrowWithFileAndKey) {
  const LabelledPoints train = Blobs({kGrass, kBramble, kBush}, 12, 2, 6, 80);
  TrainOptions o = Fast();
  o.holdout_fraction = 0.5;
  const std::string text = TrainDag(train, o).ToYaml();
  EXPECT_EQ(LoadError(text, "format: lagrsim-dag-classifier", "format: other"),
            "model.yaml:1:9: error: format: expected 'lagrsim-dag-classifier'");
  EXPECT_EQ(LoadError(text, "  folds: 3", "  folds: three"),
            "model.yaml:10:10: error: options.folds: expected an integer in [2, 2147483647], got "
            "'three'");
  EXPECT_EQ(LoadError(text, "  knn_k: 10", "  knn_k: 10\n  colour: red"),
            "model.yaml:14:3: error: options.colour: unknown key");
  EXPECT_EQ(LoadError(text, "[grass, bramble, bush]", "[grass, bramble, shrub]"),
            "model.yaml:4:27: error: classes[2]: unknown class 'shrub' (expected one of grass, "
            "grass-leaves, pavement, vegSoft, bramble, bush, treeBig)");
  EXPECT_NE(LoadError(text, "rho: ", "rho: x")
                .find("error: nodes[0].svm.rho: expected a finite "
                      "number, got 'x"),
            std::string::npos);
  EXPECT_NE(LoadError(text, "    svm:", "    svn:").find("error: nodes[0].svn: unknown key"),
            std::string::npos);
  EXPECT_NE(LoadError(text, "coefficients: [", "coefficients: [1, ").find("error: nodes[0].svm: "),
            std::string::npos);
  EXPECT_NE(LoadError(text, "mean: [", "mean: [1, ")
                .find("error: nodes[0].whitening.mean: expected 2 numbers, got 3"),
            std::string::npos);
  EXPECT_NE(LoadError(text, "dim: 2", "dim: 2\n]").find("model.yaml:"), std::string::npos);
  EXPECT_NE(LoadError(text, "[grass, bramble, bush]", "[grass, bramble]")
                .find("error: nodes: expected 1 nodes for 2 classes, got 3"),
            std::string::npos);
  EXPECT_THROW(DagClassifier::FromYaml("", "empty.yaml"), ClassifierFileError);
  try {
    DagClassifier::Load("/nonexistent/model.yaml");
    FAIL();
  } catch (const ClassifierFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/model.yaml: error: cannot read", 0), 0u);
  }
  EXPECT_THROW(TrainDag(train, o).Save("/nonexistent/dir/model.yaml"), ClassifierFileError);
}

TEST(DagTest, PrecomputedAndLibsvmKernelsAgree) {
  // Nodes above kernel_matrix_max_points let libsvm compute the kernel: same model up to the
  // solver's tolerance.
  const std::vector<TerrainClass> cls = {kGrass, kBramble, kBush};
  const LabelledPoints train = Blobs(cls, 30, 3, 3, 90);
  const LabelledPoints test = Blobs(cls, 100, 3, 3, 90, "test.blobs.test");
  TrainOptions o = Fast();
  std::vector<NodeReport> pre, lib;
  const DagClassifier a = TrainDag(train, o, {}, &pre);
  o.kernel_matrix_max_points = 0;
  const DagClassifier b = TrainDag(train, o, {}, &lib);
  ASSERT_EQ(pre.size(), lib.size());
  for (size_t n = 0; n < pre.size(); ++n) {
    EXPECT_EQ(pre[n].best, lib[n].best);
    for (size_t i = 0; i < pre[n].grid.size(); ++i)
      EXPECT_NEAR(pre[n].grid[i].score, lib[n].grid[i].score, 0.02);
  }
  const auto pa = a.Predict(test.x), pb = b.Predict(test.x);
  int same = 0;
  for (size_t i = 0; i < pa.size(); ++i) same += pa[i] == pb[i];
  EXPECT_GE(same, static_cast<int>(pa.size()) - 3);
}

}  // namespace
}  // namespace lagr::perception
