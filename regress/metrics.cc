#include "regress/metrics.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

#include "core/dsp.h"
#include "core/format.h"
#include "regress/extero_truth.h"
#include "report/extero_figures.h"
#include "triallog/camera_io.h"
#include "triallog/lidar_io.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr::regress {
namespace {

double PoseFinalDrive(const triallog::TrialLog& log) {
  if (log.stops.empty() || log.pose.empty()) return 0;
  const auto& s = log.stops.back();
  const auto& p = log.pose.back();
  return std::hypot(p.x - s.x, p.y - s.y);
}

Measured TrialFact(const triallog::TrialLog& log, const std::string& m,
                   const std::optional<SimFacts>& sim) {
  if (m == "stops") return Measured::Number(static_cast<double>(log.stops.size()));
  if (m == "end_reason") return Measured::Text(log.end_reason);
  if (m == "stall") return Measured::Number(log.end_reason == "stall" ? 1 : 0);
  if (m == "duration_s") return Measured::Number(log.duration_s);
  if (m == "final_drive_m") return Measured::Number(sim ? sim->final_drive_m : PoseFinalDrive(log));
  std::set<std::string> classes;
  for (const auto& l : log.labels) classes.insert(triallog::ClassLabel(log.classes, l.cls));
  if (m == "classes_labelled") return Measured::Number(static_cast<double>(classes.size()));
  if (m.rfind("labelled.", 0) == 0) return Measured::Number(classes.count(m.substr(9)) ? 1 : 0);
  if (m == "extero_stops") return Measured::Number(static_cast<double>(log.extero.size()));
  return Measured::Error("not a trial fact");
}

// signal.<name>.<what> -> {name, what}.
std::pair<std::string, std::string> SplitSignal(const std::string& m) {
  const size_t dot = m.rfind('.');
  return {m.substr(7, dot - 7), m.substr(dot + 1)};
}

Measured SignalFact(const triallog::ProprioLog& proprio, const std::string& name,
                    const std::string& what) {
  if (!proprio.FindSensor(name)) return Measured::Error("the log has no signal '" + name + "'");
  const triallog::Signal s = triallog::LoadSignal(proprio, name);
  if (s.samples.empty()) return Measured::Error("signal '" + name + "' has no samples");
  double lo = 0, hi = 0;
  if (ParseBand(what, &lo, &hi)) {
    try {
      return Measured::Number(BandRms(s.samples, s.rate_hz, lo, hi));
    } catch (const std::invalid_argument& e) {
      return Measured::Error("signal '" + name + "': " + e.what());
    }
  }
  double sum2 = 0, peak = 0;
  size_t clipped = 0;
  for (float v : s.samples) {
    const double a = std::fabs(static_cast<double>(v));
    sum2 += a * a;
    peak = std::max(peak, a);
    if (a >= 1.0 - 1e-6) ++clipped;
  }
  const double n = static_cast<double>(s.samples.size());
  if (what == "rms") return Measured::Number(std::sqrt(sum2 / n));
  if (what == "peak") return Measured::Number(peak);
  return Measured::Number(static_cast<double>(clipped) / n);
}

// Points per lidar stop: {min, mean}; n == 0 when the log has no lidar stops.
struct LidarCounts {
  double lo = 0, sum = 0;
  int n = 0;
};

LidarCounts CountLidar(const triallog::TrialLog& log) {
  double lo = 0, sum = 0;
  int n = 0;
  for (const auto& e : log.extero) {
    if (e.lidar.empty()) continue;
    const auto pts = triallog::ReadLidarPly((std::filesystem::path(log.dir) / e.lidar).string());
    const double k = static_cast<double>(pts.size());
    lo = n == 0 ? k : std::min(lo, k);
    sum += k;
    ++n;
  }
  return {lo, sum, n};
}

Measured LidarFact(const LidarCounts& c, const std::string& m) {
  if (c.n == 0) return Measured::Error("the log has no lidar stops");
  return Measured::Number(m == "lidar.points_per_stop_min" ? c.lo : c.sum / c.n);
}

Measured CameraFact(const triallog::TrialLog& log) {
  if (log.extero.empty()) return Measured::Number(0);
  int present = 0;
  for (const auto& e : log.extero) {
    try {
      const bool l = !triallog::ReadStopImage(log, e.stop, "left").empty();
      const bool r = !triallog::ReadStopImage(log, e.stop, "right").empty();
      present += l && r;
    } catch (const triallog::TrialLogError&) {
    }
  }
  return Measured::Number(static_cast<double>(present) / static_cast<double>(log.extero.size()));
}

// `project --check` over every stop, left camera: agree / checked.
Measured ProjectionFact(const triallog::TrialLog& log) {
  if (log.extero.empty()) return Measured::Error("the log has no lidar or cameras");
  try {
    const TruthVisibility vis(log.dir);
    int64_t checked = 0, agree = 0;
    for (const auto& e : log.extero) {
      const auto v = vis.Visible(e.stop, "left");
      const auto c = report::CheckProjection(log.dir, e.stop, "left", 3, &v);
      checked += c.checked;
      agree += c.agree;
    }
    if (checked == 0)
      return Measured::Error("no lidar point checked against the left camera's mask");
    return Measured::Number(static_cast<double>(agree) / static_cast<double>(checked));
  } catch (const std::exception& e) {
    return Measured::Error(e.what());
  }
}

}  // namespace

bool ParseBand(const std::string& what, double* lo_hz, double* hi_hz) {
  if (what.rfind("band_", 0) != 0 || what.size() < 9 || what.compare(what.size() - 3, 3, "_hz"))
    return false;
  const std::string mid = what.substr(5, what.size() - 8);  // "<lo>_<hi>"
  const size_t u = mid.find('_');
  if (u == std::string::npos || u == 0 || u + 1 >= mid.size()) return false;
  for (size_t i = 0; i < mid.size(); ++i)
    if (i != u && !std::isdigit(static_cast<unsigned char>(mid[i]))) return false;
  *lo_hz = std::stod(mid.substr(0, u));
  *hi_hz = std::stod(mid.substr(u + 1));
  return *lo_hz < *hi_hz;
}

double BandRms(const std::vector<float>& x, double rate_hz, double lo_hz, double hi_hz) {
  if (!(hi_hz < rate_hz / 2))
    throw std::invalid_argument("band top " + core::FormatNumber(hi_hz) +
                                " Hz is not below the Nyquist frequency " +
                                core::FormatNumber(rate_hz / 2) + " Hz");
  const size_t skip = static_cast<size_t>(std::ceil(0.1 * rate_hz));
  if (x.size() < 2 * skip) throw std::invalid_argument("shorter than 0.2 s");
  core::dsp::Chain chain;
  if (lo_hz > 0) chain.AddButterworthHighPass(rate_hz, lo_hz, 4);
  chain.AddButterworthLowPass(rate_hz, hi_hz, 4);
  // Start from the steady state of the first sample held (five time constants of the lowest
  // corner), so a DC level or a slow band does not begin with the filters' step response.
  const double settle_s = 5 / (lo_hz > 0 ? lo_hz : hi_hz);
  for (int64_t k = 0; k < static_cast<int64_t>(std::ceil(settle_s * rate_hz)); ++k)
    chain.Step(static_cast<double>(x[0]));
  double sum2 = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double y = chain.Step(static_cast<double>(x[i]));
    if (i >= skip) sum2 += y * y;
  }
  return std::sqrt(sum2 / static_cast<double>(x.size() - skip));
}

std::string Measured::Show() const {
  if (!ok) return "error: " + error;
  if (text) return str;
  return core::General(value, 6);
}

std::map<std::string, Measured> MeasureLog(const std::string& dir,
                                           const std::vector<std::string>& metrics,
                                           const std::optional<SimFacts>& sim) {
  const triallog::TrialLog log = triallog::ReadTrialLog(dir);
  std::optional<triallog::ProprioLog> proprio;
  std::optional<LidarCounts> lidar;
  std::map<std::string, Measured> out;
  for (const auto& m : metrics) {
    if (out.count(m)) continue;
    if (m.rfind("signal.", 0) == 0) {
      if (!proprio) proprio = triallog::ReadProprio(dir);
      const auto [name, what] = SplitSignal(m);
      out[m] = SignalFact(*proprio, name, what);
    } else if (m.rfind("lidar.", 0) == 0) {
      if (!lidar) lidar = CountLidar(log);
      out[m] = LidarFact(*lidar, m);
    } else if (m == "camera.images_present") {
      out[m] = CameraFact(log);
    } else if (m == "camera.projection_agreement") {
      out[m] = ProjectionFact(log);
    } else {
      out[m] = TrialFact(log, m, sim);
    }
  }
  return out;
}

}  // namespace lagr::regress
