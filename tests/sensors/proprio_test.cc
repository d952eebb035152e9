// Physics checks of the proprioceptive synthesis on hand-made state timelines, where each test
// controls exactly what happens: rolling on one class, a trunk impact, bramble, the mallet bangs.
#include "core/dsp.h"
#include "pipeline/proprio_sinks.h"
#include "sensors/proprio_synth.h"
#include "triallog/wav.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

namespace lagr::sensors {
namespace {

namespace fs = std::filesystem;
using scenarios::TerrainClass;
constexpr double kPi = 3.14159265358979323846;

// What the robot does at time t in a hand-made timeline.
struct Act {
  double v = 0;             // forward speed, m/s
  bool right_wheel = true;  // does the right wheel roll too
  int cls = 0;              // ground class under the wheels
  double bumper_n = 0;      // push-back on the bumper
  int veg_class = sim::kNoClass;
  int stems = 0;  // stems bent against the bumper
};

sim::Timeline MakeTimeline(double duration, const std::function<Act(double)>& act,
                           double wheel_radius = 0.195) {
  sim::Timeline tl;
  tl.dt = 0.002;
  double ang[2] = {0, 0}, x = 0;
  for (int i = 0; i * tl.dt <= duration; ++i) {
    const double t = i * tl.dt;
    const Act a = act(t);
    sim::StateSample s;
    s.t = t;
    s.x = x;
    s.v_forward = static_cast<float>(a.v);
    for (int w = 0; w < 2; ++w) {
      const double om = (w == 1 && !a.right_wheel) ? 0.0 : a.v / wheel_radius;
      s.wheel_omega[w] = static_cast<float>(om);
      s.wheel_angle[w] = ang[w];
      ang[w] += om * tl.dt;
      s.torque[w] = a.v > 0 ? 2.0f : 0.0f;
    }
    for (auto& c : s.contact) c.cls = static_cast<uint8_t>(a.cls), c.normal_n = 250;
    s.bumper_force_n = static_cast<float>(a.bumper_n);
    s.veg_class = static_cast<uint8_t>(a.veg_class);
    s.stems_bent = static_cast<uint16_t>(a.stems);
    s.phase = a.v > 0 ? sim::Phase::kMoving : sim::Phase::kStopped;
    x += a.v * tl.dt;
    tl.samples.push_back(s);
  }
  for (const auto& m : scenarios::DefaultMallets()) {  // the thesis's two bangs, as sim/ records
    sim::Event e{m.time_s, "mallet", m.site, 0, 0, 0, m.force_n};
    e.width_s = m.width_s;
    const double n = std::hypot(m.direction[0], m.direction[1], m.direction[2]);
    for (int i = 0; i < 3; ++i) e.direction[i] = m.direction[i] / n;
    tl.events.push_back(e);
  }
  return tl;
}

struct Fixture {
  scenarios::Scenario sc;
  scenarios::SuiteSpec suite;
  fs::path dir;
};

Fixture Thesis(const std::string& name) {
  Fixture f;
  const std::string path = std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/sea2-11.yaml";
  f.sc = scenarios::LoadScenario(path, &f.suite);
  f.dir = fs::temp_directory_path() / ("lagr_proprio_" + std::to_string(::getpid())) / name;
  fs::remove_all(f.dir);
  return f;
}

std::vector<float> ReadWav(const fs::path& p, double* rate) {
  triallog::WavReader r(p.string());
  *rate = r.header().rate_hz;
  return r.ReadAll();
}

struct Sig {
  std::vector<float> x;  // full-scale units
  double rate, range, offset, drift;
  // Samples of robot-time interval [t0, t1].
  std::vector<double> Between(double t0, double t1) const {
    const auto k = [&](double t) {
      return static_cast<long>(std::llround(rate * (offset + (1 + drift * 1e-6) * t)));
    };
    std::vector<double> out;
    for (long i = std::max(0L, k(t0)); i < std::min<long>(k(t1), static_cast<long>(x.size())); ++i)
      out.push_back(x[i] * range);
    return out;
  }
};

Sig Load(const Fixture& f, const std::string& name) {
  Sig s{};
  s.x = ReadWav(f.dir / (name + ".wav"), &s.rate);
  for (const auto& sen : f.suite.sensors) {
    if (sen.name != name) continue;
    const auto& t = f.suite.Type(sen.type);
    const auto& b = f.suite.Board(sen.board);
    s.range = sen.range > 0 ? sen.range : t.range;
    s.offset = b.clock_offset_s;
    s.drift = b.clock_drift_ppm;
  }
  return s;
}

double Rms(const std::vector<double>& x) {
  double m = 0, s = 0;
  for (double v : x) m += v;
  m /= std::max<size_t>(1, x.size());
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / std::max<size_t>(1, x.size()));
}

double Mean(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v;
  return m / std::max<size_t>(1, x.size());
}

// Welch power spectral density (Hann, 50 % overlap), one value per bin of rate / nfft.
std::vector<double> Psd(const std::vector<double>& x, int nfft) {
  std::vector<double> psd(nfft / 2 + 1, 0.0);
  int segs = 0;
  cv::Mat in(1, nfft, CV_64F), out;
  for (size_t s = 0; s + nfft <= x.size(); s += nfft / 2, ++segs) {
    for (int i = 0; i < nfft; ++i)
      in.at<double>(0, i) = x[s + i] * 0.5 * (1 - std::cos(2 * kPi * i / nfft));
    cv::dft(in, out, cv::DFT_COMPLEX_OUTPUT);
    for (int k = 0; k <= nfft / 2; ++k) {
      const auto c = out.at<cv::Vec2d>(0, k);
      psd[k] += c[0] * c[0] + c[1] * c[1];
    }
  }
  for (auto& p : psd) p /= std::max(1, segs);
  return psd;
}

double BandMean(const std::vector<double>& psd, double rate, int nfft, double f0, double f1) {
  double s = 0;
  int n = 0;
  for (size_t k = 0; k < psd.size(); ++k) {
    const double f = k * rate / nfft;
    if (f >= f0 && f <= f1) s += psd[k], ++n;
  }
  return n ? s / n : 0.0;
}

double HighPassRms(const std::vector<double>& x, double rate, double f) {
  // Simple one-pole high-pass to compare vibration above the rigid-body band.
  const double a = std::exp(-2 * kPi * f / rate);
  double y = 0, prev = x.empty() ? 0 : x[0], s = 0;
  for (double v : x) {
    y = a * (y + v - prev);
    prev = v;
    s += y * y;
  }
  return std::sqrt(s / std::max<size_t>(1, x.size()));
}

double Db(double ratio) { return 20 * std::log10(ratio); }

TEST(ProprioTest, WritesEverySignalAtItsRateCoveringTheWholeTrial) {
  Fixture f = Thesis("coverage");
  const auto tl = MakeTimeline(6, [](double t) { return Act{t > 2 ? 0.5 : 0.0}; });
  const auto r = SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  ASSERT_EQ(r.signals.size(), 19u);
  for (const auto& s : r.signals) {
    const Sig sig = Load(f, s.name);
    EXPECT_EQ(sig.rate, s.rate_hz) << s.name;
    // The last sample is at the trial's end on the board's clock.
    const double t_last = (sig.x.size() / sig.rate - sig.offset) / (1 + sig.drift * 1e-6);
    EXPECT_NEAR(t_last, 6.0, 2.0 / sig.rate + 1e-6) << s.name;
    for (float v : sig.x) ASSERT_TRUE(std::isfinite(v) && std::abs(v) <= 1.0f) << s.name;
  }
  fs::remove_all(f.dir);
}

TEST(ProprioTest, EnergyAboveEachSensorsBandwidthIsAtLeast40DbBelowTheBand) {
  Fixture f = Thesis("bandwidth");
  // Rolling on pavement: broadband texture, grit and joints.
  const auto tl = MakeTimeline(8, [](double t) { return Act{t > 2 ? 0.5 : 0.0, true, 2}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  int checked = 0;
  for (const auto& sen : f.suite.sensors) {
    const Sig s = Load(f, sen.name);
    const double bw = sen.bandwidth_hz > 0 ? sen.bandwidth_hz : f.suite.Type(sen.type).bandwidth_hz;
    if (2 * bw >= 0.45 * s.rate) continue;  // no room above the band before Nyquist
    const int nfft = s.rate < 1000 ? 256 : 4096;
    const auto psd = Psd(s.Between(3, 7.5), nfft);
    const double in = BandMean(psd, s.rate, nfft, 0.1 * bw, 0.8 * bw);
    const double out = BandMean(psd, s.rate, nfft, 2 * bw, 0.45 * s.rate);
    EXPECT_LT(10 * std::log10(out / in), -40.0) << sen.name << " in " << in << " out " << out;
    ++checked;
  }
  EXPECT_GE(checked, 12);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, TrunkImpactClipsThe3gAdxlButNotThe50gIepe) {
  Fixture f = Thesis("impact");
  const auto tl = MakeTimeline(6, [](double t) {
    Act a{t > 2 && t < 4 ? 0.5 : 0.0};
    if (t >= 4 && t < 4.06) {
      // A bumper hit: ~3 kN within 4 ms, then the robot rests against the trunk.
      const double u = t - 4;
      a.bumper_n = u < 0.004 ? 3000 * u / 0.004 : 3000 * std::exp(-(u - 0.004) / 0.015);
      a.veg_class = static_cast<int>(TerrainClass::kTreeBig);
    }
    return a;
  });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  auto peak = [&](const std::string& n) {
    const auto x = Load(f, n).Between(3.98, 4.1);
    double p = 0;
    for (double v : x) p = std::max(p, std::abs(v));
    return p;
  };
  EXPECT_GE(peak("adxl-bumper-forward"), 3.0 * 0.999);
  EXPECT_LT(peak("iepe50g-bumper-forward"), 50.0 * 0.9);
  EXPECT_GT(peak("iepe50g-bumper-forward"), 3.0);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, ImuZHasNoGravityOffsetWhileTheAdxlFeelsOneG) {
  Fixture f = Thesis("gravity");
  const auto tl = MakeTimeline(4, [](double) { return Act{}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  EXPECT_NEAR(Mean(Load(f, "imu-zAccel").Between(2.0, 3.9)), 0.0, 0.005);
  EXPECT_NEAR(Mean(Load(f, "adxl-axle-up").Between(2.0, 3.9)), 1.0, 0.02);
  EXPECT_NEAR(Mean(Load(f, "adxl-axle-forward").Between(2.0, 3.9)), 0.0, 0.02);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, GroundTextureIsStrongerAtTheAxleThanAtTheBumper) {
  for (int cls : {0, 1, 2}) {
    Fixture f = Thesis("ground" + std::to_string(cls));
    const auto tl = MakeTimeline(7, [cls](double t) { return Act{t > 2 ? 0.5 : 0.0, true, cls}; });
    SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
    for (const char* kind : {"iepe10g", "adxl", "contact"}) {
      const std::string axle = std::string(kind) + "-axle-up",
                        bumper = std::string(kind) + "-bumper-up";
      const Sig a = Load(f, axle), b = Load(f, bumper);
      const double ra = HighPassRms(a.Between(3, 6.5), a.rate, 20),
                   rb = HighPassRms(b.Between(3, 6.5), b.rate, 20);
      EXPECT_GT(Db(ra / rb), 6.0) << axle << " vs " << bumper << " on class " << cls;
    }
    fs::remove_all(f.dir);
  }
}

TEST(ProprioTest, AboveGroundContactsDominateTheBumperForwardAxis) {
  Fixture f = Thesis("bramble");
  const auto tl = MakeTimeline(8, [](double t) {
    Act a{t > 2 ? 0.5 : 0.0};
    if (t > 4)
      a.veg_class = static_cast<int>(TerrainClass::kBramble), a.stems = 5, a.bumper_n = 40,
      a.v = 0.3;
    return a;
  });
  auto events = tl;
  for (double t = 4.02; t < 8; t += 0.07)
    events.events.push_back({t, "stem_contact", "bramble", 0, 0, 0, 0});
  for (double t = 4.05; t < 8; t += 0.21)
    events.events.push_back({t, "stem_override", "bramble", 0, 0, 0, 0});
  std::sort(events.events.begin(), events.events.end(), [](auto& x, auto& y) { return x.t < y.t; });
  SynthesizeProprio(f.sc, f.suite, events, pipeline::WavSinks(f.dir.string()), 2);
  const Sig bf = Load(f, "iepe10g-bumper-forward"), au = Load(f, "iepe10g-axle-up");
  const double in_bramble = HighPassRms(bf.Between(4.5, 7.5), bf.rate, 100);
  const double axle = HighPassRms(au.Between(4.5, 7.5), au.rate, 100);
  std::printf("bumper-forward over axle-up in bramble: %.2f dB\n", Db(in_bramble / axle));
  // 3.0 dB before the bumper's modes had shapes (docs/proprio_model.md): the bumper suite at the
  // centre sits on the even modes' nodes, 0.03 dB less.
  EXPECT_GT(Db(in_bramble / axle), 2.5);
  // And the bumper's forward axis rises well above its own level on plain ground.
  EXPECT_GT(Db(in_bramble / HighPassRms(bf.Between(2.5, 3.8), bf.rate, 100)), 10.0);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, AirMicrophoneTwiceAsFarHearsASourceAbout6DbQuieter) {
  Fixture f = Thesis("distance");
  // Two microphones above the left wheel's contact, at 0.25 m and 0.5 m; only that wheel
  // rolls, and every other sound is off.
  f.sc.vehicle.mounts.push_back({"mic-near", "chassis", "chassis", {0.0, 0.33, 0.26}});
  f.sc.vehicle.mounts.push_back({"mic-far", "chassis", "chassis", {0.0, 0.33, 0.51}});
  auto& pm = f.sc.proprio;
  pm.air.ambient_pa = 0;
  pm.air.wind_mps = 0;
  pm.air.ground_reflection_grass = pm.air.ground_reflection_pavement = 0;
  pm.drivetrain.motor_air_pa = 0;
  pm.drivetrain.brush_noise_pa = 0;  // the motors sit near the wheel too
  scenarios::SuiteSpec suite;
  suite.boards = {{"audio", 44100, 0, 0, 24}};
  scenarios::SensorTypeSpec mic;
  mic.name = "mic";
  mic.medium = "air";
  mic.bandwidth_hz = 20000;
  mic.highpass_hz = 50;
  mic.noise_density = 0;
  mic.range = 20;
  mic.unit = "Pa";
  suite.types = {mic};
  suite.sensors = {{"near", "mic", "mic-near", "audio", {0, 0, 1}, 0, 0, 0},
                   {"far", "mic", "mic-far", "audio", {0, 0, 1}, 0, 0, 0}};
  f.suite = suite;
  const auto tl = MakeTimeline(6, [](double t) { return Act{t > 2 ? 0.5 : 0.0, false, 1}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const double near = Rms(Load(f, "near").Between(3, 5.5)),
               far = Rms(Load(f, "far").Between(3, 5.5));
  EXPECT_NEAR(Db(far / near), -6.0, 1.0);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, MalletBangRecoversEveryBoardClockWithin1Ms) {
  Fixture f = Thesis("clocks");
  const auto tl = MakeTimeline(3, [](double) { return Act{}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const double c = f.sc.proprio.air.speed_of_sound_mps;
  for (const auto& b : f.suite.boards) {
    if (b.clock_offset_s == 0 && b.clock_drift_ppm == 0) continue;  // the robot's own clock
    // The bang at the bumper suite: the first signal of the board that hears it well.
    const scenarios::SensorSpec* sen = nullptr;
    for (const auto& s : f.suite.sensors)
      if (s.board == b.name && (!sen || s.mount == "bumper-suite")) sen = &s;
    ASSERT_NE(sen, nullptr);
    const Sig s = Load(f, sen->name);
    // Onset: first sample whose deviation from the quiet level before the bang exceeds 10 % of
    // the bang's peak deviation (DC-coupled sensors carry gravity).
    const long k0 = std::max(0L, static_cast<long>(s.rate * (s.offset + 0.5)));
    const long k1 = static_cast<long>(s.rate * (s.offset + 1.45));
    double quiet = 0;
    for (long k = k0; k < k0 + static_cast<long>(0.3 * s.rate); ++k) quiet += s.x[k];
    quiet /= 0.3 * s.rate;
    double peak = 0;
    for (long k = k0; k < k1; ++k) peak = std::max(peak, std::abs(s.x[k] - quiet));
    long onset = k0;
    while (onset < k1 && std::abs(s.x[onset] - quiet) < 0.1 * peak) ++onset;
    // Sound reaches a microphone r / c after the bang.
    double delay = 0;
    if (f.suite.Type(sen->type).medium == "air") {
      scenarios::Vec3 mp{}, bp{0.36, 0, 0.26};
      for (const auto& m : f.sc.vehicle.mounts)
        if (m.name == sen->mount) mp = m.pos_m;
      delay = std::hypot(mp[0] - bp[0], mp[1] - bp[1], mp[2] - bp[2]) / c;
    }
    // The detector's latency through the sensor's own filters, measured on a clean bang.
    const auto& ty = f.suite.Type(sen->type);
    core::dsp::Chain chain;
    if (ty.highpass_hz > 0) chain.AddButterworthHighPass(s.rate, ty.highpass_hz, 2);
    chain.AddButterworthLowPass(s.rate, sen->bandwidth_hz > 0 ? sen->bandwidth_hz : ty.bandwidth_hz,
                                ty.lowpass_order);
    std::vector<double> pulse(static_cast<size_t>(0.05 * s.rate));
    double ppeak = 0;
    for (size_t k = 0; k < pulse.size(); ++k) {
      const double t = k / s.rate;
      pulse[k] = chain.Step(t < 0.001 ? std::sin(kPi * t / 0.001) : 0.0);
      ppeak = std::max(ppeak, std::abs(pulse[k]));
    }
    size_t lat = 0;
    while (lat < pulse.size() && std::abs(pulse[lat]) < 0.1 * ppeak) ++lat;
    // Recovered offset: board time of the onset, less that latency, minus the bang's robot time
    // (drift over 1 s is < 0.1 ms).
    const double recovered = onset / s.rate - lat / s.rate - (1.0 + delay);
    std::printf("board %s via %s: clock offset recovered to %.3f ms\n", b.name.c_str(),
                sen->name.c_str(), 1e3 * std::abs(recovered - b.clock_offset_s));
    EXPECT_NEAR(recovered, b.clock_offset_s, 1e-3)
        << b.name << " via " << sen->name << " onset " << onset << " peak " << peak;
  }
  fs::remove_all(f.dir);
}

// ---- Where a vibration sensor sits (docs/proprio_model.md "Where a sensor sits") ----

// A wide-band, noiseless accelerometer for probing the structural paths.
scenarios::SensorTypeSpec ProbeType() {
  scenarios::SensorTypeSpec t;
  t.name = "probe";
  t.medium = "solid";
  t.bandwidth_hz = 2000;
  t.lowpass_order = 4;
  t.highpass_hz = 0.5;
  t.noise_density = 0;
  t.range = 50;
  t.unit = "g";
  return t;
}

scenarios::SensorSpec Probe(const std::string& name, const std::string& mount,
                            std::array<double, 3> axis) {
  return {name, "probe", mount, "probe-board", axis, 0, 0, 0};
}

// Amplitude of the f Hz component of x (sampled at rate), over a whole number of periods.
double ToneAmplitude(const std::vector<double>& x, double rate, double f) {
  double re = 0, im = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    re += x[k] * std::cos(2 * kPi * f * k / rate);
    im += x[k] * std::sin(2 * kPi * f * k / rate);
  }
  return 2 * std::hypot(re, im) / std::max<size_t>(1, x.size());
}

std::string FileBytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Pitch rocking at 2 Hz (rate amplitude w0) on top of a timeline.
void AddPitchRocking(sim::Timeline* tl, double w0, double f) {
  for (auto& s : tl->samples) {
    s.omega_v[1] = static_cast<float>(w0 * std::sin(2 * kPi * f * s.t));
    s.alpha_v[1] = static_cast<float>(w0 * 2 * kPi * f * std::cos(2 * kPi * f * s.t));
  }
}

TEST(ProprioTest, MovingAnAccelerometerToTheMastTopScalesItsRigidPartByTheLeverArmAndNothingElse) {
  // The thesis suite plus one probe, first on the chassis at (0, 0, 0.5), then at the mast top
  // (-0.30, 0, 1.25). The body pitches at 2 Hz: the 2 Hz part of a_x at the site is alpha_y r_z,
  // of a_z -alpha_y r_x (omega x (omega x r) has no 2 Hz part).
  const double z_a = 0.5, z_b = 1.25, x_b = -0.30;
  auto tl = MakeTimeline(6, [](double t) { return Act{t > 0.5 ? 0.5 : 0.0, true, 0}; });
  AddPitchRocking(&tl, 0.1, 2.0);
  Fixture a = Thesis("move_a"), b = Thesis("move_b");
  for (Fixture* f : {&a, &b}) {
    f->suite.boards.push_back({"probe-board", 12800, 0, 0, 24});
    f->suite.types.push_back(ProbeType());
    f->suite.sensors.push_back(Probe("probe-x", "probe-site", {1, 0, 0}));
    f->suite.sensors.push_back(Probe("probe-z", "probe-site", {0, 0, 1}));
  }
  a.sc.vehicle.mounts.push_back({"probe-site", "chassis", "chassis", {0.0, 0.0, z_a}});
  b.sc.vehicle.mounts.push_back({"probe-site", "chassis", "mast", {x_b, 0.0, z_b}});
  SynthesizeProprio(a.sc, a.suite, tl, pipeline::WavSinks(a.dir.string()), 2);
  SynthesizeProprio(b.sc, b.suite, tl, pipeline::WavSinks(b.dir.string()), 2);
  // Every other signal is byte-identical.
  for (const auto& s : a.suite.sensors) {
    if (s.mount == "probe-site") continue;
    const std::string x = FileBytes(a.dir / (s.name + ".wav")),
                      y = FileBytes(b.dir / (s.name + ".wav"));
    EXPECT_GT(x.size(), 44u) << s.name;
    EXPECT_TRUE(x == y) << s.name << " changed when the probe moved";
  }
  const double ax_a = ToneAmplitude(Load(a, "probe-x").Between(3, 5), 12800, 2.0);
  const double ax_b = ToneAmplitude(Load(b, "probe-x").Between(3, 5), 12800, 2.0);
  const double az_b = ToneAmplitude(Load(b, "probe-z").Between(3, 5), 12800, 2.0);
  const double alpha = 0.1 * 2 * kPi * 2.0 / 9.81;  // g per m of lever arm
  std::printf(
      "2 Hz a_x: chassis %.4f g (lever arm %.4f), mast top %.4f g (%.4f); a_z %.4f (%.4f)\n", ax_a,
      alpha * z_a, ax_b, alpha * z_b, az_b, alpha * -x_b);
  // The sensor's 0.5 Hz high-pass and anti-alias filter act alike on both: compare ratios.
  EXPECT_NEAR(ax_b / ax_a, z_b / z_a, 0.03 * z_b / z_a);
  EXPECT_NEAR(az_b / ax_a, -x_b / z_a, 0.03 * -x_b / z_a);
  EXPECT_NEAR(ax_a, alpha * z_a, 0.05 * alpha * z_a);
  fs::remove_all(a.dir);
  fs::remove_all(b.dir);
}

// Band rms of a - b (same length) in [f0, f1] Hz.
double DiffBandRms(const std::vector<double>& a, const std::vector<double>& b, double rate,
                   int nfft, double f0, double f1) {
  std::vector<double> d(std::min(a.size(), b.size()));
  for (size_t k = 0; k < d.size(); ++k) d[k] = a[k] - b[k];
  const auto psd = Psd(d, nfft);
  double s = 0;
  for (size_t k = 0; k < psd.size(); ++k) {
    const double f = k * rate / nfft;
    if (f >= f0 && f <= f1) s += psd[k];
  }
  return std::sqrt(s);
}

TEST(ProprioTest, MastSwayFollowsTheCantileverModeShapeAlongItsHeight) {
  // Probes on the mast at its base (xi = 0), mid-height and top, the robot rolling on grass.
  // Without rotation the rigid part and the base motion are the same at all three, so
  // probe - base is the mast's modal response; around the first mode its ratio top / mid is
  // phi_1(1) / phi_1(0.5) of a clamped-free Euler-Bernoulli beam (Blevins 1979, Table 8-1).
  Fixture f = Thesis("mast_shape");
  const auto& veh = f.sc.vehicle;
  const double z0 = veh.chassis_z_m[1], len = veh.mast_height_m - z0;
  f.sc.vehicle.mounts.push_back({"m-base", "chassis", "mast", {-0.3, 0, z0}});
  f.sc.vehicle.mounts.push_back({"m-mid", "chassis", "mast", {-0.3, 0, z0 + 0.5 * len}});
  f.sc.vehicle.mounts.push_back({"m-top", "chassis", "mast", {-0.3, 0, z0 + len}});
  f.suite.boards = {{"probe-board", 12800, 0, 0, 24}};
  f.suite.types = {ProbeType()};
  f.suite.sensors = {Probe("base", "m-base", {1, 0, 0}), Probe("mid", "m-mid", {1, 0, 0}),
                     Probe("top", "m-top", {1, 0, 0})};
  const auto tl = MakeTimeline(8, [](double t) { return Act{t > 0.5 ? 0.5 : 0.0, true, 0}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const auto base = Load(f, "base").Between(2, 7.5), mid = Load(f, "mid").Between(2, 7.5),
             top = Load(f, "top").Between(2, 7.5);
  const double f1 = f.sc.proprio.structure.mast_mode_hz;
  const double r_mid = DiffBandRms(mid, base, 12800, 16384, 0.6 * f1, 2 * f1);
  const double r_top = DiffBandRms(top, base, 12800, 16384, 0.6 * f1, 2 * f1);
  auto phi1 = [](double xi) {
    const double b = 1.87510407 * xi, s = 0.734095514;
    return std::cosh(b) - std::cos(b) - s * (std::sinh(b) - std::sin(b));
  };
  const double expect = phi1(1.0) / phi1(0.5);
  std::printf(
      "mast mode band rms (arb. units): mid %.3g, top %.3g, ratio %.3f (shape ratio %.3f)\n", r_mid,
      r_top, r_top / r_mid, expect);
  EXPECT_GT(r_mid, 1e-5);
  EXPECT_NEAR(r_top / r_mid, expect, 0.05 * expect);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, BumperModesFollowTheBeamShapeAcrossItsWidth) {
  // Probes on the bumper at its end (every simply supported mode has a node there), its centre
  // and near its corner; the mallet bang at t = 1 s rings the modes. probe - end is the modal
  // part; around mode k its ratio corner / centre is sin(k pi u_corner) / sin(k pi / 2).
  Fixture f = Thesis("bumper_shape");
  const double w = f.sc.vehicle.bumper_width_m, y_corner = 0.27;
  f.sc.vehicle.mounts.push_back({"b-end", "chassis", "bumper", {0.36, -w / 2, 0.26}});
  f.sc.vehicle.mounts.push_back({"b-centre", "chassis", "bumper", {0.36, 0, 0.26}});
  f.sc.vehicle.mounts.push_back({"b-corner", "chassis", "bumper", {0.36, y_corner, 0.26}});
  f.suite.boards = {{"probe-board", 12800, 0, 0, 24}};
  f.suite.types = {ProbeType()};
  f.suite.sensors = {Probe("end", "b-end", {1, 0, 0}), Probe("centre", "b-centre", {1, 0, 0}),
                     Probe("corner", "b-corner", {1, 0, 0})};
  const auto tl = MakeTimeline(2.5, [](double) { return Act{}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const auto end = Load(f, "end").Between(0.9, 1.45), centre = Load(f, "centre").Between(0.9, 1.45),
             corner = Load(f, "corner").Between(0.9, 1.45);
  const auto& st = f.sc.proprio.structure;
  const double m1 = st.bumper_mode_hz, m2 = st.bumper_mode_hz + st.mode_spacing_hz * 1.07;
  const double u = y_corner / w + 0.5;
  const double c1 = DiffBandRms(centre, end, 12800, 2048, m1 - 15, m1 + 15);
  const double k1 = DiffBandRms(corner, end, 12800, 2048, m1 - 15, m1 + 15);
  const double c2 = DiffBandRms(centre, end, 12800, 2048, m2 - 15, m2 + 15);
  const double k2 = DiffBandRms(corner, end, 12800, 2048, m2 - 15, m2 + 15);
  const double expect1 = std::abs(std::sin(kPi * u));
  std::printf(
      "bumper band rms (arb. units), mode 1 (%.0f Hz): centre %.3g, corner %.3g, ratio %.3f (shape "
      "%.3f); mode 2 "
      "(%.0f Hz): centre %.3g, corner %.3g (shape %.3f vs node)\n",
      m1, c1, k1, k1 / c1, expect1, m2, c2, k2, std::abs(std::sin(2 * kPi * u)));
  EXPECT_NEAR(k1 / c1, expect1, 0.15 * expect1);
  // The centre is a node of mode 2: what its mode-2 band holds is the skirts of modes 1 and 3.
  // Relative to its mode-1 band, it lies > 12 dB below the corner's.
  EXPECT_LT(c2 / c1, 0.25 * (k2 / k1));
  fs::remove_all(f.dir);
}

// ---- Magnitudes against cited numbers (docs/proprio_model.md "Magnitudes") ----

// A quiet world: only what a test turns on makes sound.
void Quiet(scenarios::Scenario* sc) {
  auto& pm = sc->proprio;
  pm.air.ambient_pa = 0;
  pm.air.wind_mps = 0;
  pm.air.ground_reflection_grass = pm.air.ground_reflection_pavement = 0;
  pm.drivetrain.motor_air_pa = 0;
  pm.drivetrain.brush_noise_pa = 0;
}

scenarios::SuiteSpec OneMic(const std::string& mount, double highpass_hz) {
  scenarios::SuiteSpec suite;
  suite.boards = {{"audio", 44100, 0, 0, 24}};
  scenarios::SensorTypeSpec mic;
  mic.name = "mic";
  mic.medium = "air";
  mic.bandwidth_hz = 20000;
  mic.highpass_hz = highpass_hz;
  mic.noise_density = 0;
  mic.range = 20;
  mic.unit = "Pa";
  suite.types = {mic};
  suite.sensors = {{"mic", "mic", mount, "audio", {0, 0, 1}, 0, 0, 0}};
  return suite;
}

// One-sided power in [f0, f1] Hz (units^2) from a Hann-windowed Welch estimate.
double BandPower(const std::vector<double>& x, double rate, int nfft, double f0, double f1) {
  const auto psd = Psd(x, nfft);
  const double norm = 2.0 / (rate * 3.0 * nfft / 8.0);  // Hann: sum w^2 = 3 N / 8
  double s = 0;
  for (size_t k = 1; k < psd.size(); ++k) {
    const double f = k * rate / nfft;
    if (f >= f0 && f < f1) s += psd[k] * norm * rate / nfft;
  }
  return s;
}

double ThirdOctaveDb(const std::vector<double>& x, double rate, double fc) {
  const double p =
      BandPower(x, rate, 16384, fc * std::pow(2.0, -1.0 / 6), fc * std::pow(2.0, 1.0 / 6));
  return 10 * std::log10(p / (20e-6 * 20e-6));
}

TEST(ProprioTest, WindNoiseFollowsStrasbergsThirdOctaveSpectrumAt5Mps) {
  // Strasberg (SIGNALS.md §4): a screened mic of D = 5 cm at V = 5 m/s hears a third-octave
  // level L = 40 log V - 23 log(f D / V) + 15 dB: 48 dB at 63 Hz, 34 dB at 250 Hz, for
  // 0.1 < f D / V < 5. The mic sits at the wind's reference height, gusts off.
  Fixture f = Thesis("wind");
  Quiet(&f.sc);
  auto& air = f.sc.proprio.air;
  air.wind_mps = 5;
  air.gust_db = 0;
  air.wind_ref_height_m = 1.0;
  air.screen_diameter_m = 0.05;
  f.sc.vehicle.mounts.push_back({"wind-mic", "chassis", "chassis", {0.0, 0.0, 1.0}});
  f.suite = OneMic("wind-mic", 5);
  const auto tl = MakeTimeline(14, [](double) { return Act{}; });
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const auto x = Load(f, "mic").Between(2, 14);
  auto strasberg = [](double fc) {
    return 40 * std::log10(5.0) - 23 * std::log10(fc * 0.05 / 5) + 15;
  };
  double meas_total = 0, pred_total = 0;
  for (double fc : {20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0, 100.0, 125.0, 160.0, 200.0, 250.0,
                    315.0, 400.0}) {
    const double m = ThirdOctaveDb(x, 44100, fc), p = strasberg(fc);
    std::printf("wind third octave %6.1f Hz: %5.1f dB (Strasberg %5.1f)\n", fc, m, p);
    if (fc >= 25 && fc <= 315) {
      EXPECT_NEAR(m, p, 1.5) << fc << " Hz";
    }
    meas_total += std::pow(10.0, m / 10), pred_total += std::pow(10.0, p / 10);
  }
  const double slope = ThirdOctaveDb(x, 44100, 63) - ThirdOctaveDb(x, 44100, 250);
  std::printf("63 -> 250 Hz: %.1f dB down (Strasberg %.1f); 20-400 Hz total %.1f dB (%.1f)\n",
              slope, 23 * std::log10(250.0 / 63), 10 * std::log10(meas_total),
              10 * std::log10(pred_total));
  EXPECT_NEAR(slope, 23 * std::log10(250.0 / 63), 1.0);
  EXPECT_NEAR(10 * std::log10(meas_total), 10 * std::log10(pred_total), 1.0);
  // The overall level is well above the third-octave level at f D / V = 1 (the old total).
  EXPECT_GT(10 * std::log10(meas_total), strasberg(100) + 8);
  fs::remove_all(f.dir);
}

TEST(ProprioTest, RollingSoundRollsOff6DbPerOctaveBelowTheWheelsRadiatorFrequency) {
  // A compact vibrating body radiates less below ka = 1 (Kinsler et al., Fundamentals of
  // Acoustics, oscillating sphere; Fahy & Gardonio 2007): pressure ~ ka, a first-order high-pass
  // at f_c = c / (2 pi a), 273 Hz for a = 0.2 m. The same rolling with and without it: the ratio
  // of band powers is |H|^2 = (f/f_c)^2 / (1 + (f/f_c)^2).
  Fixture a = Thesis("rad_on"), b = Thesis("rad_off");
  for (Fixture* f : {&a, &b}) {
    Quiet(&f->sc);
    f->sc.vehicle.mounts.push_back({"wheel-mic", "chassis", "chassis", {0.0, 0.33, 0.3}});
    f->suite = OneMic("wheel-mic", 10);
  }
  a.sc.proprio.air.rolling_radiator_m = 0.2;
  b.sc.proprio.air.rolling_radiator_m = 0;
  const auto tl = MakeTimeline(8, [](double t) { return Act{t > 1 ? 0.5 : 0.0, false, 2}; });
  SynthesizeProprio(a.sc, a.suite, tl, pipeline::WavSinks(a.dir.string()), 2);
  SynthesizeProprio(b.sc, b.suite, tl, pipeline::WavSinks(b.dir.string()), 2);
  const auto xa = Load(a, "mic").Between(2, 8), xb = Load(b, "mic").Between(2, 8);
  const double fc = a.sc.proprio.air.speed_of_sound_mps / (2 * kPi * 0.2);
  for (double k : {0.25, 0.5, 1.0, 4.0}) {
    const double f = k * fc;
    const double ratio = 10 * std::log10(BandPower(xa, 44100, 8192, f / 1.06, f * 1.06) /
                                         BandPower(xb, 44100, 8192, f / 1.06, f * 1.06));
    const double expect = 10 * std::log10(k * k / (1 + k * k));
    std::printf("rolling sound at %.0f Hz (%.2f f_c): %.2f dB (model %.2f)\n", f, k, ratio, expect);
    EXPECT_NEAR(ratio, expect, 0.7) << f << " Hz";
  }
  fs::remove_all(a.dir);
  fs::remove_all(b.dir);
}

TEST(ProprioTest, TrunkImpactIsAHalfSineWhosePeakFollowsTheImpulse) {
  // The sim reports a trunk_impact with the closing speed v; the bumper's impact mass m stops in
  // a half-sine of duration T: impulse J = m v, peak pi J / (2 T) (impulse-momentum; e.g.
  // Goldsmith, Impact, 1960). Its part below 30 Hz is MuJoCo's (the contact forces' rigid band is
  // split off by a 2nd-order high-pass), so the probe at the bumper's end (a node of every bumper
  // mode) reads HP30(F(t)) / (m_bumper g). Two impacts, at 0.5 and 0.25 m/s.
  Fixture f = Thesis("trunk_impact");
  Quiet(&f.sc);
  const double w = f.sc.vehicle.bumper_width_m;
  f.sc.vehicle.mounts.push_back({"b-end", "chassis", "bumper", {0.36, -w / 2, 0.26}});
  f.suite.boards = {{"probe-board", 51200, 0, 0, 24}};
  auto type = ProbeType();
  type.bandwidth_hz = 10000;
  f.suite.types = {type};
  f.suite.sensors = {Probe("end", "b-end", {1, 0, 0})};
  auto tl = MakeTimeline(3.5, [](double) { return Act{}; });
  tl.events.push_back({2.0, "trunk_impact", "treeBig", 0, 0, 0, 0.5});
  tl.events.push_back({2.6, "trunk_impact", "treeBig", 0, 0, 0, 0.25});
  SynthesizeProprio(f.sc, f.suite, tl, pipeline::WavSinks(f.dir.string()), 2);
  const Sig sig = Load(f, "end");
  auto peak_of = [](const std::vector<double>& x) {
    double p = 0;
    for (double a : x) p = std::max(p, a);
    return p;
  };
  const double p1 = peak_of(sig.Between(1.99, 2.05)), p2 = peak_of(sig.Between(2.59, 2.65));
  // The model's pulse through the same high-pass.
  const auto& st = f.sc.proprio.structure;
  const double g = 9.81, f_peak = kPi * st.impact_mass_kg * 0.5 / (2 * st.impact_contact_s);
  core::dsp::Chain hp;
  hp.AddButterworthHighPass(51200, 30.0, 2);
  double expect = 0;
  for (int k = 0; k < 51200 / 20; ++k) {
    const double t = k / 51200.0;
    const double fx =
        t < st.impact_contact_s ? f_peak * std::sin(kPi * t / st.impact_contact_s) : 0.0;
    expect = std::max(expect, hp.Step(fx) / (st.bumper_mass_kg * g));
  }
  std::printf(
      "trunk impact at 0.5 m/s: peak %.2f g (model %.2f g; %.2f g before the rigid-band "
      "split); at 0.25 m/s %.2f g\n",
      p1, expect, f_peak / (st.bumper_mass_kg * g), p2);
  EXPECT_NEAR(p1, expect, 0.08 * expect);
  EXPECT_NEAR(p2 / p1, 0.5, 0.03);
  fs::remove_all(f.dir);
}

// Every signal of suite `suite` in folders a and b has the same bytes (and more than a header).
void ExpectSameWavs(const scenarios::SuiteSpec& suite, const fs::path& a, const fs::path& b) {
  ASSERT_FALSE(suite.sensors.empty());
  for (const auto& s : suite.sensors) {
    // Two missing (or empty) files would read as equal empty strings: both must exist and hold
    // more than a WAV header before their bytes are compared.
    const fs::path pa = a / (s.name + ".wav"), pb = b / (s.name + ".wav");
    ASSERT_TRUE(fs::is_regular_file(pa)) << pa;
    ASSERT_TRUE(fs::is_regular_file(pb)) << pb;
    EXPECT_GT(fs::file_size(pa), 44u) << pa;
    EXPECT_EQ(fs::file_size(pa), fs::file_size(pb)) << s.name;
    std::ifstream fa(pa, std::ios::binary), fb(pb, std::ios::binary);
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    const std::string x = sa.str(), y = sb.str();
    size_t first = 0;
    while (first < std::min(x.size(), y.size()) && x[first] == y[first]) ++first;
    EXPECT_TRUE(x == y) << s.name << " sizes " << x.size() << " " << y.size()
                        << " first difference at byte " << first;
  }
}

TEST(ProprioTest, SameSeedSameSignalsAtOneAndTwoThreads) {
  Fixture a = Thesis("det1"), b = Thesis("det2");
  const auto tl = MakeTimeline(5, [](double t) { return Act{t > 2 ? 0.5 : 0.0, true, 1}; });
  SynthesizeProprio(a.sc, a.suite, tl, pipeline::WavSinks(a.dir.string()), 1);
  SynthesizeProprio(b.sc, b.suite, tl, pipeline::WavSinks(b.dir.string()), 2);
  ExpectSameWavs(a.suite, a.dir, b.dir);
  fs::remove_all(a.dir);
  fs::remove_all(b.dir);
}

// The fast path (filters over blocks, the next block's sources made alongside) promises the
// reference path's bytes: rolling on every class, bramble against the bumper, the mallet bangs,
// at one and two workers, with a block length that does not divide the trial.
TEST(ProprioTest, FastPathGivesTheReferencePathsBytesAtOneAndTwoThreads) {
  Fixture ref = Thesis("ref"), f1 = Thesis("fast1"), f2 = Thesis("fast2");
  const auto tl = MakeTimeline(4.3, [](double t) {
    Act a{t > 1.8 ? 0.6 : 0.0, true, t < 2.6 ? 0 : t < 3.4 ? 1 : 2};
    if (t > 3.0)
      a.bumper_n = 60, a.veg_class = static_cast<int>(TerrainClass::kBramble), a.stems = 3;
    return a;
  });
  for (Fixture* f : {&ref, &f1, &f2}) f->sc.proprio.block_s = 0.037;
  SynthesisOptions o;
  o.threads = 2;
  o.path = SynthesisOptions::Path::kReference;
  SynthesizeProprio(ref.sc, ref.suite, tl, pipeline::WavSinks(ref.dir.string()), o);
  o.path = SynthesisOptions::Path::kFast;
  o.threads = 1;
  SynthesizeProprio(f1.sc, f1.suite, tl, pipeline::WavSinks(f1.dir.string()), o);
  o.threads = 2;
  core::StageProfile prof;
  o.profile = &prof;
  SynthesizeProprio(f2.sc, f2.suite, tl, pipeline::WavSinks(f2.dir.string()), o);
  ExpectSameWavs(ref.suite, ref.dir, f1.dir);
  ExpectSameWavs(ref.suite, ref.dir, f2.dir);
  // The profile names each group of sources, each mount and each board.
  std::string names;
  for (const auto& st : prof.Stages()) names += st.name + ";";
  for (const char* want :
       {"excitation: left wheel", "transfer: mount bumper-suite", "conditioning: piezo_contact",
        "resampling: board ni9234", "quantisation", "writing"})
    EXPECT_NE(names.find(want), std::string::npos) << want << " in " << names;
  for (Fixture* f : {&ref, &f1, &f2}) fs::remove_all(f->dir);
}

}  // namespace
}  // namespace lagr::sensors
