#include "perception/clock_sync.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <opencv2/core.hpp>
#include <set>
#include <span>
#include <stdexcept>

#include "core/config_io.h"
#include "core/format.h"
#include "core/parallel.h"
#include "perception/clock_sync_steps.h"

namespace lagr::perception {
namespace clock_sync_detail {

using core::Fixed;

// Position "file:line:col" of boards[i] in proprio/clocks.yaml (the file alone when unknown).
std::string BoardPosition(const std::string& path, size_t i) {
  return core::ListEntryPosition(path, "boards", i);
}

ClockEstimate Core::Run(const std::function<WindowView(size_t, int64_t, int64_t)>& view,
                        const std::vector<int64_t>& lengths) {
  if (!ChooseReference()) return est;
  SetSearchWindows(lengths);
  ScanSignals(view, lengths);
  events.assign(nb, {});
  for (size_t b = 0; b < nb; ++b) {
    GroupBoardEvents(b);
    if (events[b].empty()) NoBangFound(b);
  }
  MatchBoards();
  CollectObservations();
  FitClocks();
  CheckOffsets();
  Finish();
  return est;
}

bool Core::ChooseReference() {
  if (pl.boards.empty())
    throw TrialLogError(clocks_path + ": error: no boards to synchronise (the log has no " +
                        "proprioceptive sensors)");
  nb = pl.boards.size();
  // Boards already on the robot's clock (proprio/clocks.yaml `synchronised: true`) need nothing
  // searched: the reference is the named board or the first, every clock offset 0, drift 0.
  est.reference_given = !pl.robot_clock_board.empty() || pl.boards_synchronised;
  ref = 0;
  if (est.reference_given) {
    for (size_t b = 0; b < nb; ++b)
      if (pl.boards[b].name == pl.robot_clock_board) ref = b;
  } else if (!pl.boards_synchronised) {
    est.warnings.push_back(clocks_path + " names no robot_clock_board: board '" +
                           pl.boards[0].name +
                           "' (the first) stands for robot time, so labels and poses are off by "
                           "its real clock offset");
  }
  est.reference_board = pl.boards[ref].name;
  const double t_move = log.moves.empty() ? log.duration_s : log.moves.front().t_start;
  t_end = std::max(0.0, t_move - o.motion_guard_s);
  est.window_begin_s = 0;
  est.window_end_s = t_end;
  est.boards.resize(nb);
  for (size_t b = 0; b < nb; ++b) {
    est.boards[b].clock = BoardClock{pl.boards[b].name, 0, 0};
    est.boards[b].reference = b == ref;
  }
  return nb > 1 && !pl.boards_synchronised;
}

void Core::SetSearchWindows(const std::vector<int64_t>& lengths) {
  std::map<std::string, size_t> board_index;
  for (size_t b = 0; b < nb; ++b) board_index[pl.boards[b].name] = b;
  ns = pl.sensors.size();
  board_of.assign(ns, 0);
  for (size_t s = 0; s < ns; ++s) board_of[s] = board_index.at(pl.sensors[s].board);
  exact_ref = est.reference_given;
  for (size_t b = 0; b < nb; ++b) {
    BoardSync& bs = est.boards[b];
    const bool exact = b == ref && exact_ref;
    bs.search_begin_s = exact ? 0.0 : -o.max_offset_s;
    bs.search_end_s = exact ? t_end : t_end + o.max_offset_s;
    // Clipped to the recording (of its longest signal).
    double rec = 0;
    for (size_t s = 0; s < ns; ++s)
      if (board_of[s] == b)
        rec = std::max(rec, static_cast<double>(lengths[s]) / pl.sensors[s].rate_hz);
    bs.search_begin_s = std::max(bs.search_begin_s, 0.0);
    bs.search_end_s = std::min(bs.search_end_s, rec);
  }
}

void Core::ScanSignals(const std::function<WindowView(size_t, int64_t, int64_t)>& view,
                       const std::vector<int64_t>& lengths) {
  scans.assign(ns, {});
  latency.assign(ns, 0.0);
  std::map<double, double> latency_of_bw;
  for (size_t s = 0; s < ns; ++s) {
    const double bw = pl.sensors[s].bandwidth_hz;
    auto it = latency_of_bw.find(bw);
    if (it == latency_of_bw.end())
      it = latency_of_bw
               .emplace(bw, BangLatency(bw, o.assumed_lowpass_order, o.bang_duration_s,
                                        o.onset_fraction))
               .first;
    latency[s] = it->second;
  }
  core::ParallelFor(static_cast<int64_t>(ns), o.threads, [&](int64_t task, int) {
    const auto s = static_cast<size_t>(task);
    const BoardSync& bs = est.boards[board_of[s]];
    const double rate = pl.sensors[s].rate_hz;
    if (!(bs.search_end_s > bs.search_begin_s)) return;
    const auto k0 = static_cast<int64_t>(std::floor(bs.search_begin_s * rate));
    const auto k1 =
        std::min<int64_t>(lengths[s], static_cast<int64_t>(std::ceil(bs.search_end_s * rate)));
    if (k1 <= k0) return;
    scans[s] = FindOnsets(view(s, k0, k1), rate, o);
  });
}

void Core::GroupBoardEvents(size_t b) {
  BoardSync& bs = est.boards[b];
  std::vector<Member> all;
  for (size_t s = 0; s < ns; ++s) {
    if (board_of[s] != b) continue;
    for (const RawOnset& r : scans[s].onsets) {
      SignalOnset so;
      so.signal = pl.sensors[s].name;
      so.air = pl.sensors[s].medium == "air";
      so.board_time_s = r.board_time_s;
      so.latency_s = latency[s];
      so.corrected_s = r.board_time_s - latency[s];
      so.snr = r.snr;
      all.push_back({s, bs.onsets.size()});
      bs.onsets.push_back(so);
    }
  }
  std::sort(all.begin(), all.end(), [&](const Member& a, const Member& c) {
    const double ta = bs.onsets[a.onset].corrected_s, tc = bs.onsets[c.onset].corrected_s;
    return ta != tc ? ta < tc : a.onset < c.onset;
  });
  for (size_t i = 0; i < all.size();) {
    const double t0 = bs.onsets[all[i].onset].corrected_s;
    BoardEvent ev;
    for (; i < all.size() && bs.onsets[all[i].onset].corrected_s - t0 <= o.match_tolerance_s; ++i) {
      // One onset per signal: the stronger one.
      auto same = std::find_if(ev.members.begin(), ev.members.end(),
                               [&](const Member& m) { return m.sensor == all[i].sensor; });
      if (same == ev.members.end())
        ev.members.push_back(all[i]);
      else if (bs.onsets[all[i].onset].snr > bs.onsets[same->onset].snr)
        *same = all[i];
    }
    std::vector<double> solid, air;
    double best_solid = -1;
    for (const Member& m : ev.members) {
      const SignalOnset& so = bs.onsets[m.onset];
      (so.air ? air : solid).push_back(so.corrected_s);
      ev.snr = std::max(ev.snr, so.snr);
      if (!so.air && so.snr > best_solid) {
        best_solid = so.snr;
        ev.site_snr = so.snr;
        ev.site_known = true;
        ev.site = pl.sensors[m.sensor].mount_pos_m;
      }
    }
    ev.t = Median(solid.empty() ? air : solid);
    // Events of the reference outside robot time [0, t_end] cannot be bangs.
    if (b == ref && exact_ref && (ev.t < -o.match_tolerance_s || ev.t > t_end)) continue;
    events[b].push_back(std::move(ev));
  }
  // Events far weaker than the board's strongest are not bangs (motion, knocks).
  double strongest = 0;
  for (const BoardEvent& e : events[b]) strongest = std::max(strongest, e.snr);
  std::erase_if(events[b],
                [&](const BoardEvent& e) { return e.snr < o.min_relative_snr * strongest; });
}

void Core::NoBangFound(size_t b) const {
  const BoardSync& bs = est.boards[b];
  std::string sig;
  double best = 0;
  for (size_t s = 0; s < ns; ++s)
    if (board_of[s] == b) {
      sig += (sig.empty() ? "" : ", ") + pl.sensors[s].name;
      best = std::max(best, scans[s].best_rejected_snr);
    }
  const bool exact = b == ref && exact_ref;
  throw TrialLogError(BoardPosition(clocks_path, b) + ": error: board '" + pl.boards[b].name +
                      "': no mallet bang found in board time [" + Fixed(bs.search_begin_s, 3) +
                      ", " + Fixed(bs.search_end_s, 3) + "] s (robot time [0, " + Fixed(t_end, 3) +
                      "] s, up to motion_guard_s before the first moving interval" +
                      (exact ? ", on the robot's clock"
                             : ", widened by max_offset_s = " + core::FormatNumber(o.max_offset_s) +
                                   " s for its unknown offset") +
                      "; " +
                      (best > 0 ? "the strongest candidate had snr " + Fixed(best, 1) +
                                      " < min_snr " + core::FormatNumber(o.min_snr)
                                : std::string("no onset triggered")) +
                      "; signals: " + (sig.empty() ? "none" : sig) + ")");
}

void Core::MatchBoards() {
  std::vector<size_t> order(nb);
  std::iota(order.begin(), order.end(), 0);
  auto snr_sum = [&](size_t b) {
    double s = 0;
    for (const BoardEvent& e : events[b]) s += e.snr;
    return s;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t c) {
    const double sa = snr_sum(a), sc = snr_sum(c);
    if (sa != sc) return sa > sc;
    return events[a].size() > events[c].size();
  });
  shift.assign(nb, 0.0);
  line.clear();

  for (size_t i = 0; i < events[order[0]].size(); ++i) {
    line.push_back({});
    AddToLine(order[0], i, line.back());
  }

  for (size_t oi = 1; oi < nb; ++oi) MatchBoard(order[oi]);
}

void Core::AddToLine(size_t b, size_t i, LineEvent& le) {
  le.members.push_back({b, i});
  double sum = 0;
  for (const auto& [mb, mi] : le.members) sum += events[mb][mi].t - shift[mb];
  le.t = sum / static_cast<double>(le.members.size());
  const BoardEvent& be = events[b][i];
  if (be.site_known && be.site_snr > le.site_snr) {
    le.site_known = true;
    le.site_snr = be.site_snr;
    le.site = be.site;
  }
}

void Core::MatchBoard(size_t b) {
  const std::vector<BoardEvent>& ev = events[b];
  struct Fit {
    double delta = 0;
    int matches = 0, sites = 0, support = 0;
    double line_sum = 0;
    std::vector<int> match;  // line event per board event, -1 none
  };
  auto evaluate = [&](double delta) {
    Fit f;
    f.delta = delta;
    f.match.assign(ev.size(), -1);
    std::vector<bool> used(line.size(), false);
    for (size_t i = 0; i < ev.size(); ++i) {
      int best = -1;
      double bd = o.match_tolerance_s;
      for (size_t j = 0; j < line.size(); ++j) {
        const double d = std::fabs(ev[i].t - delta - line[j].t);
        if (!used[j] && d <= bd) bd = d, best = static_cast<int>(j);
      }
      if (best < 0) continue;
      used[best] = true;
      f.match[i] = best;
      ++f.matches;
      f.line_sum += line[best].t;
      f.support += Support(line[best]);
      if (ev[i].site_known && line[best].site_known &&
          Dist(ev[i].site, line[best].site) <= o.site_radius_m)
        ++f.sites;
    }
    return f;
  };
  auto better = [](const Fit& a, const Fit& c) {
    if (a.matches != c.matches) return a.matches > c.matches;
    if (a.sites != c.sites) return a.sites > c.sites;
    if (a.support != c.support) return a.support > c.support;
    return a.line_sum < c.line_sum;
  };
  std::vector<Fit> fits;
  for (const BoardEvent& e : ev)
    for (const LineEvent& le : line) fits.push_back(evaluate(e.t - le.t));
  std::stable_sort(fits.begin(), fits.end(), better);
  const Fit& best = fits.front();
  if (best.matches == 0) {
    std::string times;
    for (const BoardEvent& e : ev) times += (times.empty() ? "" : ", ") + Fixed(e.t, 4);
    throw TrialLogError(BoardPosition(clocks_path, b) + ": error: board '" + pl.boards[b].name +
                        "': its onsets at board time " + times +
                        " s match no onset of the other boards within match_tolerance_s = " +
                        core::FormatNumber(o.match_tolerance_s) + " s");
  }
  for (const Fit& f : fits) {
    if (f.matches != best.matches || f.sites != best.sites || f.support != best.support) break;
    std::vector<int> a = f.match, c = best.match;
    if (a != c) {
      est.warnings.push_back("board '" + pl.boards[b].name + "': its onsets fit the other " +
                             "boards' equally well with " + std::to_string(best.matches) +
                             " coinciding onset(s) under more than one shift; took the one "
                             "matching the earliest bangs");
      break;
    }
  }
  double sum = 0;
  for (size_t i = 0; i < ev.size(); ++i)
    if (best.match[i] >= 0) sum += ev[i].t - line[best.match[i]].t;
  shift[b] = sum / best.matches;
  const std::vector<int> match = best.match;
  for (size_t i = 0; i < ev.size(); ++i) {
    if (match[i] >= 0) {
      AddToLine(b, i, line[match[i]]);
    } else {
      line.push_back({});
      AddToLine(b, i, line.back());
    }
  }
}

}  // namespace clock_sync_detail

using clock_sync_detail::Core;
using clock_sync_detail::WindowView;

void ClockSyncOptions::ValidateOrThrow() const {
  std::vector<std::string> bad;
  auto need = [&](bool ok, const char* what) {
    if (!ok) bad.push_back(what);
  };
  need(max_offset_s >= 0 && std::isfinite(max_offset_s), "max_offset_s must be >= 0");
  need(sta_s > 0 && std::isfinite(sta_s), "sta_s must be > 0");
  need(lta_s > 0 && std::isfinite(lta_s), "lta_s must be > 0");
  need(trigger_ratio > 1 && std::isfinite(trigger_ratio), "trigger_ratio must be > 1");
  need(event_gap_s > 0 && std::isfinite(event_gap_s), "event_gap_s must be > 0");
  need(min_snr > 0 && std::isfinite(min_snr), "min_snr must be > 0");
  need(onset_fraction > 0 && onset_fraction < 1, "onset_fraction must be in (0, 1)");
  need(refine_rate_hz > 0 && std::isfinite(refine_rate_hz), "refine_rate_hz must be > 0");
  need(assumed_lowpass_order >= 1 && assumed_lowpass_order <= 8,
       "assumed_lowpass_order must be in 1..8");
  need(bang_duration_s > 0 && std::isfinite(bang_duration_s), "bang_duration_s must be > 0");
  need(speed_of_sound_mps > 0 && std::isfinite(speed_of_sound_mps),
       "speed_of_sound_mps must be > 0");
  need(site_radius_m >= 0 && std::isfinite(site_radius_m), "site_radius_m must be >= 0");
  need(match_tolerance_s > 0 && std::isfinite(match_tolerance_s), "match_tolerance_s must be > 0");
  need(drift_min_span_s > 0, "drift_min_span_s must be > 0");
  need(motion_guard_s >= 0 && std::isfinite(motion_guard_s), "motion_guard_s must be >= 0");
  need(outlier_s > 0, "outlier_s must be > 0");
  need(min_relative_snr >= 0 && min_relative_snr < 1, "min_relative_snr must be in [0, 1)");
  need(threads >= 0, "threads must be >= 0");
  if (bad.empty()) return;
  std::string msg = "clock sync options:";
  for (const std::string& b : bad) msg += " " + b + ";";
  msg.pop_back();
  throw std::invalid_argument(msg);
}

const BoardClock& ClockEstimate::Of(const std::string& board) const {
  for (const BoardSync& b : boards)
    if (b.clock.name == board) return b.clock;
  std::string known;
  for (const BoardSync& b : boards) known += (known.empty() ? "" : ", ") + b.clock.name;
  throw TrialLogError("clock estimate: error: no board '" + board +
                      "' (boards: " + (known.empty() ? "none" : known) + ")");
}

std::vector<BoardClock> ClockEstimate::Clocks() const {
  std::vector<BoardClock> c;
  for (const BoardSync& b : boards) c.push_back(b.clock);
  return c;
}

ClockEstimate EstimateClocks(const TrialLog& log, const ProprioLog& proprio,
                             const std::vector<Signal>& signals, const ClockSyncOptions& options) {
  options.ValidateOrThrow();
  if (signals.size() != proprio.sensors.size())
    throw std::invalid_argument("EstimateClocks: " + std::to_string(signals.size()) +
                                " signals for " + std::to_string(proprio.sensors.size()) +
                                " sensors");
  std::vector<int64_t> lengths;
  for (const Signal& s : signals) lengths.push_back(static_cast<int64_t>(s.samples.size()));
  Core core(log, proprio, options, proprio.dir + "/proprio/clocks.yaml");
  return core.Run(
      [&](size_t s, int64_t k0, int64_t k1) {
        return WindowView{std::span<const float>(signals[s].samples)
                              .subspan(static_cast<size_t>(k0), static_cast<size_t>(k1 - k0)),
                          k0, lengths[s]};
      },
      lengths);
}

ClockEstimate EstimateClocks(const TrialLog& log, const ProprioLog& proprio,
                             const ClockSyncOptions& options) {
  options.ValidateOrThrow();
  // Load every signal (in parallel), keep the part the search may need: at most the first
  // moving interval's start plus twice max_offset_s (the exact windows are set by the core).
  const size_t ns = proprio.sensors.size();
  std::vector<Signal> kept(ns);
  const double t_move = log.moves.empty() ? log.duration_s : log.moves.front().t_start;
  const double keep_s = t_move + options.max_offset_s + 1.0;
  std::vector<int64_t> lengths(ns, 0);
  core::ParallelFor(static_cast<int64_t>(ns), options.threads, [&](int64_t task, int) {
    const auto s = static_cast<size_t>(task);
    Signal sig = LoadSignal(proprio, proprio.sensors[s].name);
    lengths[s] = static_cast<int64_t>(sig.samples.size());
    const auto keep =
        std::min<int64_t>(lengths[s], static_cast<int64_t>(std::ceil(keep_s * sig.rate_hz)));
    sig.samples.resize(static_cast<size_t>(keep));
    sig.samples.shrink_to_fit();
    kept[s] = std::move(sig);
  });
  Core core(log, proprio, options, proprio.dir + "/proprio/clocks.yaml");
  return core.Run(
      [&](size_t s, int64_t k0, int64_t k1) {
        const auto have = static_cast<int64_t>(kept[s].samples.size());
        k1 = std::min(k1, have);
        k0 = std::min(k0, k1);
        return WindowView{std::span<const float>(kept[s].samples)
                              .subspan(static_cast<size_t>(k0), static_cast<size_t>(k1 - k0)),
                          k0, lengths[s]};
      },
      lengths);
}

}  // namespace lagr::perception
