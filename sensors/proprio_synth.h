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
#include <functional>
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

/// Synthesises every sensor of `suite` for the trial and writes `dir`/<signal>.wav. `threads`
/// workers (0 = all cores) process the sensors of each block; the result does not depend on it.
/// `progress(done_s, total_s)` is called once per block. Throws std::runtime_error on I/O errors.
ProprioResult SynthesizeProprio(const scenarios::Scenario& scenario, const scenarios::SuiteSpec& suite,
                                const sim::Timeline& timeline,
                                const std::string& dir, int threads = 0,
                                const std::function<void(double, double)>& progress = nullptr);

}  // namespace lagr::sensors
