#pragma once
// Clock synchronisation of the DAQ boards from the rubber-mallet bangs (thesis §3.4, SPEC.md §3).
//
// Every board has its own clock: t_board = clock_offset_s + (1 + clock_drift_ppm 1e-6) t_robot
// (perception/proprio_io.h). Before the robot starts moving, someone bangs on it with a rubber
// mallet near the bumper and near the axle sensor suites; every board records the bangs, and
// the bangs' onsets, aligned to the onsets the reference board (proprio/clocks.yaml's
// `robot_clock_board`, which runs on the robot's clock) recorded, give each board's clock.
//
// Method (EstimateClocks):
//  1. Search window. The bangs happen in robot time [0, t_end], t_end = the first moving
//     interval's t_start (the trial's duration when there is none) less motion_guard_s, so
//     that the start of motion is no bang. The reference board is searched over exactly that
//     span of its own time. Any other board's offset is unknown, so it is searched over board
//     time [-max_offset_s, t_end + max_offset_s] clipped to its recording (boards start
//     recording before the trial, so its samples cover the window).
//  2. Onsets per signal. The first difference d of the samples (which removes DC, gravity and
//     slow transients) is scanned with an STA/LTA trigger: the mean of d^2 over sta_s against
//     the mean over the lta_s before it (or the window's noise floor, the 25th percentile of
//     10 ms blocks, when that is larger); a ratio >= trigger_ratio starts an event, and the
//     next sample that may start one is event_gap_s later. Each event is refined on the raw
//     samples: baseline = their mean over the 30 ms that end 5 ms before the trigger, noise =
//     their rms about it; the samples from 5 ms before to 20 ms after the trigger are
//     interpolated (windowed sinc) to at least refine_rate_hz, and the onset is where
//     |x - baseline| last rises through onset_fraction of its peak, walking back from the peak
//     until it has stayed below that level for 2 ms (so ringing after the bang does not count),
//     linearly interpolated between the two points around the crossing. The event counts when
//     peak / noise >= min_snr (its detection score, "snr"; with the defaults the onset level
//     onset_fraction x peak is then at least 5 noise rms).
//  3. Latency correction. trial.yaml gives each sensor's bandwidth_hz but not its filter, so the
//     analogue chain is modelled as an assumed_lowpass_order Butterworth low-pass at
//     bandwidth_hz, and the bang as a half-sine force of bang_duration_s. A sensor's latency is
//     how much later the modelled filter's response to that pulse reaches onset_fraction of its
//     peak than the pulse itself does (BangLatency): with the defaults 0.63 ms at 500 Hz (the
//     ADXL335), 1.95 ms at 100 Hz (the IMU), 0.04 ms at 10 kHz. High-pass (AC coupling) filters
//     and structural paths are not modelled. Microphones hear the bang later by the acoustic
//     path: |mic - site| / speed_of_sound_mps, the site being the mount position of the solid
//     (vibration) sensor that recorded the bang with the highest snr (when no solid sensor
//     recorded it the air delay stays uncorrected and a warning says so).
//  4. Board events. A board's corrected signal onsets within match_tolerance_s of each other are
//     one event, its time the median of its members' corrected onsets (solid sensors only when
//     the bang's site is unknown and the event has any), its snr its best member's. Events with
//     an snr below min_relative_snr of the board's strongest are dropped (a mallet bang is the
//     loudest thing before the robot moves).
//  5. Matching. Boards are taken in order of the summed snr of their events; the first defines
//     a provisional time line, and every next board's shift is the difference of one of its
//     events and one event on the time line that lets the most of its events coincide (within
//     match_tolerance_s), then the most whose sites agree (within site_radius_m), then the one
//     matching events that the most boards saw, then the one matching the earliest (a
//     reference board that saw one of two bangs is taken to have seen the first: a warning
//     says when this last rule decided).
//  6. Clocks. The events on the time line that the reference places in [0, t_end] and that two
//     or more boards saw are the bangs, at robot times T_j. Least squares over every board's
//     bang onsets tau_bj = offset_b + T_j (reference offset 0), each weighted by snr^2 (the
//     inverse variance of a noise-limited onset), gives the offsets; when every board saw
//     every bang with equal snr, offset_b = mean_j (tau_bj - tau_ref,j). An onset further than
//     outlier_s from the fit is left out (the worst first, then the fit is redone; a warning
//     names it), as is a bang left with fewer than two boards. The drift stays 0 unless a
//     board's bangs span at least drift_min_span_s of robot time: the bangs of one trial lie
//     0.5 s apart, where an onset error of 0.1 ms is already 200 ppm, so no drift is estimated
//     from them; a log with bangs far apart (e.g. one before and one after the trial) gets
//     tau_bj = offset_b + (1 + drift_b 1e-6) T_j.
// Accuracy on the seven simulated thesis locales (tests/perception/clock_sync_test.cc,
// ClockSyncLocale): every board within 0.56 ms of the truth at the bangs, the reference's own
// 400 Hz onset being most of it; at the end of a 90 s trial the unestimated drift (up to 55 ppm)
// adds up to 5 ms.
// Without `robot_clock_board` the first board of proprio/clocks.yaml stands for robot time
// (its offset and drift are taken as 0, so the labels and poses are off by its real offset) and
// the result carries a warning; that board is searched like any other, and bangs are taken in
// [-max_offset_s, t_end + max_offset_s] of its time (so events of the motion may serve too,
// those that do not fit being left out as outliers). A log with one board needs no
// synchronisation: that board gets offset 0 and no bang is searched.
//
// Depends on nothing of the simulator (DESIGN.md boundary 1).
#include <array>
#include <string>
#include <vector>

#include "perception/log_types.h"

namespace lagr::perception {

/// Parameters of the bang detection and alignment; every default is documented above.
struct ClockSyncOptions {
  /// Largest |clock_offset_s| a board may have, s: widens its search window on both sides.
  double max_offset_s = 3.0;
  double sta_s = 0.002;             ///< short-term window of the trigger, s (at least one sample)
  double lta_s = 0.1;               ///< long-term window before it, s (at least 4 samples)
  double trigger_ratio = 20;        ///< STA/LTA energy ratio that starts an event
  double event_gap_s = 0.05;        ///< after a trigger, no new event for this long, s
  double min_snr = 25;              ///< peak / pre-bang noise rms for an onset to count
  double min_relative_snr = 0.05;   ///< a board's events weaker than this x its strongest drop
  double onset_fraction = 0.2;      ///< the onset is where the rise passes this fraction of peak
  double refine_rate_hz = 20000;    ///< signals are interpolated to at least this rate, Hz
  int assumed_lowpass_order = 4;    ///< Butterworth order of the latency model (1..8)
  double bang_duration_s = 0.001;   ///< half-sine contact of the mallet, s
  double speed_of_sound_mps = 343;  ///< for the microphones' acoustic delay, m/s
  double site_radius_m = 0.25;      ///< two sites closer than this are the same place, m
  double match_tolerance_s = 0.02;  ///< onsets this close are the same bang, s
  double drift_min_span_s = 20;     ///< bangs spanning this much robot time give a drift, s
  double motion_guard_s = 0.2;      ///< bangs end this long before the first moving interval, s
  double outlier_s = 0.002;         ///< onsets further than this from the fit are left out, s
  int threads = 0;  ///< worker threads for loading and scanning signals (0: hardware)

  /// Throws std::invalid_argument listing every bad field.
  void ValidateOrThrow() const;
};

/// One onset found on one signal.
struct SignalOnset {
  std::string signal;
  bool air = false;             ///< a microphone (medium air)
  double board_time_s = 0;      ///< onset as found, board time, s
  double latency_s = 0;         ///< modelled filter latency subtracted (BangLatency), s
  double acoustic_delay_s = 0;  ///< air path from the bang's site subtracted, s (0 if solid)
  double corrected_s = 0;       ///< board_time_s - latency_s - acoustic_delay_s
  double snr = 0;               ///< peak / pre-bang noise rms (detection score)
  int bang = -1;                ///< index into ClockEstimate::bang_times_s, or -1 (not a bang)
};

/// One bang as a board recorded it.
struct BoardBang {
  int bang = -1;            ///< index into ClockEstimate::bang_times_s
  double board_time_s = 0;  ///< the board's combined onset, board time, s
  double robot_time_s = 0;  ///< the same, mapped through the estimated clock, s
  double residual_s = 0;    ///< robot_time_s - the bang's robot time, s
  double snr = 0;           ///< best snr among its signals
  int signals = 0;          ///< how many of the board's signals recorded it
};

/// What was found for one board.
struct BoardSync {
  BoardClock clock;              ///< the estimate (offset 0, drift 0 for the reference)
  bool reference = false;        ///< this board defines robot time
  bool drift_estimated = false;  ///< clock_drift_ppm was fitted (else fixed at 0)
  double search_begin_s = 0;     ///< board time searched, s
  double search_end_s = 0;
  std::vector<SignalOnset> onsets;  ///< every onset found, by signal (trial.yaml order), time
  std::vector<BoardBang> bangs;     ///< the bangs it recorded, in bang order
  double score = 0;                 ///< the smallest snr among bangs (the weakest detection)
  double residual_rms_s = 0;        ///< rms of the bangs' residual_s, s
};

/// The estimated clocks and how they were found.
struct ClockEstimate {
  std::string reference_board;
  bool reference_given = false;  ///< proprio/clocks.yaml named robot_clock_board
  double window_begin_s = 0;     ///< robot time in which bangs were expected, s
  double window_end_s = 0;
  std::vector<double> bang_times_s;  ///< robot time of each bang (the reference's time), s
  std::vector<std::array<double, 3>> bang_sites_m;  ///< each bang's site in V (see above), m
  std::vector<bool> bang_site_known;                ///< whether a solid sensor located the bang
  std::vector<BoardSync> boards;                    ///< proprio/clocks.yaml order
  std::vector<std::string> warnings;  ///< fallbacks and assumptions, one sentence each

  /// The clock of `board`; throws TrialLogError naming the known boards when there is none.
  const BoardClock& Of(const std::string& board) const;
  /// Every board's clock, in proprio/clocks.yaml order.
  std::vector<BoardClock> Clocks() const;
};

/// Estimates every board's clock of the TrialLog from the mallet bangs (method above). Loads the
/// signals of `proprio` itself (only the search windows are kept). Throws TrialLogError when a
/// board recorded no bang in its search window ("<dir>/proprio/clocks.yaml:L:C: error: board
/// '<name>': no mallet bang found in board time [a, b] s ..."), when none of its onsets is a
/// bang another board recorded, when they fit the others only at an offset beyond
/// max_offset_s, for a log without boards, and whatever LoadSignal throws;
/// std::invalid_argument for bad options.
ClockEstimate EstimateClocks(const TrialLog& log, const ProprioLog& proprio,
                             const ClockSyncOptions& options = {});
/// The same on signals already loaded: `signals[i]` is the signal of `proprio.sensors[i]`.
ClockEstimate EstimateClocks(const TrialLog& log, const ProprioLog& proprio,
                             const std::vector<Signal>& signals,
                             const ClockSyncOptions& options = {});

/// The latency model of step 3: how much later (s) an `order`-th order Butterworth low-pass at
/// bandwidth_hz delays the instant at which a half-sine pulse of duration_s reaches `fraction`
/// of its peak. Positive; tends to 0 for bandwidth_hz >> 1 / duration_s. Throws
/// std::invalid_argument for a non-positive bandwidth or duration, order outside 1..8, or a
/// fraction outside (0, 1).
double BangLatency(double bandwidth_hz, int order, double duration_s, double fraction);

}  // namespace lagr::perception
