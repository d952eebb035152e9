#include "perception/dataset.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <optional>
#include <span>
#include <stdexcept>
#include <tuple>

#include "core/config_io.h"
#include "core/format.h"
#include "core/parallel.h"

namespace lagr::perception {
namespace {

std::string Fmt(double v, int decimals = 3) { return core::Fixed(v, decimals); }

// Line numbers of the data rows of a CSV (empty lines are skipped, as ReadTrialLog does).
std::vector<int> DataRowLines(const std::string& path) {
  std::vector<int> lines;
  std::ifstream in(path);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n > 1 && !line.empty()) lines.push_back(n);
  }
  return lines;
}

}  // namespace

std::vector<double> WindowStarts(double t_start_s, double t_end_s, double window_s,
                                 double overlap) {
  if (!(window_s > 0) || !std::isfinite(window_s))
    throw std::invalid_argument("dataset: window_s must be > 0, got " +
                                core::FormatNumber(window_s));
  if (!(overlap >= 0 && overlap < 1))
    throw std::invalid_argument("dataset: overlap must be in [0, 1), got " +
                                core::FormatNumber(overlap));
  std::vector<double> t;
  const double hop = window_s * (1 - overlap);
  const double span = t_end_s - t_start_s;
  if (!(span >= window_s - 1e-9)) return t;
  const auto n = static_cast<int64_t>(std::floor((span - window_s) / hop + 1e-9)) + 1;
  for (int64_t i = 0; i < n; ++i) t.push_back(t_start_s + static_cast<double>(i) * hop);
  return t;
}

WindowTable MakeWindows(const TrialLog& log, double window_s, double overlap) {
  WindowTable w;
  w.window_s = window_s;
  w.hop_s = window_s * (1 - overlap);
  const std::vector<int> lines = DataRowLines(log.dir + "/labels/intervals.csv");
  for (size_t r = 0; r < log.labels.size(); ++r) {
    const TimeLabel& l = log.labels[r];
    LabelledSequence seq;
    seq.row = static_cast<int>(r);
    seq.line =
        r < lines.size() && lines.size() == log.labels.size() ? lines[r] : static_cast<int>(r) + 2;
    seq.cls = l.cls;
    seq.t_start_s = l.t_start;
    seq.t_end_s = l.t_end;
    seq.first_window = static_cast<int>(w.labelled.size());
    for (double t0 : WindowStarts(l.t_start, l.t_end, window_s, overlap))
      w.labelled.push_back(
          {static_cast<int>(w.labelled_sequences.size()), l.cls, t0, t0 + window_s});
    seq.num_windows = static_cast<int>(w.labelled.size()) - seq.first_window;
    w.labelled_sequences.push_back(seq);
  }
  for (const MovingInterval& m : log.moves) {
    PredictionSequence seq;
    seq.move_index = m.index;
    seq.to_waypoint = m.to_waypoint;
    seq.t_start_s = m.t_start;
    seq.t_end_s = m.t_end;
    seq.t_cv_start_s = m.t_cv_start;
    seq.t_cv_end_s = m.t_cv_end;
    seq.first_window = static_cast<int>(w.prediction.size());
    for (double t0 : WindowStarts(m.t_start, m.t_end, window_s, overlap)) {
      PredictionWindow pw;
      pw.sequence = static_cast<int>(w.prediction_sequences.size());
      pw.move_index = m.index;
      pw.to_waypoint = m.to_waypoint;
      pw.final_drive = m.to_waypoint == -1;
      pw.t0_s = t0;
      pw.t1_s = t0 + window_s;
      pw.constant_velocity = t0 >= m.t_cv_start - 1e-9 && pw.t1_s <= m.t_cv_end + 1e-9;
      w.prediction.push_back(pw);
    }
    seq.num_windows = static_cast<int>(w.prediction.size()) - seq.first_window;
    w.prediction_sequences.push_back(seq);
  }
  return w;
}

namespace {

Points Combine(const Dataset& d, SensorCombination c, bool labelled) {
  if (d.sensors.empty()) throw std::invalid_argument("dataset: no sensors to combine");
  Points p;
  const size_t nw = labelled ? d.windows->labelled.size() : d.windows->prediction.size();
  std::vector<std::vector<std::vector<double>>> per_sensor;
  for (const auto& s : d.sensors) per_sensor.push_back(labelled ? s->labelled : s->prediction);
  if (nw == 0) return p;
  p.x = CombineSensors(per_sensor, c);
  const int k = PointsPerWindow(c, static_cast<int>(d.sensors.size()));
  for (size_t i = 0; i < nw; ++i)
    for (int j = 0; j < k; ++j) {
      p.window.push_back(static_cast<int>(i));
      if (labelled) p.cls.push_back(d.windows->labelled[i].cls);
    }
  return p;
}

}  // namespace

Points MakeLabelledPoints(const Dataset& d, SensorCombination c) { return Combine(d, c, true); }
Points MakePredictionPoints(const Dataset& d, SensorCombination c) { return Combine(d, c, false); }

bool FeatureCache::Key::operator<(const Key& k) const {
  return std::tie(sensor, window_s, set) < std::tie(k.sensor, k.window_s, k.set);
}

FeatureCache::FeatureCache(TrialLog log, ProprioLog proprio, std::vector<BoardClock> clocks,
                           DatasetOptions options)
    : log_(std::move(log)),
      proprio_(std::move(proprio)),
      clocks_(std::move(clocks)),
      opt_(std::move(options)) {
  opt_.features.ValidateOrThrow();
  if (!(opt_.overlap >= 0 && opt_.overlap < 1))
    throw std::invalid_argument("dataset: overlap must be in [0, 1), got " +
                                core::FormatNumber(opt_.overlap));
  if (opt_.threads < 0) throw std::invalid_argument("dataset: threads must be >= 0");
  for (const BoardInfo& b : proprio_.boards) Clock(b.name);
  for (const SensorInfo& s : proprio_.sensors) Clock(s.board);
}

const BoardClock& FeatureCache::Clock(const std::string& board) const {
  for (const BoardClock& c : clocks_)
    if (c.name == board) return c;
  throw TrialLogError(proprio_.dir + "/proprio/clocks.yaml: error: no clock given for board '" +
                      board + "'");
}

std::shared_ptr<const WindowTable> FeatureCache::Windows(double window_s) {
  std::lock_guard<std::mutex> lock(mu_);
  auto& w = windows_[window_s];
  if (!w) w = std::make_shared<const WindowTable>(MakeWindows(log_, window_s, opt_.overlap));
  return w;
}

size_t FeatureCache::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  size_t n = 0;
  for (const auto& [k, e] : entries_) n += e->value != nullptr;
  return n;
}

std::shared_ptr<FeatureCache::Entry> FeatureCache::EntryFor(const Key& k) {
  std::lock_guard<std::mutex> lock(mu_);
  auto& e = entries_[k];
  if (!e) e = std::make_shared<Entry>();
  return e;
}

std::shared_ptr<const SensorFeatures> FeatureCache::Compute(const Signal& sig, double window_s,
                                                            FeatureSet set) {
  const std::shared_ptr<const WindowTable> w = Windows(window_s);
  const BoardClock& clock = Clock(sig.board);
  const double rate = sig.rate_hz;
  const auto n = static_cast<int64_t>(sig.samples.size());
  auto out = std::make_shared<SensorFeatures>();
  out->sensor = sig.name;
  out->window_s = window_s;
  out->set = set;
  out->window_samples = WindowSamples(window_s, rate);
  out->dim = FeatureDim(set, out->window_samples, rate, opt_.features);
  const int64_t len = out->window_samples;
  const std::span<const float> x(sig.samples);

  // Whether a sequence and all its windows lie inside the recording; a message otherwise.
  auto coverage = [&](double t0, double t1, const auto& starts, std::vector<SampleRange>& ranges) {
    ranges.clear();
    const double k0 = clock.SampleIndex(t0, rate), k1 = clock.SampleIndex(t1, rate);
    bool ok = k0 >= -1e-6 && k1 <= static_cast<double>(n) + 1e-6;
    for (double ts : starts) {
      const int64_t b = std::llround(clock.SampleIndex(ts, rate));
      if (b < 0 || b + len > n) ok = false;
      ranges.push_back({b, b + len});
    }
    if (ok) return std::string();
    return "lies outside the recording of sensor '" + sig.name + "' (board '" + sig.board +
           "' at " + core::FormatNumber(rate) + " Hz: samples [" + Fmt(k0, 1) + ", " + Fmt(k1, 1) +
           ") of its " + std::to_string(n) + ", which cover robot time [" +
           Fmt(clock.RobotTime(0, rate)) + ", " +
           Fmt(clock.RobotTime(static_cast<double>(n), rate)) + "] s)";
  };

  // The window one hop before a sequence's first, for its flux (features.h SequenceFeatures);
  // none when it would start before the recording (a sequence within one hop of its start).
  auto lead = [&](const std::vector<double>& starts) -> std::optional<SampleRange> {
    if (starts.empty()) return std::nullopt;
    const int64_t b = std::llround(clock.SampleIndex(starts[0] - w->hop_s, rate));
    if (b < 0 || b + len > n) return std::nullopt;
    return SampleRange{b, b + len};
  };

  std::vector<SampleRange> ranges;
  out->labelled.reserve(w->labelled.size());
  for (const LabelledSequence& seq : w->labelled_sequences) {
    std::vector<double> starts;
    for (int i = 0; i < seq.num_windows; ++i)
      starts.push_back(w->labelled[seq.first_window + i].t0_s);
    const std::string bad = coverage(seq.t_start_s, seq.t_end_s, starts, ranges);
    if (!bad.empty())
      throw TrialLogError(log_.dir + "/labels/intervals.csv:" + std::to_string(seq.line) +
                          ": error: interval [" + Fmt(seq.t_start_s) + ", " + Fmt(seq.t_end_s) +
                          "] (" + std::string(triallog::ClassName(seq.cls)) + ") " + bad);
    for (auto& v : SequenceFeatures(x, rate, ranges, set, opt_.features, lead(starts)))
      out->labelled.push_back(std::move(v));
  }
  out->prediction.reserve(w->prediction.size());
  for (size_t si = 0; si < w->prediction_sequences.size(); ++si) {
    const PredictionSequence& seq = w->prediction_sequences[si];
    std::vector<double> starts;
    for (int i = 0; i < seq.num_windows; ++i)
      starts.push_back(w->prediction[seq.first_window + i].t0_s);
    const std::string bad = coverage(seq.t_start_s, seq.t_end_s, starts, ranges);
    if (!bad.empty())
      throw TrialLogError(
          core::ListEntryPosition(log_.dir + "/trial.yaml", "moving_intervals", si) +
          ": error: moving_intervals[" + std::to_string(si) + "] [" + Fmt(seq.t_start_s) + ", " +
          Fmt(seq.t_end_s) + "] " + bad);
    for (auto& v : SequenceFeatures(x, rate, ranges, set, opt_.features, lead(starts)))
      out->prediction.push_back(std::move(v));
  }
  return out;
}

std::shared_ptr<const SensorFeatures> FeatureCache::Features(const std::string& sensor,
                                                             double window_s, FeatureSet set) {
  proprio_.Sensor(sensor);  // throws for an unknown name
  const std::shared_ptr<Entry> e = EntryFor({sensor, window_s, set});
  std::call_once(e->once, [&] {
    const Signal sig = LoadSignal(proprio_, sensor);
    auto v = Compute(sig, window_s, set);
    std::lock_guard<std::mutex> lock(mu_);
    e->value = std::move(v);
  });
  std::lock_guard<std::mutex> lock(mu_);
  return e->value;
}

Dataset FeatureCache::Get(const std::vector<std::string>& sensors, double window_s,
                          FeatureSet set) {
  Dataset d;
  d.windows = Windows(window_s);
  d.set = set;
  for (const std::string& s : sensors) d.sensors.push_back(Features(s, window_s, set));
  return d;
}

void FeatureCache::Precompute(const std::vector<std::string>& sensors,
                              const std::vector<double>& window_lengths, FeatureSet set) {
  for (const std::string& s : sensors) proprio_.Sensor(s);
  for (double w : window_lengths) Windows(w);
  // Heaviest signals first (the order of the work does not change any result).
  std::vector<size_t> order(sensors.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return proprio_.Sensor(sensors[a]).rate_hz > proprio_.Sensor(sensors[b]).rate_hz;
  });
  std::vector<std::exception_ptr> errors(sensors.size());
  // Every sensor runs; the error reported is that of the first failing sensor in `sensors` order.
  core::ParallelFor(static_cast<int64_t>(order.size()), opt_.threads, [&](int64_t k, int) {
    const size_t i = order[k];
    try {
      std::vector<std::shared_ptr<Entry>> todo;
      std::vector<double> lengths;
      for (double w : window_lengths) {
        auto e = EntryFor({sensors[i], w, set});
        std::lock_guard<std::mutex> lock(mu_);
        if (!e->value) todo.push_back(e), lengths.push_back(w);
      }
      if (todo.empty()) return;
      const Signal sig = LoadSignal(proprio_, sensors[i]);
      for (size_t j = 0; j < todo.size(); ++j)
        std::call_once(todo[j]->once, [&] {
          auto v = Compute(sig, lengths[j], set);
          std::lock_guard<std::mutex> lock(mu_);
          todo[j]->value = std::move(v);
        });
    } catch (...) {
      errors[i] = std::current_exception();
    }
  });
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

std::unique_ptr<FeatureCache> OpenFeatureCache(const std::string& dir, const ClockSyncOptions& sync,
                                               const DatasetOptions& options,
                                               ClockEstimate* clocks) {
  TrialLog log = ReadTrialLog(dir);
  ProprioLog proprio = ReadProprio(dir);
  ClockEstimate est = EstimateClocks(log, proprio, sync);
  auto cache =
      std::make_unique<FeatureCache>(std::move(log), std::move(proprio), est.Clocks(), options);
  if (clocks) *clocks = std::move(est);
  return cache;
}

}  // namespace lagr::perception
