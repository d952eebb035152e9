#include "report/proprio_figures.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

#include "core/atomic_file.h"
#include "core/dsp.h"
#include "core/format.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"
#include "triallog/wav.h"

namespace lagr::report {
namespace {

namespace fs = std::filesystem;
using triallog::TerrainClass;

[[noreturn]] void Fail(const std::string& msg) { throw std::runtime_error(msg); }

// printf("%g"): numbers in messages.
std::string Num(double v) { return core::General(v, 6); }

void CheckExtension(const std::string& path, const std::string& ext) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  if (e != ext) Fail(path + ": error: the file name must end in " + ext);
}

// ---- spectra ----

// Short-time magnitude spectra of one sequence, appended as columns (kmax + 1 floats each).
class Stft {
 public:
  Stft(int n, int hop, int kmax, bool remove_mean)
      : n_(n), hop_(hop), kmax_(kmax), remove_mean_(remove_mean), window_(n), buf_(1, n, CV_32F) {
    for (int i = 0; i < n; ++i)
      window_[i] = static_cast<float>(0.54 - 0.46 * std::cos(2 * std::numbers::pi * i / (n - 1)));
  }
  // Returns the number of columns added.
  int Add(const std::vector<float>& x, std::vector<float>& columns) {
    if (static_cast<int64_t>(x.size()) < n_) return 0;
    const int64_t frames = 1 + (static_cast<int64_t>(x.size()) - n_) / hop_;
    for (int64_t f = 0; f < frames; ++f) {
      const float* in = x.data() + f * hop_;
      double mean = 0;
      if (remove_mean_) {
        for (int i = 0; i < n_; ++i) mean += in[i];
        mean /= n_;
      }
      float* b = buf_.ptr<float>();
      for (int i = 0; i < n_; ++i) b[i] = static_cast<float>(in[i] - mean) * window_[i];
      cv::dft(buf_, spec_, cv::DFT_COMPLEX_OUTPUT);
      const cv::Vec2f* z = spec_.ptr<cv::Vec2f>();
      double sum = 0;
      mag_.resize(n_ / 2 + 1);
      for (int k = 0; k <= n_ / 2; ++k) {
        mag_[k] = std::hypot(z[k][0], z[k][1]);
        sum += mag_[k];
      }
      for (int k = 0; k <= kmax_; ++k)
        columns.push_back(sum > 0 ? static_cast<float>(100.0 * mag_[k] / sum) : 0.0f);
    }
    return static_cast<int>(frames);
  }

 private:
  int n_, hop_, kmax_;
  bool remove_mean_;
  std::vector<float> window_;
  cv::Mat buf_, spec_;
  std::vector<double> mag_;
};

}  // namespace

void CheckSpectrogramOptions(const SpectrogramOptions& o) {
  std::vector<std::string> bad;
  if (!(o.window_s > 0 && o.window_s <= 10)) bad.push_back("window_s must be in (0, 10] s");
  if (!(o.overlap >= 0 && o.overlap <= 0.95)) bad.push_back("overlap must be in [0, 0.95]");
  if (!(o.fmax_hz >= 0 && std::isfinite(o.fmax_hz))) bad.push_back("fmax_hz must be >= 0");
  if (!(o.fmin_log_hz >= 0 && std::isfinite(o.fmin_log_hz)))
    bad.push_back("fmin_log_hz must be >= 0");
  if (!(o.colour_decades >= 0.5 && o.colour_decades <= 10))
    bad.push_back("colour_decades must be in [0.5, 10]");
  if (o.width_px < 500 || o.width_px > 20000) bad.push_back("width_px must be in [500, 20000]");
  if (o.height_px < 300 || o.height_px > 20000) bad.push_back("height_px must be in [300, 20000]");
  if (bad.empty()) return;
  std::string s = "spectrogram: error: bad options:";
  for (const auto& b : bad) s += " " + b + ";";
  s.pop_back();
  Fail(s);
}

ClassSpectrogram ComputeClassSpectrogram(const std::vector<std::string>& log_dirs,
                                         const std::string& signal,
                                         const SpectrogramOptions& options) {
  CheckSpectrogramOptions(options);
  if (log_dirs.empty()) Fail("spectrogram: error: no TrialLog given");
  ClassSpectrogram out;
  out.signal = signal;
  out.num_logs = static_cast<int>(log_dirs.size());
  std::array<std::vector<float>, triallog::kNumClasses> columns;
  std::array<ClassSegment, triallog::kNumClasses> seg;
  std::array<int, triallog::kNumClasses> labelled{};
  std::unique_ptr<Stft> stft;
  std::string first_dir;
  int rows = 0;
  for (const std::string& dir : log_dirs) {
    const triallog::TrialLog log = triallog::ReadTrialLog(dir);
    const triallog::ProprioLog proprio = triallog::ReadProprio(dir);
    const triallog::Signal sig = triallog::LoadSignal(proprio, signal);
    const triallog::TrueClocks truth = triallog::ReadTrueClocks(dir);
    const triallog::BoardClock clock = truth.Of(sig.board);
    out.logs_with_true_clocks += truth.present;
    if (std::find(out.locales.begin(), out.locales.end(), log.locale_id) == out.locales.end())
      out.locales.push_back(log.locale_id);
    if (!stft) {
      first_dir = dir;
      out.rate_hz = sig.rate_hz;
      out.window_samples = static_cast<int>(std::lround(options.window_s * sig.rate_hz));
      if (out.window_samples < 16)
        Fail(dir + ": error: a " + Num(options.window_s) + " s window holds only " +
             std::to_string(out.window_samples) + " samples of '" + signal + "' at " +
             Num(sig.rate_hz) + " Hz (need >= 16)");
      out.hop_samples =
          std::max(1, static_cast<int>(std::lround(out.window_samples * (1 - options.overlap))));
      out.bin_hz = sig.rate_hz / out.window_samples;
      const double nyquist = sig.rate_hz / 2;
      if (options.fmax_hz > nyquist * (1 + 1e-9))
        Fail(dir + ": error: fmax " + Num(options.fmax_hz) + " Hz is above the Nyquist frequency " +
             Num(nyquist) + " Hz of '" + signal + "'");
      out.fmax_hz = options.fmax_hz > 0 ? options.fmax_hz : std::min(nyquist, 5000.0);
      const int kmax = std::min(out.window_samples / 2,
                                static_cast<int>(std::ceil(out.fmax_hz / out.bin_hz - 1e-9)));
      rows = kmax + 1;
      stft = std::make_unique<Stft>(out.window_samples, out.hop_samples, kmax, options.remove_mean);
    } else if (sig.rate_hz != out.rate_hz) {
      Fail(dir + ": error: signal '" + signal + "' is sampled at " + Num(sig.rate_hz) +
           " Hz here but at " + Num(out.rate_hz) + " Hz in " + first_dir);
    }
    for (const triallog::TimeLabel& l : log.labels) {
      const int c = static_cast<int>(l.cls);
      ++labelled[c];
      const std::vector<float> x = triallog::ExtractInterval(sig, clock, l.t_start, l.t_end);
      const int before = seg[c].num_cols;
      const int added = stft->Add(x, columns[c]);
      if (added == 0) {
        ++seg[c].num_skipped;
        continue;
      }
      seg[c].sequence_cols.push_back(before);
      seg[c].sequence_s.push_back(static_cast<double>(x.size()) / sig.rate_hz);
      seg[c].num_cols += added;
      ++seg[c].num_sequences;
      seg[c].duration_s += static_cast<double>(x.size()) / sig.rate_hz;
    }
  }
  int total = 0;
  for (TerrainClass cls : triallog::kAllClasses) {
    const int c = static_cast<int>(cls);
    if (seg[c].num_cols == 0) {
      if (labelled[c] > 0) out.classes_without_windows.push_back(cls);
      continue;
    }
    seg[c].cls = cls;
    seg[c].first_col = total;
    total += seg[c].num_cols;
    out.classes.push_back(seg[c]);
  }
  if (total == 0) {
    std::string dirs;
    for (const auto& d : log_dirs) dirs += (dirs.empty() ? "" : ", ") + d;
    Fail("spectrogram: error: no labelled sequence of '" + signal + "' is as long as one " +
         Num(options.window_s) + " s window in " + dirs);
  }
  out.percent.create(rows, total, CV_32F);
  for (const ClassSegment& s : out.classes) {
    std::vector<float>& col = columns[static_cast<int>(s.cls)];
    for (int j = 0; j < s.num_cols; ++j)
      for (int k = 0; k < rows; ++k)
        out.percent.at<float>(k, s.first_col + j) = col[static_cast<size_t>(j) * rows + k];
    std::vector<float>().swap(col);
  }
  return out;
}

cv::Mat SpectrogramFigure(const std::vector<std::string>& log_dirs, const std::string& signal,
                          const SpectrogramOptions& options) {
  return RenderSpectrogram(ComputeClassSpectrogram(log_dirs, signal, options), options);
}

void WritePng(const cv::Mat& image, const std::string& path) {
  CheckExtension(path, ".png");
  if (image.empty()) Fail(path + ": error: empty image");
  // Unlike core::WriteFileAtomic, a figure is never written into a folder that does not exist.
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    Fail(path + ": error: cannot write PNG (does the folder exist?)");
  std::vector<uchar> bytes;
  bool ok = false;
  std::string why;
  try {
    ok = cv::imencode(".png", image, bytes);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  if (!ok) Fail(path + ": error: cannot write PNG" + (why.empty() ? " (cannot encode)" : why));
  core::WriteFileAtomic(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::vector<float> Resample(const std::vector<float>& x, double in_rate_hz, double out_rate_hz) {
  if (!(in_rate_hz > 0 && out_rate_hz > 0 && std::isfinite(in_rate_hz) &&
        std::isfinite(out_rate_hz)))
    throw std::invalid_argument("Resample: rates must be finite and > 0");
  if (x.empty()) return {};
  if (in_rate_hz == out_rate_hz) return x;
  const size_t n = x.size();
  const double step = in_rate_hz / out_rate_hz;  // input samples per output sample
  const size_t m = static_cast<size_t>(std::floor((n - 1) / step + 1e-9)) + 1;
  // Kernel in input-sample units: cut-off fc (1 = input Nyquist), Kaiser-windowed over +-half.
  const double s = std::min(1.0, out_rate_hz / in_rate_hz);
  const double fc = 0.95 * s;
  const double half = 50.0 / s;
  const double beta = 7.857;  // 80 dB stop band (Kaiser's formula 0.1102 (A - 8.7))
  const core::dsp::KaiserSinc kernel(fc, half, beta);
  std::vector<float> y(m);
  const auto last = static_cast<int64_t>(n) - 1;

  // Whole-number rates with a small ratio P / Q (44100 / 400 = 441 / 4): output j lies at input
  // position (j Q) / P, whose fraction takes only P values; one kernel per phase (polyphase).
  const bool whole = in_rate_hz == std::round(in_rate_hz) &&
                     out_rate_hz == std::round(out_rate_hz) && in_rate_hz < 1e9 &&
                     out_rate_hz < 1e9;
  const int64_t g =
      whole ? std::gcd(static_cast<int64_t>(in_rate_hz), static_cast<int64_t>(out_rate_hz)) : 1;
  const int64_t P = whole ? static_cast<int64_t>(out_rate_hz) / g : 0;
  const int64_t Q = whole ? static_cast<int64_t>(in_rate_hz) / g : 0;
  if (whole && P <= 4096) {
    const int H = static_cast<int>(std::ceil(half)) + 1;  // taps t in [-H, H] around floor(p)
    const int taps = 2 * H + 1;
    std::vector<float> bank(static_cast<size_t>(P) * taps);
    for (int64_t ph = 0; ph < P; ++ph)
      for (int t = -H; t <= H; ++t)
        bank[ph * taps + t + H] = static_cast<float>(kernel(static_cast<double>(ph) / P - t));
    for (size_t j = 0; j < m; ++j) {
      const int64_t num = static_cast<int64_t>(j) * Q;
      const int64_t base = num / P;
      const float* h = bank.data() + (num % P) * taps;
      const int64_t k0 = std::max<int64_t>(0, base - H), k1 = std::min<int64_t>(last, base + H);
      const float* xs = x.data() + k0;
      const float* hs = h + (k0 - (base - H));
      float acc = 0;
      for (int64_t i = 0, cnt = k1 - k0 + 1; i < cnt; ++i) acc += xs[i] * hs[i];
      y[j] = acc;
    }
    return y;
  }

  // Otherwise: the kernel tabulated finely, interpolated linearly.
  constexpr int kL = 256;  // table entries per input sample
  const int nt = static_cast<int>(std::ceil(half * kL)) + 2;
  std::vector<float> table(nt);
  for (int i = 0; i < nt; ++i) table[i] = static_cast<float>(kernel(static_cast<double>(i) / kL));
  for (size_t j = 0; j < m; ++j) {
    const double p = static_cast<double>(j) * step;
    const int64_t k0 = std::max<int64_t>(0, static_cast<int64_t>(std::ceil(p - half)));
    const int64_t k1 = std::min<int64_t>(last, static_cast<int64_t>(std::floor(p + half)));
    double acc = 0;
    for (int64_t k = k0; k <= k1; ++k) {
      const double d = std::fabs(p - static_cast<double>(k)) * kL;
      const int i = std::min(static_cast<int>(d), nt - 2);
      const double f = d - i;
      acc += x[static_cast<size_t>(k)] * (table[i] + f * (table[i + 1] - table[i]));
    }
    y[j] = static_cast<float>(acc);
  }
  return y;
}

ListenInfo WriteListenWav(const std::string& log_dir, const std::string& signal,
                          const std::string& out_path, int rate_hz) {
  CheckExtension(out_path, ".wav");
  if (rate_hz < 8000 || rate_hz > 192000)
    Fail(out_path + ": error: audio rate must be in [8000, 192000] Hz, got " +
         std::to_string(rate_hz));
  const triallog::ProprioLog proprio = triallog::ReadProprio(log_dir);
  const triallog::Signal sig = triallog::LoadSignal(proprio, signal);
  std::vector<float> x = sig.samples;
  double mean = 0;
  for (float v : x) mean += v;
  mean /= std::max<size_t>(1, x.size());
  for (float& v : x) v = static_cast<float>(v - mean);
  std::vector<float> y = Resample(x, sig.rate_hz, rate_hz);
  // Fades against clicks at the ends.
  const size_t fade = std::min(y.size() / 2, static_cast<size_t>(0.01 * rate_hz));
  for (size_t i = 0; i < fade; ++i) {
    const float g = static_cast<float>(i) / fade;
    y[i] *= g;
    y[y.size() - 1 - i] *= g;
  }
  float peak = 0;
  for (float v : y) peak = std::max(peak, std::fabs(v));
  ListenInfo info;
  info.duration_s = static_cast<double>(y.size()) / rate_hz;
  const double target = std::pow(10.0, -1.0 / 20);  // -1 dBFS
  if (peak > 0) {
    const double g = target / peak;
    for (float& v : y) v = static_cast<float>(v * g);
    info.gain_db = 20 * std::log10(g);
  }
  const std::string tmp = core::TempSibling(out_path).string();
  try {
    triallog::WavWriter w(tmp, rate_hz, triallog::WavSamples::kPcm16, /*clip=*/true);
    w.Write(y);
    w.Close();
  } catch (const std::runtime_error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    // e.what() names the temporary file; the user named out_path.
    const std::string what = e.what();
    const size_t at = what.find(": error: ");
    Fail(out_path + ": error: " + (at == std::string::npos ? what : what.substr(at + 9)) +
         " (does the folder exist?)");
  }
  core::RenameIntoPlace(tmp, out_path);
  return info;
}

}  // namespace lagr::report
