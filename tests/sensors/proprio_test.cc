// Physics checks of the proprioceptive synthesis on hand-made state timelines, where each test
// controls exactly what happens: rolling on one class, a trunk impact, bramble, the mallet bangs.
#include "sensors/proprio_synth.h"
#include "core/dsp.h"
#include "pipeline/proprio_sinks.h"
#include "triallog/wav.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <unistd.h>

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
  double v = 0;                 // forward speed, m/s
  bool right_wheel = true;      // does the right wheel roll too
  int cls = 0;                  // ground class under the wheels
  double bumper_n = 0;          // push-back on the bumper
  int veg_class = sim::kNoClass;
  int stems = 0;                // stems bent against the bumper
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
  tl.events.push_back({1.0, "mallet", "bumper-suite", 0, 0, 0, 400});
  tl.events.push_back({1.5, "mallet", "axle-suite", 0, 0, 0, 400});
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
    for (int i = 0; i < nfft; ++i) in.at<double>(0, i) = x[s + i] * 0.5 * (1 - std::cos(2 * kPi * i / nfft));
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
      const std::string axle = std::string(kind) + "-axle-up", bumper = std::string(kind) + "-bumper-up";
      const Sig a = Load(f, axle), b = Load(f, bumper);
      const double ra = HighPassRms(a.Between(3, 6.5), a.rate, 20), rb = HighPassRms(b.Between(3, 6.5), b.rate, 20);
      EXPECT_GT(Db(ra / rb), 6.0) << axle << " vs " << bumper << " on class " << cls;
    }
    fs::remove_all(f.dir);
  }
}

TEST(ProprioTest, AboveGroundContactsDominateTheBumperForwardAxis) {
  Fixture f = Thesis("bramble");
  const auto tl = MakeTimeline(8, [](double t) {
    Act a{t > 2 ? 0.5 : 0.0};
    if (t > 4) a.veg_class = static_cast<int>(TerrainClass::kBramble), a.stems = 5, a.bumper_n = 40, a.v = 0.3;
    return a;
  });
  auto events = tl;
  for (double t = 4.02; t < 8; t += 0.07) events.events.push_back({t, "stem_contact", "bramble", 0, 0, 0, 0});
  for (double t = 4.05; t < 8; t += 0.21) events.events.push_back({t, "stem_override", "bramble", 0, 0, 0, 0});
  std::sort(events.events.begin(), events.events.end(), [](auto& x, auto& y) { return x.t < y.t; });
  SynthesizeProprio(f.sc, f.suite, events, pipeline::WavSinks(f.dir.string()), 2);
  const Sig bf = Load(f, "iepe10g-bumper-forward"), au = Load(f, "iepe10g-axle-up");
  const double in_bramble = HighPassRms(bf.Between(4.5, 7.5), bf.rate, 100);
  const double axle = HighPassRms(au.Between(4.5, 7.5), au.rate, 100);
  EXPECT_GT(Db(in_bramble / axle), 3.0);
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
  const double near = Rms(Load(f, "near").Between(3, 5.5)), far = Rms(Load(f, "far").Between(3, 5.5));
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
    chain.AddButterworthLowPass(s.rate, sen->bandwidth_hz > 0 ? sen->bandwidth_hz : ty.bandwidth_hz, ty.lowpass_order);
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
    std::printf("board %s via %s: clock offset recovered to %.3f ms\n", b.name.c_str(), sen->name.c_str(),
                1e3 * std::abs(recovered - b.clock_offset_s));
    EXPECT_NEAR(recovered, b.clock_offset_s, 1e-3) << b.name << " via " << sen->name << " onset " << onset
                                                   << " peak " << peak;
  }
  fs::remove_all(f.dir);
}

TEST(ProprioTest, SameSeedSameSignalsAtOneAndTwoThreads) {
  Fixture a = Thesis("det1"), b = Thesis("det2");
  const auto tl = MakeTimeline(5, [](double t) { return Act{t > 2 ? 0.5 : 0.0, true, 1}; });
  SynthesizeProprio(a.sc, a.suite, tl, pipeline::WavSinks(a.dir.string()), 1);
  SynthesizeProprio(b.sc, b.suite, tl, pipeline::WavSinks(b.dir.string()), 2);
  ASSERT_FALSE(a.suite.sensors.empty());
  for (const auto& s : a.suite.sensors) {
    // Two missing (or empty) files would read as equal empty strings: both must exist and hold
    // more than a WAV header before their bytes are compared.
    const fs::path pa = a.dir / (s.name + ".wav"), pb = b.dir / (s.name + ".wav");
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
    EXPECT_TRUE(x == y) << s.name << " sizes " << x.size() << " " << y.size() << " first difference at byte " << first;
  }
  fs::remove_all(a.dir);
  fs::remove_all(b.dir);
}

}  // namespace
}  // namespace lagr::sensors
