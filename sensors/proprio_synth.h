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

#include "core/profile.h"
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

/// How a synthesis runs; none of it changes the samples beyond float rounding (see `path`).
struct SynthesisOptions {
  /// Workers (0 = all cores) processing the mounts and sensors of each block; the samples do
  /// not depend on it.
  int threads = 0;
  /// Called once per block with (done_s, total_s).
  std::function<void(double, double)> progress;
  /// Optional: where the time goes, as stages within "proprio synthesis" (excitation per group
  /// of sources, transfer per mount, conditioning per sensor type, resampling per board,
  /// quantisation, the sinks' writing); stages run by several workers sum their times.
  core::StageProfile* profile = nullptr;
  /// kFast (the default): the next block's sources made while the paths and transducers work
  /// on this one, every filter run over the block with its state in locals. kReference: the
  /// implementation the fast path was derived from (sources, then paths, then transducers, a
  /// barrier between them, each path and transducer sample by sample). The same bytes (a test);
  /// kept for that test and the benchmark's before/after (docs/proprio_model.md, "Speed").
  enum class Path { kFast, kReference } path = Path::kFast;
};

/// Synthesises every sensor of `suite` for the trial into the sinks `make_sink` returns.
/// Throws std::runtime_error for an inconsistent suite and passes on the sinks' exceptions.
ProprioResult SynthesizeProprio(const scenarios::Scenario& scenario,
                                const scenarios::SuiteSpec& suite, const sim::Timeline& timeline,
                                const SignalSinkFactory& make_sink,
                                const SynthesisOptions& options);
/// The same with `threads` workers and a progress callback.
ProprioResult SynthesizeProprio(const scenarios::Scenario& scenario,
                                const scenarios::SuiteSpec& suite, const sim::Timeline& timeline,
                                const SignalSinkFactory& make_sink, int threads = 0,
                                const std::function<void(double, double)>& progress = nullptr);

}  // namespace lagr::sensors
