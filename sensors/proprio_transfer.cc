#include "sensors/proprio_transfer.h"

#include <cmath>

namespace lagr::sensors::proprio {
namespace {
namespace dsp = core::dsp;
using core::Rng;
using scenarios::TerrainClass;
constexpr double kG = 9.81;
const double kSqrt12 = std::sqrt(12.0);
}  // namespace

void InitMountPaths(const scenarios::VehicleSpec& veh, const scenarios::ProprioSpec& pm, double fm,
                    uint64_t seed, size_t B, std::vector<MountState>* mounts) {
  // Air paths and structural filters per mount.
  const double hb = 0.5 * (veh.bumper_z_m[0] + veh.bumper_z_m[1]);
  const scenarios::Vec3 src_pos[kNumAirSources] = {{0, veh.wheel_track_m / 2, 0.01},
                                                   {0, -veh.wheel_track_m / 2, 0.01},
                                                   {veh.bumper_front_x_m, 0, hb},
                                                   {-0.05, 0.22, 0.22},
                                                   {-0.05, -0.22, 0.22},
                                                   {0.36, 0, 0.26},
                                                   {0.0, 0.24, 0.195}};
  for (size_t i = 0; i < veh.mounts.size(); ++i) {
    for (auto& m : *mounts) {
      if (m.name != veh.mounts[i].name) continue;
      for (int s = 0; s < kNumAirSources; ++s) {
        const auto& q = src_pos[s];
        const double dx = m.pos[0] - q[0], dy = m.pos[1] - q[1];
        const double r =
            std::max(0.05, std::sqrt(dx * dx + dy * dy + (m.pos[2] - q[2]) * (m.pos[2] - q[2])));
        const double ri = std::sqrt(dx * dx + dy * dy + (m.pos[2] + q[2]) * (m.pos[2] + q[2]));
        m.air.push_back({1.0 / r, r / pm.air.speed_of_sound_mps * fm, 1.0 / ri,
                         ri / pm.air.speed_of_sound_mps * fm});
      }
      const auto& st = pm.structure;
      m.panel =
          dsp::ModalBank(fm, st.bumper_mode_hz, st.mode_spacing_hz, st.modes, st.loss_factor, 1.0);
      m.mast =
          dsp::ModalBank(fm, st.mast_mode_hz, st.mast_mode_hz * 2.7, 2, st.mast_loss_factor, 1.0);
      for (auto& c : m.rigid_lp2) c.AddButterworthLowPass(fm, 150.0, 2);
      m.wind_rng = Rng(seed, "proprio.wind." + m.name);
      m.wind_lp.AddButterworthLowPass(fm, pm.air.wind_corner_hz, 2);
      {
        const double z0 = pm.air.roughness_length_m;
        const double prof = std::log(std::max(m.pos[2], 2 * z0) / z0) /
                            std::log(std::max(pm.air.wind_ref_height_m, 2 * z0) / z0);
        m.wind_height_gain = prof * prof;
      }
      for (auto& a : m.a) a.assign(B, 0.0);
      for (auto& g : m.grav) g.assign(B, 0.0);
      m.p.assign(B, 0.0);
    }
  }
}

void TransferBlock(const TransferInputs& in, const TransferParams& tp, size_t n, MountState* mp) {
  MountState& m = *mp;
  const scenarios::ProprioSpec& pm = *tp.pm;
  const auto& st = pm.structure;
  const double iso = tp.iso, cross = tp.cross, wind_gain = tp.wind_gain;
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
  auto LerpAt = [&](size_t i, auto&& get) { return in.timeline.Lerp(i, get); };
  const bool any_air = m.any_air, any_solid = m.any_solid;
  for (size_t i = 0; i < n; ++i) {
    if (any_solid) {
      // Rigid-body specific force from MuJoCo (V frame, g), smoothed above 150 Hz.
      double rigid[3];
      for (int k = 0; k < 3; ++k)
        rigid[k] = LerpAt(i,
                          [&](const sim::StateSample& x) {
                            return m.axle ? x.acc_axle[m.side][k] : x.acc_v[k];
                          }) /
                   kG;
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
      const double ch_up =
          iso * (wheel[0].tex[i] + wheel[1].tex[i] + 0.5 * (wheel[0].mesh[i] + wheel[1].mesh[i])) /
          (st.unsprung_mass_kg * kG);
      const double bumper_direct = bump_hf[i] / (st.bumper_mass_kg * kG);
      if (m.structure == "axle") {
        a[0] = axle_fwd + cross * bumper_direct * 0.6;
        a[1] = axle_lat;
        a[2] = axle_up + cross * bumper_direct * 0.3 + axle_mallet[i] / (st.unsprung_mass_kg * kG);
      } else if (m.structure == "bumper") {
        // The bumper's panel modes ring under its own contact forces and the chassis vibration.
        const double ring = m.panel.Step(bumper_direct + 0.5 * ch_up);
        a[0] = bumper_direct + 3.0 * ring;
        a[1] = 0.2 * ring + 0.1 * ch_up;
        a[2] = 0.5 * bump_up_hf[i] / (st.bumper_mass_kg * kG) + ch_up + 1.5 * ring;
      } else if (m.structure == "mast") {
        const double sway = m.mast.Step(ch_up + 0.2 * bumper_direct * cross);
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
      m.p[i] = p + wind_gain * m.wind_height_gain * gust[i] *
                       m.wind_lp.Step(kSqrt12 * (m.wind_rng.Uniform() - 0.5));
    }
  }
}

}  // namespace lagr::sensors::proprio
