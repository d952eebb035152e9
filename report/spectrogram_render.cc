// RenderSpectrogram (report/proprio_figures.h), step by step: the frequency axis and its display
// rows, the class segments' widths and pixels, the colours, then the axes, bar and title.
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/format.h"
#include "report/proprio_figures.h"

namespace lagr::report {
namespace {

[[noreturn]] void Fail(const std::string& msg) { throw std::runtime_error(msg); }
// printf("%g"): the figures' tick labels.
std::string Num(double v) { return core::General(v, 6); }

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

// The frequency axis: u in [0, 1] from the plot's bottom to its top.
struct FreqAxis {
  bool log = false;
  double lo = 0, hi = 0;
  cv::Rect plot;
  double FreqAt(double u) const { return log ? lo * std::pow(hi / lo, u) : lo + u * (hi - lo); }
  int YOf(double f) const {
    const double u = log ? std::log(f / lo) / std::log(hi / lo) : (f - lo) / (hi - lo);
    return plot.y + static_cast<int>(std::lround(plot.height - u * plot.height));
  }
};

FreqAxis MakeAxis(const ClassSpectrogram& sp, const SpectrogramOptions& o, const cv::Rect& plot) {
  FreqAxis ax;
  ax.log = o.log_freq;
  ax.hi = sp.fmax_hz;
  ax.plot = plot;
  if (o.log_freq) {
    ax.lo = o.fmin_log_hz > 0 ? o.fmin_log_hz : std::max(10.0, sp.bin_hz);
    if (!(ax.lo < ax.hi))
      Fail("spectrogram: error: the lowest frequency of a log axis (" + Num(ax.lo) +
           " Hz) must be below fmax (" + Num(ax.hi) + " Hz)");
  }
  return ax;
}

// A display row from the bins: the mean of the bins centred in the row's band, or linear
// interpolation between neighbouring bins when the band holds none.
struct RowMap {
  int k0, k1;  // mean over [k0, k1) when k1 > k0
  int ka;      // else interpolate between ka and ka + 1 with weight wa on ka + 1
  float wa;
};

std::vector<RowMap> RowMaps(const ClassSpectrogram& sp, const FreqAxis& ax) {
  const int ph = ax.plot.height, nbins = sp.percent.rows;
  std::vector<RowMap> rowmap(ph);
  for (int r = 0; r < ph; ++r) {
    const double fa = ax.FreqAt(static_cast<double>(ph - 1 - r) / ph);
    const double fb = ax.FreqAt(static_cast<double>(ph - r) / ph);
    RowMap m{};
    m.k0 = std::clamp(static_cast<int>(std::ceil(fa / sp.bin_hz - 1e-9)), 0, nbins);
    m.k1 = std::clamp(static_cast<int>(std::ceil(fb / sp.bin_hz - 1e-9)), 0, nbins);
    const double fc = ax.log ? std::sqrt(fa * fb) : 0.5 * (fa + fb);
    const double kf = std::clamp(fc / sp.bin_hz, 0.0, nbins - 1.0);
    m.ka = std::min(static_cast<int>(kf), std::max(0, nbins - 2));
    m.wa = static_cast<float>(std::clamp(kf - m.ka, 0.0, 1.0));
    rowmap[r] = m;
  }
  return rowmap;
}

constexpr double kName = 0.5, kSmall = 0.4;
constexpr int kGap = 10;

// The classes' names, statistics and segment widths, at least wide enough for the name and its
// statistics.
struct Segments {
  std::vector<std::string> names, stats;
  std::vector<int> widths;
};

Segments LayOutSegments(const ClassSpectrogram& sp, const cv::Rect& plot, int W, int margins) {
  Segments seg;
  const int n = static_cast<int>(sp.classes.size());
  std::vector<double> weight;
  std::vector<int> min_w;
  for (const ClassSegment& s : sp.classes) {
    seg.names.emplace_back(triallog::ClassName(s.cls));
    seg.stats.push_back(std::to_string(s.num_sequences) + " seq, " + core::Fixed(s.duration_s, 1) +
                        " s");
    weight.push_back(s.duration_s);
    min_w.push_back(std::max({48, TextSize(seg.names.back(), kName).width + 10,
                              TextSize(seg.stats.back(), kSmall).width + 10}));
  }
  int min_total = kGap * (n - 1);
  for (int w : min_w) min_total += w;
  if (min_total > plot.width)
    Fail("spectrogram: error: a figure " + std::to_string(W) + " px wide is too narrow for " +
         std::to_string(n) + " classes (need about " + std::to_string(min_total + margins) +
         " px)");
  seg.widths = Widths(weight, min_w, plot.width - kGap * (n - 1));
  return seg;
}

// Per segment, pixel columns along its labelled time: a pixel shows the mean of the windows
// centred in it, else the window nearest to its centre. Returns the largest value in `vmax`.
std::vector<cv::Mat> SegmentPixels(const ClassSpectrogram& sp, const std::vector<RowMap>& rowmap,
                                   const std::vector<int>& widths, float& vmax) {
  const int ph = static_cast<int>(rowmap.size()), nbins = sp.percent.rows;
  const int n = static_cast<int>(sp.classes.size());
  const double window_s = sp.window_samples / sp.rate_hz, hop_s = sp.hop_samples / sp.rate_hz;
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
  std::vector<cv::Mat> shown(n);
  vmax = 0;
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
  return shown;
}

// Values to jet colours, linear up to vmax or over `decades` below it.
struct Colours {
  bool log = false;
  double decades = 0, vmin_log = 0;
  float vmax = 1;
  double Level(float v) const {
    if (log) {
      if (!(v > vmin_log)) return 0;
      return std::min(1.0, std::log10(v / vmin_log) / decades);
    }
    return std::clamp(v / vmax, 0.0f, 1.0f);
  }
  cv::Mat Colourise(const cv::Mat& v) const {
    cv::Mat u8(v.size(), CV_8U);
    for (int r = 0; r < v.rows; ++r)
      for (int c = 0; c < v.cols; ++c)
        u8.at<uint8_t>(r, c) = static_cast<uint8_t>(std::lround(255 * Level(v.at<float>(r, c))));
    cv::Mat bgr;
    cv::applyColorMap(u8, bgr, cv::COLORMAP_JET);
    return bgr;
  }
};

// The class segments side by side, with the joins of their sequences and their time ticks.
void DrawSegments(cv::Mat& img, const ClassSpectrogram& sp, const std::vector<cv::Mat>& shown,
                  const Segments& seg, const Colours& colours, const cv::Rect& plot, int H) {
  const int ph = plot.height;
  int x = plot.x;
  for (size_t i = 0; i < sp.classes.size(); ++i) {
    const ClassSegment& s = sp.classes[i];
    const int w = seg.widths[i];
    colours.Colourise(shown[i]).copyTo(img(cv::Rect(x, plot.y, w, ph)));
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
    Text(img, seg.names[i], x + w / 2, plot.y + ph + 40, kName, 1, kInk, 1);
    Text(img, seg.stats[i], x + w / 2, plot.y + ph + 57, kSmall, 1, kGrey);
    x += w + kGap;
  }
  Text(img, "time (s) within each class; its labelled sequences concatenated (marks above: joins)",
       plot.x + plot.width / 2, H - 12, kSmall, 1, kGrey);
}

// Frequency ticks, grid labels and the axis name on the left.
void DrawFrequencyAxis(cv::Mat& img, const FreqAxis& ax) {
  const cv::Rect& plot = ax.plot;
  std::vector<double> major, minor;
  if (ax.log) {
    for (double d = std::pow(10.0, std::floor(std::log10(ax.lo))); d <= ax.hi * (1 + 1e-9); d *= 10)
      for (int m = 1; m <= 9; ++m) {
        const double f = m * d;
        if (f < ax.lo * (1 - 1e-9) || f > ax.hi * (1 + 1e-9)) continue;
        (m == 1 || m == 2 || m == 5 ? major : minor).push_back(f);
      }
  } else {
    const double step = NiceStep((ax.hi - ax.lo) * 40.0 / plot.height);
    for (double f = 0; f <= ax.hi * (1 + 1e-9); f += step) major.push_back(f);
    for (double f = step / 2; f <= ax.hi * (1 + 1e-9); f += step) minor.push_back(f);
  }
  for (double f : minor) {
    const int y = ax.YOf(f);
    cv::line(img, {plot.x - 4, y}, {plot.x - 1, y}, kInk, 1);
  }
  for (double f : major) {
    const int y = ax.YOf(f);
    cv::line(img, {plot.x - 7, y}, {plot.x - 1, y}, kInk, 1);
    Text(img, Num(f), plot.x - 10, y + 5, kSmall, 2);
  }
  VerticalText(img, "frequency (Hz)" + std::string(ax.log ? ", log scale" : ""), 16,
               plot.y + plot.height / 2, 0.5);
}

// The colour bar on the right, with its ticks and unit.
void DrawColourBar(cv::Mat& img, const ClassSpectrogram& sp, const Colours& colours,
                   const cv::Rect& plot, int W) {
  const int ph = plot.height;
  const float vmax = colours.vmax;
  const double vmin_log = colours.vmin_log, decades = colours.decades;
  const cv::Rect bar(plot.x + plot.width + 16, plot.y, 16, ph);
  cv::Mat v(ph, 1, CV_32F);
  for (int r = 0; r < ph; ++r) {
    const double u = static_cast<double>(ph - 1 - r) / (ph - 1);
    v.at<float>(r, 0) =
        static_cast<float>(colours.log ? vmin_log * std::pow(10.0, u * decades) : u * vmax);
  }
  cv::Mat bgr = colours.Colourise(v), wide;
  cv::resize(bgr, wide, bar.size(), 0, 0, cv::INTER_NEAREST);
  wide.copyTo(img(bar));
  cv::rectangle(img, cv::Rect(bar.x - 1, bar.y - 1, bar.width + 2, bar.height + 2), kInk, 1);
  auto y_of_value = [&](double val) {
    const double u = colours.log ? std::log10(val / vmin_log) / decades : val / vmax;
    return bar.y + static_cast<int>(std::lround((1 - u) * (ph - 1)));
  };
  std::vector<double> ticks;
  if (colours.log) {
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
  VerticalText(img, "% of window magnitude per " + core::General(sp.bin_hz, 3) + " Hz bin", W - 16,
               plot.y + ph / 2, 0.45);
}

// The title: the signal, then the locales, logs, rate, window and clocks.
void DrawTitle(cv::Mat& img, const ClassSpectrogram& sp, const cv::Rect& plot, int W) {
  Text(img, "Spectrograms per terrain class: " + sp.signal, plot.x, 26, 0.7, 0, kInk, 2);
  std::string locales;
  for (const auto& l : sp.locales) locales += (locales.empty() ? "" : ", ") + l;
  std::string sub = "locales: " + locales + "  |  " + std::to_string(sp.num_logs) +
                    (sp.num_logs == 1 ? " log" : " logs") + "  |  " + Num(sp.rate_hz) +
                    " Hz, Hamming " + core::Fixed(sp.window_samples * 1000.0 / sp.rate_hz, 0) +
                    " ms, hop " + core::Fixed(sp.hop_samples * 1000.0 / sp.rate_hz, 0) + " ms";
  sub += sp.logs_with_true_clocks == sp.num_logs ? "  |  board clocks: truth"
         : sp.logs_with_true_clocks == 0
             ? "  |  board clocks: offset 0 (unknown)"
             : "  |  board clocks: truth in " + std::to_string(sp.logs_with_true_clocks) +
                   " logs, else offset 0";
  if (!sp.classes_without_windows.empty()) {
    sub += "  |  too short for a window: ";
    for (size_t i = 0; i < sp.classes_without_windows.size(); ++i)
      sub += (i ? ", " : "") + std::string(triallog::ClassName(sp.classes_without_windows[i]));
  }
  const int max_sub = W - plot.x - 10;
  while (sub.size() > 4 && TextSize(sub, kSmall).width > max_sub)
    sub.resize(sub.size() - 4), sub += "...";
  Text(img, sub, plot.x, 48, kSmall, 0, kGrey);
}

}  // namespace

cv::Mat RenderSpectrogram(const ClassSpectrogram& sp, const SpectrogramOptions& o,
                          cv::Rect* plot_area) {
  CheckSpectrogramOptions(o);
  if (sp.classes.empty() || sp.percent.empty() || sp.percent.type() != CV_32F)
    Fail("spectrogram: error: nothing to draw for '" + sp.signal + "'");
  const int W = o.width_px, H = o.height_px;
  cv::Mat img(H, W, CV_8UC3, kWhite);
  const int left = 84, right = 128, top = 66, bottom = 96;
  const cv::Rect plot(left, top, W - left - right, H - top - bottom);
  const FreqAxis ax = MakeAxis(sp, o, plot);
  const std::vector<RowMap> rowmap = RowMaps(sp, ax);
  const Segments seg = LayOutSegments(sp, plot, W, left + right);
  Colours colours;
  const std::vector<cv::Mat> shown = SegmentPixels(sp, rowmap, seg.widths, colours.vmax);
  colours.log = o.log_colour;
  colours.decades = o.colour_decades;
  colours.vmin_log = colours.vmax * std::pow(10.0, -colours.decades);
  DrawSegments(img, sp, shown, seg, colours, plot, H);
  DrawFrequencyAxis(img, ax);
  DrawColourBar(img, sp, colours, plot, W);
  DrawTitle(img, sp, plot, W);
  if (plot_area) *plot_area = plot;
  return img;
}

}  // namespace lagr::report
