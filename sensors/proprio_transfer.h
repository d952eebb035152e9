#pragma once
// Layer 2 of the proprioceptive synthesis (sensors/proprio_synth.h): the transfer paths from the
// sources to each mount. Solid mounts get 3-axis acceleration (V frame, g): the rigid-body motion
// from MuJoCo plus the axle's direct response to tyre forces, the chassis behind the
// suspension's isolation, the bumper's panel modes and the mast's sway mode. Air mounts get sound
// pressure (Pa) from each source position with 1/r spreading, r/c delay and a ground-reflected
// image, plus wind noise.
#include <time.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/dsp.h"
#include "core/rng.h"
#include "scenarios/scenario.h"
#include "sim/timeline.h"

namespace lagr::sensors::proprio {

/// CPU seconds of the calling thread (for the synthesis's per-stage profile: time another
/// process takes from this one's core is not counted).
inline double CpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// One air path: a source position seen from a microphone, direct and ground-reflected.
struct AirPath {
  double gain_direct, delay_direct;  // delay in master samples
  double gain_image, delay_image;
};

/// Streams of the source signals kept with a history so that air paths can read them delayed.
class DelayStream {
 public:
  explicit DelayStream(size_t history) : hist_(history) {}
  void Begin(size_t n) {
    // Keep the last `hist_` samples in front of the new block.
    if (buf_.size() > hist_) buf_.erase(buf_.begin(), buf_.end() - hist_);
    if (buf_.size() < hist_) buf_.insert(buf_.begin(), hist_ - buf_.size(), 0.0);
    buf_.resize(hist_ + n, 0.0);
    std::fill(buf_.begin() + hist_, buf_.end(), 0.0);
  }
  double* block() { return buf_.data() + hist_; }
  /// Value `delay` samples (fractional) before block sample i.
  double Delayed(size_t i, double delay) const {
    const double p = static_cast<double>(hist_ + i) - delay;
    const size_t a = static_cast<size_t>(p);
    const double f = p - a;
    return (1 - f) * buf_[a] + f * buf_[std::min(a + 1, buf_.size() - 1)];
  }

 private:
  size_t hist_;
  std::vector<double> buf_;
};

enum AirSource {
  kAirWheelL,
  kAirWheelR,
  kAirBumper,
  kAirMotorL,
  kAirMotorR,
  kAirMalletBumper,
  kAirMalletAxle,
  kNumAirSources
};

/// One mount's transfer state and its block of signals.
struct MountState {
  std::string name;
  std::string structure;
  /// `structure` as a kind, set by InitMountPaths (the paths branch on it per sample).
  enum class Kind { kAxle, kBumper, kMast, kOther } kind = Kind::kOther;
  bool axle = false;
  int side = 0;  // for axle mounts: 0 left, 1 right
  scenarios::Vec3 pos;
  // Site relative to the rigid body's reference point (V's origin, or the axle's centre for
  // axle mounts), for the lever-arm terms of the rigid-body acceleration.
  scenarios::Vec3 lever = {0, 0, 0};
  double chassis_w[2] = {1, 1};   // structure-borne spreading from each axle's attachment
  std::vector<AirPath> air;       // per AirSource
  core::dsp::ModalBank panel;     // bumper modes, scaled by their beam shapes at the site
  core::dsp::ModalBank mast[2];   // the mast's first two cantilever modes
  double mast_shape[2] = {0, 0};  // their relative response at the site's height
  core::dsp::Chain rigid_lp2[3];  // smooths the 500 Hz rigid-body signal
  core::Rng wind_rng{0, "unused"};
  std::vector<core::dsp::Biquad> wind_shape;  // Strasberg's spectrum at the mount's wind speed
  double wind_gain = 0;                       // Pa per unit of the shaped noise
  std::vector<double> a[3];                   // block: fwd, lat, up (g) — solid
  std::vector<double> p;                      // block: pressure (Pa) — air
  std::vector<double> grav[3];              // block: static gravity part of the specific force (g)
  bool any_air = false, any_solid = false;  // which media its sensors measure
  // Scratch of one block: chassis vibration and bumper response (g), the modes' drive and
  // output, the wind noise.
  std::vector<double> ch_up, bumper_direct, drive, modal, wind;
};

/// The timeline at the master samples of one block: where each falls, computed once per block.
struct BlockTimeline {
  const sim::Timeline& tl;
  const std::vector<size_t>& lo;
  const std::vector<size_t>& near;
  const std::vector<double>& frac;
  const sim::StateSample& Near(size_t i) const { return tl.samples[near[i]]; }
  template <class F>
  double Lerp(size_t i, F&& get) const {
    const size_t a = lo[i], b = std::min(a + 1, tl.samples.size() - 1);
    return (1 - frac[i]) * get(tl.samples[a]) + frac[i] * get(tl.samples[b]);
  }
};

/// Layer 1's signals of one block that the paths carry.
struct TransferInputs {
  const BlockTimeline& timeline;
  const std::vector<double>* tex[2];       // rolling-texture force under each wheel, N
  const std::vector<double>* mesh[2];      // drivetrain gear-mesh force of each wheel, N
  const std::vector<double>& bump_hf;      // bumper contact force above the rigid band, fwd, N
  const std::vector<double>& bump_up_hf;   // the same, up
  const std::vector<double>& axle_mallet;  // mallet force on the axle, N
  const std::vector<double>& gust;         // wind-noise level
  const std::vector<std::array<double, 3>>& gravity;  // gravity in V, g
  const DelayStream* air_src;                         // kNumAirSources source sound streams
};

/// Constants of the paths.
struct TransferParams {
  const scenarios::ProprioSpec* pm;
  double iso, cross;  // suspension isolation, bumper-to-chassis cross-coupling (linear)
};

/// The air paths, structural modes, wind and block buffers (B samples) of every mount. The
/// mallets' knocks sound from their mounts (`mallets`: the first on an axle mount, the first on
/// any other).
void InitMountPaths(const scenarios::VehicleSpec& veh, const scenarios::ProprioSpec& pm,
                    const std::vector<scenarios::MalletSpec>& mallets, double fm, uint64_t seed,
                    size_t B, std::vector<MountState>* mounts);

/// Shape of the n-th (1 or 2) bending mode of a clamped-free beam at xi = height / length in
/// [0, 1] (Euler-Bernoulli; Blevins 1979, Table 8-1), 2 at the free end.
double CantileverShape(int n, double xi);
/// The response at height xi of a cantilever's mode n (1 or 2) to base acceleration, relative to
/// mode 1's at the free end: participation factor x shape.
double CantileverResponse(int n, double xi);
/// Shape of the k-th (1-based) bending mode of a beam of length w simply supported at both ends,
/// at y (centre 0), scaled by sqrt(2) so that its mean square along the beam is 1.
double BeamShape(int k, double y, double w);
/// Strasberg's third-octave wind-noise level (dB re 20 uPa) of a screened microphone of screen
/// diameter d at wind speed v and frequency f: 40 log v - 23 log(f d / v) + 15.
double StrasbergThirdOctaveDb(double v, double d, double f);
/// The filters (into `secs`) and gain turning unit-variance white noise at fm into wind noise
/// with Strasberg's spectrum at speed v (flat below f d / v = 0.1, falling as a 2nd-order
/// low-pass beyond 5); gain 0 when v is below 0.05 m/s.
double DesignWindNoise(double fm, double v, double d, std::vector<core::dsp::Biquad>* secs);
/// Rigid-body acceleration (V frame, m/s^2) at mount m's site at one state sample:
/// a_o + alpha x r + omega x (omega x r), with a_o the chassis origin's or the axle's.
std::array<double, 3> SiteAcceleration(const sim::StateSample& s, const MountState& m);

/// Mount m's signals of the block's n samples (m->a, m->grav for solid, m->p for air sensors).
void TransferBlock(const TransferInputs& in, const TransferParams& tp, size_t n, MountState* mp);
/// The same, sample by sample with every filter stepped per sample (the reference path,
/// proprio_reference.cc): the same values.
void TransferBlockReference(const TransferInputs& in, const TransferParams& tp, size_t n,
                            MountState* mp);

}  // namespace lagr::sensors::proprio
