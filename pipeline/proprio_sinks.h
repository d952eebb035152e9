#pragma once
// The proprioceptive synthesis (sensors/proprio_synth.h) into WAV files through the TrialLog's
// one libsndfile wrapper (triallog/wav.h).
#include <atomic>
#include <string>

#include "core/profile.h"
#include "sensors/proprio_synth.h"
#include "triallog/writer.h"

namespace lagr::pipeline {

/// Sinks writing proprio/<name>.wav of the log `w` is building.
/// `profile` (optional): the time spent encoding and writing is added to its "WAV writing" stage,
/// within `within`. `abort` (optional): once it is set, the next block written throws (another
/// part of the log failed; the synthesis stops instead of finishing for nothing).
sensors::SignalSinkFactory WavSinks(triallog::TrialLogWriter& w,
                                    core::StageProfile* profile = nullptr,
                                    const std::string& within = "proprio synthesis",
                                    const std::atomic<bool>* abort = nullptr);
/// Sinks writing `dir`/<name>.wav (folder created as needed): for benchmarks and tests.
sensors::SignalSinkFactory WavSinks(const std::string& dir);

}  // namespace lagr::pipeline
