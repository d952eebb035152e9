// The reference path of the proprioceptive synthesis (SynthesisOptions::Path::kReference): the
// transfer paths and transducers sample by sample, each filter stepped per sample, as they were
// before the fast path (proprio_transfer.cc, proprio_transducer.cc) computed the same values over
// blocks. Kept for the test that both give the same bytes and for the benchmark's before/after.
#include <algorithm>
#include <cmath>

#include "sensors/proprio_transducer.h"
#include "sensors/proprio_transfer.h"

namespace lagr::sensors::proprio {
namespace {
using scenarios::TerrainClass;
constexpr double kG = 9.81;
const double kSqrt12 = std::sqrt(12.0);
}  // namespace

void TransferBlockReference(const TransferInputs& in, const TransferParams& tp, size_t n,
                            MountState* mp) {
  MountState& m = *mp;
  const scenarios::ProprioSpec& pm = *tp.pm;
  const auto& st = pm.structure;
  const double iso = tp.iso, cross = tp.cross;
  const auto& gravity = in.gravity;
  const auto& bump_hf = in.bump_hf;
  const auto& bump_up_hf = in.bump_up_hf;
  const auto& axle_mallet = in.axle_mallet;
  const auto& gust = in.gust;
  const DelayStream* air_src = in.air_src;
  struct WheelView {
    const std::vector<double>& tex;
    const std::vector<double>& mesh;
  } wheel[2] = {{*in.tex[0], *in.mesh[0]}, {*in.tex[1], *in.mesh[1]}};
  auto NearAt = [&](size_t i) -> const sim::StateSample& { return in.timeline.Near(i); };
  const bool any_air = m.any_air, any_solid = m.any_solid;
  for (size_t i = 0; i < n; ++i) {
    if (any_solid) {
      // Rigid-body acceleration at the site from MuJoCo's body state (V frame, g), smoothed
      // above 150 Hz.
      double rigid[3];
      {
        const size_t lo = in.timeline.lo[i];
        const size_t hi = std::min(lo + 1, in.timeline.tl.samples.size() - 1);
        const double f = in.timeline.frac[i];
        const auto a0 = SiteAcceleration(in.timeline.tl.samples[lo], m);
        const auto a1 = SiteAcceleration(in.timeline.tl.samples[hi], m);
        for (int k = 0; k < 3; ++k) rigid[k] = ((1 - f) * a0[k] + f * a1[k]) / kG;
      }
      // Gravity seen by an accelerometer at rest: +1 g along V's up, tilted by roll/pitch.
      const double* grav = gravity[i].data();
      const int w = m.side;
      const double tex = wheel[w].tex[i], tex_other = wheel[1 - w].tex[i];
      const double mesh = wheel[w].mesh[i];
      double a[3] = {0, 0, 0};
      // Direct response of the unsprung axle to the tyre and drivetrain forces.
      const double axle_up = (tex + 0.5 * mesh) / (st.unsprung_mass_kg * kG);
      const double axle_fwd = (0.25 * tex + 0.5 * mesh) / (st.unsprung_mass_kg * kG);
      const double axle_lat = 0.15 * (tex_other + 0.3 * mesh) / (st.unsprung_mass_kg * kG);
      // Chassis: both axles behind the suspension's isolation, plus the bumper's forces.
      const double ch_up = iso *
                           (m.chassis_w[0] * (wheel[0].tex[i] + 0.5 * wheel[0].mesh[i]) +
                            m.chassis_w[1] * (wheel[1].tex[i] + 0.5 * wheel[1].mesh[i])) /
                           (st.unsprung_mass_kg * kG);
      const double bumper_direct = bump_hf[i] / (st.bumper_mass_kg * kG);
      if (m.kind == MountState::Kind::kAxle) {
        a[0] = axle_fwd + cross * bumper_direct * 0.6;
        a[1] = axle_lat;
        a[2] = axle_up + cross * bumper_direct * 0.3 + axle_mallet[i] / (st.unsprung_mass_kg * kG);
      } else if (m.kind == MountState::Kind::kBumper) {
        // The bumper's panel modes ring under its own contact forces and the chassis vibration.
        const double ring = m.panel.Step(bumper_direct + 0.5 * ch_up);
        a[0] = bumper_direct + 3.0 * ring;
        a[1] = 0.2 * ring + 0.1 * ch_up;
        a[2] = 0.5 * bump_up_hf[i] / (st.bumper_mass_kg * kG) + ch_up + 1.5 * ring;
      } else if (m.kind == MountState::Kind::kMast) {
        // The mast's cantilever modes under its base's motion, in their shapes at the site.
        const double base = ch_up + 0.2 * bumper_direct * cross;
        const double sway =
            m.mast_shape[0] * m.mast[0].Step(base) + m.mast_shape[1] * m.mast[1].Step(base);
        a[0] = 0.3 * ch_up + 2.0 * sway;
        a[1] = 1.2 * sway;
        a[2] = ch_up;
      } else {
        a[0] = 0.3 * ch_up + 0.5 * cross * bumper_direct;
        a[1] = 0.2 * ch_up;
        a[2] = ch_up;
      }
      for (int k = 0; k < 3; ++k) {
        m.a[k][i] = m.rigid_lp2[k].Step(rigid[k]) + grav[k] + a[k];
        m.grav[k][i] = grav[k];
      }
    }
    if (any_air) {
      double p = 0;
      const sim::StateSample& s = NearAt(i);
      const bool hard = s.contact[0].cls == static_cast<uint8_t>(TerrainClass::kPavement);
      const double refl = hard ? pm.air.ground_reflection_pavement : pm.air.ground_reflection_grass;
      for (int src = 0; src < kNumAirSources; ++src) {
        const AirPath& ap = m.air[src];
        p += ap.gain_direct * air_src[src].Delayed(i, ap.delay_direct) +
             refl * ap.gain_image * air_src[src].Delayed(i, ap.delay_image);
      }
      double wn = kSqrt12 * (m.wind_rng.Uniform() - 0.5);
      for (auto& b : m.wind_shape) wn = b.Step(wn);
      m.p[i] = p + m.wind_gain * gust[i] * wn;
    }
  }
}

void TransduceBlockReference(SensorState& s, const std::vector<double> (&a)[3],
                             const std::vector<double> (&grav)[3], const std::vector<double>& p,
                             int64_t j0, size_t n, bool last, double t0, double fm) {
  // Conditioned signal at the master rate.
  const size_t old = s.hist.size();
  s.hist.resize(old + n);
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
    x += s.noise_rms * kSqrt12 * (s.noise.Uniform() - 0.5);
    s.hist[old + i] = static_cast<float>(s.gain * s.chain.Step(x));
  }
  // Output samples whose kernel lies within the conditioned history.
  const double rate = s.board->rate_hz, d = 1 + s.board->clock_drift_ppm * 1e-6;
  const int64_t have_end = j0 + static_cast<int64_t>(n);
  std::vector<float> out;
  while (s.next_k < s.total_k) {
    const double t = (s.next_k / rate - s.board->clock_offset_s) / d;
    const double pos = (t - t0) * fm;
    if (!last && pos + s.interp->reach() + 1 >= static_cast<double>(have_end)) break;
    double y = s.interp->At(s.hist.data(), static_cast<long>(s.hist.size()), pos - s.hist_start);
    if (std::abs(y) >= s.range) {
      ++s.stats.clipped;
      y = y > 0 ? s.range : -s.range;
    }
    // Quantise with a triangular dither of one LSB.
    const double u1 = s.dither.Uniform(), u2 = s.dither.Uniform();
    y = s.lsb * std::round(y / s.lsb + (u1 - u2));
    y = std::clamp(y, -s.range, s.range) / s.range;
    s.sum_sq += y * y;
    out.push_back(static_cast<float>(y));
    ++s.next_k;
  }
  s.out->Write(out);
  s.stats.samples += static_cast<int64_t>(out.size());
  // Drop history no output will need again.
  const double t_next = (s.next_k / rate - s.board->clock_offset_s) / d;
  const int64_t need = static_cast<int64_t>(std::floor((t_next - t0) * fm)) - s.interp->reach() - 2;
  if (need > s.hist_start) {
    const size_t drop = static_cast<size_t>(
        std::min<int64_t>(need - s.hist_start, static_cast<int64_t>(s.hist.size())));
    s.hist.erase(s.hist.begin(), s.hist.begin() + static_cast<long>(drop));
    s.hist_start += static_cast<int64_t>(drop);
  }
}

}  // namespace lagr::sensors::proprio
