#include "sensors/proprio_excitation.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/dsp.h"
#include "core/rng.h"

namespace lagr::sensors::proprio {
namespace {
namespace dsp = core::dsp;

using core::Rng;
using scenarios::TerrainClass;
constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;
const double kSqrt12 = std::sqrt(12.0);

double Db(double db) { return std::pow(10.0, db / 20.0); }

/// A decaying sinusoid: one texture, contact or snap event.
struct Ring {
  double re, im, cr, ci, decay;  // phasor, its per-sample rotation and decay
  double amp;
  int64_t start;
};

/// Active decaying events, rendered into a block.
class RingBank {
 public:
  void Add(int64_t at, double amp, double freq, double decay_s, double fs) {
    const double w = 2 * kPi * freq / fs;
    rings_.push_back(
        {1.0, 0.0, std::cos(w), std::sin(w), std::exp(-1.0 / (decay_s * fs)), amp, at});
  }
  /// Adds the events' output over master samples [j0, j0 + n) to out.
  void Render(int64_t j0, size_t n, double* out) {
    size_t keep = 0;
    for (auto& r : rings_) {
      for (size_t i = 0; i < n; ++i) {
        if (j0 + static_cast<int64_t>(i) < r.start) continue;
        out[i] += r.amp * r.im;
        const double re = r.re * r.cr - r.im * r.ci, im = r.re * r.ci + r.im * r.cr;
        r.re = re * r.decay, r.im = im * r.decay;
      }
      if (std::abs(r.re) + std::abs(r.im) > 1e-4) rings_[keep++] = r;
    }
    rings_.resize(keep);
  }

 private:
  std::vector<Ring> rings_;
};

/// A half-sine force pulse (mallet bang).
double HalfSine(double t, double width) {
  return (t >= 0 && t < width) ? std::sin(kPi * t / width) : 0.0;
}

/// Band-limited noise source with a per-sample gain.
class BandNoise {
 public:
  BandNoise(double fs, double lo, double hi, Rng rng) : rng_(rng) {
    hp_.AddButterworthHighPass(fs, lo, 2);
    lp_.AddButterworthLowPass(fs, std::min(hi, 0.45 * fs), 2);
    // Normalise to unit rms for white input: bandwidth over Nyquist.
    norm_ = 1.0 / std::sqrt(std::max(1e-6, (std::min(hi, 0.45 * fs) - lo) / (fs / 2)));
  }
  double Step() { return norm_ * lp_.Step(hp_.Step(std::sqrt(12.0) * (rng_.Uniform() - 0.5))); }

 private:
  Rng rng_;
  dsp::Chain hp_, lp_;
  double norm_;
};

}  // namespace

// Every source's state, carried from block to block. Members are initialised in declaration
// order from the scenario; Init() does what is not an initialiser.
struct Excitation::State {
  State(const scenarios::Scenario& sc_in, const sim::Timeline& tl_in, double fm_in, double t0_in,
        size_t B_in)
      : sc(sc_in), tl(tl_in), fm(fm_in), t0(t0_in), B(B_in) {
    Init();
  }
  void Init();
  const sim::StateSample& NearAt(size_t i) const { return bt->Near(i); }
  int WheelClass(size_t i, int w) const {
    const uint8_t c = NearAt(i).contact[w].cls;
    return c <= 2 ? c : 0;
  }
  template <class F>
  double LerpAt(size_t i, F&& get) const {
    return bt->Lerp(i, get);
  }
  void Events(int64_t j0, size_t n);
  void Wheel(int w, int64_t j0, size_t n);
  void Bumper(int64_t j0, size_t n, const std::vector<double>& t_block);
  void Finish(int64_t j0, size_t n);

  const scenarios::Scenario& sc;
  const sim::Timeline& tl;
  const double fm, t0;
  const size_t B;
  const scenarios::ProprioSpec& pm = sc.proprio;
  const uint64_t seed = sc.seed;
  const double r = sc.vehicle.wheel_radius_m;
  const BlockTimeline* bt = nullptr;  // this block's
  const scenarios::StructureSpec& st = pm.structure;
  const double iso = Db(st.isolation_db), cross = Db(st.cross_db);
  const double rough = sc.locale.terrain.roughness_scale, moist = sc.locale.terrain.moisture;
  struct WheelSrc {
    Rng noise{0, "unused"}, events{0, "unused"};
    dsp::Chain cushion[3];
    double state[3] = {0, 0, 0};
    double weight[3] = {1, 0, 0};
    double cached_v[3] = {-1, -1, -1}, cached_a[3] = {0, 0, 0}, cached_norm[3] = {1, 1, 1};
    double patch = 0, patch_s = 0;     // slowly varying texture level along the track (unit normal)
    double patch_gain[3] = {1, 1, 1};  // Db(patchiness_db * patch) per class
    double patch_gain_of = std::nan("");  // the patch level patch_gain was computed for
    Rng patch_rng{0, "unused"};
    double next_joint_s = 0;
    RingBank rings;
    std::vector<double> tex, mesh, motor;
    std::vector<uint8_t> cls;  // ground class under the wheel per sample, from the scene
  } wheel[2];
  RingBank bumper_rings, bumper_air_rings, mallet_air_bumper, mallet_air_axle;
  struct Mallet {
    double t, force_n, width_s;
    std::array<double, 3> dir;  // unit, in V
    bool axle;                  // struck on an axle mount (else through the bumper's path)
  };
  std::vector<Mallet> mallets;  // the timeline's mallet events
  // True when mallet event `e` struck a mount on the axle structure.
  bool AtAxle(const sim::Event& e) const {
    for (const auto& m : sc.vehicle.mounts)
      if (m.name == e.detail) return m.structure == "axle";
    return false;
  }
  std::vector<std::pair<double, double>> impacts;  // trunk impacts: time, peak force (N)
  dsp::Chain bump_hp_fwd, bump_hp_up;              // contact forces above the rigid-body band
  Rng veg_rng{seed, "proprio.vegetation_events"};
  BandNoise scrape_noise[3] = {
      BandNoise(fm, pm.veg_soft.scrape_hz[0], pm.veg_soft.scrape_hz[1],
                Rng(seed, "proprio.scrape", 0)),
      BandNoise(fm, pm.bramble.scrape_hz[0], pm.bramble.scrape_hz[1],
                Rng(seed, "proprio.scrape", 1)),
      BandNoise(fm, pm.bush.scrape_hz[0], pm.bush.scrape_hz[1], Rng(seed, "proprio.scrape", 2))};
  BandNoise rustle_air[3] = {
      BandNoise(fm, pm.veg_soft.scrape_hz[0], pm.veg_soft.scrape_hz[1],
                Rng(seed, "proprio.rustle", 0)),
      BandNoise(fm, pm.bramble.scrape_hz[0], pm.bramble.scrape_hz[1],
                Rng(seed, "proprio.rustle", 1)),
      BandNoise(fm, pm.bush.scrape_hz[0], pm.bush.scrape_hz[1], Rng(seed, "proprio.rustle", 2))};
  const scenarios::VegetationSoundSpec& veg_spec(int cls) const {
    return cls == static_cast<int>(TerrainClass::kVegSoft) ? pm.veg_soft
           : cls == static_cast<int>(TerrainClass::kBush)  ? pm.bush
                                                           : pm.bramble;
  }
  static int veg_slot(int cls) {
    return cls == static_cast<int>(TerrainClass::kVegSoft) ? 0
           : cls == static_cast<int>(TerrainClass::kBush)  ? 2
                                                           : 1;
  }
  // Ambient: pink noise (Voss-McCartney-like sum of octave-held values, then smoothed).
  Rng amb_rng{seed, "proprio.ambient"};
  dsp::Chain amb_shape;
  const double amb_gain = pm.air.ambient_pa / std::sqrt(400.0 * kPi / 2 / (fm / 2));
  // Gusts: the wind-noise level wanders in time, the same gust at every microphone.
  Rng gust_rng{seed, "proprio.wind_gusts"};
  double gust_z = gust_rng.Normal();
  const double gust_rho = std::exp(-64.0 / (pm.air.gust_s * fm)),
               gust_q = std::sqrt(1 - gust_rho * gust_rho);
  std::vector<double> gust = std::vector<double>(B, 1.0);
  // Motor brush noise, one stream per motor.
  BandNoise motor_noise[2] = {
      BandNoise(fm, pm.drivetrain.brush_noise_hz[0], pm.drivetrain.brush_noise_hz[1],
                Rng(seed, "proprio.motor_noise", 0)),
      BandNoise(fm, pm.drivetrain.brush_noise_hz[0], pm.drivetrain.brush_noise_hz[1],
                Rng(seed, "proprio.motor_noise", 1))};
  // The leafy outer shoots of bramble.
  BandNoise leafy_force{fm, pm.veg_soft.scrape_hz[0], pm.veg_soft.scrape_hz[1],
                        Rng(seed, "proprio.leafy", 0)};
  BandNoise leafy_air{fm, pm.veg_soft.scrape_hz[0], pm.veg_soft.scrape_hz[1],
                      Rng(seed, "proprio.leafy", 1)};
  Times times;
  // The block being made (Begin()).
  const std::vector<double>* t_block = nullptr;
  int64_t j0 = 0;
  size_t n = 0;
  // Timeline events in time order, consumed block by block.
  size_t ev_next = 0;
  std::vector<const sim::Event*> events;
  double prev_bumper = 0;
  DelayStream air_src[kNumAirSources] = {DelayStream(1024), DelayStream(1024), DelayStream(1024),
                                         DelayStream(1024), DelayStream(1024), DelayStream(1024),
                                         DelayStream(1024)};
  std::vector<double> bump_fwd = std::vector<double>(B), bump_up = std::vector<double>(B),
                      bump_hf = std::vector<double>(B), bump_up_hf = std::vector<double>(B),
                      axle_mallet = std::vector<double>(B);
  std::vector<std::array<double, 3>> gravity = std::vector<std::array<double, 3>>(B);
  std::vector<double> wheel_air[2];  // this block's wheel sound, Pa
  // Small-radiator efficiency of the wheels: a compact body radiates 6 dB/octave less below
  // ka = 1 (first-order high-pass at c / (2 pi a)).
  const double rad_hz = pm.air.rolling_radiator_m > 0
                            ? pm.air.speed_of_sound_mps / (2 * kPi * pm.air.rolling_radiator_m)
                            : 0.0;
  dsp::Biquad rolling_rad[2] = {dsp::Biquad::HighPass1(fm, std::max(rad_hz, 1.0)),
                                dsp::Biquad::HighPass1(fm, std::max(rad_hz, 1.0))};
};

void Excitation::State::Init() {
  for (int w = 0; w < 2; ++w) {
    wheel[w].noise = Rng(seed, "proprio.texture", w);
    wheel[w].patch_rng = Rng(seed, "proprio.texture_patches", w);
    wheel[w].patch = wheel[w].patch_rng.Normal();
    wheel[w].events = Rng(seed, "proprio.texture_events", w);
    for (int c = 0; c < 3; ++c) {
      const auto& tx = pm.Texture(c);
      if (tx.cushion_hz > 0) wheel[w].cushion[c].AddButterworthLowPass(fm, tx.cushion_hz, 2);
    }
    wheel[w].next_joint_s = pm.pavement.joint_spacing_m * wheel[w].events.Uniform(0.3, 1.0);
    wheel[w].tex.assign(B, 0.0);
    wheel[w].mesh.assign(B, 0.0);
    wheel[w].motor.assign(B, 0.0);
    wheel[w].cls.assign(B, 0);
  }
  for (const auto& e : tl.events) {
    if (e.kind == "mallet") mallets.push_back({e.t, e.value, e.width_s, e.direction, AtAxle(e)});
    // A half-sine of impulse J = m v over T peaks at pi J / (2 T).
    if (e.kind == "trunk_impact")
      impacts.push_back({e.t, kPi * st.impact_mass_kg * e.value / (2 * st.impact_contact_s)});
  }
  bump_hp_fwd.AddButterworthHighPass(fm, 30.0, 2);
  bump_hp_up.AddButterworthHighPass(fm, 30.0, 2);
  amb_shape.Add(dsp::Biquad::LowPass1(fm, 400.0));
  amb_shape.AddButterworthHighPass(fm, 30.0, 2);
  for (const auto& e : tl.events) events.push_back(&e);
}

// Events of this block.
void Excitation::State::Events(int64_t j0, size_t n) {
  const double tb1 = t0 + (j0 + static_cast<int64_t>(n)) / fm;
  while (ev_next < events.size() && events[ev_next]->t < tb1) {
    const sim::Event& e = *events[ev_next++];
    const int64_t at = static_cast<int64_t>(std::llround((e.t - t0) * fm));
    const auto cls = scenarios::ParseClass(e.detail);
    const int ci = cls ? static_cast<int>(*cls) : -1;
    if (e.kind == "stem_contact" && ci >= 0) {
      const auto& vs = veg_spec(ci);
      bumper_rings.Add(at, vs.contact_force_n * veg_rng.Uniform(0.5, 1.5),
                       veg_rng.Uniform(1500, 4000), 0.002, fm);
      bumper_air_rings.Add(at, vs.snap_air_pa * 0.3 * veg_rng.Uniform(0.3, 1.0),
                           veg_rng.Uniform(2000, 6000), 0.0015, fm);
    } else if ((e.kind == "stem_snap" || e.kind == "stem_override") && ci >= 0) {
      const auto& vs = veg_spec(ci);
      const double k = e.kind == "stem_snap" ? 1.0 : 0.4;
      bumper_rings.Add(at, k * vs.snap_force_n * std::exp(0.6 * veg_rng.Normal()),
                       veg_rng.Uniform(1200, 6000), 0.0015, fm);
      bumper_air_rings.Add(at, k * vs.snap_air_pa * std::exp(0.6 * veg_rng.Normal()),
                           veg_rng.Uniform(1500, 7000), 0.0012, fm);
    } else if (e.kind == "stem_entangle" && ci >= 0) {
      const auto& vs = veg_spec(ci);
      bumper_rings.Add(at, 0.5 * vs.snap_force_n, veg_rng.Uniform(300, 800), 0.02, fm);
    } else if (e.kind == "trunk_impact") {
      // The knock of the impact in the air (a wooden trunk and the bumper, low and short).
      const double peak = kPi * st.impact_mass_kg * e.value / (2 * st.impact_contact_s);
      bumper_air_rings.Add(at, st.impact_air_pa_per_n * peak, veg_rng.Uniform(400, 900), 0.008, fm);
    } else if (e.kind == "mallet") {
      // The force pulse is rendered below from its time; its knock in the air as a ring.
      // 2 Pa at 1 m for a 400 N blow.
      if (AtAxle(e))
        mallet_air_axle.Add(at, 0.005 * e.value, 650.0, 0.01, fm);
      else
        mallet_air_bumper.Add(at, 0.005 * e.value, 900.0, 0.01, fm);
    }
  }
}

// Per-sample sources under each wheel: rolling texture, its events, gear mesh and motor noise.
void Excitation::State::Wheel(int w, int64_t j0, size_t n) {
  wheel_air[w].assign(n, 0.0);
  auto& ws = wheel[w];
  std::vector<double> ev(n, 0.0);
  const double follow = 1.0 / (0.02 * fm);  // the class weights' step, once per block
  for (size_t i = 0; i < n; ++i) {
    const double omega = LerpAt(i, [&](const sim::StateSample& s) { return s.wheel_omega[w]; });
    const double angle = LerpAt(i, [&](const sim::StateSample& s) { return s.wheel_angle[w]; });
    const double torque = LerpAt(i, [&](const sim::StateSample& s) { return s.torque[w]; });
    // The ground class under the wheel: the scene's class map at the contact point of the
    // nearest physics step (sim/trial.cc), the same query the cameras and lidar see.
    const int cls = WheelClass(i, w);
    ws.cls[i] = static_cast<uint8_t>(cls);
    const double v = std::abs(omega) * r;
    const double speed_gain = v / 0.5;
    // Class weights follow the surface under the wheel within ~20 ms.
    for (int c = 0; c < 3; ++c) ws.weight[c] += ((c == cls ? 1.0 : 0.0) - ws.weight[c]) * follow;
    double tex = 0;
    const double white = kSqrt12 * (ws.noise.Uniform() - 0.5);
    // The texture level wanders along the track: a first-order process in distance, one step
    // per centimetre rolled.
    const double rolled = std::abs(angle) * r;
    while (rolled - ws.patch_s >= 0.01) {
      const double rho = std::exp(-0.01 / pm.Texture(cls).patch_length_m);
      ws.patch = rho * ws.patch + std::sqrt(1 - rho * rho) * ws.patch_rng.Normal();
      ws.patch_s += 0.01;
      ws.patch_gain_of = std::nan("");
    }
    // The level's gain per class, recomputed only when the level has moved.
    if (!(ws.patch_gain_of == ws.patch)) {
      for (int c = 0; c < 3; ++c) ws.patch_gain[c] = Db(pm.Texture(c).patchiness_db * ws.patch);
      ws.patch_gain_of = ws.patch;
    }
    for (int c = 0; c < 3; ++c) {
      if (ws.weight[c] < 1e-4 && c != cls) continue;
      const auto& tx = pm.Texture(c);
      if (std::abs(v - ws.cached_v[c]) > 0.002) {
        // The spatial corner moves with speed; recompute only when the speed has changed.
        const double fc = std::max(1.0, v * tx.corner_cycles_per_m);
        ws.cached_v[c] = v;
        ws.cached_a[c] = std::exp(-2 * kPi * fc / fm);
        // Unit rms for white input: one-pole variance (1-a)/(1+a).
        ws.cached_norm[c] = 1.0 / std::sqrt((1 - ws.cached_a[c]) / (1 + ws.cached_a[c]));
      }
      const double a = ws.cached_a[c];
      ws.state[c] = a * ws.state[c] + (1 - a) * white;
      double x = ws.state[c] * ws.cached_norm[c];
      if (!ws.cushion[c].empty()) x = ws.cushion[c].Step(x);
      tex += ws.weight[c] * tx.force_n * rough * speed_gain * x * ws.patch_gain[c];
    }
    // Texture events: crackle, grit; pavement joints.
    const double ds = v / fm;
    const double rate = pm.Texture(cls).event_rate_per_m *
                        (cls == 1 ? std::clamp(1.4 - 0.8 * moist, 0.2, 1.4) : 1.0);
    if (rate > 0 && ws.events.Uniform() < rate * ds) {
      const auto& tx = pm.Texture(cls);
      const double f =
          tx.event_hz[0] * std::pow(tx.event_hz[1] / tx.event_hz[0], ws.events.Uniform());
      ws.rings.Add(j0 + static_cast<int64_t>(i),
                   tx.event_force_n * std::exp(0.8 * ws.events.Normal()), f, tx.event_decay_s, fm);
    }
    const double s_rolled = std::abs(angle) * r;
    if (pm.pavement.joint_spacing_m > 0 && s_rolled >= ws.next_joint_s) {
      if (cls == 2)
        ws.rings.Add(j0 + static_cast<int64_t>(i), pm.pavement.joint_force_n, 650.0, 0.006, fm);
      ws.next_joint_s += pm.pavement.joint_spacing_m * ws.events.Uniform(0.6, 1.4);
    }
    ws.tex[i] = tex;
    ws.motor[i] = 0;
    // Gear mesh lines: the mesh phase follows the wheel angle through the gearbox.
    const double phi = pm.drivetrain.gear_teeth * pm.drivetrain.gear_ratio * angle;
    const double on = std::clamp(std::abs(omega) / 0.3, 0.0, 1.0);
    const double amp =
        on * (pm.drivetrain.mesh_force_n + pm.drivetrain.mesh_force_per_nm * std::abs(torque));
    if (amp > 0) {
      // Mesh fundamental with its 2nd and 3rd harmonics, modulated at the motor shaft rate.
      const double s1 = std::sin(phi), c1 = std::cos(phi);
      const double s2 = 2 * s1 * c1, s3 = s1 * (3 - 4 * s1 * s1);
      ws.mesh[i] = amp * (s1 + 0.6 * s2 + 0.3 * s3) *
                   (1 + 0.25 * std::sin(pm.drivetrain.gear_ratio * angle));
      if (pm.drivetrain.brush_noise_pa > 0)
        ws.motor[i] = pm.drivetrain.brush_noise_pa * std::min(1.5, speed_gain) * amp /
                      std::max(1e-3, pm.drivetrain.mesh_force_n) * motor_noise[w].Step();
    } else {
      ws.mesh[i] = 0;
    }
  }
  ws.rings.Render(j0, n, ev.data());
  for (size_t i = 0; i < n; ++i) {
    ws.tex[i] += ev[i];
    const double air = pm.Texture(ws.cls[i]).air_pa * ws.tex[i];
    wheel_air[w][i] = rad_hz > 0 ? rolling_rad[w].Step(air) : air;
  }
  // The wheel's and its motor's sound streams.
  double* wheel_src = air_src[w == 0 ? kAirWheelL : kAirWheelR].block();
  double* motor_src = air_src[w == 0 ? kAirMotorL : kAirMotorR].block();
  for (size_t i = 0; i < n; ++i) {
    wheel_src[i] = wheel_air[w][i];
    motor_src[i] = pm.drivetrain.motor_air_pa * ws.mesh[i] + ws.motor[i];
  }
}

void Excitation::State::Bumper(int64_t j0, size_t n, const std::vector<double>& t_block) {
  // Bumper: contact forces, scrape noise, events, mallet.
  for (size_t i = 0; i < n; ++i) {
    const double t = t_block[i];
    const sim::StateSample& s = NearAt(i);
    const double fb = LerpAt(i, [](const sim::StateSample& x) { return x.bumper_force_n; });
    const double v = std::abs(LerpAt(i, [](const sim::StateSample& x) { return x.v_forward; }));
    double scrape = 0, rustle = 0;
    if (s.veg_class != sim::kNoClass &&
        s.veg_class != static_cast<uint8_t>(TerrainClass::kTreeBig)) {
      const int slot = veg_slot(s.veg_class);
      const auto& vs = veg_spec(s.veg_class);
      const double stems = s.veg_class == static_cast<uint8_t>(TerrainClass::kBush)
                               ? fb / 40.0
                               : s.stems_bent + s.stems_scraping + 0.5 * s.stems_entangled;
      const double level = std::sqrt(std::max(0.0, stems)) * std::min(1.5, v / 0.5);
      if (vs.leafy_stems > 0 && stems > 0) {
        // Sparse first contact: the outer leafy shoots rustle like soft vegetation; the woody
        // canes take over as more stems load the bumper.
        const double wdy = stems / (stems + vs.leafy_stems);
        const double a = std::sqrt(1 - wdy), b = std::sqrt(wdy);
        scrape = level * (a * pm.veg_soft.scrape_force_n * leafy_force.Step() +
                          b * vs.scrape_force_n * scrape_noise[slot].Step());
        rustle = level * (a * pm.veg_soft.scrape_air_pa * leafy_air.Step() +
                          b * vs.scrape_air_pa * rustle_air[slot].Step());
      } else {
        scrape = vs.scrape_force_n * level * scrape_noise[slot].Step();
        rustle = vs.scrape_air_pa * level * rustle_air[slot].Step();
      }
      // Bushes: twigs crack as the compression force rises.
      const double rise = std::max(0.0, (fb - prev_bumper) * fm);
      if (vs.twig_rate_per_n_s > 0 && veg_rng.Uniform() < vs.twig_rate_per_n_s * rise / fm) {
        bumper_rings.Add(j0 + static_cast<int64_t>(i),
                         vs.snap_force_n * 0.5 * std::exp(0.5 * veg_rng.Normal()),
                         veg_rng.Uniform(1000, 5000), 0.002, fm);
        bumper_air_rings.Add(j0 + static_cast<int64_t>(i), vs.snap_air_pa * 0.5,
                             veg_rng.Uniform(1500, 6000), 0.0015, fm);
      }
    }
    prev_bumper = fb;
    // Mallet pulses (half-sines) at their mounts: the bumper's push-back is the blow's rearward
    // and downward parts, the axle's its downward part.
    double mallet_fwd = 0, mallet_up = 0, mallet_a = 0;
    for (const auto& ml : mallets) {
      const double f = ml.force_n * HalfSine(t - ml.t, ml.width_s);
      if (ml.axle) {
        mallet_a -= f * ml.dir[2];
      } else {
        mallet_fwd -= f * ml.dir[0];
        mallet_up -= f * ml.dir[2];
      }
    }
    // Trunk impacts: horizontal, along the bumper's forward axis.
    double impact = 0;
    for (const auto& [ti, fpk] : impacts) impact += fpk * HalfSine(t - ti, st.impact_contact_s);
    bump_fwd[i] = fb + scrape + mallet_fwd + impact;
    bump_up[i] = 0.35 * scrape + mallet_up;
    axle_mallet[i] = mallet_a;
    air_src[kAirBumper].block()[i] = rustle;
  }
}

// The rendered rings, the sound sources' streams, gravity in V and the wind gusts.
void Excitation::State::Finish(int64_t j0, size_t n) {
  {
    std::vector<double> rings(n, 0.0), air(n, 0.0);
    bumper_rings.Render(j0, n, rings.data());
    bumper_air_rings.Render(j0, n, air.data());
    mallet_air_bumper.Render(j0, n, air_src[kAirMalletBumper].block());
    mallet_air_axle.Render(j0, n, air_src[kAirMalletAxle].block());
    for (size_t i = 0; i < n; ++i) {
      bump_fwd[i] += rings[i];
      bump_up[i] += 0.4 * rings[i];
      air_src[kAirBumper].block()[i] += air[i];
      // The rigid-body part of the contact forces is in MuJoCo's motion already.
      bump_hf[i] = bump_hp_fwd.Step(bump_fwd[i]);
      bump_up_hf[i] = bump_hp_up.Step(bump_up[i]);
    }
  }
  // Gravity in V per sample (from the attitude of the nearest timeline step).
  {
    const sim::StateSample* last = nullptr;
    std::array<double, 3> g{0, 0, 1};
    for (size_t i = 0; i < n; ++i) {
      const sim::StateSample& s = NearAt(i);
      if (&s != last) {
        last = &s;
        const double cr = std::cos(s.roll), sr = std::sin(s.roll), cp = std::cos(s.pitch),
                     sp = std::sin(s.pitch);
        g = {-sp, sr * cp, cr * cp};
      }
      gravity[i] = g;
    }
  }

  for (size_t i = 0; i < n; i += 64) {
    gust_z = gust_rho * gust_z + gust_q * gust_rng.Normal();
    // Log-normal gusts around Strasberg's mean level: E[gv^2] = 1.
    const double a = pm.air.gust_db * std::log(10.0) / 20;
    const double gv = Db(pm.air.gust_db * gust_z) * std::exp(-a * a);
    for (size_t k = i; k < std::min(n, i + 64); ++k) gust[k] = gv;
  }
}

Excitation::Excitation(const scenarios::Scenario& sc, const sim::Timeline& tl, double fm, double t0,
                       size_t B)
    : s_(std::make_unique<State>(sc, tl, fm, t0, B)) {}

Excitation::~Excitation() = default;

void Excitation::Block(const BlockTimeline& bt, const std::vector<double>& t_block, int64_t j0,
                       size_t n) {
  Begin(bt, t_block, j0, n);
  Wheel(0);
  Wheel(1);
  Rest();
}

void Excitation::Begin(const BlockTimeline& bt, const std::vector<double>& t_block, int64_t j0,
                       size_t n) {
  State& s = *s_;
  s.bt = &bt;
  s.t_block = &t_block;
  s.j0 = j0;
  s.n = n;
}

void Excitation::Wheel(int w) {
  State& s = *s_;
  const double c0 = CpuNow();
  // The streams this task writes start the block here (not in Begin: in the task's time).
  s.air_src[w == 0 ? kAirWheelL : kAirWheelR].Begin(s.n);
  s.air_src[w == 0 ? kAirMotorL : kAirMotorR].Begin(s.n);
  s.Wheel(w, s.j0, s.n);
  s.times.wheels[w] += CpuNow() - c0;
}

void Excitation::Rest() {
  State& s = *s_;
  const double c0 = CpuNow();
  for (int src : {kAirBumper, kAirMalletBumper, kAirMalletAxle}) s.air_src[src].Begin(s.n);
  std::fill(s.bump_fwd.begin(), s.bump_fwd.end(), 0.0);
  std::fill(s.bump_up.begin(), s.bump_up.end(), 0.0);
  std::fill(s.bump_hf.begin(), s.bump_hf.end(), 0.0);
  std::fill(s.axle_mallet.begin(), s.axle_mallet.end(), 0.0);
  s.Events(s.j0, s.n);
  const double c1 = CpuNow();
  s.Bumper(s.j0, s.n, *s.t_block);
  const double c2 = CpuNow();
  s.Finish(s.j0, s.n);
  const double c3 = CpuNow();
  s.times.events += c1 - c0;
  s.times.bumper += c2 - c1;
  s.times.finish += c3 - c2;
}

const Excitation::Times& Excitation::times() const { return s_->times; }

TransferInputs Excitation::Inputs(const BlockTimeline& bt) const {
  const State& s = *s_;
  return TransferInputs{bt,
                        {&s.wheel[0].tex, &s.wheel[1].tex},
                        {&s.wheel[0].mesh, &s.wheel[1].mesh},
                        s.bump_hf,
                        s.bump_up_hf,
                        s.axle_mallet,
                        s.gust,
                        s.gravity,
                        s.air_src};
}

const std::vector<uint8_t>& Excitation::WheelClasses(int w) const { return s_->wheel[w].cls; }

TransferParams Excitation::Params() const { return {&s_->pm, s_->iso, s_->cross}; }

double Excitation::AmbientStep() {
  State& s = *s_;
  return s.amb_gain * s.amb_shape.Step(kSqrt12 * (s.amb_rng.Uniform() - 0.5));
}

void Excitation::Ambient(size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) out[i] = AmbientStep();
}

}  // namespace lagr::sensors::proprio
