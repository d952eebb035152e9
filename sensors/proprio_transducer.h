#pragma once
// Layer 3 of the proprioceptive synthesis (sensors/proprio_synth.h): the transducer and DAQ board
// chain of each sensor. The conditioned signal at the master rate (input-referred noise,
// high-pass, element resonance, Butterworth roll-off, gain), then the board's clock (offset,
// drift) and rate by windowed-sinc resampling, clipping at the full range and dithered
// quantisation, streamed block by block into the sensor's sink.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dsp.h"
#include "core/rng.h"
#include "scenarios/suite.h"
#include "sensors/proprio_synth.h"

namespace lagr::sensors::proprio {

/// One sensor's transducer and DAQ state, carried from block to block.
struct SensorState {
  const scenarios::SensorSpec* spec;
  const scenarios::SensorTypeSpec* type;
  const scenarios::BoardSpec* board;
  int mount;
  bool air;
  double axis[3];
  double bandwidth, range, gain, noise_rms;
  core::dsp::Chain chain;
  core::Rng noise{0, "unused"};
  core::Rng dither{0, "unused"};
  std::shared_ptr<const core::dsp::SincInterpolator> interp;  // shared by the sensors of a board
  std::vector<float> hist;  // master-rate conditioned signal, from master index hist_start
  int64_t hist_start = 0;
  int64_t next_k = 0, total_k = 0;
  double lsb;
  std::unique_ptr<SignalSink> out;
  SignalStats stats;
  double sum_sq = 0;
  /// Wall-clock seconds spent in each step, summed over blocks (for the synthesis's profile).
  struct Times {
    double conditioning = 0, resampling = 0, quantisation = 0, writing = 0;
  } times;
  std::vector<double> block;      // this block's conditioning, scratch
  std::vector<double> resampled;  // this block's output samples before clipping, scratch
  std::vector<float> stored;      // this block's stored samples, scratch
};

/// The transducers of `suite`'s sensors, in suite order, for a trial ending at robot time t_end
/// at master rate fm; `mount_index` gives a sensor's mount (and may register it), `make_sink` its
/// sink (called in suite order).
std::vector<SensorState> MakeTransducers(const scenarios::SuiteSpec& suite, double fm, double t_end,
                                         uint64_t seed,
                                         const std::function<int(const std::string&)>& mount_index,
                                         const SignalSinkFactory& make_sink);

/// Processes master samples [j0, j0 + n) of the sensor's mount (`a`, `grav`: fwd, lat, up in g,
/// solid; `p`: Pa, air) and writes every output sample whose kernel lies within the conditioned
/// history (all of them when `last`). Master sample 0 is at robot time t0.
void TransduceBlock(SensorState& s, const std::vector<double> (&a)[3],
                    const std::vector<double> (&grav)[3], const std::vector<double>& p, int64_t j0,
                    size_t n, bool last, double t0, double fm);

/// The same, sample by sample with the filters stepped per sample (the reference path,
/// proprio_reference.cc): the same values.
void TransduceBlockReference(SensorState& s, const std::vector<double> (&a)[3],
                             const std::vector<double> (&grav)[3], const std::vector<double>& p,
                             int64_t j0, size_t n, bool last, double t0, double fm);

/// Closes the sensor's sink and returns its statistics.
SignalStats FinishTransducer(SensorState& s);

}  // namespace lagr::sensors::proprio
