// The classifier's libsvm wrapper, the onset scan of clock synchronisation and the interpolation
// kernels they share with core/dsp.h, tested at their own seams.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/dsp.h"
#include "perception/onset_detection.h"
#include "perception/svm_solver.h"

namespace lagr::perception {
namespace {

TEST(InterpolationKernels, LanczosIsExactAtSamplesAndSmoothBetween) {
  std::vector<float> x(64, 0.f);
  x[20] = 1.f;
  EXPECT_EQ(core::dsp::LanczosAt(x, 20.0), 1.0);
  EXPECT_EQ(core::dsp::LanczosAt(x, 21.0), 0.0);
  // Half a sample beside an impulse: sinc(0.5) times the window sinc(0.5 / 8).
  const double a = std::numbers::pi * 0.5, b = a / 8;
  EXPECT_NEAR(core::dsp::LanczosAt(x, 20.5), (std::sin(a) / a) * (std::sin(b) / b), 1e-15);
  // A constant far from the ends stays (nearly) constant between the samples.
  std::vector<float> c(64, 2.f);
  EXPECT_NEAR(core::dsp::LanczosAt(c, 31.3), 2.0, 0.02);
  // Positions beyond the ends only see the samples inside.
  EXPECT_EQ(core::dsp::LanczosAt(x, -20.5), 0.0);
}

TEST(InterpolationKernels, KaiserSincAndBessel) {
  EXPECT_EQ(core::dsp::BesselI0(0), 1.0);
  EXPECT_NEAR(core::dsp::BesselI0(1), 1.2660658777520082, 1e-15);
  EXPECT_NEAR(core::dsp::BesselI0(8), 427.56411572180474, 1e-10);
  const core::dsp::KaiserSinc k(0.5, 10, 7.857);
  EXPECT_DOUBLE_EQ(k(0), 0.5);
  EXPECT_EQ(k(10), 0.0);
  EXPECT_EQ(k(12.5), 0.0);
  EXPECT_EQ(k(3.3), k(-3.3));
  EXPECT_NEAR(k(2), 0.0, 1e-12);  // a zero of sinc(0.5 d)
  EXPECT_GT(k(1), 0.0);
}

TEST(LibsvmWrapper, SeparatesTwoClustersWithEitherKernelForm) {
  using classifier_detail::WhitenedPoints;
  WhitenedPoints pts;
  pts.n = 6;
  pts.k = 1;
  pts.z = {-3, -2.5, -2, 2, 2.5, 3};
  pts.zt = pts.z;
  std::vector<double> y = {-1, -1, -1, 1, 1, 1};
  for (bool pre : {false, true}) {
    classifier_detail::Scratch scratch;
    const classifier_detail::SvmRows rows(scratch, NodeKernel::kLinear, 0.0, pts, pre);
    std::vector<svm_node*> x;
    for (int i = 0; i < pts.n; ++i) x.push_back(rows.row(i));
    std::vector<double> yy = y;
    const auto sol = classifier_detail::SolveSvm(
        x, yy, classifier_detail::LibsvmKernelType(NodeKernel::kLinear, pre), 0.0, 10.0, 1e-6);
    ASSERT_FALSE(sol.sv.empty()) << pre;
    // Decision f(z) = sum coef_i <z_i, z> - rho, positive for the +1 class.
    auto f = [&](double z) {
      double s = -sol.rho;
      for (size_t v = 0; v < sol.sv.size(); ++v) s += sol.coef[v] * pts.z[sol.sv[v]] * z;
      return s;
    };
    EXPECT_GT(f(2.2), 0) << pre;
    EXPECT_LT(f(-2.2), 0) << pre;
    EXPECT_NEAR(f(0), 0, 1e-3) << pre;  // the margin's middle
    if (pre) {
      EXPECT_DOUBLE_EQ(rows.K(1, 4), -2.5 * 2.5);
    }
  }
}

TEST(OnsetScan, FindsOneBangAtItsRise) {
  const double rate = 10000;
  std::vector<float> x(20000, 0.f);
  // A 1 ms half-sine tap at 1.2 s, then a decaying ring.
  const int k0 = 12000;
  for (int i = 0; i < 400; ++i) {
    const double t = i / rate;
    x[k0 + i] = static_cast<float>(t < 0.001 ? std::sin(std::numbers::pi * t / 0.001)
                                             : 0.3 * std::exp(-(t - 0.001) * 200));
  }
  // A little noise floor so the trigger sees a baseline.
  for (size_t i = 0; i < x.size(); ++i) x[i] += static_cast<float>(1e-4 * std::sin(0.7 * i));
  const ClockSyncOptions o;
  const auto r = clock_sync_detail::FindOnsets({x, 0, static_cast<int64_t>(x.size())}, rate, o);
  ASSERT_EQ(r.onsets.size(), 1u);
  EXPECT_NEAR(r.onsets[0].board_time_s, 1.2, 0.0002);
  EXPECT_GT(r.onsets[0].snr, o.min_snr);
  // The same window read from sample 5000 on: board time still counts from the recording start.
  const std::span<const float> part(x.data() + 5000, x.size() - 5000);
  const auto r2 =
      clock_sync_detail::FindOnsets({part, 5000, static_cast<int64_t>(x.size())}, rate, o);
  ASSERT_EQ(r2.onsets.size(), 1u);
  EXPECT_NEAR(r2.onsets[0].board_time_s, r.onsets[0].board_time_s, 1e-9);
  // Silence has no onset.
  const std::vector<float> quiet(20000, 0.f);
  EXPECT_TRUE(clock_sync_detail::FindOnsets({quiet, 0, 20000}, rate, o).onsets.empty());
}

}  // namespace
}  // namespace lagr::perception
