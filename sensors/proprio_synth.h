#pragma once
// Synthesis of the proprioceptive signals (SPEC.md §4, DESIGN.md "Modelling the signals"):
// excitation at each contact from the state timeline, transfer paths to each mount, and the
// transducer and DAQ chain of each sensor, streamed block by block into one float WAV per signal.
//
// Layers, all at the master rate `proprio.master_rate_hz` on the robot clock:
//  1. sources: rolling texture under each wheel (class-specific spectrum, compliant cushioning
//     on grass, leaf crackle, grit and pavement joints as decaying modal events), drivetrain
//     gear-mesh lines tied to each wheel's angle, bumper forces (the timeline's push-back from
//     stems, bushes and trunks), stem scrape/rustle noise, stem contact clicks, snaps and
//     entanglement creaks from the timeline's events, bush twig cracks, the mallet bangs, ambient
//     and wind sound;
//  2. paths: solid mounts get 3-axis acceleration (V frame, g) — the rigid-body motion from
//     MuJoCo plus the axle's direct response to tyre forces, the chassis behind the suspension's
//     isolation, the bumper's panel modes and the mast's sway mode; air mounts get sound pressure
//     (Pa) from each source position with 1/r spreading, r/c delay and a ground-reflected image;
//  3. transducers: input-referred noise, high-pass, element resonance, Butterworth roll-off,
//     gain, then each board's clock (offset, drift) and rate by windowed-sinc resampling, clipping
//     at the full range and quantisation.
// The samples go to a sink per signal (the pipeline writes them to the TrialLog's WAVs); this
// file does no I/O.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "scenarios/scenario.h"
#include "scenarios/suite.h"
#include "scenes/scene.h"
#include "sim/timeline.h"

namespace lagr::sensors {

/// Per-signal outcome of a synthesis.
struct SignalStats {
  std::string name;
  double rate_hz = 0;
  int64_t samples = 0;
  int64_t clipped = 0;
  double rms = 0;  ///< rms of the stored (output / range) samples
};

struct ProprioResult {
  std::vector<SignalStats> signals;
  double master_samples = 0;
};

/// Where the samples of one signal go, block by block, in order: stored units (output / range,
/// |v| <= 1). Write() of one sink is called by one worker at a time; Close() once at the end.
class SignalSink {
 public:
  virtual ~SignalSink() = default;
  virtual void Write(const std::vector<float>& samples) = 0;
  virtual void Close() = 0;
};
/// Makes the sink of signal `name` sampled at `rate_hz` (a whole number of Hz), in suite order.
using SignalSinkFactory =
    std::function<std::unique_ptr<SignalSink>(const std::string& name, int rate_hz)>;

/// Synthesises every sensor of `suite` for the trial into the sinks `make_sink` returns.
/// `threads` workers (0 = all cores) process the sensors of each block; the result does not
/// depend on it. `progress(done_s, total_s)` is called once per block. Throws
/// std::runtime_error for an inconsistent suite and passes on the sinks' exceptions.
ProprioResult SynthesizeProprio(const scenarios::Scenario& scenario,
                                const scenarios::SuiteSpec& suite, const sim::Timeline& timeline,
                                const SignalSinkFactory& make_sink, int threads = 0,
                                const std::function<void(double, double)>& progress = nullptr);

}  // namespace lagr::sensors
