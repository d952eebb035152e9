#include "core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace lagr::core {

Progress::Progress(std::string what, std::string unit, int step_percent)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      step_(std::max(1, step_percent)),
      tty_(isatty(2) != 0),
      t0_(Clock::now()) {}

void Progress::Update(double done, double total) {
  const double el = std::chrono::duration<double>(Clock::now() - t0_).count();
  const int pct = total > 0 ? std::clamp(static_cast<int>(100 * done / total), 0, 100) : 100;
  if (tty_) {
    const double eta = done > 0 ? el * std::max(0.0, total - done) / done : 0;
    std::fprintf(stderr, "\r[%s] %.6g/%.6g %s (%d%%), %.0f s, about %.0f s left   ", what_.c_str(),
                 done, total, unit_.c_str(), pct, el, eta);
  } else if (pct >= next_) {
    std::fprintf(stderr, "[%s] %.6g/%.6g %s (%d%%), %.0f s\n", what_.c_str(), done, total,
                 unit_.c_str(), pct, el);
    next_ = pct / step_ * step_ + step_;
  }
}

void Progress::Done() {
  if (tty_ && !done_) std::fprintf(stderr, "\n");
  done_ = true;
}

}  // namespace lagr::core
