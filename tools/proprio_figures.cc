#include "tools/proprio_figures.h"

#include <unistd.h>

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

#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"
#include "triallog/wav.h"

namespace lagr::tools {
namespace {

namespace fs = std::filesystem;
using scenarios::TerrainClass;

[[noreturn]] void Fail(const std::string& msg) { throw std::runtime_error(msg); }

std::string Num(double v, const char* fmt = "%g") {
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

void CheckOptions(const SpectrogramOptions& o) {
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

// Temporary name next to `path`, ending in `ext` (image codecs choose the format by extension).
std::string TempPath(const std::string& path, const char* ext) {
  const fs::path p(path);
  std::string name = ".";  // one append at a time: GCC 12 warns wrongly on "." + string
  name += p.filename().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += ext;
  return (p.parent_path() / name).string();
}

void CheckExtension(const std::string& path, const std::string& ext) {
  std::string e = fs::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  if (e != ext) Fail(path + ": error: the file name must end in " + ext);
}

void RenameIntoPlace(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    Fail(path + ": error: cannot write: " + ec.message());
  }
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

// ---- drawing ----

const cv::Scalar kWhite(255, 255, 255), kInk(40, 40, 40), kGrey(110, 110, 110);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Size TextSize(const std::string& s, double scale, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

// Draws `s` with its baseline at y; align: 0 left at x, 1 centred on x, 2 right-aligned at x.
void Text(cv::Mat& img, const std::string& s, int x, int y, double scale, int align = 0,
          const cv::Scalar& colour = kInk, int thick = 1) {
  const cv::Size sz = TextSize(s, scale, thick);
  const int x0 = align == 0 ? x : align == 1 ? x - sz.width / 2 : x - sz.width;
  cv::putText(img, s, {x0, y}, kFont, scale, colour, thick, cv::LINE_AA);
}

// Draws `s` rotated 90 degrees counter-clockwise, centred on (cx, cy).
void VerticalText(cv::Mat& img, const std::string& s, int cx, int cy, double scale) {
  int base = 0;
  const cv::Size sz = cv::getTextSize(s, kFont, scale, 1, &base);
  cv::Mat t(sz.height + base + 4, sz.width + 4, CV_8UC3, kWhite);
  cv::putText(t, s, {2, sz.height + 2}, kFont, scale, kInk, 1, cv::LINE_AA);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect roi(cx - r.cols / 2, cy - r.rows / 2, r.cols, r.rows);
  roi &= cv::Rect(0, 0, img.cols, img.rows);
  r(cv::Rect(0, 0, roi.width, roi.height)).copyTo(img(roi));
}

// The smallest of 1, 2, 2.5, 5 x 10^k that is >= x.
double NiceStep(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p >= x * (1 - 1e-9)) return m * p;
  return 10 * p;
}

// Widths (px) summing to `avail`, proportional to `weight` but at least `min_w` each.
std::vector<int> Widths(const std::vector<double>& weight, const std::vector<int>& min_w,
                        int avail) {
  const size_t n = weight.size();
  std::vector<double> w(n);
  std::vector<bool> fixed(n, false);
  for (int iter = 0; iter <= static_cast<int>(n); ++iter) {
    double free_px = avail, free_weight = 0;
    for (size_t i = 0; i < n; ++i) {
      if (fixed[i])
        free_px -= min_w[i];
      else
        free_weight += weight[i];
    }
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
      if (fixed[i]) {
        w[i] = min_w[i];
        continue;
      }
      w[i] = free_weight > 0 ? free_px * weight[i] / free_weight : free_px / n;
      if (w[i] < min_w[i]) fixed[i] = changed = true;
    }
    if (!changed) break;
  }
  std::vector<int> out(n);
  double acc = 0;
  int prev = 0;
  for (size_t i = 0; i < n; ++i) {
    acc += w[i];
    const int edge = i + 1 == n ? avail : static_cast<int>(std::lround(acc));
    out[i] = edge - prev;
    prev = edge;
  }
  return out;
}

// ---- resampling ----

double BesselI0(double x) {
  double sum = 1, term = 1;
  for (int k = 1; k < 200; ++k) {
    term *= (x / (2 * k)) * (x / (2 * k));
    sum += term;
    if (term < sum * 1e-17) break;
  }
  return sum;
}

}  // namespace

ClassSpectrogram ComputeClassSpectrogram(const std::vector<std::string>& log_dirs,
                                         const std::string& signal,
                                         const SpectrogramOptions& options) {
  CheckOptions(options);
  if (log_dirs.empty()) Fail("spectrogram: error: no TrialLog given");
  ClassSpectrogram out;
  out.signal = signal;
  out.num_logs = static_cast<int>(log_dirs.size());
  std::array<std::vector<float>, scenarios::kNumClasses> columns;
  std::array<ClassSegment, scenarios::kNumClasses> seg;
  std::array<int, scenarios::kNumClasses> labelled{};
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
  for (TerrainClass cls : scenarios::kAllClasses) {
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

cv::Mat RenderSpectrogram(const ClassSpectrogram& sp, const SpectrogramOptions& o,
                          cv::Rect* plot_area) {
  CheckOptions(o);
  if (sp.classes.empty() || sp.percent.empty() || sp.percent.type() != CV_32F)
    Fail("spectrogram: error: nothing to draw for '" + sp.signal + "'");
  const int W = o.width_px, H = o.height_px;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const int left = 84, right = 128, top = 66, bottom = 96;
  const cv::Rect plot(left, top, W - left - right, H - top - bottom);
  const int ph = plot.height;

  // Frequency axis: u in [0, 1] from bottom to top.
  double f_lo = 0;
  const double f_hi = sp.fmax_hz;
  if (o.log_freq) {
    f_lo = o.fmin_log_hz > 0 ? o.fmin_log_hz : std::max(10.0, sp.bin_hz);
    if (!(f_lo < f_hi))
      Fail("spectrogram: error: the lowest frequency of a log axis (" + Num(f_lo) +
           " Hz) must be below fmax (" + Num(f_hi) + " Hz)");
  }
  auto freq_at = [&](double u) {
    return o.log_freq ? f_lo * std::pow(f_hi / f_lo, u) : f_lo + u * (f_hi - f_lo);
  };
  auto y_of = [&](double f) {
    const double u =
        o.log_freq ? std::log(f / f_lo) / std::log(f_hi / f_lo) : (f - f_lo) / (f_hi - f_lo);
    return plot.y + static_cast<int>(std::lround(ph - u * ph));
  };

  // Display rows from the bins: the mean of the bins centred in the row's band, or linear
  // interpolation between neighbouring bins when the band holds none.
  const int nbins = sp.percent.rows;
  struct RowMap {
    int k0, k1;  // mean over [k0, k1) when k1 > k0
    int ka;      // else interpolate between ka and ka + 1 with weight wa on ka + 1
    float wa;
  };
  std::vector<RowMap> rowmap(ph);
  for (int r = 0; r < ph; ++r) {
    const double fa = freq_at(static_cast<double>(ph - 1 - r) / ph);
    const double fb = freq_at(static_cast<double>(ph - r) / ph);
    RowMap m{};
    m.k0 = std::clamp(static_cast<int>(std::ceil(fa / sp.bin_hz - 1e-9)), 0, nbins);
    m.k1 = std::clamp(static_cast<int>(std::ceil(fb / sp.bin_hz - 1e-9)), 0, nbins);
    const double fc = o.log_freq ? std::sqrt(fa * fb) : 0.5 * (fa + fb);
    const double kf = std::clamp(fc / sp.bin_hz, 0.0, nbins - 1.0);
    m.ka = std::min(static_cast<int>(kf), std::max(0, nbins - 2));
    m.wa = static_cast<float>(std::clamp(kf - m.ka, 0.0, 1.0));
    rowmap[r] = m;
  }

  // Segment widths, at least wide enough for the class name and its statistics.
  const double kName = 0.5, kSmall = 0.4;
  const int gap = 10;
  const double window_s = sp.window_samples / sp.rate_hz, hop_s = sp.hop_samples / sp.rate_hz;
  const int n = static_cast<int>(sp.classes.size());
  std::vector<double> weight;
  std::vector<int> min_w;
  std::vector<std::string> names, stats;
  for (const ClassSegment& s : sp.classes) {
    names.emplace_back(scenarios::ClassName(s.cls));
    stats.push_back(std::to_string(s.num_sequences) + " seq, " + Num(s.duration_s, "%.1f") + " s");
    weight.push_back(s.duration_s);
    min_w.push_back(std::max(
        {48, TextSize(names.back(), kName).width + 10, TextSize(stats.back(), kSmall).width + 10}));
  }
  int min_total = gap * (n - 1);
  for (int w : min_w) min_total += w;
  if (min_total > plot.width)
    Fail("spectrogram: error: a figure " + std::to_string(W) + " px wide is too narrow for " +
         std::to_string(n) + " classes (need about " + std::to_string(min_total + left + right) +
         " px)");
  const std::vector<int> widths = Widths(weight, min_w, plot.width - gap * (n - 1));

  // One window's spectrum on the display rows (row 0 at the top).
  std::vector<double> cum(nbins + 1);
  auto display_rows = [&](int col, std::vector<double>& acc) {
    cum[0] = 0;
    for (int k = 0; k < nbins; ++k) cum[k + 1] = cum[k] + sp.percent.at<float>(k, col);
    for (int r = 0; r < ph; ++r) {
      const RowMap& m = rowmap[r];
      if (m.k1 > m.k0) {
        acc[r] += (cum[m.k1] - cum[m.k0]) / (m.k1 - m.k0);
      } else {
        const double a = sp.percent.at<float>(m.ka, col);
        const double b = m.ka + 1 < nbins ? sp.percent.at<float>(m.ka + 1, col) : a;
        acc[r] += a + m.wa * (b - a);
      }
    }
  };
  // Per segment, pixel columns along its labelled time: a pixel shows the mean of the windows
  // centred in it, else the window nearest to its centre.
  std::vector<cv::Mat> shown(n);
  float vmax = 0;
  std::vector<double> acc(ph);
  for (int i = 0; i < n; ++i) {
    const ClassSegment& s = sp.classes[i];
    std::vector<double> centre(s.num_cols);
    double t0 = 0;
    for (size_t q = 0; q < s.sequence_cols.size(); ++q) {
      const int c0 = s.sequence_cols[q];
      const int c1 = q + 1 < s.sequence_cols.size() ? s.sequence_cols[q + 1] : s.num_cols;
      for (int c = c0; c < c1; ++c) centre[c] = t0 + (c - c0) * hop_s + window_s / 2;
      t0 += s.sequence_s[q];
    }
    const int w = widths[i];
    shown[i].create(ph, w, CV_32F);
    const double seconds = std::max(s.duration_s, 1e-9);
    int lo = 0;
    for (int px = 0; px < w; ++px) {
      const double ta = seconds * px / w, tb = seconds * (px + 1) / w;
      while (lo < s.num_cols && centre[lo] < ta) ++lo;
      int hi = lo;
      while (hi < s.num_cols && centre[hi] < tb) ++hi;
      int c0 = lo, c1 = hi;
      if (c1 == c0) {  // nearest window
        const double tc = 0.5 * (ta + tb);
        int c =
            static_cast<int>(std::lower_bound(centre.begin(), centre.end(), tc) - centre.begin());
        if (c == s.num_cols || (c > 0 && tc - centre[c - 1] < centre[c] - tc)) --c;
        c0 = c, c1 = c + 1;
      }
      std::fill(acc.begin(), acc.end(), 0.0);
      for (int c = c0; c < c1; ++c) display_rows(s.first_col + c, acc);
      for (int r = 0; r < ph; ++r) {
        const float val = static_cast<float>(acc[r] / (c1 - c0));
        shown[i].at<float>(r, px) = val;
        vmax = std::max(vmax, val);
      }
    }
  }
  if (!(vmax > 0)) vmax = 1;  // silence everywhere
  const double decades = o.colour_decades;
  const double vmin_log = vmax * std::pow(10.0, -decades);
  auto level = [&](float v) -> double {
    if (o.log_colour) {
      if (!(v > vmin_log)) return 0;
      return std::min(1.0, std::log10(v / vmin_log) / decades);
    }
    return std::clamp(v / vmax, 0.0f, 1.0f);
  };
  auto colourise = [&](const cv::Mat& v) {
    cv::Mat u8(v.size(), CV_8U);
    for (int r = 0; r < v.rows; ++r)
      for (int c = 0; c < v.cols; ++c)
        u8.at<uint8_t>(r, c) = static_cast<uint8_t>(std::lround(255 * level(v.at<float>(r, c))));
    cv::Mat bgr;
    cv::applyColorMap(u8, bgr, cv::COLORMAP_JET);
    return bgr;
  };

  // Frequency ticks and grid labels.
  std::vector<double> major, minor;
  if (o.log_freq) {
    for (double d = std::pow(10.0, std::floor(std::log10(f_lo))); d <= f_hi * (1 + 1e-9); d *= 10)
      for (int m = 1; m <= 9; ++m) {
        const double f = m * d;
        if (f < f_lo * (1 - 1e-9) || f > f_hi * (1 + 1e-9)) continue;
        (m == 1 || m == 2 || m == 5 ? major : minor).push_back(f);
      }
  } else {
    const double step = NiceStep((f_hi - f_lo) * 40.0 / ph);
    for (double f = 0; f <= f_hi * (1 + 1e-9); f += step) major.push_back(f);
    for (double f = step / 2; f <= f_hi * (1 + 1e-9); f += step) minor.push_back(f);
  }

  int x = plot.x;
  for (int i = 0; i < n; ++i) {
    const ClassSegment& s = sp.classes[i];
    const int w = widths[i];
    colourise(shown[i]).copyTo(img(cv::Rect(x, plot.y, w, ph)));
    cv::rectangle(img, cv::Rect(x - 1, plot.y - 1, w + 2, ph + 2), kInk, 1);
    const double seconds = std::max(s.duration_s, 1e-9);
    // Joins of the concatenated sequences: short marks above the plot.
    int last = -1000;
    double tq = 0;
    for (size_t q = 0; q + 1 < s.sequence_s.size(); ++q) {
      tq += s.sequence_s[q];
      const int xs = x + static_cast<int>(std::lround(tq / seconds * w));
      if (xs - last < 4) continue;
      cv::line(img, {xs, plot.y - 7}, {xs, plot.y - 2}, kGrey, 1);
      last = xs;
    }
    // Time ticks within the class.
    const double step = NiceStep(seconds * 40.0 / w);
    for (double t = 0; t <= seconds + 1e-9; t += step) {
      const int xt = x + static_cast<int>(std::lround(t / seconds * w));
      cv::line(img, {xt, plot.y + ph + 1}, {xt, plot.y + ph + 5}, kInk, 1);
      if (t > 0 && xt > x + w - 20) continue;  // keep clear of the next class's "0"
      Text(img, Num(t), xt, plot.y + ph + 19, kSmall, 1);
    }
    Text(img, names[i], x + w / 2, plot.y + ph + 40, kName, 1, kInk, 1);
    Text(img, stats[i], x + w / 2, plot.y + ph + 57, kSmall, 1, kGrey);
    x += w + gap;
  }
  Text(img, "time (s) within each class; its labelled sequences concatenated (marks above: joins)",
       plot.x + plot.width / 2, H - 12, kSmall, 1, kGrey);

  // Frequency axis on the left.
  for (double f : minor) {
    const int y = y_of(f);
    cv::line(img, {plot.x - 4, y}, {plot.x - 1, y}, kInk, 1);
  }
  for (double f : major) {
    const int y = y_of(f);
    cv::line(img, {plot.x - 7, y}, {plot.x - 1, y}, kInk, 1);
    Text(img, Num(f), plot.x - 10, y + 5, kSmall, 2);
  }
  VerticalText(img, "frequency (Hz)" + std::string(o.log_freq ? ", log scale" : ""), 16,
               plot.y + ph / 2, 0.5);

  // Colour bar on the right.
  const cv::Rect bar(plot.x + plot.width + 16, plot.y, 16, ph);
  {
    cv::Mat v(ph, 1, CV_32F);
    for (int r = 0; r < ph; ++r) {
      const double u = static_cast<double>(ph - 1 - r) / (ph - 1);
      v.at<float>(r, 0) =
          static_cast<float>(o.log_colour ? vmin_log * std::pow(10.0, u * decades) : u * vmax);
    }
    cv::Mat bgr = colourise(v), wide;
    cv::resize(bgr, wide, bar.size(), 0, 0, cv::INTER_NEAREST);
    wide.copyTo(img(bar));
    cv::rectangle(img, cv::Rect(bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2), kInk, 1);
    auto y_of_value = [&](double val) {
      const double u = o.log_colour ? std::log10(val / vmin_log) / decades : val / vmax;
      return bar.y + static_cast<int>(std::lround((1 - u) * (ph - 1)));
    };
    std::vector<double> ticks;
    if (o.log_colour) {
      for (double d = std::pow(10.0, std::floor(std::log10(vmin_log))); d <= vmax * (1 + 1e-9);
           d *= 10) {
        for (double m : {1.0, 2.0, 5.0})
          if (m * d >= vmin_log && m * d <= vmax * (1 + 1e-9) && (m == 1 || decades <= 3))
            ticks.push_back(m * d);
      }
    } else {
      const double step = NiceStep(vmax / 6);
      for (double t = 0; t <= vmax * (1 + 1e-9); t += step) ticks.push_back(t);
    }
    for (double t : ticks) {
      const int y = y_of_value(t);
      cv::line(img, {bar.x + bar.width, y}, {bar.x + bar.width + 4, y}, kInk, 1);
      Text(img, Num(t), bar.x + bar.width + 7, y + 5, kSmall, 0);
    }
    VerticalText(img, "% of window magnitude per " + Num(sp.bin_hz, "%.3g") + " Hz bin", W - 16,
                 plot.y + ph / 2, 0.45);
  }

  // Title.
  Text(img, "Spectrograms per terrain class: " + sp.signal, plot.x, 26, 0.7, 0, kInk, 2);
  std::string locales;
  for (const auto& l : sp.locales) locales += (locales.empty() ? "" : ", ") + l;
  std::string sub = "locales: " + locales + "  |  " + std::to_string(sp.num_logs) +
                    (sp.num_logs == 1 ? " log" : " logs") + "  |  " + Num(sp.rate_hz) +
                    " Hz, Hamming " + Num(sp.window_samples * 1000.0 / sp.rate_hz, "%.0f") +
                    " ms, hop " + Num(sp.hop_samples * 1000.0 / sp.rate_hz, "%.0f") + " ms";
  sub += sp.logs_with_true_clocks == sp.num_logs ? "  |  board clocks: truth"
         : sp.logs_with_true_clocks == 0
             ? "  |  board clocks: offset 0 (unknown)"
             : "  |  board clocks: truth in " + std::to_string(sp.logs_with_true_clocks) +
                   " logs, else offset 0";
  if (!sp.classes_without_windows.empty()) {
    sub += "  |  too short for a window: ";
    for (size_t i = 0; i < sp.classes_without_windows.size(); ++i)
      sub += (i ? ", " : "") + std::string(scenarios::ClassName(sp.classes_without_windows[i]));
  }
  const int max_sub = W - plot.x - 10;
  while (sub.size() > 4 && TextSize(sub, kSmall).width > max_sub)
    sub.resize(sub.size() - 4), sub += "...";
  Text(img, sub, plot.x, 48, kSmall, 0, kGrey);

  if (plot_area) *plot_area = plot;
  return img;
}

cv::Mat SpectrogramFigure(const std::vector<std::string>& log_dirs, const std::string& signal,
                          const SpectrogramOptions& options) {
  return RenderSpectrogram(ComputeClassSpectrogram(log_dirs, signal, options), options);
}

void WritePng(const cv::Mat& image, const std::string& path) {
  CheckExtension(path, ".png");
  if (image.empty()) Fail(path + ": error: empty image");
  const std::string tmp = TempPath(path, ".png");
  bool ok = false;
  std::string why;
  try {
    ok = cv::imwrite(tmp, image);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  if (!ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    Fail(path + ": error: cannot write PNG" + (why.empty() ? " (does the folder exist?)" : why));
  }
  RenameIntoPlace(tmp, path);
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
  const double i0b = BesselI0(beta);
  auto kernel = [&](double d) {
    d = std::fabs(d);
    if (d >= half) return 0.0;
    const double a = std::numbers::pi * fc * d;
    const double sinc = d == 0 ? 1.0 : std::sin(a) / a;
    const double u = d / half;
    return fc * sinc * BesselI0(beta * std::sqrt(1 - u * u)) / i0b;
  };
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
  const std::string tmp = TempPath(out_path, ".wav");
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
  RenameIntoPlace(tmp, out_path);
  return info;
}

}  // namespace lagr::tools
