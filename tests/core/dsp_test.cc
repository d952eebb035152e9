#include "core/dsp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

}  // namespace
}  // namespace lagr::core::dsp
