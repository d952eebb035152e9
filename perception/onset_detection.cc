#include "perception/onset_detection.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "core/dsp.h"

namespace lagr::perception {
namespace clock_sync_detail {
namespace {

// Fixed parts of the onset refinement (documented in clock_sync.h).
constexpr double kBlockS = 0.01;   // noise-floor blocks
constexpr double kGuardS = 0.005;  // baseline ends this long before the trigger
constexpr double kPreS = 0.03;     // baseline length
constexpr double kPostS = 0.02;    // peak searched up to this long after the trigger
constexpr double kQuietS = 0.002;  // the rise starts after this long below the threshold
constexpr int kSincHalfTaps = 8;   // interpolation kernel half-width, samples

}  // namespace

// Step 2 of the method on one signal's window.
ScanResult FindOnsets(const WindowView& w, double rate, const ClockSyncOptions& o) {
  ScanResult res;
  const std::span<const float> x = w.x;
  const auto n = static_cast<int64_t>(x.size());
  const int64_t ns = std::max<int64_t>(1, std::llround(o.sta_s * rate));
  const int64_t nl = std::max<int64_t>(4, std::llround(o.lta_s * rate));
  if (n < nl + ns + 2) return res;
  // Prefix sums of the squared first difference.
  std::vector<double> s(static_cast<size_t>(n) + 1, 0.0);
  for (int64_t i = 1; i < n; ++i) {
    const double d = static_cast<double>(x[i]) - static_cast<double>(x[i - 1]);
    s[i + 1] = s[i] + d * d;
  }
  s[1] = 0;
  auto mean_sq = [&](int64_t a, int64_t b) { return (s[b] - s[a]) / static_cast<double>(b - a); };
  const int64_t nb = std::max<int64_t>(4, std::llround(kBlockS * rate));
  std::vector<double> blocks;
  for (int64_t a = 1; a + nb <= n; a += nb) blocks.push_back(mean_sq(a, a + nb));
  double floor2 = 0;
  if (!blocks.empty()) {
    auto q = blocks.begin() + static_cast<std::ptrdiff_t>(blocks.size() / 4);
    std::nth_element(blocks.begin(), q, blocks.end());
    floor2 = *q;
  }
  floor2 = std::max(floor2, 1e-30);

  const int64_t guard = std::max<int64_t>(3, std::llround(kGuardS * rate));
  const int64_t pre_n = std::max<int64_t>(4, std::llround(kPreS * rate));
  const int64_t post = std::llround(kPostS * rate) + ns;
  const int up = std::max(1, static_cast<int>(std::ceil(o.refine_rate_hz / rate - 1e-9)));
  const int64_t quiet = std::max<int64_t>(1, std::llround(kQuietS * rate * up));
  const int64_t gap = std::max<int64_t>(1, std::llround(o.event_gap_s * rate));
  for (int64_t i = nl + 1; i + ns <= n; ++i) {
    const double sta = mean_sq(i, i + ns), lta = mean_sq(i - nl, i);
    if (!(sta >= o.trigger_ratio * std::max(lta, floor2))) continue;
    ++res.triggers;
    const int64_t next = i + gap;
    // Refinement on the raw samples.
    const int64_t a = i - guard;
    const int64_t p0 = std::max<int64_t>(0, a - pre_n);
    const int64_t e = std::min(n, i + post);
    if (a - p0 < 4 || e - a < 2) {
      i = next - 1;
      continue;
    }
    double b = 0;
    for (int64_t k = p0; k < a; ++k) b += x[k];
    b /= static_cast<double>(a - p0);
    double v = 0;
    for (int64_t k = p0; k < a; ++k) v += (x[k] - b) * (x[k] - b);
    const double sigma = std::max(std::sqrt(v / static_cast<double>(a - p0)), 1e-12);
    const int64_t nq = (e - 1 - a) * up + 1;
    std::vector<double> y(static_cast<size_t>(nq));
    for (int64_t q = 0; q < nq; ++q)
      y[q] = std::fabs(core::dsp::LanczosAt(x, static_cast<double>(a) + static_cast<double>(q) / up,
                                            kSincHalfTaps) -
                       b);
    const auto qp = static_cast<int64_t>(std::max_element(y.begin(), y.end()) - y.begin());
    const double peak = y[qp], snr = peak / sigma;
    if (snr < o.min_snr) {
      res.best_rejected_snr = std::max(res.best_rejected_snr, snr);
      i = next - 1;
      continue;
    }
    const double thr = o.onset_fraction * peak;
    int64_t above = qp, below_run = 0;
    bool found = false;
    for (int64_t q = qp - 1; q >= 0; --q) {
      if (y[q] >= thr) {
        above = q;
        below_run = 0;
      } else if (++below_run >= quiet) {
        found = true;
        break;
      }
    }
    if (!found || above == 0) {  // no quiet stretch before the rise: not a clean onset
      res.best_rejected_snr = std::max(res.best_rejected_snr, snr);
      i = next - 1;
      continue;
    }
    const double y0 = y[above - 1], y1 = y[above];
    const double frac = y1 > y0 ? (thr - y0) / (y1 - y0) : 0.0;
    const double idx = static_cast<double>(a) + (static_cast<double>(above - 1) + frac) / up;
    res.onsets.push_back({(static_cast<double>(w.k_begin) + idx) / rate, snr});
    i = next - 1;
  }
  return res;
}

}  // namespace clock_sync_detail

double BangLatency(double bandwidth_hz, int order, double duration_s, double fraction) {
  if (!(bandwidth_hz > 0 && std::isfinite(bandwidth_hz)) || !(duration_s > 0) ||
      !std::isfinite(duration_s) || order < 1 || order > 8 || !(fraction > 0 && fraction < 1))
    throw std::invalid_argument(
        "BangLatency: needs bandwidth_hz > 0, duration_s > 0, order in 1..8, fraction in (0, 1)");
  // Butterworth poles on the circle of radius 2 pi bandwidth, a cascade of complex first-order
  // sections discretised exactly for an input held over each step.
  const double wc = 2 * std::numbers::pi * bandwidth_hz;
  std::vector<std::complex<double>> poles;
  std::complex<double> gain = 1;
  for (int k = 0; k < order; ++k) {
    const double th = std::numbers::pi * (2.0 * k + order + 1) / (2.0 * order);
    poles.push_back(wc * std::complex<double>(std::cos(th), std::sin(th)));
    gain *= -poles.back();
  }
  const double dt = std::min(duration_s, 1.0 / bandwidth_hz) / 2000.0;
  const double horizon = duration_s + 4.0 * order / wc + 2.0 / bandwidth_hz;
  const auto steps = static_cast<size_t>(std::ceil(horizon / dt));
  std::vector<std::complex<double>> e(poles.size()), g(poles.size()), st(poles.size(), 0.0);
  for (size_t k = 0; k < poles.size(); ++k) {
    e[k] = std::exp(poles[k] * dt);
    g[k] = (e[k] - 1.0) / poles[k];
  }
  std::vector<double> y(steps);
  for (size_t i = 0; i < steps; ++i) {
    const double t = (static_cast<double>(i) + 0.5) * dt;
    std::complex<double> v = t < duration_s ? std::sin(std::numbers::pi * t / duration_s) : 0.0;
    for (size_t k = 0; k < poles.size(); ++k) {
      st[k] = e[k] * st[k] + g[k] * v;
      v = st[k];
    }
    y[i] = std::fabs((gain * v).real());
  }
  const double peak = *std::max_element(y.begin(), y.end());
  double t_filtered = 0;
  for (size_t i = 0; i < steps; ++i)
    if (y[i] >= fraction * peak) {
      const double y0 = i ? y[i - 1] : 0.0;
      const double frac = y[i] > y0 ? (fraction * peak - y0) / (y[i] - y0) : 0.0;
      t_filtered = (static_cast<double>(i) + frac) * dt;
      break;
    }
  const double t_pulse = duration_s * std::asin(fraction) / std::numbers::pi;
  return std::max(0.0, t_filtered - t_pulse);
}

}  // namespace lagr::perception
