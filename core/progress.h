#pragma once
// Progress of long work on stderr, the one home: on a terminal one line updated in place, with
// elapsed time and an estimate of what is left; elsewhere (logs, CI) a plain line at every
// `step_percent` so a log file is not flooded.
#include <chrono>
#include <string>

namespace lagr::core {

class Progress {
 public:
  /// `what` names the work ("bramble1-1", "selection"); `unit` the counted things ("runs", "s").
  Progress(std::string what, std::string unit, int step_percent = 10);
  /// Reports `done` of `total` (same unit). Thread-compatible, not thread-safe: call from one
  /// thread.
  void Update(double done, double total);
  /// Ends the terminal line.
  void Done();
  bool tty() const { return tty_; }

 private:
  using Clock = std::chrono::steady_clock;
  std::string what_, unit_;
  int step_;
  bool tty_;
  Clock::time_point t0_;
  int next_ = 0;
  bool done_ = false;
};

}  // namespace lagr::core
