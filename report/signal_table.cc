#include "report/signal_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <opencv2/core.hpp>

#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr::report {
namespace {

struct Acc {
  std::vector<double> logrms, centroid;
};

double MeanOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}
double StdOf(const std::vector<double>& v) {
  const double m = MeanOf(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() > 1 ? std::sqrt(s / (v.size() - 1)) : 0;
}

}  // namespace

std::string SignalTable(const std::vector<std::string>& logs, const std::string& signal,
                        double window_s) {
  // (class, locale) -> window statistics.
  std::map<std::pair<int, std::string>, Acc> acc;
  for (const auto& dir : logs) {
    const auto log = triallog::ReadTrialLog(dir);
    const auto pl = triallog::ReadProprio(dir);
    const auto sig = triallog::LoadSignal(pl, signal);
    const auto clocks = triallog::ReadTrueClocks(dir);
    const auto clock = clocks.Of(sig.board);
    const double range = pl.Sensor(signal).range / pl.Sensor(signal).gain;
    const int n = static_cast<int>(std::lround(window_s * sig.rate_hz));
    cv::Mat in(1, n, CV_64F), out;
    for (const auto& lab : log.labels) {
      for (double t = lab.t_start; t + window_s <= lab.t_end; t += window_s / 2) {
        const auto x = triallog::ExtractInterval(sig, clock, t, t + window_s);
        if (static_cast<int>(x.size()) < n) continue;
        double mean = 0, ss = 0;
        for (int i = 0; i < n; ++i) mean += x[i];
        mean /= n;
        for (int i = 0; i < n; ++i) {
          const double v = (x[i] - mean) * range;
          ss += v * v;
          in.at<double>(0, i) = v * (0.54 - 0.46 * std::cos(2 * M_PI * i / (n - 1)));
        }
        cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT);
        double num = 0, den = 0;
        for (int k = 1; k <= n / 2; ++k) {
          const auto c = out.at<cv::Vec2d>(0, k);
          const double mag = std::hypot(c[0], c[1]);
          num += mag * k * sig.rate_hz / n;
          den += mag;
        }
        auto& a = acc[{static_cast<int>(lab.cls), log.locale_id}];
        a.logrms.push_back(std::log10(std::sqrt(ss / n) + 1e-12));
        a.centroid.push_back(den > 0 ? num / den : 0);
      }
    }
  }
  std::string s =
      "| class | locale | windows | log10 rms: mean | std | centroid (Hz): mean | std |\n"
      "|---|---|---|---|---|---|---|\n";
  char buf[256];
  std::map<int, Acc> per_class;
  for (const auto& [key, a] : acc) {
    std::snprintf(
        buf, sizeof(buf), "| %s | %s | %zu | %.2f | %.2f | %.0f | %.0f |\n",
        std::string(triallog::ClassName(static_cast<triallog::TerrainClass>(key.first))).c_str(),
        key.second.c_str(), a.logrms.size(), MeanOf(a.logrms), StdOf(a.logrms), MeanOf(a.centroid),
        StdOf(a.centroid));
    s += buf;
    auto& pc = per_class[key.first];
    pc.logrms.insert(pc.logrms.end(), a.logrms.begin(), a.logrms.end());
    pc.centroid.insert(pc.centroid.end(), a.centroid.begin(), a.centroid.end());
  }
  s += "\nSeparation of classes, d' = |mean difference| / pooled std (log10 rms; centroid):\n\n"
       "| class A | class B | d' log-rms | d' centroid |\n|---|---|---|---|\n";
  for (auto a = per_class.begin(); a != per_class.end(); ++a)
    for (auto b = std::next(a); b != per_class.end(); ++b) {
      auto dprime = [](const std::vector<double>& x, const std::vector<double>& y) {
        const double p = std::sqrt(0.5 * (StdOf(x) * StdOf(x) + StdOf(y) * StdOf(y)));
        return p > 0 ? std::abs(MeanOf(x) - MeanOf(y)) / p : 0.0;
      };
      std::snprintf(
          buf, sizeof(buf), "| %s | %s | %.2f | %.2f |\n",
          std::string(triallog::ClassName(static_cast<triallog::TerrainClass>(a->first))).c_str(),
          std::string(triallog::ClassName(static_cast<triallog::TerrainClass>(b->first))).c_str(),
          dprime(a->second.logrms, b->second.logrms),
          dprime(a->second.centroid, b->second.centroid));
      s += buf;
    }
  return s;
}

}  // namespace lagr::report
