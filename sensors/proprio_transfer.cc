#include "sensors/proprio_transfer.h"

#include <cmath>
#include <complex>
#include <cstdint>

namespace lagr::sensors::proprio {
namespace {
namespace dsp = core::dsp;
using core::Rng;
using scenarios::TerrainClass;
constexpr double kG = 9.81;
const double kSqrt12 = std::sqrt(12.0);
constexpr double kPi = 3.14159265358979323846;

// Clamped-free beam: beta_n L and sigma_n of its first two modes (Blevins 1979, Table 8-1).
constexpr double kCantBeta[2] = {1.87510407, 4.69409113};
constexpr double kCantSigma[2] = {0.734095514, 1.018467319};

// Participation factor of cantilever mode n under base acceleration: int(phi) / int(phi^2).
double CantileverParticipation(int n) {
  double s1 = 0, s2 = 0;
  const int steps = 400;  // Simpson over [0, 1]
  for (int i = 0; i <= steps; ++i) {
    const double w = (i == 0 || i == steps) ? 1 : (i % 2 ? 4 : 2);
    const double phi = CantileverShape(n, static_cast<double>(i) / steps);
    s1 += w * phi, s2 += w * phi * phi;
  }
  return s1 / s2;
}

// Structure-borne spreading from each front axle's attachment (0, +-track/2, wheel radius) to
// point p: amplitude ~ (r0 / r)^1/2 beyond the reference distance r0.
void ChassisSpreading(const scenarios::VehicleSpec& veh, double r0, const scenarios::Vec3& p,
                      double w[2]) {
  for (int s = 0; s < 2; ++s) {
    const double y = (s == 0 ? 1 : -1) * veh.wheel_track_m / 2;
    const double d = std::hypot(p[0], p[1] - y, p[2] - veh.wheel_radius_m);
    w[s] = std::min(1.0, std::sqrt(r0 / std::max(d, 1e-6)));
  }
}

// Position-dependent structural filters of one mount: the bumper's beam shapes across its width,
// the mast's cantilever shapes along its height, the chassis spreading and the lever arm.
void InitStructure(const scenarios::VehicleSpec& veh, const scenarios::StructureSpec& st, double fm,
                   MountState* mp) {
  MountState& m = *mp;
  m.panel =
      dsp::ModalBank(fm, st.bumper_mode_hz, st.mode_spacing_hz, st.modes, st.loss_factor, 1.0);
  std::vector<double> shape(m.panel.size());
  for (size_t k = 0; k < shape.size(); ++k)
    shape[k] = BeamShape(static_cast<int>(k) + 1, m.pos[1], veh.bumper_width_m);
  m.panel.ScaleModes(shape);
  const double f2 = st.mast_mode_hz * std::pow(kCantBeta[1] / kCantBeta[0], 2);
  m.mast[0] = dsp::ModalBank(fm, st.mast_mode_hz, 0, 1, st.mast_loss_factor, 1.0);
  m.mast[1] = dsp::ModalBank(fm, f2, 0, 1, st.mast_loss_factor, 1.0);
  const double z0 = veh.chassis_z_m[1];
  const double xi = std::clamp((m.pos[2] - z0) / std::max(1e-6, veh.mast_height_m - z0), 0.0, 1.0);
  for (int n = 0; n < 2; ++n)
    m.mast_shape[n] = m.structure == "mast" ? CantileverResponse(n + 1, xi) : 0.0;
  // A mast carries the chassis vibration at its base; every other structure at the site.
  const scenarios::Vec3 at = m.structure == "mast" ? scenarios::Vec3{veh.mast_x_m, 0, z0} : m.pos;
  ChassisSpreading(veh, st.chassis_ref_distance_m, at, m.chassis_w);
  m.lever = m.pos;
  if (m.axle) {
    m.lever[1] -= (m.side == 0 ? 1 : -1) * veh.wheel_track_m / 2;
    m.lever[2] -= veh.wheel_radius_m;
  }
}
}  // namespace

double CantileverShape(int n, double xi) {
  const double b = kCantBeta[n - 1] * xi, sg = kCantSigma[n - 1];
  return std::cosh(b) - std::cos(b) - sg * (std::sinh(b) - std::sin(b));
}

double CantileverResponse(int n, double xi) {
  static const double g1 = CantileverParticipation(1) * CantileverShape(1, 1.0);
  return CantileverParticipation(n) * CantileverShape(n, xi) / g1;
}

double BeamShape(int k, double y, double w) {
  const double u = std::clamp(y / w + 0.5, 0.0, 1.0);
  return std::sqrt(2.0) * std::sin(k * kPi * u);
}

double StrasbergThirdOctaveDb(double v, double d, double f) {
  return 40 * std::log10(v) - 23 * std::log10(f * d / v) + 15;
}

namespace {
// |H| of a biquad at f Hz (sampled at fs).
double Magnitude(const dsp::Biquad& b, double f, double fs) {
  const std::complex<double> z1 = std::polar(1.0, -2 * kPi * f / fs), z2 = z1 * z1;
  return std::abs((b.b0 + b.b1 * z1 + b.b2 * z2) / (1.0 + b.a1 * z1 + b.a2 * z2));
}
// The first-order section (s + wz) / (s + wp) by the bilinear transform.
dsp::Biquad Shelf1(double fs, double fz, double fp) {
  const double k = 2 * fs, wz = 2 * kPi * fz, wp = 2 * kPi * fp;
  dsp::Biquad b;
  b.b0 = (k + wz) / (k + wp), b.b1 = (wz - k) / (k + wp), b.a1 = (wp - k) / (k + wp);
  return b;
}
}  // namespace

double DesignWindNoise(double fm, double v, double d, std::vector<dsp::Biquad>* secs) {
  secs->clear();
  if (v < 0.05) return 0.0;
  // Third-octave level falling 23 dB/decade: a band power ~ f^-2.3, a PSD ~ f^-3.3, an
  // amplitude ~ f^-1.65. One pole (-1) and pole-zero pairs a quarter decade apart, each falling
  // over 0.65 of its interval (-0.65 on average), from f_lo = 0.1 v / d; beyond 5 v / d
  // (the end of Strasberg's fit) a 2nd-order low-pass.
  const double f_lo = 0.1 * v / d, f_hi = 5 * v / d, q = std::pow(10.0, 0.25);
  const double fp0 = std::min(0.4 * fm, f_lo / 2);
  secs->push_back(dsp::Biquad::LowPass1(fm, fp0));
  for (double fp = fp0; fp < 2 * f_hi && fp * std::pow(q, 0.65) < 0.4 * fm; fp *= q)
    secs->push_back(Shelf1(fm, fp * std::pow(q, 0.65), fp));
  secs->push_back(dsp::Biquad::LowPass(fm, std::min(0.4 * fm, f_hi), std::sqrt(0.5)));
  // Level at f d / v = 1: the PSD of the third-octave band around f_ref.
  const double f_ref = v / d;
  const double psd = std::pow(20e-6, 2) * std::pow(10.0, StrasbergThirdOctaveDb(v, d, f_ref) / 10) /
                     ((std::pow(2.0, 1.0 / 6) - std::pow(2.0, -1.0 / 6)) * f_ref);
  double h = 1;
  for (const auto& b : *secs) h *= Magnitude(b, f_ref, fm);
  // Unit-variance white noise has a one-sided PSD of 2 / fm.
  return std::sqrt(psd * fm / 2) / h;
}

std::array<double, 3> SiteAcceleration(const sim::StateSample& s, const MountState& m) {
  const float* a0 = m.axle ? s.acc_axle[m.side] : s.acc_v;
  const float* w = s.omega_v;
  const float* al = s.alpha_v;
  const auto& r = m.lever;
  const double wr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                        w[0] * r[1] - w[1] * r[0]};
  return {a0[0] + (al[1] * r[2] - al[2] * r[1]) + (w[1] * wr[2] - w[2] * wr[1]),
          a0[1] + (al[2] * r[0] - al[0] * r[2]) + (w[2] * wr[0] - w[0] * wr[2]),
          a0[2] + (al[0] * r[1] - al[1] * r[0]) + (w[0] * wr[1] - w[1] * wr[0])};
}

void InitMountPaths(const scenarios::VehicleSpec& veh, const scenarios::ProprioSpec& pm,
                    const std::vector<scenarios::MalletSpec>& mallets, double fm, uint64_t seed,
                    size_t B, std::vector<MountState>* mounts) {
  // Air paths and structural filters per mount.
  const double hb = 0.5 * (veh.bumper_z_m[0] + veh.bumper_z_m[1]);
  // The mallets' knocks: from the mount each first strikes (the bumper's and the left axle's
  // centre when none does).
  scenarios::Vec3 mallet_pos[2] = {{veh.bumper_front_x_m, 0, hb},
                                   {0, veh.wheel_track_m / 2, veh.wheel_radius_m}};
  bool placed[2] = {false, false};
  for (const auto& ml : mallets)
    for (const auto& m : veh.mounts) {
      const int k = m.structure == "axle" ? 1 : 0;
      if (m.name != ml.site || placed[k]) continue;
      mallet_pos[k] = m.pos_m, placed[k] = true;
    }
  const scenarios::Vec3 src_pos[kNumAirSources] = {{0, veh.wheel_track_m / 2, 0.01},
                                                   {0, -veh.wheel_track_m / 2, 0.01},
                                                   {veh.bumper_front_x_m, 0, hb},
                                                   {-0.05, 0.22, 0.22},
                                                   {-0.05, -0.22, 0.22},
                                                   mallet_pos[0],
                                                   mallet_pos[1]};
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
      InitStructure(veh, pm.structure, fm, &m);
      m.kind = m.structure == "axle"     ? MountState::Kind::kAxle
               : m.structure == "bumper" ? MountState::Kind::kBumper
               : m.structure == "mast"   ? MountState::Kind::kMast
                                         : MountState::Kind::kOther;
      for (auto& c : m.rigid_lp2) c.AddButterworthLowPass(fm, 150.0, 2);
      m.wind_rng = Rng(seed, "proprio.wind." + m.name);
      {
        // The log wind profile at the mount's height, then Strasberg's spectrum at that speed.
        const double z0 = pm.air.roughness_length_m;
        const double prof = std::log(std::max(m.pos[2], 2 * z0) / z0) /
                            std::log(std::max(pm.air.wind_ref_height_m, 2 * z0) / z0);
        m.wind_gain =
            DesignWindNoise(fm, pm.air.wind_mps * prof, pm.air.screen_diameter_m, &m.wind_shape) *
            std::pow(10.0, pm.air.wind_screen_db / 20);
      }
      for (auto& a : m.a) a.assign(B, 0.0);
      for (auto& g : m.grav) g.assign(B, 0.0);
      m.p.assign(B, 0.0);
    }
  }
}

namespace {

// Per sample of the block, into the mount's scratch: the rigid-body acceleration at the site
// (V frame, g) in m.a, the chassis's vibration behind the suspension and the bumper's direct
// response (g).
void RigidAndChassis(const TransferInputs& in, const TransferParams& tp, size_t n, MountState& m) {
  const auto& st = tp.pm->structure;
  const auto& tex = in.tex;
  const auto& mesh = in.mesh;
  m.ch_up.resize(n), m.bumper_direct.resize(n);
  // The site's rigid-body acceleration at the two timeline steps around the sample, computed
  // once per step (many master samples fall between two steps).
  size_t site_lo = SIZE_MAX;
  std::array<double, 3> a0{}, a1{};
  for (size_t i = 0; i < n; ++i) {
    const size_t lo = in.timeline.lo[i];
    if (lo != site_lo) {
      const size_t hi = std::min(lo + 1, in.timeline.tl.samples.size() - 1);
      a0 = SiteAcceleration(in.timeline.tl.samples[lo], m);
      a1 = SiteAcceleration(in.timeline.tl.samples[hi], m);
      site_lo = lo;
    }
    const double f = in.timeline.frac[i];
    for (int k = 0; k < 3; ++k) m.a[k][i] = ((1 - f) * a0[k] + f * a1[k]) / kG;
    // Chassis: both axles behind the suspension's isolation, plus the bumper's forces.
    m.ch_up[i] = tp.iso *
                 (m.chassis_w[0] * ((*tex[0])[i] + 0.5 * (*mesh[0])[i]) +
                  m.chassis_w[1] * ((*tex[1])[i] + 0.5 * (*mesh[1])[i])) /
                 (st.unsprung_mass_kg * kG);
    m.bumper_direct[i] = in.bump_hf[i] / (st.bumper_mass_kg * kG);
  }
}

// The structure's modes over the block into m.modal: the bumper's panel ringing, or the mast's
// sway at the site.
void Modes(const TransferParams& tp, size_t n, MountState& m) {
  m.modal.assign(n, 0.0);
  m.drive.resize(n);
  if (m.kind == MountState::Kind::kBumper) {
    // The bumper's panel modes ring under its own contact forces and the chassis vibration.
    for (size_t i = 0; i < n; ++i) m.drive[i] = m.bumper_direct[i] + 0.5 * m.ch_up[i];
    m.panel.Run(m.drive.data(), m.modal.data(), n);
  } else if (m.kind == MountState::Kind::kMast) {
    // The mast's cantilever modes under its base's motion, in their shapes at the site.
    for (size_t i = 0; i < n; ++i) m.drive[i] = m.ch_up[i] + 0.2 * m.bumper_direct[i] * tp.cross;
    std::vector<double>& y1 = m.wind;  // scratch (a solid pass)
    y1.assign(n, 0.0);
    m.mast[0].Run(m.drive.data(), m.modal.data(), n);
    m.mast[1].Run(m.drive.data(), y1.data(), n);
    for (size_t i = 0; i < n; ++i)
      m.modal[i] = m.mast_shape[0] * m.modal[i] + m.mast_shape[1] * y1[i];
  }
}

// Solid mounts: 3-axis acceleration (m.a) and its static gravity part (m.grav), g.
void SolidBlock(const TransferInputs& in, const TransferParams& tp, size_t n, MountState& m) {
  const auto& st = tp.pm->structure;
  const double cross = tp.cross;
  const auto& axle_mallet = in.axle_mallet;
  RigidAndChassis(in, tp, n, m);
  // Smoothed above 150 Hz.
  dsp::Chain::Run3(m.rigid_lp2, {m.a[0].data(), m.a[1].data(), m.a[2].data()}, n);
  Modes(tp, n, m);
  const int w = m.side;
  for (size_t i = 0; i < n; ++i) {
    // Gravity seen by an accelerometer at rest: +1 g along V's up, tilted by roll/pitch.
    const double* grav = in.gravity[i].data();
    const double tex = (*in.tex[w])[i], tex_other = (*in.tex[1 - w])[i];
    const double mesh = (*in.mesh[w])[i];
    const double ch_up = m.ch_up[i], bumper_direct = m.bumper_direct[i];
    double a[3] = {0, 0, 0};
    if (m.kind == MountState::Kind::kAxle) {
      // Direct response of the unsprung axle to the tyre and drivetrain forces.
      const double axle_up = (tex + 0.5 * mesh) / (st.unsprung_mass_kg * kG);
      const double axle_fwd = (0.25 * tex + 0.5 * mesh) / (st.unsprung_mass_kg * kG);
      const double axle_lat = 0.15 * (tex_other + 0.3 * mesh) / (st.unsprung_mass_kg * kG);
      a[0] = axle_fwd + cross * bumper_direct * 0.6;
      a[1] = axle_lat;
      a[2] = axle_up + cross * bumper_direct * 0.3 + axle_mallet[i] / (st.unsprung_mass_kg * kG);
    } else if (m.kind == MountState::Kind::kBumper) {
      const double ring = m.modal[i];
      a[0] = bumper_direct + 3.0 * ring;
      a[1] = 0.2 * ring + 0.1 * ch_up;
      a[2] = 0.5 * in.bump_up_hf[i] / (st.bumper_mass_kg * kG) + ch_up + 1.5 * ring;
    } else if (m.kind == MountState::Kind::kMast) {
      const double sway = m.modal[i];
      a[0] = 0.3 * ch_up + 2.0 * sway;
      a[1] = 1.2 * sway;
      a[2] = ch_up;
    } else {
      a[0] = 0.3 * ch_up + 0.5 * cross * bumper_direct;
      a[1] = 0.2 * ch_up;
      a[2] = ch_up;
    }
    for (int k = 0; k < 3; ++k) {
      m.a[k][i] = m.a[k][i] + grav[k] + a[k];
      m.grav[k][i] = grav[k];
    }
  }
}

// Air mounts: sound pressure (Pa) from every source, direct and ground-reflected, and wind noise.
void AirBlock(const TransferInputs& in, const TransferParams& tp, size_t n, MountState& m) {
  const auto& air = tp.pm->air;
  // Wind noise: white noise through Strasberg's filters, over the block.
  m.wind.resize(n);
  core::Rng rng = m.wind_rng;
  for (size_t i = 0; i < n; ++i) m.wind[i] = kSqrt12 * (rng.Uniform() - 0.5);
  m.wind_rng = rng;
  dsp::CascadeInPlace(m.wind_shape.data(), m.wind_shape.size(), m.wind.data(), n);
  // The ground's reflection under the robot per sample.
  std::vector<double>& refl = m.drive;  // scratch (after the solid pass)
  refl.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const bool hard =
        in.timeline.Near(i).contact[0].cls == static_cast<uint8_t>(TerrainClass::kPavement);
    refl[i] = hard ? air.ground_reflection_pavement : air.ground_reflection_grass;
  }
  // Source by source over the block, each sample's terms added in source order.
  double* p = m.p.data();
  std::fill(p, p + n, 0.0);
  for (int src = 0; src < kNumAirSources; ++src) {
    const AirPath& ap = m.air[src];
    const DelayStream& d = in.air_src[src];
    for (size_t i = 0; i < n; ++i)
      p[i] += ap.gain_direct * d.Delayed(i, ap.delay_direct) +
              refl[i] * ap.gain_image * d.Delayed(i, ap.delay_image);
  }
  for (size_t i = 0; i < n; ++i) p[i] = p[i] + m.wind_gain * in.gust[i] * m.wind[i];
}

}  // namespace

void TransferBlock(const TransferInputs& in, const TransferParams& tp, size_t n, MountState* mp) {
  if (mp->any_solid) SolidBlock(in, tp, n, *mp);
  if (mp->any_air) AirBlock(in, tp, n, *mp);
}

}  // namespace lagr::sensors::proprio
