#include "perception/features.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <sstream>
#include <stdexcept>

namespace lagr::perception {
namespace {

constexpr FeatureSet kAllSets[] = {FeatureSet::kGianna, FeatureSet::kShape,
                                   FeatureSet::kGiannaShape, FeatureSet::kRaw400,
                                   FeatureSet::kLogBins};
constexpr SensorCombination kAllCombinations[] = {
    SensorCombination::kConcatenate, SensorCombination::kAverage, SensorCombination::kDoubleData};

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

void CheckRate(double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("features: rate_hz must be > 0 and finite, got " + Num(rate_hz));
}

void CheckLength(size_t n, size_t min_n) {
  if (n < min_n)
    throw std::invalid_argument("features: a window needs at least " + std::to_string(min_n) +
                                " samples, got " + std::to_string(n));
}

// Symmetric Hamming window of n >= 2 points.
std::vector<double> Hamming(int n) {
  std::vector<double> w(n);
  for (int i = 0; i < n; ++i) w[i] = 0.54 - 0.46 * std::cos(2 * std::numbers::pi * i / (n - 1));
  return w;
}

// Copies the window to double, checks it, optionally removes the mean, scales by max|x|.
template <class T>
std::vector<double> Scaled(std::span<const T> window, const FeatureOptions& opt) {
  std::vector<double> x(window.size());
  for (size_t i = 0; i < window.size(); ++i) {
    x[i] = static_cast<double>(window[i]);
    if (!std::isfinite(x[i]))
      throw std::invalid_argument("features: sample " + std::to_string(i) + " is not finite");
  }
  if (opt.subtract_mean && !x.empty()) {
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(x.size());
    for (double& v : x) v -= mean;
  }
  double m = 0;
  for (double v : x) m = std::max(m, std::abs(v));
  if (m > 0)
    for (double& v : x) v /= m;
  return x;
}

// Steps 3-4 on an already scaled window.
Spectrum SpectrumOfScaled(const std::vector<double>& x, double rate_hz,
                          const std::vector<double>& hamming) {
  const int n = static_cast<int>(x.size());
  cv::Mat src(1, n, CV_64F);
  auto* s = src.ptr<double>();
  for (int i = 0; i < n; ++i) s[i] = x[i] * hamming[i];
  // Real input, CCS-packed output (faster than DFT_COMPLEX_OUTPUT into a fresh Mat): for a row,
  // [Re Y0, Re Y1, Im Y1, ..., Re Y(N/2) when N is even].
  cv::Mat dst;
  cv::dft(src, dst, 0);
  const auto* y = dst.ptr<double>();
  Spectrum out;
  out.rate_hz = rate_hz;
  out.window_samples = n;
  out.p.resize(n / 2 + 1);
  out.p[0] = std::abs(y[0]);
  for (int k = 1; k <= (n - 1) / 2; ++k) out.p[k] = std::hypot(y[2 * k - 1], y[2 * k]);
  if (n % 2 == 0) out.p[n / 2] = std::abs(y[n - 1]);
  double sum = 0;
  for (double v : out.p) sum += v;
  if (sum > 0)
    for (double& v : out.p) v /= sum;
  else
    std::fill(out.p.begin(), out.p.end(), 0.0);
  return out;
}

WindowFeatures AnalyseScaled(const std::vector<double>& x, double rate_hz,
                             const std::vector<double>& hamming, const Spectrum* prev,
                             const FeatureOptions& opt) {
  const int n = static_cast<int>(x.size());
  WindowFeatures f;
  // Zero crossings: sign changes between consecutive non-zero samples.
  int crossings = 0, last_sign = 0;
  for (double v : x) {
    const int sign = (v > 0) - (v < 0);
    if (sign == 0) continue;
    if (last_sign != 0 && sign != last_sign) ++crossings;
    last_sign = sign;
  }
  f.zcr_hz = crossings * rate_hz / n;
  // Short-time energy and energy entropy over k subframes.
  const int k = opt.entropy_subframes;
  std::vector<double> sub(k, 0.0);
  for (int j = 0; j < k; ++j) {
    const int64_t b = int64_t{j} * n / k, e = int64_t{j + 1} * n / k;
    for (int64_t i = b; i < e; ++i) sub[j] += x[i] * x[i];
  }
  for (double e : sub) f.ste += e;
  if (f.ste > 0) {
    for (double e : sub) {
      const double s = e / f.ste;
      if (s > 0) f.entropy_bits -= s * std::log2(s);
    }
  }
  // Spectral features.
  f.spectrum = SpectrumOfScaled(x, rate_hz, hamming);
  const Spectrum& sp = f.spectrum;
  const double df = sp.BinHz();
  double total = 0, mu = 0;
  for (size_t i = 0; i < sp.p.size(); ++i) {
    total += sp.p[i];
    mu += i * df * sp.p[i];
  }
  if (total > 0) {
    double m2 = 0, m3 = 0, m4 = 0;
    for (size_t i = 0; i < sp.p.size(); ++i) {
      const double d = i * df - mu, d2 = d * d;
      m2 += d2 * sp.p[i];
      m3 += d2 * d * sp.p[i];
      m4 += d2 * d2 * sp.p[i];
    }
    f.centroid_hz = mu;
    f.std_hz = std::sqrt(m2);
    if (m2 > 0) {
      f.skewness = m3 / (m2 * f.std_hz);
      f.kurtosis = m4 / (m2 * m2);
    }
    // Rolloff on power (thesis §5.3: "the frequency value under which a certain percentage of
    // the total power lies"): the cumulative sum of p_k^2, not of the magnitudes.
    double power = 0;
    for (double v : sp.p) power += v * v;
    double cum = 0;
    for (size_t i = 0; i < sp.p.size(); ++i) {
      cum += sp.p[i] * sp.p[i];
      if (cum >= opt.rolloff_fraction * power) {
        f.rolloff_hz = i * df;
        break;
      }
    }
  }
  if (prev) {
    if (prev->window_samples != sp.window_samples || prev->rate_hz != sp.rate_hz ||
        prev->p.size() != sp.p.size())
      throw std::invalid_argument(
          "features: the previous spectrum has N = " + std::to_string(prev->window_samples) +
          " at " + Num(prev->rate_hz) + " Hz, this window N = " +
          std::to_string(sp.window_samples) + " at " + Num(sp.rate_hz) + " Hz");
    for (size_t i = 0; i < sp.p.size(); ++i) {
      const double d = sp.p[i] - prev->p[i];
      f.flux += d * d;
    }
  }
  return f;
}

template <class T>
Spectrum NormalisedSpectrumT(std::span<const T> window, double rate_hz, const FeatureOptions& opt) {
  CheckRate(rate_hz);
  CheckLength(window.size(), 2);
  const std::vector<double> x = Scaled(window, opt);
  return SpectrumOfScaled(x, rate_hz, Hamming(static_cast<int>(x.size())));
}

template <class T>
WindowFeatures AnalyseWindowT(std::span<const T> window, double rate_hz, const Spectrum* prev,
                              const FeatureOptions& opt) {
  opt.ValidateOrThrow();
  CheckRate(rate_hz);
  CheckLength(window.size(), std::max(2, opt.entropy_subframes));
  const std::vector<double> x = Scaled(window, opt);
  return AnalyseScaled(x, rate_hz, Hamming(static_cast<int>(x.size())), prev, opt);
}

template <class T>
std::vector<std::vector<double>> SequenceFeaturesT(std::span<const T> signal, double rate_hz,
                                                   const std::vector<SampleRange>& windows,
                                                   FeatureSet set, const FeatureOptions& opt,
                                                   const std::optional<SampleRange>& lead) {
  opt.ValidateOrThrow();
  CheckRate(rate_hz);
  std::vector<std::vector<double>> out;
  if (windows.empty()) return out;
  const int64_t n = windows.front().size();
  CheckLength(n < 0 ? 0 : static_cast<size_t>(n), std::max(2, opt.entropy_subframes));
  for (size_t i = 0; i < windows.size(); ++i) {
    const SampleRange& w = windows[i];
    if (w.begin < 0 || w.end > static_cast<int64_t>(signal.size()) || w.size() != n)
      throw std::invalid_argument(
          "features: window " + std::to_string(i) + " [" + std::to_string(w.begin) + ", " +
          std::to_string(w.end) + ") is not a window of " + std::to_string(n) +
          " samples inside the signal of " + std::to_string(signal.size()) + " samples");
  }
  if (lead &&
      (lead->begin < 0 || lead->end > static_cast<int64_t>(signal.size()) || lead->size() != n))
    throw std::invalid_argument("features: the lead window [" + std::to_string(lead->begin) + ", " +
                                std::to_string(lead->end) + ") is not a window of " +
                                std::to_string(n) + " samples inside the signal of " +
                                std::to_string(signal.size()) + " samples");
  const std::vector<double> hamming = Hamming(static_cast<int>(n));
  out.reserve(windows.size());
  Spectrum prev;
  bool have_prev = false;
  if (lead) {
    prev = SpectrumOfScaled(Scaled(signal.subspan(lead->begin, n), opt), rate_hz, hamming);
    have_prev = true;
  }
  for (size_t i = 0; i < windows.size(); ++i) {
    const std::vector<double> x = Scaled(signal.subspan(windows[i].begin, n), opt);
    WindowFeatures f = AnalyseScaled(x, rate_hz, hamming, have_prev ? &prev : nullptr, opt);
    have_prev = true;
    out.push_back(FeatureVector(f, set, opt));
    prev = std::move(f.spectrum);
  }
  return out;
}

}  // namespace

std::string_view FeatureSetName(FeatureSet s) {
  switch (s) {
    case FeatureSet::kGianna:
      return "gianna";
    case FeatureSet::kShape:
      return "shape";
    case FeatureSet::kGiannaShape:
      return "gianna+shape";
    case FeatureSet::kRaw400:
      return "raw400";
    case FeatureSet::kLogBins:
      return "logbins";
  }
  return "?";
}

std::optional<FeatureSet> ParseFeatureSet(std::string_view name) {
  for (FeatureSet s : kAllSets)
    if (FeatureSetName(s) == name) return s;
  return std::nullopt;
}

std::string AllFeatureSetNames() {
  std::string s;
  for (FeatureSet f : kAllSets) {
    if (!s.empty()) s += ", ";
    s += FeatureSetName(f);
  }
  return s;
}

void FeatureOptions::ValidateOrThrow() const {
  std::vector<std::string> errors;
  if (entropy_subframes < 1)
    errors.push_back("entropy_subframes: must be >= 1, got " + std::to_string(entropy_subframes));
  if (!(rolloff_fraction > 0 && rolloff_fraction <= 1))
    errors.push_back("rolloff_fraction: must be in (0, 1], got " + Num(rolloff_fraction));
  if (!(raw_max_hz > 0) || !std::isfinite(raw_max_hz))
    errors.push_back("raw_max_hz: must be > 0, got " + Num(raw_max_hz));
  if (log_bins < 1) errors.push_back("log_bins: must be >= 1, got " + std::to_string(log_bins));
  if (!(log_low_hz > 0) || !std::isfinite(log_low_hz))
    errors.push_back("log_low_hz: must be > 0, got " + Num(log_low_hz));
  if (errors.empty()) return;
  std::string msg;
  for (const std::string& e : errors) {
    if (!msg.empty()) msg += '\n';
    msg += "error: ";
    msg += e;
  }
  throw std::invalid_argument(msg);
}

Spectrum NormalisedSpectrum(std::span<const float> window, double rate_hz,
                            const FeatureOptions& opt) {
  return NormalisedSpectrumT(window, rate_hz, opt);
}
Spectrum NormalisedSpectrum(std::span<const double> window, double rate_hz,
                            const FeatureOptions& opt) {
  return NormalisedSpectrumT(window, rate_hz, opt);
}

WindowFeatures AnalyseWindow(std::span<const float> window, double rate_hz, const Spectrum* prev,
                             const FeatureOptions& opt) {
  return AnalyseWindowT(window, rate_hz, prev, opt);
}
WindowFeatures AnalyseWindow(std::span<const double> window, double rate_hz, const Spectrum* prev,
                             const FeatureOptions& opt) {
  return AnalyseWindowT(window, rate_hz, prev, opt);
}

std::vector<double> LogBins(const Spectrum& s, const FeatureOptions& opt) {
  const double nyq = s.rate_hz / 2, lo = opt.log_low_hz;
  const int nb = opt.log_bins;
  if (!(lo < nyq))
    throw std::invalid_argument("features: log_low_hz = " + Num(lo) +
                                " Hz must be below the Nyquist frequency " + Num(nyq) + " Hz");
  std::vector<double> edges(nb + 1);
  for (int j = 0; j <= nb; ++j) edges[j] = lo * std::pow(nyq / lo, static_cast<double>(j) / nb);
  edges[nb] = nyq;
  std::vector<double> bands(nb, 0.0);
  const double df = s.BinHz();
  for (size_t k = 0; k < s.p.size(); ++k) {
    if (s.p[k] == 0) continue;
    const double a = std::max(0.0, (k - 0.5) * df), b = std::min(nyq, (k + 0.5) * df);
    const double w = b - a;
    if (!(w > 0)) continue;
    if (b <= lo) {
      bands[0] += s.p[k];
      continue;
    }
    double from = a;
    if (a < lo) {
      bands[0] += s.p[k] * (lo - a) / w;
      from = lo;
    }
    // First band whose upper edge is above `from`.
    int j =
        static_cast<int>(std::upper_bound(edges.begin(), edges.end(), from) - edges.begin()) - 1;
    j = std::clamp(j, 0, nb - 1);
    for (; j < nb && edges[j] < b; ++j) {
      const double overlap = std::min(b, edges[j + 1]) - std::max(from, edges[j]);
      if (overlap > 0) bands[j] += s.p[k] * overlap / w;
    }
  }
  return bands;
}

std::vector<double> RawBins(const Spectrum& s, const FeatureOptions& opt) {
  std::vector<double> out;
  for (size_t k = 0; k < s.p.size() && s.FrequencyHz(static_cast<int>(k)) < opt.raw_max_hz; ++k)
    out.push_back(s.p[k]);
  return out;
}

std::vector<double> FeatureVector(const WindowFeatures& w, FeatureSet set,
                                  const FeatureOptions& opt) {
  switch (set) {
    case FeatureSet::kGianna:
      return {w.zcr_hz, w.ste, w.entropy_bits, w.centroid_hz, w.rolloff_hz, w.flux};
    case FeatureSet::kShape:
      return {w.centroid_hz, w.std_hz, w.skewness, w.kurtosis};
    case FeatureSet::kGiannaShape:
      return {w.zcr_hz, w.ste,    w.entropy_bits, w.centroid_hz, w.rolloff_hz,
              w.flux,   w.std_hz, w.skewness,     w.kurtosis};
    case FeatureSet::kRaw400:
      return RawBins(w.spectrum, opt);
    case FeatureSet::kLogBins:
      return LogBins(w.spectrum, opt);
  }
  return {};
}

int FeatureDim(FeatureSet set, int window_samples, double rate_hz, const FeatureOptions& opt) {
  return static_cast<int>(FeatureNames(set, window_samples, rate_hz, opt).size());
}

std::vector<std::string> FeatureNames(FeatureSet set, int window_samples, double rate_hz,
                                      const FeatureOptions& opt) {
  CheckRate(rate_hz);
  CheckLength(window_samples < 0 ? 0 : window_samples, 2);
  switch (set) {
    case FeatureSet::kGianna:
      return {"zcr_hz", "ste", "entropy_bits", "centroid_hz", "rolloff_hz", "flux"};
    case FeatureSet::kShape:
      return {"centroid_hz", "std_hz", "skewness", "kurtosis"};
    case FeatureSet::kGiannaShape:
      return {"zcr_hz", "ste",    "entropy_bits", "centroid_hz", "rolloff_hz",
              "flux",   "std_hz", "skewness",     "kurtosis"};
    case FeatureSet::kRaw400: {
      std::vector<std::string> names;
      const double df = rate_hz / window_samples;
      for (int k = 0; k <= window_samples / 2 && k * df < opt.raw_max_hz; ++k)
        names.push_back("raw_" + Num(k * df) + "hz");
      return names;
    }
    case FeatureSet::kLogBins: {
      std::vector<std::string> names;
      for (int j = 0; j < opt.log_bins; ++j) names.push_back("logbin_" + std::to_string(j));
      return names;
    }
  }
  return {};
}

int WindowSamples(double window_s, double rate_hz) {
  CheckRate(rate_hz);
  if (!(window_s > 0) || !std::isfinite(window_s))
    throw std::invalid_argument("features: window_s must be > 0, got " + Num(window_s));
  const double n = std::round(window_s * rate_hz);
  if (n < 2 || n > 1e9)
    throw std::invalid_argument("features: a window of " + Num(window_s) + " s at " + Num(rate_hz) +
                                " Hz has " + Num(n) + " samples; it needs at least 2");
  return static_cast<int>(n);
}

std::vector<SampleRange> CutWindows(SampleRange interval, double rate_hz, double window_s,
                                    double overlap) {
  if (!(overlap >= 0 && overlap < 1))
    throw std::invalid_argument("features: overlap must be in [0, 1), got " + Num(overlap));
  const int64_t n = WindowSamples(window_s, rate_hz);
  const int64_t hop = std::max<int64_t>(1, std::llround(n * (1 - overlap)));
  std::vector<SampleRange> out;
  for (int64_t b = interval.begin; b + n <= interval.end; b += hop) out.push_back({b, b + n});
  return out;
}

std::vector<std::vector<double>> SequenceFeatures(std::span<const float> signal, double rate_hz,
                                                  const std::vector<SampleRange>& windows,
                                                  FeatureSet set, const FeatureOptions& opt,
                                                  const std::optional<SampleRange>& lead) {
  return SequenceFeaturesT(signal, rate_hz, windows, set, opt, lead);
}
std::vector<std::vector<double>> SequenceFeatures(std::span<const double> signal, double rate_hz,
                                                  const std::vector<SampleRange>& windows,
                                                  FeatureSet set, const FeatureOptions& opt,
                                                  const std::optional<SampleRange>& lead) {
  return SequenceFeaturesT(signal, rate_hz, windows, set, opt, lead);
}

std::string_view SensorCombinationName(SensorCombination c) {
  switch (c) {
    case SensorCombination::kConcatenate:
      return "concatenate";
    case SensorCombination::kAverage:
      return "average";
    case SensorCombination::kDoubleData:
      return "double-data";
  }
  return "?";
}

std::optional<SensorCombination> ParseSensorCombination(std::string_view name) {
  for (SensorCombination c : kAllCombinations)
    if (SensorCombinationName(c) == name) return c;
  return std::nullopt;
}

std::vector<double> ConcatenateFeatures(const std::vector<std::vector<double>>& per_sensor) {
  if (per_sensor.empty()) throw std::invalid_argument("features: no sensors to concatenate");
  std::vector<double> out;
  for (const auto& v : per_sensor) out.insert(out.end(), v.begin(), v.end());
  return out;
}

std::vector<double> AverageFeatures(const std::vector<std::vector<double>>& per_sensor) {
  if (per_sensor.empty()) throw std::invalid_argument("features: no sensors to average");
  std::vector<double> out(per_sensor.front().size(), 0.0);
  for (size_t s = 0; s < per_sensor.size(); ++s) {
    if (per_sensor[s].size() != out.size())
      throw std::invalid_argument("features: sensor " + std::to_string(s) + " has " +
                                  std::to_string(per_sensor[s].size()) +
                                  " components, sensor 0 has " + std::to_string(out.size()));
    for (size_t i = 0; i < out.size(); ++i) out[i] += per_sensor[s][i];
  }
  for (double& v : out) v /= static_cast<double>(per_sensor.size());
  return out;
}

int PointsPerWindow(SensorCombination c, int num_sensors) {
  return c == SensorCombination::kDoubleData ? num_sensors : 1;
}

std::vector<std::vector<double>> CombineSensors(
    const std::vector<std::vector<std::vector<double>>>& per_sensor, SensorCombination c) {
  if (per_sensor.empty()) throw std::invalid_argument("features: no sensors to combine");
  const size_t windows = per_sensor.front().size();
  for (size_t s = 0; s < per_sensor.size(); ++s)
    if (per_sensor[s].size() != windows)
      throw std::invalid_argument("features: sensor " + std::to_string(s) + " has " +
                                  std::to_string(per_sensor[s].size()) + " windows, sensor 0 has " +
                                  std::to_string(windows));
  std::vector<std::vector<double>> out;
  out.reserve(windows * PointsPerWindow(c, static_cast<int>(per_sensor.size())));
  std::vector<std::vector<double>> one(per_sensor.size());
  for (size_t i = 0; i < windows; ++i) {
    for (size_t s = 0; s < per_sensor.size(); ++s) one[s] = per_sensor[s][i];
    switch (c) {
      case SensorCombination::kConcatenate:
        out.push_back(ConcatenateFeatures(one));
        break;
      case SensorCombination::kAverage:
        out.push_back(AverageFeatures(one));
        break;
      case SensorCombination::kDoubleData:
        for (size_t s = 1; s < one.size(); ++s)
          if (one[s].size() != one[0].size())
            throw std::invalid_argument(
                "features: sensor " + std::to_string(s) + " has " + std::to_string(one[s].size()) +
                " components, sensor 0 has " + std::to_string(one[0].size()));
        for (auto& v : one) out.push_back(v);
        break;
    }
  }
  return out;
}

}  // namespace lagr::perception
