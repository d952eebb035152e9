#pragma once
// The proprioceptive synthesis (sensors/proprio_synth.h) into WAV files through the TrialLog's
// one libsndfile wrapper (triallog/wav.h).
#include <string>

#include "sensors/proprio_synth.h"
#include "triallog/writer.h"

namespace lagr::pipeline {

/// Sinks writing proprio/<name>.wav of the log `w` is building.
sensors::SignalSinkFactory WavSinks(triallog::TrialLogWriter& w);
/// Sinks writing `dir`/<name>.wav (folder created as needed): for benchmarks and tests.
sensors::SignalSinkFactory WavSinks(const std::string& dir);

}  // namespace lagr::pipeline
