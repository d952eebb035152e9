#include "perception/features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

namespace lagr::perception {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRate = 10000;  // Hz
constexpr int kN = 2000;         // 200 ms at kRate: 5 Hz bins, Nyquist 5000 Hz

std::vector<double> Sine(double f_hz, int n = kN, double rate = kRate, double amp = 1,
                         double phase = 0.3) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = amp * std::sin(2 * kPi * f_hz * i / rate + phase);
  return x;
}

std::vector<double> Noise(int n, unsigned seed, double sigma = 1) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> nd(0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = nd(gen);
  return x;
}

WindowFeatures Analyse(const std::vector<double>& x, double rate = kRate,
                       const Spectrum* prev = nullptr, const FeatureOptions& opt = {}) {
  return AnalyseWindow(std::span<const double>(x), rate, prev, opt);
}

TEST(FeaturesTest, PureToneCentroidAndSpread) {
  // Tones on a bin centre: the centroid is the tone's frequency within one bin, and the spread
  // is the Hamming main lobe's (under one bin), tiny next to a flat spectrum's
  // Nyquist / sqrt(12) = 1443 Hz.
  for (double f : {50.0, 1000.0, 2500.0, 4000.0}) {
    SCOPED_TRACE(f);
    const WindowFeatures w = Analyse(Sine(f));
    EXPECT_NEAR(w.centroid_hz, f, kRate / kN);
    EXPECT_LT(w.std_hz, kRate / kN);
    EXPECT_NEAR(w.rolloff_hz, f, kRate / kN);
  }
}

TEST(FeaturesTest, SineZeroCrossingRate) {
  // 2 f crossings per second, within one crossing per window (1 / 0.2 s = 5 Hz).
  for (double f : {10.0, 37.0, 440.0, 1234.5, 3000.0}) {
    SCOPED_TRACE(f);
    EXPECT_NEAR(Analyse(Sine(f)).zcr_hz, 2 * f, kRate / kN);
  }
  // Exact zeros are skipped: a sine starting at 0 and hitting 0 at every half period.
  EXPECT_NEAR(Analyse(Sine(50, kN, kRate, 1, 0)).zcr_hz, 100, kRate / kN);
}

TEST(FeaturesTest, WhiteNoiseSpectrumIsFlat) {
  // The mean normalised spectrum of many windows is flat; one window's moments are those of a
  // uniform distribution on [0, Nyquist].
  const double nyq = kRate / 2;
  const int windows = 200;
  std::vector<double> mean(kN / 2 + 1, 0.0);
  for (int i = 0; i < windows; ++i) {
    const Spectrum s = AnalyseWindow(std::span<const double>(Noise(kN, 100 + i)), kRate).spectrum;
    ASSERT_EQ(s.p.size(), mean.size());
    for (size_t k = 0; k < s.p.size(); ++k) mean[k] += s.p[k] / windows;
  }
  // Interior bins (DC and Nyquist bins have a different distribution).
  double m = 0, v = 0;
  const int lo = 2, hi = kN / 2 - 2;
  for (int k = lo; k < hi; ++k) m += mean[k];
  m /= hi - lo;
  for (int k = lo; k < hi; ++k) v += (mean[k] - m) * (mean[k] - m);
  const double sd = std::sqrt(v / (hi - lo));
  EXPECT_LT(sd / m, 0.1);
  const WindowFeatures w = Analyse(Noise(kN, 7));
  EXPECT_NEAR(w.centroid_hz, nyq / 2, 0.03 * nyq);
  EXPECT_NEAR(w.rolloff_hz, 0.8 * nyq, 0.03 * nyq);
  EXPECT_NEAR(w.std_hz, nyq / std::sqrt(12.0), 0.03 * nyq);
  EXPECT_NEAR(w.skewness, 0, 0.05);
  EXPECT_NEAR(w.kurtosis, 1.8, 0.05);
  EXPECT_NEAR(w.zcr_hz, nyq, 0.05 * nyq);  // white noise changes sign every other sample
}

TEST(FeaturesTest, SpectrumSumsToOne) {
  const Spectrum s = NormalisedSpectrum(std::span<const double>(Noise(kN, 3)), kRate);
  EXPECT_EQ(s.window_samples, kN);
  EXPECT_EQ(s.rate_hz, kRate);
  EXPECT_EQ(s.p.size(), size_t{kN / 2 + 1});
  EXPECT_NEAR(std::accumulate(s.p.begin(), s.p.end(), 0.0), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.BinHz(), 5.0);
  EXPECT_DOUBLE_EQ(s.FrequencyHz(200), 1000.0);
  // Odd N: (N - 1) / 2 + 1 bins.
  const Spectrum odd = NormalisedSpectrum(std::span<const double>(Noise(101, 3)), 1000);
  EXPECT_EQ(odd.p.size(), 51u);
}

TEST(FeaturesTest, SpectrumMatchesDirectDft) {
  // Scaling, symmetric Hamming, |DFT| of bins 0..N/2, normalised: against an O(N^2) DFT, for
  // even and odd N.
  for (int n : {64, 65, 10}) {
    SCOPED_TRACE(n);
    const std::vector<double> x = Noise(n, 40 + n, 3.0);
    double m = 0;
    for (double v : x) m = std::max(m, std::abs(v));
    std::vector<double> ref(n / 2 + 1);
    double sum = 0;
    for (int k = 0; k <= n / 2; ++k) {
      double re = 0, im = 0;
      for (int i = 0; i < n; ++i) {
        const double w = 0.54 - 0.46 * std::cos(2 * kPi * i / (n - 1));
        re += x[i] / m * w * std::cos(2 * kPi * k * i / n);
        im -= x[i] / m * w * std::sin(2 * kPi * k * i / n);
      }
      ref[k] = std::hypot(re, im);
      sum += ref[k];
    }
    FeatureOptions plain;  // x / max|x|, no mean removed (as the reference)
    plain.subtract_mean = false;
    const Spectrum s = NormalisedSpectrum(std::span<const double>(x), 1000, plain);
    ASSERT_EQ(s.p.size(), ref.size());
    for (size_t k = 0; k < ref.size(); ++k) EXPECT_NEAR(s.p[k], ref[k] / sum, 1e-12) << k;
  }
}

TEST(FeaturesTest, EnergyEntropy) {
  // The plain scaling (no mean removed: an impulse keeps all its energy in one subframe).
  FeatureOptions plain;
  plain.subtract_mean = false;
  // An impulse: all energy in one subframe.
  std::vector<double> impulse(kN, 0.0);
  impulse[777] = 0.3;
  const WindowFeatures w = Analyse(impulse, kRate, nullptr, plain);
  EXPECT_EQ(w.entropy_bits, 0.0);
  EXPECT_DOUBLE_EQ(w.ste, 1.0);
  // Constant-amplitude noise (random signs): every subframe holds a tenth of the energy.
  std::mt19937 gen(5);
  std::vector<double> signs(kN);
  for (double& v : signs) v = (gen() & 1) ? 1 : -1;
  EXPECT_NEAR(Analyse(signs, kRate, nullptr, plain).entropy_bits, std::log2(10.0), 1e-12);
  // Gaussian noise: close to log2(10).
  EXPECT_NEAR(Analyse(Noise(kN, 11), kRate, nullptr, plain).entropy_bits, std::log2(10.0), 0.02);
  // Energy in two of the ten subframes, equally: 1 bit.
  std::vector<double> two(kN, 0.0);
  two[10] = 1;
  two[kN - 10] = -1;
  EXPECT_NEAR(Analyse(two, kRate, nullptr, plain).entropy_bits, 1.0, 1e-12);
  // N not divisible by k: subframes of floor(jN/k) boundaries, still log2(10) for flat energy.
  std::vector<double> flat(1003, 1.0);
  for (size_t i = 0; i < flat.size(); i += 2) flat[i] = -1;
  EXPECT_NEAR(Analyse(flat, 5015, nullptr, plain).entropy_bits, std::log2(10.0), 1e-4);
}

TEST(FeaturesTest, ShortTimeEnergyOfSquareWave) {
  // A square wave of any amplitude scales to full scale: STE = N.
  std::vector<double> sq(kN);
  for (int i = 0; i < kN; ++i) sq[i] = ((i / 25) % 2) ? 3.5 : -3.5;
  const WindowFeatures w = Analyse(sq);
  EXPECT_DOUBLE_EQ(w.ste, kN);
  EXPECT_NEAR(w.zcr_hz, 2 * 200, kRate / kN);  // period 50 samples: 200 Hz
  // A full-scale sine: N / 2.
  EXPECT_NEAR(Analyse(Sine(1000, kN, kRate, 1, kPi / 2)).ste, kN / 2.0, 1e-6);
}

TEST(FeaturesTest, Flux) {
  // A periodic signal whose windows are sample-for-sample identical: flux 0 after the first.
  std::vector<double> pattern = Noise(100, 21);
  std::vector<double> sig(10 * kN);
  for (size_t i = 0; i < sig.size(); ++i) sig[i] = pattern[i % pattern.size()];
  const auto windows = CutWindows({0, static_cast<int64_t>(sig.size())}, kRate, 0.2);
  ASSERT_EQ(windows.size(), 19u);
  const auto feats =
      SequenceFeatures(std::span<const double>(sig), kRate, windows, FeatureSet::kGianna);
  ASSERT_EQ(feats.size(), windows.size());
  for (const auto& f : feats) EXPECT_EQ(f[5], 0.0);
  // Different windows: > 0; the first window of a sequence: 0.
  const WindowFeatures a = Analyse(Sine(1000));
  const WindowFeatures b = Analyse(Noise(kN, 2), kRate, &a.spectrum);
  EXPECT_EQ(a.flux, 0.0);
  EXPECT_GT(b.flux, 0.0);
  double expected = 0;
  for (size_t k = 0; k < a.spectrum.p.size(); ++k)
    expected += std::pow(b.spectrum.p[k] - a.spectrum.p[k], 2);
  EXPECT_DOUBLE_EQ(b.flux, expected);
  EXPECT_EQ(Analyse(Sine(1000), kRate, &a.spectrum).flux, 0.0);
  // The previous window must have the same shape.
  const WindowFeatures other = Analyse(Sine(100, 1000));
  EXPECT_THROW(Analyse(Sine(1000), kRate, &other.spectrum), std::invalid_argument);
}

TEST(FeaturesTest, FluxOfTheFirstWindowAgainstTheLead) {
  // The lead window (one hop before the first) gives the first window a flux like every other.
  const std::vector<double> sig = Noise(6 * kN, 33);
  const auto windows = CutWindows({kN, static_cast<int64_t>(sig.size())}, kRate, 0.2);
  const std::span<const double> x(sig);
  const auto without = SequenceFeatures(x, kRate, windows, FeatureSet::kGianna);
  const SampleRange lead{kN / 2, kN / 2 + kN};
  const auto with = SequenceFeatures(x, kRate, windows, FeatureSet::kGianna, {}, lead);
  ASSERT_EQ(with.size(), without.size());
  EXPECT_EQ(without[0][5], 0.0);
  const WindowFeatures l =
      Analyse(std::vector<double>(sig.begin() + lead.begin, sig.begin() + lead.end));
  const WindowFeatures first =
      Analyse(std::vector<double>(sig.begin() + kN, sig.begin() + 2 * kN), kRate, &l.spectrum);
  EXPECT_GT(with[0][5], 0.0);
  EXPECT_EQ(with[0][5], first.flux);
  // The other windows and components do not change.
  for (size_t i = 1; i < with.size(); ++i) EXPECT_EQ(with[i], without[i]) << i;
  for (int c = 0; c < 5; ++c) EXPECT_EQ(with[0][c], without[0][c]) << c;
  // A lead outside the signal or of another length is refused.
  try {
    SequenceFeatures(x, kRate, windows, FeatureSet::kGianna, {}, SampleRange{-1, kN - 1});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "features: the lead window [-1, 1999) is not a window of 2000 samples inside "
                 "the signal of 12000 samples");
  }
  EXPECT_THROW(SequenceFeatures(x, kRate, windows, FeatureSet::kGianna, {}, SampleRange{0, 10}),
               std::invalid_argument);
}

TEST(FeaturesTest, RolloffIsOnPower) {
  // Two on-bin tones, 500 Hz at amplitude 1 and 3000 Hz at 0.4: the magnitudes put 1 / 1.4 =
  // 71 % of the spectrum at 500 Hz (below 80 %, so a rolloff on magnitudes would be at 3000 Hz),
  // the power 1 / 1.16 = 86 %: the rolloff is at the 500 Hz tone's main lobe (its upper bin,
  // 505 Hz, where the power's cumulative sum crosses 80 %).
  std::vector<double> x = Sine(500);
  const std::vector<double> b = Sine(3000, kN, kRate, 0.4, 1.1);
  for (int i = 0; i < kN; ++i) x[i] += b[i];
  const WindowFeatures w = Analyse(x);
  EXPECT_NEAR(w.rolloff_hz, 505, 1e-9);
  double mag = 0;
  size_t k = 0;
  for (; k < w.spectrum.p.size() && mag < 0.8; ++k) mag += w.spectrum.p[k];
  EXPECT_NEAR(w.spectrum.FrequencyHz(static_cast<int>(k - 1)), 3000, 10);
}

TEST(FeaturesTest, SkewnessSign) {
  // A comb of on-bin tones whose amplitudes fall (rise) linearly with frequency over
  // 100..4000 Hz: mass at low (high) frequencies, tail to high (low) ones.
  auto tilted = [](bool low) {
    std::vector<double> x(kN, 0.0);
    for (int j = 0; j < 40; ++j) {
      const double f = 100 + 100 * j, a = low ? 40 - j : j + 1;
      const auto s = Sine(f, kN, kRate, a, 0.1 * j);
      for (int i = 0; i < kN; ++i) x[i] += s[i];
    }
    return x;
  };
  const WindowFeatures lo = Analyse(tilted(true)), hi = Analyse(tilted(false));
  EXPECT_GT(lo.skewness, 0.2);
  EXPECT_LT(hi.skewness, -0.2);
  EXPECT_LT(lo.centroid_hz, hi.centroid_hz);
  EXPECT_LT(lo.rolloff_hz, hi.rolloff_hz);
}

TEST(FeaturesTest, Dimensions) {
  EXPECT_EQ(FeatureDim(FeatureSet::kGianna, kN, kRate), 6);
  EXPECT_EQ(FeatureDim(FeatureSet::kShape, kN, kRate), 4);
  EXPECT_EQ(FeatureDim(FeatureSet::kGiannaShape, kN, kRate), 9);
  EXPECT_EQ(FeatureDim(FeatureSet::kLogBins, kN, kRate), 65);
  // Raw bins below 400 Hz: 400 Hz x window length, whatever the rate.
  for (double rate : {12500.0, 44100.0, 51200.0}) {
    EXPECT_EQ(FeatureDim(FeatureSet::kRaw400, WindowSamples(0.2, rate), rate), 80) << rate;
    EXPECT_EQ(FeatureDim(FeatureSet::kRaw400, WindowSamples(0.4, rate), rate), 160) << rate;
  }
  // A 400 Hz IMU: Nyquist 200 Hz, so all N/2 + 1 = 41 bins.
  EXPECT_EQ(FeatureDim(FeatureSet::kRaw400, 80, 400), 41);
  const WindowFeatures w = Analyse(Noise(kN, 1));
  for (FeatureSet s : {FeatureSet::kGianna, FeatureSet::kShape, FeatureSet::kGiannaShape,
                       FeatureSet::kRaw400, FeatureSet::kLogBins}) {
    SCOPED_TRACE(FeatureSetName(s));
    EXPECT_EQ(static_cast<int>(FeatureVector(w, s).size()), FeatureDim(s, kN, kRate));
    EXPECT_EQ(FeatureNames(s, kN, kRate).size(), FeatureVector(w, s).size());
  }
  EXPECT_EQ(FeatureNames(FeatureSet::kRaw400, kN, kRate).back(), "raw_395hz");
  // Component order.
  const auto v = FeatureVector(w, FeatureSet::kGiannaShape);
  EXPECT_EQ(v, (std::vector<double>{w.zcr_hz, w.ste, w.entropy_bits, w.centroid_hz, w.rolloff_hz,
                                    w.flux, w.std_hz, w.skewness, w.kurtosis}));
  EXPECT_EQ(FeatureVector(w, FeatureSet::kShape),
            (std::vector<double>{w.centroid_hz, w.std_hz, w.skewness, w.kurtosis}));
  const auto raw = FeatureVector(w, FeatureSet::kRaw400);
  for (size_t k = 0; k < raw.size(); ++k) EXPECT_EQ(raw[k], w.spectrum.p[k]);
}

TEST(FeaturesTest, LogBins) {
  const WindowFeatures w = Analyse(Noise(kN, 9));
  const auto bins = LogBins(w.spectrum);
  ASSERT_EQ(bins.size(), 65u);
  EXPECT_NEAR(std::accumulate(bins.begin(), bins.end(), 0.0), 1.0, 1e-12);
  for (double b : bins) EXPECT_GT(b, 0.0);  // no empty band, even below one DFT bin wide
  // White noise: a band's share grows with its width, i.e. geometrically.
  EXPECT_GT(bins[60], 10 * bins[10]);
  // A tone lands in the band holding its frequency: edges 20 * 250^(j/65).
  const auto tone = LogBins(Analyse(Sine(1000)).spectrum);
  const int j = static_cast<int>(std::floor(65 * std::log(1000.0 / 20) / std::log(5000.0 / 20)));
  EXPECT_EQ(std::max_element(tone.begin(), tone.end()) - tone.begin(), j);
  // The low edge must be below Nyquist.
  FeatureOptions opt;
  opt.log_low_hz = 6000;
  EXPECT_THROW(LogBins(w.spectrum, opt), std::invalid_argument);
}

TEST(FeaturesTest, Windowing) {
  // 1 s at 200 ms, 50 % overlap: 9 windows; at 400 ms: 4.
  EXPECT_EQ(CutWindows({0, 10000}, kRate, 0.2).size(), 9u);
  EXPECT_EQ(CutWindows({0, 10000}, kRate, 0.4).size(), 4u);
  EXPECT_EQ(CutWindows({0, 44100}, 44100, 0.2).size(), 9u);
  const auto w = CutWindows({500, 10500}, kRate, 0.2);
  ASSERT_EQ(w.size(), 9u);
  EXPECT_EQ(w[0].begin, 500);
  EXPECT_EQ(w[0].end, 2500);
  EXPECT_EQ(w[1].begin, 1500);
  EXPECT_EQ(w.back().end, 10500);
  EXPECT_TRUE(CutWindows({0, 1999}, kRate, 0.2).empty());
  EXPECT_EQ(CutWindows({0, 2000}, kRate, 0.2).size(), 1u);
  EXPECT_EQ(CutWindows({0, 10000}, kRate, 0.2, 0).size(), 5u);
  EXPECT_EQ(WindowSamples(0.2, 12500), 2500);
  EXPECT_EQ(WindowSamples(0.2, 51200), 10240);
  EXPECT_THROW(CutWindows({0, 100}, kRate, 0.2, 1.0), std::invalid_argument);
  EXPECT_THROW(CutWindows({0, 100}, kRate, 0), std::invalid_argument);
  EXPECT_THROW(WindowSamples(0.0001, kRate), std::invalid_argument);
  EXPECT_THROW(WindowSamples(0.2, 0), std::invalid_argument);
}

TEST(FeaturesTest, ScaleInvariance) {
  const std::vector<double> x = Noise(5 * kN, 33);
  std::vector<double> x7 = x;
  for (double& v : x7) v *= 7;
  const auto windows = CutWindows({0, static_cast<int64_t>(x.size())}, kRate, 0.2);
  for (FeatureSet s : {FeatureSet::kGiannaShape, FeatureSet::kRaw400, FeatureSet::kLogBins}) {
    SCOPED_TRACE(FeatureSetName(s));
    const auto a = SequenceFeatures(std::span<const double>(x), kRate, windows, s);
    const auto b = SequenceFeatures(std::span<const double>(x7), kRate, windows, s);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t k = 0; k < a[i].size(); ++k)
        EXPECT_NEAR(a[i][k], b[i][k], 1e-12 * std::max(1.0, std::abs(a[i][k]))) << i << " " << k;
  }
}

TEST(FeaturesTest, FloatAndDoubleAgree) {
  const std::vector<double> d = Noise(kN, 4, 0.1);
  const std::vector<float> f(d.begin(), d.end());
  std::vector<double> back(f.begin(), f.end());
  const auto a = FeatureVector(Analyse(back), FeatureSet::kGiannaShape);
  const auto b =
      FeatureVector(AnalyseWindow(std::span<const float>(f), kRate), FeatureSet::kGiannaShape);
  EXPECT_EQ(a, b);
  const auto windows = CutWindows({0, kN}, kRate, 0.2);
  EXPECT_EQ(SequenceFeatures(std::span<const float>(f), kRate, windows, FeatureSet::kGianna),
            SequenceFeatures(std::span<const double>(back), kRate, windows, FeatureSet::kGianna));
}

TEST(FeaturesTest, SilentWindow) {
  const std::vector<double> zero(kN, 0.0);
  const WindowFeatures w = Analyse(zero);
  for (double v : FeatureVector(w, FeatureSet::kGiannaShape)) EXPECT_EQ(v, 0.0);
  for (double v : w.spectrum.p) EXPECT_EQ(v, 0.0);
  for (double v : LogBins(w.spectrum)) EXPECT_EQ(v, 0.0);
  // Its flux against a tone is the tone spectrum's sum of squares.
  const WindowFeatures tone = Analyse(Sine(1000));
  double ss = 0;
  for (double p : tone.spectrum.p) ss += p * p;
  EXPECT_DOUBLE_EQ(Analyse(zero, kRate, &tone.spectrum).flux, ss);
}

TEST(FeaturesTest, SubtractMean) {
  // A sine riding on a large offset (gravity on a DC-coupled accelerometer).
  // The default removes the offset (the features are blind to volume, thesis §5.3).
  std::vector<double> x = Sine(40, kN, kRate, 0.05);
  for (double& v : x) v += 1.0;
  EXPECT_TRUE(FeatureOptions{}.subtract_mean);
  const WindowFeatures w = Analyse(x);
  EXPECT_NEAR(w.zcr_hz, 80, kRate / kN);
  EXPECT_NEAR(w.centroid_hz, 40, 2 * kRate / kN);
  FeatureOptions keep;
  keep.subtract_mean = false;
  EXPECT_EQ(Analyse(x, kRate, nullptr, keep).zcr_hz, 0.0);
}

TEST(FeaturesTest, Names) {
  for (FeatureSet s : {FeatureSet::kGianna, FeatureSet::kShape, FeatureSet::kGiannaShape,
                       FeatureSet::kRaw400, FeatureSet::kLogBins})
    EXPECT_EQ(ParseFeatureSet(FeatureSetName(s)), s);
  EXPECT_EQ(ParseFeatureSet("gianna+shape"), FeatureSet::kGiannaShape);
  EXPECT_EQ(ParseFeatureSet("Gianna"), std::nullopt);
  EXPECT_EQ(AllFeatureSetNames(), "gianna, shape, gianna+shape, raw400, logbins");
  for (SensorCombination c : {SensorCombination::kConcatenate, SensorCombination::kAverage,
                              SensorCombination::kDoubleData})
    EXPECT_EQ(ParseSensorCombination(SensorCombinationName(c)), c);
  EXPECT_EQ(ParseSensorCombination("sum"), std::nullopt);
}

TEST(FeaturesTest, SensorCombinations) {
  const std::vector<double> a = {1, 2, 3, 4, 5, 6, 7, 8, 9}, b = {9, 8, 7, 6, 5, 4, 3, 2, 1};
  const auto cat = ConcatenateFeatures({a, b});
  ASSERT_EQ(cat.size(), 18u);
  EXPECT_EQ(cat[0], 1);
  EXPECT_EQ(cat[9], 9);
  EXPECT_EQ(AverageFeatures({a, b}), std::vector<double>(9, 5.0));
  EXPECT_THROW(AverageFeatures({a, {1, 2}}), std::invalid_argument);
  EXPECT_THROW(ConcatenateFeatures({}), std::invalid_argument);
  // Two sensors, three windows.
  const std::vector<std::vector<std::vector<double>>> per = {{a, a, a}, {b, b, b}};
  EXPECT_EQ(CombineSensors(per, SensorCombination::kConcatenate),
            std::vector<std::vector<double>>(3, cat));
  EXPECT_EQ(CombineSensors(per, SensorCombination::kAverage).size(), 3u);
  const auto dbl = CombineSensors(per, SensorCombination::kDoubleData);
  ASSERT_EQ(dbl.size(), 6u);
  EXPECT_EQ(dbl[0], a);
  EXPECT_EQ(dbl[1], b);
  EXPECT_EQ(dbl[4], a);
  EXPECT_EQ(PointsPerWindow(SensorCombination::kDoubleData, 2), 2);
  EXPECT_EQ(PointsPerWindow(SensorCombination::kConcatenate, 2), 1);
  EXPECT_THROW(CombineSensors({{a, a}, {b}}, SensorCombination::kConcatenate),
               std::invalid_argument);
  EXPECT_THROW(CombineSensors({{a}, {{1.0}}}, SensorCombination::kDoubleData),
               std::invalid_argument);
  EXPECT_THROW(CombineSensors({}, SensorCombination::kAverage), std::invalid_argument);
}

TEST(FeaturesTest, BadInput) {
  std::vector<double> x = Noise(kN, 1);
  x[17] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Analyse(x), std::invalid_argument);
  EXPECT_THROW(Analyse(std::vector<double>(5, 1.0)), std::invalid_argument);  // < 10 samples
  EXPECT_THROW(Analyse(Noise(kN, 1), 0), std::invalid_argument);
  FeatureOptions bad;
  bad.rolloff_fraction = 0;
  bad.log_bins = 0;
  try {
    bad.ValidateOrThrow();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "error: rolloff_fraction: must be in (0, 1], got 0\n"
                 "error: log_bins: must be >= 1, got 0");
  }
  const std::vector<double> sig = Noise(3000, 1);
  EXPECT_THROW(
      SequenceFeatures(std::span<const double>(sig), kRate, {{2000, 4000}}, FeatureSet::kGianna),
      std::invalid_argument);
  EXPECT_THROW(SequenceFeatures(std::span<const double>(sig), kRate, {{0, 2000}, {100, 2000}},
                                FeatureSet::kGianna),
               std::invalid_argument);
  EXPECT_TRUE(
      SequenceFeatures(std::span<const double>(sig), kRate, {}, FeatureSet::kGianna).empty());
}

}  // namespace
}  // namespace lagr::perception
