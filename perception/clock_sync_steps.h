#pragma once
// The clock synchroniser's steps (perception/clock_sync.h) and the state they share. Private to
// perception/: clock_sync.cc holds steps 1 to 5, clock_fit.cc the bangs and the clock fit.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "perception/clock_sync.h"
#include "perception/onset_detection.h"

namespace lagr::perception::clock_sync_detail {

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

inline double Dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// One corrected onset of a signal, as a member of a board event.
struct Member {
  size_t sensor;  // index in proprio.sensors
  size_t onset;   // index in the board's SignalOnset list
};
// A board's event: the onsets of several of its signals at one time.
struct BoardEvent {
  std::vector<Member> members;
  double t = 0;         // board time (combined), s
  double snr = 0;       // best member
  double site_snr = 0;  // best solid member
  bool site_known = false;
  std::array<double, 3> site{};
};
// An event on the provisional time line (the first board's time).
struct LineEvent {
  double t = 0;
  std::vector<std::pair<size_t, size_t>> members;  // (board, board event)
  bool site_known = false;
  double site_snr = 0;
  std::array<double, 3> site{};
};

// Position "file:line:col" of boards[i] in proprio/clocks.yaml (the file alone when unknown).
std::string BoardPosition(const std::string& path, size_t i);

// Observations: board, candidate bang, combined board time (air onsets corrected).
struct Obs {
  size_t board, bang;
  size_t event;  // index in events[board]
  double tau, snr;
  int signals;
  bool active = true;
};

// How many boards recorded a line event.
inline int Support(const LineEvent& le) {
  std::set<size_t> boards;
  for (const auto& m : le.members) boards.insert(m.first);
  return static_cast<int>(boards.size());
}

// The method of clock_sync.h, step by step; each step fills the members the next one reads.
class Core {
 public:
  Core(const TrialLog& log, const ProprioLog& pl, const ClockSyncOptions& o,
       std::string clocks_path)
      : log(log), pl(pl), o(o), clocks_path(std::move(clocks_path)) {}

  ClockEstimate Run(const std::function<WindowView(size_t sensor, int64_t k0, int64_t k1)>& view,
                    const std::vector<int64_t>& lengths);

 private:
  // Step 1: the reference board and robot time's window; false when there is one board only.
  bool ChooseReference();
  // The search window of each board in its own time, clipped to its recording.
  void SetSearchWindows(const std::vector<int64_t>& lengths);
  // Steps 2 and 3 (latency only) per signal, in parallel.
  void ScanSignals(const std::function<WindowView(size_t, int64_t, int64_t)>& view,
                   const std::vector<int64_t>& lengths);
  // Step 4: the events of board b (onsets of several of its signals at one time).
  void GroupBoardEvents(size_t b);
  [[noreturn]] void NoBangFound(size_t b) const;
  // Step 5: matching the boards' events on a provisional time line (the first board's time).
  void MatchBoards();
  void MatchBoard(size_t b);
  void AddToLine(size_t b, size_t i, LineEvent& le);
  // Step 6: the candidate bangs and every board's observations of them.
  void CollectObservations();
  // Least squares weighted by snr^2: tau_bj = offset_b + scale_b T_j, reference offset 0 and
  // scale 1; then the worst onset further than outlier_s from the fit is left out, and again,
  // while there is one.
  void FitClocks();
  void Solve();
  double Residual(const Obs& x) const {
    return (x.tau - off[x.board]) / scale[x.board] - T[x.bang];
  }
  // Boards with an active observation of candidate bang j.
  size_t BoardsOf(size_t j) const;
  // A board's onsets that fit the others only at an implausible offset were matched wrongly.
  void CheckOffsets() const;
  // The bangs kept, renumbered in time order, and every board's result.
  void Finish();

  const TrialLog& log;
  const ProprioLog& pl;
  const ClockSyncOptions& o;
  std::string clocks_path;

  ClockEstimate est;
  size_t nb = 0, ns = 0, ref = 0;
  bool exact_ref = false;
  double t_end = 0;
  std::vector<size_t> board_of;                 // per sensor
  std::vector<ScanResult> scans;                // per sensor
  std::vector<double> latency;                  // per sensor
  std::vector<std::vector<BoardEvent>> events;  // per board
  std::vector<double> shift;                    // board time - line time
  std::vector<LineEvent> line;
  double lo = 0, hi = 0;  // robot time searched for bangs
  std::vector<const LineEvent*> cand;
  std::vector<Obs> obs;
  size_t nc = 0;
  std::vector<double> off, scale, T;
  std::vector<bool> fit_drift;
};

}  // namespace lagr::perception::clock_sync_detail
