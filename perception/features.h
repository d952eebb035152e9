#pragma once
// Proprioceptive window features (SPEC.md §7, thesis §5.2–§5.3, §5.5).
//
// A labelled interval of one signal is cut into short windows (200 ms or 400 ms, 50 % overlap);
// each window is one data point. Per window:
//   1. scale: x <- x / max|x|, so the window spans [-1, 1] (an all-zero window stays zero);
//   2. time features on the scaled window: zero-crossing rate, short-time energy, energy entropy;
//   3. Hamming window (symmetric, w[n] = 0.54 - 0.46 cos(2 pi n / (N - 1)), as MATLAB's
//      hamming(N)), DFT (cv::dft, no zero padding), magnitude of the one-sided bins k = 0..N/2
//      at f_k = k * rate_hz / N, phase dropped;
//   4. magnitudes normalised to sum 1: p_k, a distribution over frequency;
//   5. spectral features of p: centroid, standard deviation, skewness, kurtosis, rolloff (on
//      the power p_k^2), flux (against the window one hop earlier in the recording, also for a
//      sequence's first window), and the two baselines (raw bins below 400 Hz, 65 log-spaced
//      bins).
// Every feature is invariant to the amplitude of the input (step 1).
//
// The spectrum is of magnitudes, not power, so leakage weighs heavily: a tone on a bin centre
// keeps its centroid on its frequency and a spread under one bin, but a tone between bins
// spreads mass over the whole spectrum (Hamming sidelobes fall only 6 dB/octave), e.g. 1234.5 Hz
// at 10 kHz, 200 ms: centroid 1270 Hz, spread 309 Hz. This is the thesis's pipeline as written.
//
// Depends on OpenCV core only (DESIGN.md boundary 1: nothing of the simulator).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "perception/log_types.h"

namespace lagr::perception {

/// The feature vectors of thesis §5.3. Component order is fixed (see FeatureNames):
/// - kGianna (6-D): zcr_hz, ste, entropy_bits, centroid_hz, rolloff_hz, flux
///   (Giannakopoulos et al.);
/// - kShape (4-D): centroid_hz, std_hz, skewness, kurtosis (Wellman et al.);
/// - kGiannaShape (9-D, "gianna and shape"): the six gianna components, then std_hz, skewness,
///   kurtosis (the centroid appears once);
/// - kRaw400: the normalised spectrum p_k of the bins with f_k < FeatureOptions::raw_max_hz
///   (400 Hz), unrenormalised; its dimension is ceil(400 Hz * window length in s), e.g. 80 for a
///   200 ms window and 160 for 400 ms, whatever the sample rate (the bin spacing is
///   1 / window length). The thesis calls its vector "200-d" (§5.3), which with this definition
///   needs a 0.5 s window; its own explanation of the number (a 200 Hz "Nyquist frequency") does
///   not follow from its 200 ms windows, so we keep the definition and let the size follow.
/// - kLogBins (65-D): p summed over FeatureOptions::log_bins bands whose edges are spaced
///   log-uniformly from FeatureOptions::log_low_hz to the Nyquist frequency (see LogBins).
enum class FeatureSet { kGianna, kShape, kGiannaShape, kRaw400, kLogBins };

/// "gianna", "shape", "gianna+shape", "raw400", "logbins".
std::string_view FeatureSetName(FeatureSet s);
/// Parses one of the names of FeatureSetName (exact, case-sensitive); nullopt when unknown.
std::optional<FeatureSet> ParseFeatureSet(std::string_view name);
/// "gianna, shape, gianna+shape, raw400, logbins" for error messages.
std::string AllFeatureSetNames();

/// Parameters of the feature pipeline; the defaults are the thesis's.
struct FeatureOptions {
  int entropy_subframes = 10;     ///< k of the energy entropy (§5.3: k = 10)
  double rolloff_fraction = 0.8;  ///< spectral rolloff fraction (§5.3: 80 %)
  double raw_max_hz = 400;        ///< kRaw400 keeps bins with f_k < raw_max_hz, Hz (§5.3)
  int log_bins = 65;              ///< kLogBins dimension (§5.5: 65)
  /// Lower edge of the first log band, Hz. The thesis gives no value; 20 Hz (the bottom of the
  /// audio band) keeps the lowest bands at least a few DFT bins wide for 200 ms windows at
  /// rates up to 51.2 kHz. Spectrum mass below it (DC included) is added to the first band.
  double log_low_hz = 20;
  /// Subtract the window's mean before scaling (default on). The thesis says "normalize the
  /// amplitude to range between [-1, 1]" so that the features are "blind to volume" (§5.3).
  /// Without it (x / max|x|), a DC-coupled accelerometer (the ADXLs keep gravity and bias)
  /// spans [0.9, 1] rather than [-1, 1], its ZCR is near 0 and its spectrum is dominated by the
  /// DC bin, whose share encodes the vibration's amplitude relative to 1 g: the opposite of
  /// blind to volume. Measured on the main job's logs (the 380-run selection, validated on
  /// veg2-1): removing it raised the mean min of min of the 140 runs with an ADXL from 0.415
  /// to 0.435 and left the 156 runs without a DC-coupled sensor at 0.639; the top rows tie
  /// (0.95). Off (the suite's pipeline.subtract_mean: false) reproduces the plain scaling.
  bool subtract_mean = true;

  /// Throws std::invalid_argument listing every bad field (entropy_subframes >= 1,
  /// 0 < rolloff_fraction <= 1, raw_max_hz > 0, log_bins >= 1, log_low_hz > 0).
  void ValidateOrThrow() const;
};

/// The one-sided normalised magnitude spectrum of one window.
struct Spectrum {
  double rate_hz = 0;      ///< sample rate of the window, Hz
  int window_samples = 0;  ///< N, the window length in samples
  /// p_k for k = 0..N/2 (N/2 + 1 bins) at f_k = k * rate_hz / N; sums to 1, or all zero for an
  /// all-zero window.
  std::vector<double> p;

  /// Bin spacing rate_hz / N, Hz.
  double BinHz() const { return rate_hz / window_samples; }
  /// Frequency of bin k, Hz.
  double FrequencyHz(int k) const { return k * BinHz(); }
};

/// Every scalar feature of one window, and its spectrum.
struct WindowFeatures {
  /// Zero crossings per second of the (scaled) time signal: sign changes between consecutive
  /// non-zero samples (exact zeros are skipped) divided by the window length N / rate_hz, 1/s.
  /// A sine of frequency f gives 2 f within 1 / window length.
  double zcr_hz = 0;
  /// Short-time energy: sum of squares of the scaled window (unit-less; N for a full-scale
  /// square wave).
  double ste = 0;
  /// Energy entropy, bits: the window is split into FeatureOptions::entropy_subframes subframes
  /// (subframe j covers samples [floor(j N / k), floor((j + 1) N / k))), s_j = subframe energy /
  /// window energy, E = -sum s_j log2 s_j (0 log 0 = 0). 0 when all energy is in one subframe,
  /// log2 k when it is spread evenly; 0 for an all-zero window.
  double entropy_bits = 0;
  /// Spectral centroid mu = sum f_k p_k, Hz.
  double centroid_hz = 0;
  /// Spectral standard deviation sigma = sqrt(sum (f_k - mu)^2 p_k), Hz.
  double std_hz = 0;
  /// Spectral skewness sum (f_k - mu)^3 p_k / sigma^3 (unit-less; > 0 when the mass is at low
  /// frequencies with a tail to high ones). 0 when sigma = 0.
  double skewness = 0;
  /// Spectral kurtosis sum (f_k - mu)^4 p_k / sigma^4 (unit-less, not excess: 3 for a Gaussian,
  /// 1.8 for a flat spectrum; Peeters 2004). 0 when sigma = 0.
  double kurtosis = 0;
  /// Spectral rolloff on power (thesis §5.3: "the frequency value under which a certain
  /// percentage of the total power lies"): the smallest f_k with
  /// sum_{i <= k} p_i^2 >= rolloff_fraction * sum_i p_i^2, Hz. 0 for an all-zero window.
  double rolloff_hz = 0;
  /// Spectral flux sum_k (p_k - p_prev_k)^2 against the window one hop earlier (unit-less); 0
  /// when there is none (AnalyseWindow without `prev`, SequenceFeatures without a lead).
  double flux = 0;
  Spectrum spectrum;  ///< the window's normalised spectrum
};

/// Steps 1–4 for one window of N >= 2 samples at rate_hz > 0. Throws std::invalid_argument for
/// a bad rate, a short window or a non-finite sample.
Spectrum NormalisedSpectrum(std::span<const float> window, double rate_hz,
                            const FeatureOptions& opt = {});
Spectrum NormalisedSpectrum(std::span<const double> window, double rate_hz,
                            const FeatureOptions& opt = {});

/// All scalar features of one window (N >= max(2, entropy_subframes) samples at rate_hz > 0).
/// `prev`: the previous window's spectrum in the same sequence, or nullptr for the first window
/// (flux 0); it must have the same N and rate. Throws std::invalid_argument for a bad rate, a
/// short window, a non-finite sample, a `prev` of another shape, or invalid options.
WindowFeatures AnalyseWindow(std::span<const float> window, double rate_hz,
                             const Spectrum* prev = nullptr, const FeatureOptions& opt = {});
WindowFeatures AnalyseWindow(std::span<const double> window, double rate_hz,
                             const Spectrum* prev = nullptr, const FeatureOptions& opt = {});

/// kLogBins of a spectrum: band j (j = 0..log_bins-1) spans [e_j, e_{j+1}) with
/// e_j = log_low_hz * (nyquist / log_low_hz)^(j / log_bins). DFT bin k is taken to cover
/// [f_k - df/2, f_k + df/2) (df = BinHz(), clipped to [0, nyquist]) and its p_k is shared among
/// the bands it overlaps in proportion to the overlap, so narrow low bands are never empty; the
/// mass below log_low_hz is added to band 0, so the bands sum to 1 (0 for a silent window).
/// Throws std::invalid_argument when log_low_hz >= the Nyquist frequency.
std::vector<double> LogBins(const Spectrum& s, const FeatureOptions& opt = {});
/// kRaw400 of a spectrum: p_k for the bins with f_k < raw_max_hz (all bins when the Nyquist
/// frequency is lower).
std::vector<double> RawBins(const Spectrum& s, const FeatureOptions& opt = {});

/// The feature vector of `set` from a window's features (order as in FeatureSet).
std::vector<double> FeatureVector(const WindowFeatures& w, FeatureSet set,
                                  const FeatureOptions& opt = {});
/// Dimension of `set` for windows of window_samples samples at rate_hz: 6, 4, 9, 65 (log_bins),
/// or the raw bin count (see FeatureSet). Throws std::invalid_argument for N < 2 or rate <= 0.
int FeatureDim(FeatureSet set, int window_samples, double rate_hz, const FeatureOptions& opt = {});
/// Component names of `set`, e.g. {"zcr_hz", "ste", "entropy_bits", "centroid_hz",
/// "rolloff_hz", "flux"}; raw bins are "raw_<f_k>hz", log bands "logbin_<j>".
std::vector<std::string> FeatureNames(FeatureSet set, int window_samples, double rate_hz,
                                      const FeatureOptions& opt = {});

/// Window length in samples for window_s seconds at rate_hz: round(window_s * rate_hz).
/// Throws std::invalid_argument when that is < 2 or an argument is not positive and finite.
int WindowSamples(double window_s, double rate_hz);

/// Cuts `interval` (sample indices of a signal at rate_hz) into windows of
/// WindowSamples(window_s, rate_hz) = N samples, the first starting at interval.begin, each
/// next one hop = max(1, round(N * (1 - overlap))) samples later; only whole windows inside the
/// interval are kept (an interval shorter than N gives none). overlap is a fraction in [0, 1),
/// 0.5 in the thesis: 1 s at 200 ms gives 9 windows. Throws std::invalid_argument for bad
/// arguments.
std::vector<SampleRange> CutWindows(SampleRange interval, double rate_hz, double window_s,
                                    double overlap = 0.5);

/// Feature vectors of `set` for consecutive windows of one sequence of `signal` (sampled at
/// rate_hz; windows index into it and must lie inside it, all of the same length, e.g. from
/// CutWindows). The flux of each window is taken against the window before it in `windows`;
/// that of the first against `lead`, the window one hop before it in the recording (same
/// length, inside the signal), and 0 when no lead is given: call once per labelled sequence.
/// Without the lead, the first window of every sequence would carry a flux of 0 that no other
/// window has (for a class of 3 windows per sequence, a third of its points). Throws
/// std::invalid_argument as AnalyseWindow does, and for windows (or a lead) outside the signal
/// or of differing lengths.
std::vector<std::vector<double>> SequenceFeatures(
    std::span<const float> signal, double rate_hz, const std::vector<SampleRange>& windows,
    FeatureSet set, const FeatureOptions& opt = {},
    const std::optional<SampleRange>& lead = std::nullopt);
std::vector<std::vector<double>> SequenceFeatures(
    std::span<const double> signal, double rate_hz, const std::vector<SampleRange>& windows,
    FeatureSet set, const FeatureOptions& opt = {},
    const std::optional<SampleRange>& lead = std::nullopt);

/// How the vectors of several sensors' windows become data points (thesis §5.5, Fig. 5.3).
enum class SensorCombination {
  kConcatenate,  ///< "doubling dimension": one point, the vectors side by side (2 x 9 = 18-D)
  kAverage,      ///< "averaging": one point, the component-wise mean (same dimension)
  kDoubleData,   ///< "doubling data": each sensor's vector is its own point with the same label
};
/// "concatenate", "average", "double-data".
std::string_view SensorCombinationName(SensorCombination c);
/// Parses a name of SensorCombinationName; nullopt when unknown.
std::optional<SensorCombination> ParseSensorCombination(std::string_view name);

/// The vectors of the sensors side by side, in the order given. Throws std::invalid_argument
/// for no vectors.
std::vector<double> ConcatenateFeatures(const std::vector<std::vector<double>>& per_sensor);
/// Component-wise mean of the sensors' vectors. Throws std::invalid_argument for no vectors or
/// vectors of differing lengths.
std::vector<double> AverageFeatures(const std::vector<std::vector<double>>& per_sensor);
/// Data points per window for `c` with num_sensors sensors: num_sensors for kDoubleData, else 1.
int PointsPerWindow(SensorCombination c, int num_sensors);
/// Combines per-sensor sequences of the same windows: per_sensor[s][i] is window i of sensor s
/// (every sensor has the same number of windows). Returns the data points in window order; for
/// kDoubleData window i gives num_sensors consecutive points (sensor 0, sensor 1, ...), so a
/// label per window is repeated PointsPerWindow times. Throws std::invalid_argument for no
/// sensors, differing window counts, or differing dimensions (kAverage, kDoubleData).
std::vector<std::vector<double>> CombineSensors(
    const std::vector<std::vector<std::vector<double>>>& per_sensor, SensorCombination c);

}  // namespace lagr::perception
