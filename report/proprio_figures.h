#pragma once
// Figures and audio of proprioceptive signals for people: the per-class spectrogram of the
// thesis's Figure 5.1 and a playable WAV of a signal. Reads TrialLogs only (perception/), so it
// works on real robot logs as well as simulated ones.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "triallog/terrain_class.h"

namespace lagr::report {

/// How SpectrogramFigure computes and draws. The defaults follow SPEC.md §7 and Figure 5.1.
struct SpectrogramOptions {
  double window_s = 0.2;      ///< Hamming window length, s (SPEC.md §7)
  double overlap = 0.5;       ///< window overlap, fraction in [0, 0.95]
  double fmax_hz = 0;         ///< top of the frequency axis; 0: min(Nyquist, 5 kHz); <= Nyquist
  bool log_freq = false;      ///< logarithmic frequency axis
  double fmin_log_hz = 0;     ///< bottom of a logarithmic axis; 0: max(10 Hz, one bin)
  bool remove_mean = true;    ///< subtract each window's mean (DC) before the FFT
  bool log_colour = true;     ///< colour by log10(percent) (else linear in percent)
  double colour_decades = 3;  ///< range of a logarithmic colour scale below its maximum
  int width_px = 1400;        ///< whole figure, >= 500
  int height_px = 700;        ///< whole figure, >= 300
};

/// The labelled sequences of one terrain class, concatenated.
struct ClassSegment {
  triallog::TerrainClass cls{};
  int first_col = 0;               ///< first column of ClassSpectrogram::percent
  int num_cols = 0;                ///< number of windows
  int num_sequences = 0;           ///< labelled sequences that gave at least one window
  int num_skipped = 0;             ///< labelled sequences shorter than one window (left out)
  double duration_s = 0;           ///< labelled time used: the samples of the used sequences / rate
  std::vector<int> sequence_cols;  ///< first column of each sequence, relative to first_col
  std::vector<double> sequence_s;  ///< duration of each sequence, s (sums to duration_s)
};

/// Short-time spectra of one signal over the labelled sequences of some TrialLogs.
struct ClassSpectrogram {
  std::string signal;
  double rate_hz = 0;
  int window_samples = 0, hop_samples = 0;
  double bin_hz = 0;   ///< rate_hz / window_samples; row k of `percent` is at k * bin_hz
  double fmax_hz = 0;  ///< the frequency axis ends here (rows up to the first bin >= fmax_hz)
  /// CV_32F, one row per frequency bin from 0 Hz up, one column per window: the bin's magnitude
  /// in percent of the sum of the column's magnitudes over the whole spectrum (0 to Nyquist), so
  /// a column sums to <= 100 (100 when fmax_hz is the Nyquist frequency). Zero for silence.
  cv::Mat percent;
  std::vector<ClassSegment> classes;  ///< in triallog::kAllClasses order; only classes with windows
  std::vector<triallog::TerrainClass> classes_without_windows;  ///< labelled, all too short
  std::vector<std::string> locales;  ///< locale ids of the logs, first occurrence order
  int logs_with_true_clocks = 0;     ///< logs whose truth/clocks.yaml mapped robot time
  int num_logs = 0;
};

/// Computes the spectra of `signal` for every terrain class labelled in labels/intervals.csv of
/// the TrialLogs in `log_dirs` (in order; sequences in file order). Robot time maps to samples
/// with truth/clocks.yaml when present, else with offset 0 s and drift 0 ppm. Each window of
/// options.window_s (Hamming, hop window * (1 - overlap)) lies inside one labelled sequence.
/// Throws std::runtime_error (triallog::TrialLogError for a bad log) naming the file: a log
/// that cannot be read, a signal it lacks, different rates in different logs, no labelled
/// window at all, bad options.
/// Throws std::runtime_error "spectrogram: error: bad options: ..." listing every bad option.
void CheckSpectrogramOptions(const SpectrogramOptions& options);

ClassSpectrogram ComputeClassSpectrogram(const std::vector<std::string>& log_dirs,
                                         const std::string& signal,
                                         const SpectrogramOptions& options = {});

/// Draws a ClassSpectrogram as in the thesis's Figure 5.1: time on x with the classes side by
/// side (named below, each with its own time ticks in s: the labelled time of its sequences laid
/// end to end, each window drawn at its centre), frequency on y (Hz), jet colours (red high, blue
/// low) with a colour bar in percent, a title with the signal and the locales. Each class gets a
/// width proportional to its labelled time, but at least the width of its name.
/// Returns a CV_8UC3 (BGR) image of options.width_px x options.height_px. When `plot_area` is not
/// null it receives the data rectangle (frequency options.fmax_hz at its top row, the lowest
/// frequency at its bottom row). Throws std::runtime_error for bad options.
cv::Mat RenderSpectrogram(const ClassSpectrogram& spectrogram,
                          const SpectrogramOptions& options = {}, cv::Rect* plot_area = nullptr);

/// ComputeClassSpectrogram followed by RenderSpectrogram.
cv::Mat SpectrogramFigure(const std::vector<std::string>& log_dirs, const std::string& signal,
                          const SpectrogramOptions& options = {});

/// Writes `image` as PNG to `path` (must end in .png) through a temporary file in the same folder
/// renamed into place, so a reader never sees half a file. Overwrites an existing file. Throws
/// std::runtime_error naming the path on failure.
void WritePng(const cv::Mat& image, const std::string& path);

/// Band-limited resampling by windowed-sinc interpolation (Kaiser window, about 80 dB stop band):
/// the cut-off is 0.95 of the lower of the two Nyquist frequencies, so downsampling is
/// anti-aliased and upsampling leaves no images. Output sample j is at time j / out_rate_hz;
/// input sample k at k / in_rate_hz; the signal is taken as zero outside the input.
/// Output length: floor((n - 1) * out / in) + 1 (0 for an empty input). Rates must be > 0.
std::vector<float> Resample(const std::vector<float>& x, double in_rate_hz, double out_rate_hz);

/// What WriteListenWav did.
struct ListenInfo {
  double duration_s = 0;  ///< length of the written audio
  double gain_db = 0;     ///< gain applied to the (mean-removed) full-scale signal
};

/// Writes `signal` of the TrialLog in `log_dir` as a playable WAV: mean removed, resampled to
/// rate_hz (windowed sinc, see Resample; low-rate signals such as a 400 Hz IMU are upsampled),
/// 10 ms fades at both ends, normalised to a peak of -1 dBFS, mono 16-bit PCM. The whole
/// recording, on the board's time axis. Written through a temporary file renamed into place;
/// `out_path` must end in .wav. Throws std::runtime_error (triallog::TrialLogError for a bad
/// log) naming the path on failure.
ListenInfo WriteListenWav(const std::string& log_dir, const std::string& signal,
                          const std::string& out_path, int rate_hz = 44100);

}  // namespace lagr::report
