// Tests of the keyed random streams: determinism, independence of keys, distributions, goldens.
#include "core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace lagr::core {
namespace {

constexpr int kDraws = 100000;

std::vector<uint64_t> First(Rng r, int n) {
  std::vector<uint64_t> v(n);
  for (auto& x : v) x = r.Next();
  return v;
}

TEST(Rng, GoldenValues) {
  // Pinned once: a change of the seeding or of the generator changes every simulation.
  Rng r(42, "test", 0);
  EXPECT_EQ(r.Next(), 0xead4f1c7a025a8d9ULL);
  EXPECT_EQ(r.Next(), 0xb35cfedd47c46808ULL);
  EXPECT_EQ(r.Next(), 0x5b3b77ee98c2822eULL);
}

TEST(Rng, HashNameIsFnv1a) {
  EXPECT_EQ(HashName(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(HashName("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(HashName("foobar"), 0x85944171f73967e8ULL);
}

TEST(Rng, SameKeySameSequence) {
  EXPECT_EQ(First(Rng(7, "lidar", 3), 1000), First(Rng(7, "lidar", 3), 1000));
  // Derived draws too, including the cached second normal.
  Rng a(7, "terrain", 1), b(7, "terrain", 1);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(a.Normal(), b.Normal());
    EXPECT_EQ(a.Uniform(), b.Uniform());
    EXPECT_EQ(a.Poisson(3.0), b.Poisson(3.0));
    EXPECT_EQ(a.Below(10), b.Below(10));
  }
}

TEST(Rng, DifferentKeyDifferentSequence) {
  const auto base = First(Rng(7, "lidar", 3), 16);
  EXPECT_NE(First(Rng(8, "lidar", 3), 16), base);
  EXPECT_NE(First(Rng(7, "lidaR", 3), 16), base);
  EXPECT_NE(First(Rng(7, "camera", 3), 16), base);
  EXPECT_NE(First(Rng(7, "lidar", 4), 16), base);
  EXPECT_NE(First(Rng(7, "lidar", 0), 16), base);
  // Neighbouring seeds and indices do not give shifted copies of one stream.
  const auto s0 = First(Rng(0, "x", 0), 64), s1 = First(Rng(1, "x", 0), 64);
  const auto i1 = First(Rng(0, "x", 1), 64);
  for (int k = 0; k < 64; ++k) {
    for (int j = 0; j < 64; ++j) {
      EXPECT_NE(s0[k], s1[j]);
      EXPECT_NE(s0[k], i1[j]);
    }
  }
}

TEST(Rng, UniformInUnitIntervalWithMeanHalf) {
  Rng r(1, "uniform");
  double sum = 0, lo = 1, hi = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.01);
  EXPECT_LT(lo, 1e-3);
  EXPECT_GT(hi, 1 - 1e-3);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.Uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

TEST(Rng, NormalMeanZeroStdOne) {
  Rng r(2, "normal");
  double sum = 0, sum2 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = r.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum2 / kDraws - mean * mean), 1.0, 0.02);
  Rng s(2, "normal-scaled");
  double ssum = 0;
  for (int i = 0; i < kDraws; ++i) ssum += s.Normal(10.0, 0.5);
  EXPECT_NEAR(ssum / kDraws, 10.0, 0.01);
}

TEST(Rng, PoissonMeans) {
  // Tolerances are about 6 standard errors of the mean (sqrt(mean / kDraws)).
  const struct { double mean, tol; } cases[] = {{0.5, 0.015}, {5.0, 0.045}, {80.0, 0.17}};
  for (const auto& c : cases) {
    Rng r(3, "poisson", static_cast<uint64_t>(c.mean * 10));
    double sum = 0, sum2 = 0;
    for (int i = 0; i < kDraws; ++i) {
      const double k = static_cast<double>(r.Poisson(c.mean));
      sum += k;
      sum2 += k * k;
    }
    const double mean = sum / kDraws, var = sum2 / kDraws - mean * mean;
    EXPECT_NEAR(mean, c.mean, c.tol) << "mean " << c.mean;
    EXPECT_NEAR(var, c.mean, 0.05 * c.mean) << "variance, mean " << c.mean;
  }
  Rng r(3, "poisson-zero");
  EXPECT_EQ(r.Poisson(0.0), 0u);
  EXPECT_EQ(r.Poisson(-1.0), 0u);
}

TEST(Rng, BelowIsUniform) {
  constexpr int kBins = 7;
  Rng r(4, "below");
  std::vector<int> count(kBins, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const uint64_t k = r.Below(kBins);
    ASSERT_LT(k, static_cast<uint64_t>(kBins));
    ++count[k];
  }
  double chi2 = 0;
  const double expected = static_cast<double>(n) / kBins;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 22.46);  // 99.9 % quantile of chi-square with 6 degrees of freedom
  for (int i = 0; i < 100; ++i) EXPECT_EQ(r.Below(1), 0u);
  // A bound just above 2^63 forces the rejection loop to reject about half the raw values.
  const uint64_t big = (1ULL << 63) + 1;
  for (int i = 0; i < 100; ++i) EXPECT_LT(r.Below(big), big);
}

}  // namespace
}  // namespace lagr::core
