// Clock synchronisation, step 6 (perception/clock_sync.h): the bangs that two boards recorded,
// the least-squares fit of every board's offset and drift, outliers left out, the results.
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/config_io.h"
#include "core/format.h"
#include "perception/clock_sync_steps.h"

namespace lagr::perception::clock_sync_detail {

using core::Fixed;

void Core::CollectObservations() {
  lo = exact_ref ? 0.0 : -o.max_offset_s;
  hi = exact_ref ? t_end : t_end + o.max_offset_s;
  cand.clear();
  for (const LineEvent& le : line) {
    const double r = le.t + shift[ref];
    if (Support(le) >= 2 && r >= lo - o.match_tolerance_s && r <= hi + o.match_tolerance_s)
      cand.push_back(&le);
  }
  std::sort(cand.begin(), cand.end(),
            [](const LineEvent* a, const LineEvent* c) { return a->t < c->t; });

  obs.clear();
  for (size_t j = 0; j < cand.size(); ++j) {
    for (const auto& [b, i] : cand[j]->members) {
      BoardSync& bs = est.boards[b];
      std::vector<double> all, solid, air;
      for (const Member& m : events[b][i].members) {
        SignalOnset& so = bs.onsets[m.onset];
        if (so.air && cand[j]->site_known) {
          so.acoustic_delay_s =
              Dist(pl.sensors[m.sensor].mount_pos_m, cand[j]->site) / o.speed_of_sound_mps;
          so.corrected_s = so.board_time_s - so.latency_s - so.acoustic_delay_s;
        }
        all.push_back(so.corrected_s);
        (so.air ? air : solid).push_back(so.corrected_s);
      }
      const double tau = Median(cand[j]->site_known ? all : (solid.empty() ? air : solid));
      obs.push_back(
          {b, j, i, tau, events[b][i].snr, static_cast<int>(events[b][i].members.size())});
    }
  }
}

size_t Core::BoardsOf(size_t j) const {
  std::set<size_t> s;
  for (const Obs& x : obs)
    if (x.active && x.bang == j) s.insert(x.board);
  return s.size();
}

void Core::Solve() {
  for (size_t b = 0; b < nb; ++b) off[b] = b == ref ? 0.0 : shift[b] - shift[ref], scale[b] = 1;
  for (size_t b = 0; b < nb; ++b) {
    double tmin = 1e300, tmax = -1e300;
    int count = 0;
    for (const Obs& x : obs)
      if (x.active && x.board == b) {
        const double r = cand[x.bang]->t + shift[ref];
        tmin = std::min(tmin, r), tmax = std::max(tmax, r), ++count;
      }
    fit_drift[b] = b != ref && count >= 2 && tmax - tmin >= o.drift_min_span_s;
  }
  // Gauss-Newton on tau = offset_b + scale_b T_j, weighted by snr^2 (linear in the offsets
  // and bang times; the scale differs from 1 by ppm, so a few steps settle it).
  std::vector<int> col_b(nb, -1), col_d(nb, -1), col_j(nc, -1);
  int cols = 0;
  for (size_t b = 0; b < nb; ++b)
    if (b != ref) col_b[b] = cols++;
  for (size_t b = 0; b < nb; ++b)
    if (fit_drift[b]) col_d[b] = cols++;
  for (const Obs& x : obs)
    if (x.active && col_j[x.bang] < 0) col_j[x.bang] = cols++;
  for (size_t j = 0; j < nc; ++j) T[j] = cand[j]->t + shift[ref];
  int rows = 0;
  for (const Obs& x : obs) rows += x.active;
  for (int it = 0; it < 8; ++it) {
    cv::Mat A = cv::Mat::zeros(rows, cols, CV_64F), y(rows, 1, CV_64F);
    int r = 0;
    for (const Obs& x : obs) {
      if (!x.active) continue;
      const double w = x.snr;  // the square root of the weight
      if (col_b[x.board] >= 0) A.at<double>(r, col_b[x.board]) = w;
      if (col_d[x.board] >= 0) A.at<double>(r, col_d[x.board]) = w * T[x.bang];
      A.at<double>(r, col_j[x.bang]) = w * scale[x.board];
      y.at<double>(r) = w * (x.tau - off[x.board] - scale[x.board] * T[x.bang]);
      ++r;
    }
    cv::Mat step;
    cv::solve(A, y, step, cv::DECOMP_SVD);
    double change = 0;
    for (size_t b = 0; b < nb; ++b) {
      if (col_b[b] >= 0) off[b] += step.at<double>(col_b[b]);
      if (col_d[b] >= 0) scale[b] += step.at<double>(col_d[b]);
      if (col_b[b] >= 0) change = std::max(change, std::fabs(step.at<double>(col_b[b])));
    }
    for (size_t j = 0; j < nc; ++j)
      if (col_j[j] >= 0) {
        T[j] += step.at<double>(col_j[j]);
        change = std::max(change, std::fabs(step.at<double>(col_j[j])));
      }
    if (change < 1e-12) break;
  }
}

void Core::FitClocks() {
  nc = cand.size();
  off.assign(nb, 0.0);
  scale.assign(nb, 1.0);
  T.assign(nc, 0.0);
  fit_drift.assign(nb, false);

  for (size_t round = 0; round <= obs.size(); ++round) {
    for (size_t j = 0; j < nc; ++j)  // a bang needs two boards
      if (BoardsOf(j) < 2)
        for (Obs& x : obs)
          if (x.bang == j) x.active = false;
    Solve();
    Obs* worst = nullptr;
    double wr = o.outlier_s;
    for (Obs& x : obs) {
      if (!x.active || std::fabs(Residual(x)) <= wr) continue;
      // The reference's last onset anchors robot time: keep it.
      if (x.board == ref && std::count_if(obs.begin(), obs.end(), [&](const Obs& y) {
                              return y.active && y.board == ref;
                            }) == 1)
        continue;
      wr = std::fabs(Residual(x)), worst = &x;
    }
    if (!worst) break;
    worst->active = false;
    est.warnings.push_back("board '" + pl.boards[worst->board].name +
                           "': its onset at board time " + Fixed(worst->tau, 4) + " s lies " +
                           Fixed(wr * 1e3, 2) + " ms from the other boards' fit: left out");
  }
  for (size_t b = 0; b < nb; ++b) {
    const bool seen =
        std::any_of(obs.begin(), obs.end(), [&](const Obs& x) { return x.active && x.board == b; });
    if (!seen)
      throw TrialLogError(BoardPosition(clocks_path, b) + ": error: board '" + pl.boards[b].name +
                          "': none of its onsets is a bang that another "
                          "board recorded in robot time [" +
                          Fixed(lo, 3) + ", " + Fixed(hi, 3) + "] s");
  }
}

void Core::CheckOffsets() const {
  const double max_off = (exact_ref ? 1.0 : 2.0) * o.max_offset_s + o.match_tolerance_s;
  for (size_t b = 0; b < nb; ++b)
    if (std::fabs(off[b]) > max_off)
      throw TrialLogError(BoardPosition(clocks_path, b) + ": error: board '" + pl.boards[b].name +
                          "': its onsets fit the other boards' only at a " + "clock offset of " +
                          Fixed(off[b], 3) + " s, beyond " + (exact_ref ? "" : "twice ") +
                          "max_offset_s = " + core::FormatNumber(o.max_offset_s) + " s");
}

void Core::Finish() {
  std::vector<int> index(nc, -1);
  for (size_t j = 0; j < nc; ++j) {
    if (BoardsOf(j) < 2) continue;
    index[j] = static_cast<int>(est.bang_times_s.size());
    est.bang_times_s.push_back(T[j]);
    est.bang_site_known.push_back(cand[j]->site_known);
    est.bang_sites_m.push_back(cand[j]->site);
    if (!cand[j]->site_known)
      est.warnings.push_back("bang " + std::to_string(index[j]) +
                             ": no vibration sensor recorded it, so the microphones' acoustic "
                             "delay is not corrected");
  }
  for (const Obs& x : obs) {
    if (!x.active) continue;
    for (const Member& m : events[x.board][x.event].members)
      est.boards[x.board].onsets[m.onset].bang = index[x.bang];
  }
  for (size_t b = 0; b < nb; ++b) {
    BoardSync& bs = est.boards[b];
    bs.clock.clock_offset_s = off[b];
    bs.clock.clock_drift_ppm = (scale[b] - 1.0) * 1e6;
    bs.drift_estimated = fit_drift[b];
    double ss = 0;
    bs.score = 1e300;
    for (const Obs& x : obs) {
      if (!x.active || x.board != b) continue;
      BoardBang bb;
      bb.bang = index[x.bang];
      bb.board_time_s = x.tau;
      bb.robot_time_s = (x.tau - off[b]) / scale[b];
      bb.residual_s = Residual(x);
      bb.snr = x.snr;
      bb.signals = x.signals;
      ss += bb.residual_s * bb.residual_s;
      bs.score = std::min(bs.score, x.snr);
      bs.bangs.push_back(bb);
    }
    std::sort(bs.bangs.begin(), bs.bangs.end(),
              [](const BoardBang& a, const BoardBang& c) { return a.bang < c.bang; });
    bs.residual_rms_s = std::sqrt(ss / static_cast<double>(bs.bangs.size()));
    std::stable_sort(bs.onsets.begin(), bs.onsets.end(),
                     [&](const SignalOnset& a, const SignalOnset& c) {
                       const SensorInfo* sa = pl.FindSensor(a.signal);
                       const SensorInfo* sc = pl.FindSensor(c.signal);
                       if (sa != sc) return sa < sc;
                       return a.board_time_s < c.board_time_s;
                     });
  }
}

}  // namespace lagr::perception::clock_sync_detail
