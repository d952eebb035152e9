#include "sensors/proprio_transducer.h"

#include "sensors/proprio_transfer.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace lagr::sensors::proprio {
namespace {
namespace dsp = core::dsp;
using core::Rng;
const double kSqrt12 = std::sqrt(12.0);
}  // namespace

std::vector<SensorState> MakeTransducers(const scenarios::SuiteSpec& suite, double fm, double t_end,
                                         uint64_t seed,
                                         const std::function<int(const std::string&)>& mount_index,
                                         const SignalSinkFactory& make_sink) {
  std::vector<SensorState> sensors(suite.sensors.size());
  std::map<std::string, std::shared_ptr<const dsp::SincInterpolator>> board_interp;
  for (size_t i = 0; i < suite.sensors.size(); ++i) {
    auto& s = sensors[i];
    s.spec = &suite.sensors[i];
    s.type = &suite.Type(s.spec->type);
    s.board = &suite.Board(s.spec->board);
    s.mount = mount_index(s.spec->mount);
    s.air = s.type->medium == "air";
    const double n =
        std::sqrt(s.spec->axis[0] * s.spec->axis[0] + s.spec->axis[1] * s.spec->axis[1] +
                  s.spec->axis[2] * s.spec->axis[2]);
    for (int k = 0; k < 3; ++k) s.axis[k] = s.spec->axis[k] / n;
    s.bandwidth = s.spec->bandwidth_hz > 0 ? s.spec->bandwidth_hz : s.type->bandwidth_hz;
    s.range = s.spec->range > 0 ? s.spec->range : s.type->range;
    s.gain = s.spec->gain > 0 ? s.spec->gain : s.type->gain;
    s.noise_rms = s.type->noise_density * std::sqrt(fm / 2);
    if (s.type->highpass_hz > 0) s.chain.AddButterworthHighPass(fm, s.type->highpass_hz, 2);
    if (s.type->resonance_hz > 0)
      s.chain.Add(dsp::Biquad::Peak(fm, s.type->resonance_hz, s.type->resonance_q, 12.0));
    s.chain.AddButterworthLowPass(fm, s.bandwidth, s.type->lowpass_order);
    s.noise = Rng(seed, "proprio.sensor_noise." + s.spec->name);
    s.dither = Rng(seed, "proprio.quantisation." + s.spec->name);
    const double rate = s.board->rate_hz;
    auto& shared = board_interp[s.board->name];
    if (!shared)
      shared = std::make_shared<dsp::SincInterpolator>(std::min(0.45 * rate, 0.45 * fm) / fm, 12);
    s.interp = shared;
    const double d = 1 + s.board->clock_drift_ppm * 1e-6;
    s.total_k = static_cast<int64_t>(std::floor((s.board->clock_offset_s + d * t_end) * rate));
    s.lsb = 2 * s.range / std::pow(2.0, s.board->bits);
    s.out = make_sink(s.spec->name, static_cast<int>(std::lround(rate)));
    s.stats.name = s.spec->name;
    s.stats.rate_hz = rate;
  }

  return sensors;
}

namespace {

// The conditioned signal at the master rate, appended to the sensor's history. The sensor's
// input and noise into a scratch block, then its filters over the block (the state in locals:
// the same values as a per-sample loop).
void Condition(SensorState& s, const std::vector<double> (&a)[3],
               const std::vector<double> (&grav)[3], const std::vector<double>& p, size_t n) {
  s.block.resize(n);
  double* xb = s.block.data();
  Rng noise = s.noise;
  for (size_t i = 0; i < n; ++i) {
    double x;
    if (s.air) {
      x = p[i];
    } else {
      x = 0;
      for (int k = 0; k < 3; ++k) {
        x += s.axis[k] * a[k][i];
        if (s.type->remove_gravity) x -= s.axis[k] * grav[k][i];
      }
    }
    // Uniform white noise of the same rms: Gaussian after the sensor's own filtering.
    x += s.noise_rms * kSqrt12 * (noise.Uniform() - 0.5);
    xb[i] = x;
  }
  s.noise = noise;
  s.chain.Run(xb, n);
  const size_t old = s.hist.size();
  s.hist.resize(old + n);
  float* h = s.hist.data() + old;
  for (size_t i = 0; i < n; ++i) h[i] = static_cast<float>(s.gain * xb[i]);
}

// The board's samples whose kernel lies within the conditioned history (all when `last`), into
// s.resampled.
void Resample(SensorState& s, int64_t have_end, bool last, double t0, double fm) {
  const double rate = s.board->rate_hz, d = 1 + s.board->clock_drift_ppm * 1e-6;
  s.resampled.clear();
  for (int64_t k = s.next_k; k < s.total_k; ++k) {
    const double t = (k / rate - s.board->clock_offset_s) / d;
    const double pos = (t - t0) * fm;
    if (!last && pos + s.interp->reach() + 1 >= static_cast<double>(have_end)) break;
    s.resampled.push_back(pos - s.hist_start);  // the position in the history
  }
  s.interp->AtInPlace(s.hist.data(), static_cast<long>(s.hist.size()), s.resampled.data(),
                      s.resampled.size());
  s.next_k += static_cast<int64_t>(s.resampled.size());
}

// Clipping at the full range and dithered quantisation of s.resampled into s.stored (the state
// in locals for the loop).
void Quantise(SensorState& s) {
  const size_t m = s.resampled.size();
  s.stored.resize(m);
  const double* in = s.resampled.data();
  float* out = s.stored.data();
  const double range = s.range, lsb = s.lsb;
  Rng dither = s.dither;
  double sum_sq = s.sum_sq;
  int64_t clipped = s.stats.clipped;
  for (size_t j = 0; j < m; ++j) {
    double y = in[j];
    if (std::abs(y) >= range) {
      ++clipped;
      y = y > 0 ? range : -range;
    }
    // Quantise with a triangular dither of one LSB.
    const double u1 = dither.Uniform(), u2 = dither.Uniform();
    y = lsb * dsp::RoundHalfAway(y / lsb + (u1 - u2));
    y = std::clamp(y, -range, range) / range;
    sum_sq += y * y;
    out[j] = static_cast<float>(y);
  }
  s.dither = dither;
  s.sum_sq = sum_sq;
  s.stats.clipped = clipped;
}

// Drops the history no output will need again.
void DropHistory(SensorState& s, double t0, double fm) {
  const double rate = s.board->rate_hz, d = 1 + s.board->clock_drift_ppm * 1e-6;
  const double t_next = (s.next_k / rate - s.board->clock_offset_s) / d;
  const int64_t need = static_cast<int64_t>(std::floor((t_next - t0) * fm)) - s.interp->reach() - 2;
  if (need > s.hist_start) {
    const size_t drop = static_cast<size_t>(
        std::min<int64_t>(need - s.hist_start, static_cast<int64_t>(s.hist.size())));
    s.hist.erase(s.hist.begin(), s.hist.begin() + static_cast<long>(drop));
    s.hist_start += static_cast<int64_t>(drop);
  }
}

}  // namespace

void TransduceBlock(SensorState& s, const std::vector<double> (&a)[3],
                    const std::vector<double> (&grav)[3], const std::vector<double>& p, int64_t j0,
                    size_t n, bool last, double t0, double fm) {
  const double c0 = CpuNow();
  Condition(s, a, grav, p, n);
  const double c1 = CpuNow();
  Resample(s, j0 + static_cast<int64_t>(n), last, t0, fm);
  const double c2 = CpuNow();
  Quantise(s);
  const double c3 = CpuNow();
  s.out->Write(s.stored);
  s.stats.samples += static_cast<int64_t>(s.stored.size());
  const double c4 = CpuNow();
  DropHistory(s, t0, fm);
  s.times.conditioning += c1 - c0;
  s.times.resampling += c2 - c1 + CpuNow() - c4;
  s.times.quantisation += c3 - c2;
  s.times.writing += c4 - c3;
}

SignalStats FinishTransducer(SensorState& s) {
  s.out->Close();
  s.stats.rms = s.stats.samples ? std::sqrt(s.sum_sq / s.stats.samples) : 0.0;
  return s.stats;
}

}  // namespace lagr::sensors::proprio
