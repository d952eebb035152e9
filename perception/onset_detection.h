#pragma once
// Steps 2 and 3 of clock synchronisation (perception/clock_sync.h) on one signal: mallet-bang
// onsets by an STA/LTA trigger on the first difference, refined on the band-limited
// (Lanczos-interpolated) samples. Private to perception/.
#include <cstdint>
#include <span>
#include <vector>

#include "perception/clock_sync.h"

namespace lagr::perception::clock_sync_detail {

// The samples of one signal inside its board's search window.
struct WindowView {
  std::span<const float> x;  // samples [k_begin, k_begin + x.size())
  int64_t k_begin = 0;
  int64_t total = 0;  // samples in the whole recording
};

// An onset of one signal before latency correction.
struct RawOnset {
  double board_time_s, snr;
};
struct ScanResult {
  std::vector<RawOnset> onsets;
  double best_rejected_snr = 0;  // strongest trigger that did not count
  int triggers = 0;
};

// Step 2 of the method on one signal's window.
ScanResult FindOnsets(const WindowView& w, double rate, const ClockSyncOptions& o);

}  // namespace lagr::perception::clock_sync_detail
