#include "core/dsp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "core/rng.h"

namespace lagr::core::dsp {
namespace {

constexpr double kPi = 3.14159265358979323846;

double ToneGain(Chain c, double fs, double f) {
  double peak = 0;
  for (int i = 0; i < static_cast<int>(fs); ++i) {
    const double y = c.Step(std::sin(2 * kPi * f * i / fs));
    if (i > fs / 2) peak = std::max(peak, std::abs(y));
  }
  return 20 * std::log10(peak);
}

TEST(DspTest, ButterworthLowPassIsMinus3DbAtCutoffAndRollsOffByOrder) {
  const double fs = 48000;
  Chain c;
  c.AddButterworthLowPass(fs, 1000, 4);
  EXPECT_NEAR(ToneGain(c, fs, 100), 0.0, 0.05);
  EXPECT_NEAR(ToneGain(c, fs, 1000), -3.0, 0.1);
  EXPECT_NEAR(ToneGain(c, fs, 4000), -48.2, 1.5);  // 4th order: 24 dB per octave
}

TEST(DspTest, HighPassBlocksDc) {
  Chain c;
  c.AddButterworthHighPass(1000, 10, 2);
  double y = 0;
  for (int i = 0; i < 5000; ++i) y = c.Step(1.0);
  EXPECT_NEAR(y, 0.0, 1e-6);
}

TEST(DspTest, SincInterpolatorReproducesABandLimitedSignal) {
  const double fs = 1000, f = 37;
  std::vector<float> x(4000);
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(std::sin(2 * kPi * f * i / fs));
  SincInterpolator si(0.45);
  for (double pos = 500.3; pos < 3500; pos += 97.77)
    EXPECT_NEAR(si.At(x.data(), static_cast<long>(x.size()), pos), std::sin(2 * kPi * f * pos / fs),
                2e-3);
}

TEST(DspTest, SincInterpolatorRejectsAboveItsCutoff) {
  // Decimating 8x: a tone above the output Nyquist must vanish, one below must pass.
  const double fs = 8000;
  SincInterpolator si(0.45 / 8);
  for (double f : {100.0, 700.0}) {
    std::vector<float> x(16000);
    for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(std::sin(2 * kPi * f * i / fs));
    double peak = 0;
    for (double pos = 4000; pos < 12000; pos += 1)
      peak = std::max(peak, std::abs(si.At(x.data(), 16000, pos)));
    if (f < 400)
      EXPECT_NEAR(peak, 1.0, 0.01);
    else
      EXPECT_LT(peak, 1e-3);
  }
}

TEST(DspTest, ModalBankRingsAtItsModes) {
  const double fs = 20000;
  ModalBank bank(fs, 170, 55, 3, 0.02, 1.0);
  Chain none;
  // Impulse response energy concentrates near 170 Hz: compare tone responses.
  auto gain = [&](double f) {
    ModalBank b = bank;
    double peak = 0;
    for (int i = 0; i < 20000; ++i) {
      const double y = b.Step(std::sin(2 * kPi * f * i / fs));
      if (i > 10000) peak = std::max(peak, std::abs(y));
    }
    return peak;
  };
  EXPECT_GT(gain(170), 10 * gain(120));
}

// The fast kernels promise the very values of the per-sample ones: compared bit for bit.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A cascade like the transducers' and the wind filter's: high-pass, resonance, Butterworth.
std::vector<Biquad> Sections(int count) {
  std::vector<Biquad> s;
  for (int k = 0; s.size() < static_cast<size_t>(count); ++k) {
    s.push_back(Biquad::HighPass(51200, 20 + 7 * k, 0.707));
    s.push_back(Biquad::Peak(51200, 3000 + 500 * k, 4, 12));
    s.push_back(Biquad::LowPass(51200, 9000 - 300 * k, 0.54));
    s.push_back(Biquad::LowPass1(51200, 5000 + 100 * k));
  }
  s.resize(count);
  return s;
}

TEST(DspTest, CascadeInPlaceGivesStepsValuesBitForBitForEveryLength) {
  Rng rng(7, "dsp_test.cascade");
  for (int count = 0; count <= 13; ++count) {
    std::vector<Biquad> a = Sections(count), b = a;
    // Two blocks of odd lengths: the state carries over.
    for (size_t n : {1000u, 333u}) {
      std::vector<double> x(n), y(n);
      for (auto& v : x) v = rng.Uniform() - 0.5;
      for (size_t i = 0; i < n; ++i) {
        double v = x[i];
        for (auto& q : a) v = q.Step(v);
        y[i] = v;
      }
      CascadeInPlace(b.data(), b.size(), x.data(), n);
      for (size_t i = 0; i < n; ++i)
        ASSERT_TRUE(SameBits(x[i], y[i])) << count << " sections, sample " << i;
    }
    for (int k = 0; k < count; ++k)
      EXPECT_TRUE(SameBits(a[k].z1, b[k].z1) && SameBits(a[k].z2, b[k].z2));
  }
}

TEST(DspTest, ChainRunGivesStepsValuesBitForBit) {
  Chain a, b;
  for (Chain* c : {&a, &b}) {
    c->AddButterworthHighPass(51200, 200, 2);
    c->Add(Biquad::Peak(51200, 3000, 4, 12));
    c->AddButterworthLowPass(51200, 10000, 6);
  }
  Rng rng(8, "dsp_test.chain");
  std::vector<double> x(4096), y(4096);
  for (auto& v : x) v = rng.Uniform() - 0.5;
  for (size_t i = 0; i < x.size(); ++i) y[i] = a.Step(x[i]);
  b.Run(x.data(), x.size());
  for (size_t i = 0; i < x.size(); ++i) ASSERT_TRUE(SameBits(x[i], y[i])) << i;
}

TEST(DspTest, ChainRun3GivesStepsValuesBitForBitForOneAndMoreSections) {
  Rng rng(12, "dsp_test.run3");
  for (int order : {2, 4}) {  // one section each (interleaved), two (chain by chain)
    Chain a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k].AddButterworthLowPass(51200, 150 + 40 * k, order);
      b[k].AddButterworthLowPass(51200, 150 + 40 * k, order);
    }
    std::vector<double> x[3], y[3];
    for (int k = 0; k < 3; ++k) {
      x[k].resize(2500);
      for (auto& v : x[k]) v = rng.Uniform() - 0.5;
      y[k] = x[k];
      for (auto& v : y[k]) v = a[k].Step(v);
    }
    Chain::Run3(b, {x[0].data(), x[1].data(), x[2].data()}, 2500);
    for (int k = 0; k < 3; ++k)
      for (size_t i = 0; i < 2500; ++i) ASSERT_TRUE(SameBits(x[k][i], y[k][i])) << order << k << i;
  }
}

TEST(DspTest, ModalBankRunGivesStepsValuesBitForBitForEveryModeCount) {
  Rng rng(9, "dsp_test.modes");
  for (int modes = 1; modes <= 10; ++modes) {
    ModalBank a(51200, 180, 55, modes, 0.02, 1.0), b = a;
    a.ScaleModes({1.3, -0.4, 0.8});
    b.ScaleModes({1.3, -0.4, 0.8});
    std::vector<double> x(3000), y(3000, 0.0), want(3000);
    for (auto& v : x) v = rng.Uniform() - 0.5;
    for (size_t i = 0; i < x.size(); ++i) want[i] = a.Step(x[i]);
    b.Run(x.data(), y.data(), x.size());
    for (size_t i = 0; i < x.size(); ++i)
      ASSERT_TRUE(SameBits(y[i], want[i])) << modes << " modes, sample " << i;
  }
}

TEST(DspTest, RoundHalfAwayAndFloorToIntEqualTheLibrarysForEveryKindOfValue) {
  std::vector<double> v = {0.0,
                           -0.0,
                           0.5,
                           -0.5,
                           1.5,
                           -1.5,
                           2.5,
                           -2.5,
                           0.49999999999999994,
                           -0.49999999999999994,
                           1e15 + 0.5,
                           -1e15 - 0.5,
                           0x1p52,
                           -0x1p52,
                           0x1p52 + 1,
                           1e300,
                           -1e300,
                           3.0,
                           -3.0,
                           1e-310};
  Rng rng(10, "dsp_test.round");
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::pow(2.0, rng.Uniform(-4, 40));
    v.push_back((rng.Uniform() - 0.5) * scale);
    v.push_back(std::round(v.back()) + (rng.Uniform() < 0.5 ? 0.5 : -0.5));  // exact halves
  }
  for (double x : v) {
    ASSERT_TRUE(SameBits(RoundHalfAway(x), std::round(x))) << x;
    if (std::fabs(x) < 0x1p62) {
      ASSERT_EQ(FloorToInt(x), static_cast<int64_t>(std::floor(x))) << x;
    }
  }
}

TEST(DspTest, SincInterpolatorAtInPlaceGivesAtsValues) {
  const SincInterpolator s(0.45 * 44100 / 51200, 12);
  Rng rng(11, "dsp_test.sinc");
  std::vector<float> x(2000);
  for (auto& v : x) v = static_cast<float>(rng.Uniform() - 0.5);
  std::vector<double> pos(500), want(500);
  for (size_t j = 0; j < pos.size(); ++j) {
    pos[j] = rng.Uniform(-20, 2020);  // also near and beyond both ends
    want[j] = s.At(x.data(), static_cast<long>(x.size()), pos[j]);
  }
  s.AtInPlace(x.data(), static_cast<long>(x.size()), pos.data(), pos.size());
  for (size_t j = 0; j < pos.size(); ++j) ASSERT_TRUE(SameBits(pos[j], want[j])) << j;
}

}  // namespace
}  // namespace lagr::core::dsp
