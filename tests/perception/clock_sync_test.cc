// Clock synchronisation from the mallet bangs (perception/clock_sync.h) on synthetic TrialLogs
// whose board clocks are known: every sensor records each bang as a 1 ms half-sine through a
// 4th-order Butterworth low-pass at its bandwidth (the model of clock_sync.h), microphones
// later by their distance to the bang's site over 343 m/s, plus noise, motion after t_move and,
// in some tests, spurious onsets. The measured accuracy on the simulated thesis locales is the
// `slow` test ClockSyncLocale (run through ctest, which simulates a locale first).
#include "perception/clock_sync.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "perception/dataset.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// Response of an `order`-th order Butterworth low-pass at bw_hz to a 1 ms half-sine, tabulated
// every 2 us and scaled to a peak of 1.
struct Pulse {
  double dt = 2e-6;
  std::vector<double> y;
  Pulse(double bw_hz, int order = 4) {
    const double wc = 2 * kPi * bw_hz, dur = 1e-3;
    std::vector<std::complex<double>> p, e, g, st(order, 0.0);
    std::complex<double> gain = 1;
    for (int k = 0; k < order; ++k) {
      const double th = kPi * (2.0 * k + order + 1) / (2.0 * order);
      p.push_back(wc * std::complex<double>(std::cos(th), std::sin(th)));
      gain *= -p.back();
      e.push_back(std::exp(p.back() * dt));
      g.push_back((e.back() - 1.0) / p.back());
    }
    const auto n = static_cast<size_t>((dur + 10.0 / bw_hz) / dt);
    double peak = 0;
    for (size_t i = 0; i < n; ++i) {
      const double t = (i + 0.5) * dt;
      std::complex<double> v = t < dur ? std::sin(kPi * t / dur) : 0.0;
      for (int k = 0; k < order; ++k) v = st[k] = e[k] * st[k] + g[k] * v;
      y.push_back((gain * v).real());
      peak = std::max(peak, std::fabs(y.back()));
    }
    for (double& v : y) v /= peak;
  }
  double At(double t) const {
    if (t <= 0) return 0;
    const double p = t / dt;
    const auto i = static_cast<size_t>(p);
    if (i + 1 >= y.size()) return 0;
    return y[i] + (p - i) * (y[i + 1] - y[i]);
  }
};

struct SynthBoard {
  std::string name;
  double rate_hz, offset_s, drift_ppm;
};
struct SynthSensor {
  std::string name, board, medium;
  double bandwidth_hz;
  std::array<double, 3> pos;
  std::vector<double> bang_amp;  // per bang
  std::string mount = "m";
};
struct SynthLog {
  std::vector<SynthBoard> boards;
  std::vector<SynthSensor> sensors;
  std::vector<double> bang_t{1.0, 1.5};
  std::vector<std::array<double, 3>> bang_site{{0.36, 0, 0.26}, {0, 0.24, 0.195}};
  double t_move = 3.0, duration = 5.0;
  std::string robot_clock_board;
  double noise = 2e-4;
  bool motion = true;                                    // louder noise and impulses after t_move
  std::vector<std::pair<std::string, double>> spurious;  // (board, robot time): a lone onset
};

// The default log: a 400 Hz reference board that hears only the bumper bang, a 48 kHz
// microphone board (two microphones, both bangs), a 12.5 kHz accelerometer board and a
// 25.6 kHz board with one sensor at each suite.
SynthLog DefaultLog() {
  SynthLog s;
  s.boards = {{"mics", 48000, 0.25, 20},
              {"lowlevel", 400, 0, 0},
              {"daq", 12500, 0.8, -30},
              {"ni", 25600, -0.2, 45}};
  s.sensors = {
      {"mic-bumper", "mics", "air", 20000, {0.38, 0, 0.40}, {0.3, 0.1}, "mic-bumper"},
      {"mic-axle", "mics", "air", 20000, {0.05, 0.22, 0.24}, {0.1, 0.3}, "mic-axle"},
      {"imu-z", "lowlevel", "solid", 100, {-0.3, 0, 0.85}, {0.2, 0.0}, "imu"},
      {"acc-bumper", "daq", "solid", 500, {0.36, 0, 0.26}, {0.4, 0.001}, "bumper-suite"},
      {"acc-axle", "daq", "solid", 500, {0, 0.24, 0.195}, {0.001, 0.4}, "axle-suite"},
      {"contact-bumper", "ni", "solid", 5000, {0.36, 0, 0.26}, {0.3, 0.0}, "bumper-suite"},
      {"contact-axle", "ni", "solid", 5000, {0, 0.24, 0.195}, {0.0, 0.3}, "axle-suite"},
  };
  s.robot_clock_board = "lowlevel";
  return s;
}

double Gauss(std::mt19937_64& g) {
  // Box-Muller on the raw engine (standard distributions differ between libraries).
  const double u1 = (static_cast<double>(g() >> 11) + 1.0) / 9007199254740993.0;
  const double u2 = static_cast<double>(g() >> 11) / 9007199254740992.0;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
}

double Dist(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

void WriteSynthLog(const fs::path& dir, const SynthLog& s) {
  fs::remove_all(dir);
  std::string y =
      "format: lagrsim-triallog\nversion: 1\nlocale: {id: synth, role: current}\n"
      "robot: {wheel_track_m: 0.66, wheel_radius_m: 0.195, bumper_front_x_m: 0.42}\n"
      "procedure: {speed_mps: 0.5, waypoint_spacing_m: 2.0}\n";
  char b[512];
  std::snprintf(b, sizeof b, "duration_s: %.3f\nend: {reason: stall}\nstops: []\n", s.duration);
  y += b;
  std::snprintf(b, sizeof b,
                "moving_intervals:\n  - {index: 0, to_waypoint: -1, t_start: %.3f, t_end: %.3f, "
                "t_cv_start: %.3f, t_cv_end: %.3f}\nsensors:\n",
                s.t_move, s.duration - 0.1, s.t_move + 0.2, s.duration - 0.3);
  y += b;
  for (const SynthSensor& x : s.sensors) {
    double rate = 0;
    for (const SynthBoard& bd : s.boards)
      if (bd.name == x.board) rate = bd.rate_hz;
    std::snprintf(b, sizeof b,
                  "  - {name: %s, type: t, medium: %s, unit: g, range: 1, gain: 1, mount: %s, "
                  "mount_pos_m: [%.4f, %.4f, %.4f], axis: [0, 0, 1], bandwidth_hz: %g, board: %s, "
                  "rate_hz: %g, file: proprio/%s.wav}\n",
                  x.name.c_str(), x.medium.c_str(), x.mount.c_str(), x.pos[0], x.pos[1], x.pos[2],
                  x.bandwidth_hz, x.board.c_str(), rate, x.name.c_str());
    y += b;
  }
  WriteText(dir / "trial.yaml", y);
  std::string pose = "t,x,y,yaw,speed\n";
  for (int i = 0; i * 0.01 <= s.duration + 1e-9; ++i) {
    std::snprintf(b, sizeof b, "%.3f,0,0,0,0\n", i * 0.01);
    pose += b;
  }
  WriteText(dir / "pose.csv", pose);
  std::snprintf(b, sizeof b, "t_start,t_end,class\n%.3f,%.3f,grass\n", s.t_move + 0.2,
                s.duration - 0.3);
  WriteText(dir / "labels/intervals.csv", b);
  std::string clocks = "boards:\n", truth = "boards:\n";
  for (const SynthBoard& bd : s.boards) {
    std::string sig;
    for (const SynthSensor& x : s.sensors)
      if (x.board == bd.name) sig += (sig.empty() ? "" : ", ") + x.name;
    clocks += "  - {name: " + bd.name + ", rate_hz: " + std::to_string(int(bd.rate_hz)) +
              ", signals: [" + sig + "]}\n";
    std::snprintf(b, sizeof b, "  - {name: %s, clock_offset_s: %.9g, clock_drift_ppm: %.9g}\n",
                  bd.name.c_str(), bd.offset_s, bd.drift_ppm);
    truth += b;
  }
  if (!s.robot_clock_board.empty()) clocks += "robot_clock_board: " + s.robot_clock_board + "\n";
  WriteText(dir / "proprio/clocks.yaml", clocks);
  WriteText(dir / "truth/clocks.yaml", truth);

  std::map<double, Pulse> pulses;
  std::mt19937_64 rng(12345);
  // Motion impulses: physical events every board records.
  std::vector<double> impulses;
  if (s.motion)
    for (double t = s.t_move + 0.15; t < s.duration; t += 0.31) impulses.push_back(t);
  for (const SynthSensor& x : s.sensors) {
    const SynthBoard* bd = nullptr;
    for (const SynthBoard& c : s.boards)
      if (c.name == x.board) bd = &c;
    const Pulse& h = pulses.try_emplace(x.bandwidth_hz, x.bandwidth_hz).first->second;
    const double scale = 1 + bd->drift_ppm * 1e-6;
    const auto n =
        static_cast<size_t>(std::ceil((bd->offset_s + scale * s.duration) * bd->rate_hz));
    std::vector<float> v(n);
    const bool air = x.medium == "air";
    for (size_t k = 0; k < n; ++k) {
      const double t = (k / bd->rate_hz - bd->offset_s) / scale;  // robot time of sample k
      double val = s.noise * Gauss(rng);
      if (s.motion && t > s.t_move) val += 10 * s.noise * Gauss(rng);
      for (size_t j = 0; j < s.bang_t.size(); ++j) {
        const double delay = air ? Dist(x.pos, s.bang_site[j]) / 343.0 : 0.0;
        if (j < x.bang_amp.size()) val += x.bang_amp[j] * h.At(t - s.bang_t[j] - delay);
      }
      for (double ti : impulses) val += 0.05 * h.At(t - ti);
      for (const auto& [board, ts] : s.spurious)
        if (board == x.board) val += 0.2 * h.At(t - ts);
      v[k] = static_cast<float>(std::clamp(val, -1.0, 1.0));
    }
    triallog::WriteSignalWav((dir / "proprio" / (x.name + ".wav")).string(), v, bd->rate_hz);
  }
}

class ClockSyncTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lagr_clock_sync_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  ClockEstimate Estimate(const SynthLog& s, const ClockSyncOptions& o = {}) {
    WriteSynthLog(dir_, s);
    return EstimateClocks(ReadTrialLog(dir_.string()), ReadProprio(dir_.string()), o);
  }
  // The error of `est` for board b: estimated minus true robot time of one board instant, s.
  static double ErrorAt(const BoardClock& est, const SynthBoard& b, double t_robot) {
    const double tb = b.offset_s + (1 + b.drift_ppm * 1e-6) * t_robot;
    return (tb - est.clock_offset_s) / (1 + est.clock_drift_ppm * 1e-6) - t_robot;
  }
  std::string ErrorOf(const SynthLog& s, const ClockSyncOptions& o = {}) {
    try {
      Estimate(s, o);
    } catch (const TrialLogError& e) {
      std::string msg = e.what();
      const std::string d = dir_.string();
      for (size_t at; (at = msg.find(d)) != std::string::npos;) msg.replace(at, d.size(), "{LOG}");
      return msg;
    }
    return "<no error>";
  }
  fs::path dir_;
};

// The latency of the independent model above: the first time its response reaches `fraction`
// of its peak (interpolated between its 2 us samples), less the time the 1 ms half-sine itself
// takes to reach that fraction of its peak (the onset the detector would see without a filter).
double ModelLatency(double bw_hz, int order, double fraction) {
  const double own = 1e-3 * std::asin(fraction) / kPi;
  const Pulse p(bw_hz, order);
  for (size_t i = 0; i < p.y.size(); ++i)
    if (p.y[i] >= fraction) {
      // y[i] is the response at (i + 0.5) dt (see Pulse).
      if (i == 0) return std::max(0.0, 0.5 * p.dt - own);
      const double f = (fraction - p.y[i - 1]) / (p.y[i] - p.y[i - 1]);
      return std::max(0.0, (i - 0.5 + f) * p.dt - own);
    }
  ADD_FAILURE() << "the model never reaches " << fraction;
  return 0;
}

TEST(BangLatencyTest, FollowsTheBandwidth) {
  // Against the model of the synthetic logs (Pulse), to within 5 us (its 2 us steps: sampled
  // at mid-step, the state taken at the end of the step).
  for (const auto& [bw, order] : std::vector<std::pair<double, int>>{
           {50, 4}, {100, 4}, {500, 4}, {1000, 4}, {5000, 4}, {10000, 4}, {500, 2}, {500, 6}}) {
    SCOPED_TRACE(testing::Message() << bw << " Hz, order " << order);
    EXPECT_NEAR(BangLatency(bw, order, 1e-3, 0.2), ModelLatency(bw, order, 0.2), 5e-6);
    EXPECT_NEAR(BangLatency(bw, order, 1e-3, 0.5), ModelLatency(bw, order, 0.5), 5e-6);
  }
  // The documented values (of the model): ADXL335 (500 Hz) ~0.6 ms, the IMU (100 Hz) ~2 ms,
  // wideband ~0.
  EXPECT_NEAR(ModelLatency(500, 4, 0.2), 0.63e-3, 0.02e-3);
  EXPECT_NEAR(ModelLatency(100, 4, 0.2), 1.95e-3, 0.03e-3);
  EXPECT_NEAR(ModelLatency(10000, 4, 0.2), 0.04e-3, 0.01e-3);
  EXPECT_LT(BangLatency(1e6, 4, 1e-3, 0.2), 2e-6);
  double prev = 1;
  for (double bw : {50.0, 100.0, 200.0, 500.0, 1000.0, 5000.0, 20000.0}) {
    const double l = BangLatency(bw, 4, 1e-3, 0.2);
    EXPECT_LT(l, prev) << bw;
    prev = l;
  }
  EXPECT_GT(BangLatency(500, 6, 1e-3, 0.2), BangLatency(500, 4, 1e-3, 0.2));
  EXPECT_THROW(BangLatency(0, 4, 1e-3, 0.2), std::invalid_argument);
  EXPECT_THROW(BangLatency(100, 9, 1e-3, 0.2), std::invalid_argument);
  EXPECT_THROW(BangLatency(100, 4, 0, 0.2), std::invalid_argument);
  EXPECT_THROW(BangLatency(100, 4, 1e-3, 1.0), std::invalid_argument);
}

TEST(ClockSyncOptionsTest, ListsEveryBadField) {
  ClockSyncOptions o;
  o.min_snr = 0;
  o.onset_fraction = 1.5;
  o.assumed_lowpass_order = 0;
  try {
    o.ValidateOrThrow();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "clock sync options: min_snr must be > 0; onset_fraction must be in (0, 1); "
                 "assumed_lowpass_order must be in 1..8");
  }
  EXPECT_NO_THROW(ClockSyncOptions{}.ValidateOrThrow());
}

TEST_F(ClockSyncTest, RecoversKnownOffsets) {
  const SynthLog s = DefaultLog();
  const ClockEstimate est = Estimate(s);
  EXPECT_EQ(est.reference_board, "lowlevel");
  EXPECT_TRUE(est.reference_given);
  EXPECT_DOUBLE_EQ(est.window_end_s, 2.8);  // t_move less motion_guard_s
  ASSERT_EQ(est.bang_times_s.size(), 2u);
  // The onset measured is the pulse's 20 % point, 0.064 ms after it starts; the reference's
  // 400 Hz samples place it to about 0.12 ms (the error every other board inherits).
  EXPECT_NEAR(est.bang_times_s[0], 1.0 + 0.064e-3, 0.15e-3);
  EXPECT_NEAR(est.bang_times_s[1], 1.5 + 0.064e-3, 0.15e-3);
  // The sites: the bumper suite, then the axle suite (from the solid sensors).
  ASSERT_TRUE(est.bang_site_known[0] && est.bang_site_known[1]);
  EXPECT_NEAR(Dist(est.bang_sites_m[0], {0.36, 0, 0.26}), 0, 1e-9);
  EXPECT_NEAR(Dist(est.bang_sites_m[1], {0, 0.24, 0.195}), 0, 1e-9);
  ASSERT_EQ(est.boards.size(), 4u);
  for (size_t b = 0; b < s.boards.size(); ++b) {
    const BoardSync& bs = est.boards[b];
    SCOPED_TRACE(bs.clock.name);
    EXPECT_EQ(bs.clock.name, s.boards[b].name);
    EXPECT_EQ(bs.reference, bs.clock.name == "lowlevel");
    EXPECT_FALSE(bs.drift_estimated);
    EXPECT_EQ(bs.clock.clock_drift_ppm, 0);
    // Within 0.15 ms at the bangs, and within 30 us of each other (the reference's onset is
    // the common error); the unestimated drift adds drift x time at the end.
    EXPECT_NEAR(ErrorAt(bs.clock, s.boards[b], 1.25), 0, 0.15e-3);
    if (!bs.reference) {
      EXPECT_NEAR(
          ErrorAt(bs.clock, s.boards[b], 1.25) - ErrorAt(est.boards[0].clock, s.boards[0], 1.25), 0,
          30e-6);
    }
    EXPECT_NEAR(ErrorAt(bs.clock, s.boards[b], 5.0) - ErrorAt(bs.clock, s.boards[b], 1.25),
                s.boards[b].drift_ppm * 1e-6 * (5.0 - 1.25), 5e-6);
    EXPECT_GT(bs.score, 100);
    EXPECT_LT(bs.residual_rms_s, 30e-6);
  }
  EXPECT_EQ(est.boards[1].clock.clock_offset_s, 0);
  EXPECT_EQ(est.boards[1].bangs.size(), 1u);  // the reference heard the bumper bang only
  EXPECT_EQ(est.boards[0].bangs.size(), 2u);
  // Search windows: the reference over robot time [0, t_move], others widened by 3 s.
  EXPECT_DOUBLE_EQ(est.boards[1].search_begin_s, 0);
  EXPECT_DOUBLE_EQ(est.boards[1].search_end_s, 2.8);
  EXPECT_DOUBLE_EQ(est.boards[2].search_begin_s, 0);
  EXPECT_NEAR(est.boards[2].search_end_s, 0.8 + 5.0 * (1 - 30e-6), 1e-4);  // its recording
  // Microphones: acoustic delay from the site subtracted.
  const SignalOnset* mic = nullptr;
  for (const SignalOnset& o : est.boards[0].onsets)
    if (o.signal == "mic-axle" && o.bang == 0) mic = &o;
  ASSERT_NE(mic, nullptr);
  EXPECT_TRUE(mic->air);
  EXPECT_NEAR(mic->acoustic_delay_s, Dist({0.05, 0.22, 0.24}, {0.36, 0, 0.26}) / 343, 1e-9);
  // The reference heard one of two bangs: the assumption is reported.
  ASSERT_EQ(est.warnings.size(), 1u);
  EXPECT_EQ(est.warnings[0],
            "board 'lowlevel': its onsets fit the other boards' equally well with 1 coinciding "
            "onset(s) under more than one shift; took the one matching the earliest bangs");
  EXPECT_EQ(est.Of("daq").name, "daq");
  EXPECT_EQ(est.Clocks().size(), 4u);
  EXPECT_THROW(est.Of("nope"), TrialLogError);
}

TEST_F(ClockSyncTest, SpuriousOnsetsAndMotionDoNotDisturb) {
  SynthLog s = DefaultLog();
  // A lone knock on one board just after the recording starts (like the robot settling).
  s.spurious = {{"daq", 0.05}, {"ni", 2.3}};
  const ClockEstimate est = Estimate(s);
  ASSERT_EQ(est.bang_times_s.size(), 2u);
  for (size_t b = 0; b < s.boards.size(); ++b)
    EXPECT_NEAR(ErrorAt(est.boards[b].clock, s.boards[b], 1.25), 0, 0.15e-3) << s.boards[b].name;
  // Each knock is detected (an onset near its board time on every signal of its board) and
  // assigned to no bang.
  for (const auto& [board, t_robot] : s.spurious) {
    size_t b = 0;
    while (b < s.boards.size() && s.boards[b].name != board) ++b;
    ASSERT_LT(b, s.boards.size());
    const double t_board = s.boards[b].offset_s + (1 + s.boards[b].drift_ppm * 1e-6) * t_robot;
    int found = 0;
    for (const SignalOnset& o : est.boards[b].onsets)
      if (std::fabs(o.board_time_s - t_board) < 0.01) {
        ++found;
        EXPECT_EQ(o.bang, -1) << board << " " << o.signal;
      }
    EXPECT_EQ(found, 2) << "onsets of the knock on '" << board << "' at board time " << t_board;
  }
}

TEST_F(ClockSyncTest, ThreadCountDoesNotChangeTheResult) {
  const SynthLog s = DefaultLog();
  WriteSynthLog(dir_, s);
  const TrialLog log = ReadTrialLog(dir_.string());
  const ProprioLog p = ReadProprio(dir_.string());
  ClockSyncOptions one, four;
  one.threads = 1;
  four.threads = 4;
  const ClockEstimate a = EstimateClocks(log, p, one), b = EstimateClocks(log, p, four);
  std::vector<Signal> sig;
  for (const SensorInfo& si : p.sensors) sig.push_back(LoadSignal(p, si.name));
  const ClockEstimate c = EstimateClocks(log, p, sig, one);
  ASSERT_EQ(a.boards.size(), 4u);
  ASSERT_EQ(b.boards.size(), a.boards.size());
  ASSERT_EQ(c.boards.size(), a.boards.size());
  EXPECT_EQ(a.bang_times_s, b.bang_times_s);
  EXPECT_EQ(a.bang_times_s, c.bang_times_s);
  // Four threads and pre-loaded signals: the same clocks and the same onsets, bit for bit.
  for (const ClockEstimate* other : {&b, &c}) {
    SCOPED_TRACE(other == &b ? "four threads" : "pre-loaded signals");
    for (size_t i = 0; i < a.boards.size(); ++i) {
      EXPECT_EQ(a.boards[i].clock.clock_offset_s, other->boards[i].clock.clock_offset_s);
      EXPECT_EQ(a.boards[i].clock.clock_drift_ppm, other->boards[i].clock.clock_drift_ppm);
      EXPECT_EQ(a.boards[i].residual_rms_s, other->boards[i].residual_rms_s);
      ASSERT_FALSE(a.boards[i].onsets.empty());
      ASSERT_EQ(a.boards[i].onsets.size(), other->boards[i].onsets.size());
      for (size_t k = 0; k < a.boards[i].onsets.size(); ++k) {
        EXPECT_EQ(a.boards[i].onsets[k].signal, other->boards[i].onsets[k].signal);
        EXPECT_EQ(a.boards[i].onsets[k].board_time_s, other->boards[i].onsets[k].board_time_s);
        EXPECT_EQ(a.boards[i].onsets[k].bang, other->boards[i].onsets[k].bang);
      }
    }
  }
}

TEST_F(ClockSyncTest, WithoutReferenceTheFirstBoardIsRobotTime) {
  SynthLog s = DefaultLog();
  s.robot_clock_board.clear();
  const ClockEstimate est = Estimate(s);
  EXPECT_FALSE(est.reference_given);
  EXPECT_EQ(est.reference_board, "mics");
  EXPECT_TRUE(est.boards[0].reference);
  EXPECT_EQ(est.boards[0].clock.clock_offset_s, 0);
  // Offsets relative to the first board's clock (near the bangs).
  for (size_t b = 1; b < s.boards.size(); ++b) {
    const double mics_at_bang = 0.25 + (1 + 20e-6) * 1.25;
    const double want =
        s.boards[b].offset_s + (1 + s.boards[b].drift_ppm * 1e-6) * 1.25 - mics_at_bang;
    EXPECT_NEAR(est.boards[b].clock.clock_offset_s, want, 0.15e-3) << s.boards[b].name;
  }
  ASSERT_GE(est.warnings.size(), 1u);
  EXPECT_EQ(est.warnings[0],
            dir_.string() +
                "/proprio/clocks.yaml names no robot_clock_board: board 'mics' (the "
                "first) stands for robot time, so labels and poses are off by its "
                "real clock offset");
}

TEST_F(ClockSyncTest, DriftFromBangsFarApart) {
  // One bang at the start, one 40 s later (e.g. after the trial): the drift is fitted.
  SynthLog s;
  s.boards = {{"lowlevel", 400, 0, 0}, {"daq", 4000, 0.6, 50}, {"mics", 8000, 1.1, -35}};
  s.sensors = {{"imu-z", "lowlevel", "solid", 100, {-0.3, 0, 0.85}, {0.05, 0.05}},
               {"acc", "daq", "solid", 1000, {0.36, 0, 0.26}, {0.3, 0.3}},
               {"mic", "mics", "air", 3000, {0.38, 0, 0.4}, {0.3, 0.3}}};
  s.bang_t = {1.0, 41.0};
  s.bang_site = {{0.36, 0, 0.26}, {0.36, 0, 0.26}};
  s.t_move = 43;
  s.duration = 45;
  s.robot_clock_board = "lowlevel";
  const ClockEstimate est = Estimate(s);
  ASSERT_EQ(est.bang_times_s.size(), 2u);
  for (size_t b = 1; b < 3; ++b) {
    SCOPED_TRACE(s.boards[b].name);
    EXPECT_TRUE(est.boards[b].drift_estimated);
    EXPECT_NEAR(est.boards[b].clock.clock_drift_ppm, s.boards[b].drift_ppm, 2.0);
    EXPECT_NEAR(ErrorAt(est.boards[b].clock, s.boards[b], 1.0), 0, 0.2e-3);
    EXPECT_NEAR(ErrorAt(est.boards[b].clock, s.boards[b], 45.0), 0, 0.2e-3);
  }
  // Below drift_min_span_s the drift stays 0.
  ClockSyncOptions o;
  o.drift_min_span_s = 50;
  const ClockEstimate fixed = Estimate(s, o);
  EXPECT_FALSE(fixed.boards[1].drift_estimated);
  EXPECT_EQ(fixed.boards[1].clock.clock_drift_ppm, 0);
}

TEST_F(ClockSyncTest, OneBoardNeedsNoBang) {
  SynthLog s;
  s.boards = {{"lowlevel", 400, 0, 0}};
  s.sensors = {{"imu-z", "lowlevel", "solid", 100, {-0.3, 0, 0.85}, {0.0, 0.0}}};
  s.robot_clock_board = "lowlevel";
  const ClockEstimate est = Estimate(s);
  ASSERT_EQ(est.boards.size(), 1u);
  EXPECT_EQ(est.boards[0].clock.clock_offset_s, 0);
  EXPECT_TRUE(est.bang_times_s.empty());
}

TEST_F(ClockSyncTest, BoardWithoutBangIsAnError) {
  SynthLog s = DefaultLog();
  for (SynthSensor& x : s.sensors)
    if (x.board == "daq") x.bang_amp = {0, 0};
  s.motion = false;
  EXPECT_EQ(ErrorOf(s),
            "{LOG}/proprio/clocks.yaml:4:5: error: board 'daq': no mallet bang found in board "
            "time [0.000, 5.800] s (robot time [0, 2.800] s, up to motion_guard_s before the "
            "first moving interval, widened by max_offset_s = 3 s for its unknown offset; no "
            "onset triggered; signals: acc-bumper, acc-axle)");
  // The reference is searched on the robot's clock only.
  s = DefaultLog();
  s.motion = false;
  s.sensors[2].bang_amp = {0, 0};
  s.spurious = {{"lowlevel", 3.5}};  // after motion starts: outside its window
  EXPECT_EQ(ErrorOf(s),
            "{LOG}/proprio/clocks.yaml:3:5: error: board 'lowlevel': no mallet bang found in "
            "board time [0.000, 2.800] s (robot time [0, 2.800] s, up to motion_guard_s before "
            "the first moving interval, on the robot's clock; no onset triggered; signals: "
            "imu-z)");
}

TEST_F(ClockSyncTest, OffsetBeyondTheLimitIsAnError) {
  SynthLog s = DefaultLog();
  ClockSyncOptions o;
  o.max_offset_s = 0.5;  // 'daq' runs 0.8 s ahead: its bangs still lie in its window
  EXPECT_EQ(ErrorOf(s, o),
            "{LOG}/proprio/clocks.yaml:4:5: error: board 'daq': its onsets fit the other boards' "
            "only at a clock offset of 0.800 s, beyond max_offset_s = 0.5 s");
}

TEST_F(ClockSyncTest, RobotClockBoardIsReadAndChecked) {
  SynthLog s = DefaultLog();
  WriteSynthLog(dir_, s);
  EXPECT_EQ(ReadProprio(dir_.string()).robot_clock_board, "lowlevel");
  s.robot_clock_board = "lowlevl";
  WriteSynthLog(dir_, s);
  try {
    ReadProprio(dir_.string());
    FAIL() << "no error";
  } catch (const TrialLogError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir_.string() +
                  "/proprio/clocks.yaml:6:1: error: robot_clock_board: 'lowlevl' is "
                  "not a board of this file (boards: mics, lowlevel, daq, ni)");
  }
  s.robot_clock_board.clear();
  WriteSynthLog(dir_, s);
  EXPECT_EQ(ReadProprio(dir_.string()).robot_clock_board, "");
}

TEST_F(ClockSyncTest, EstimatedClocksFeedTheDataset) {
  const SynthLog s = DefaultLog();
  WriteSynthLog(dir_, s);
  ClockEstimate est;
  const auto cache = OpenFeatureCache(dir_.string(), {}, {}, &est);
  EXPECT_EQ(cache->Clock("daq").clock_offset_s, est.Of("daq").clock_offset_s);
  EXPECT_NEAR(cache->Clock("daq").clock_offset_s, 0.8, 0.2e-3);
  // The label [3.2, 4.7] s: 14 windows of 0.2 s on every board.
  for (const char* sensor : {"mic-bumper", "imu-z", "acc-axle", "contact-bumper"})
    EXPECT_EQ(cache->Features(sensor, 0.2, FeatureSet::kGiannaShape)->labelled.size(), 14u)
        << sensor;
}

// Accuracy on a simulated thesis locale: the ctest test perception_sync_locale (label `slow`,
// tests/perception/sync_locale.sh) simulates one with the lagrsim binary and passes its TrialLog
// in LAGR_SYNC_LOG. The test exists only then (registered below), so no ordinary run lists a
// test that always skips.
class ClockSyncLocaleAccuracy : public ::testing::Test {
 public:
  explicit ClockSyncLocaleAccuracy(std::string dir) : dir_(std::move(dir)) {}
  void TestBody() override;

 private:
  std::string dir_;
};

[[maybe_unused]] const bool kClockSyncLocaleRegistered = [] {
  const char* dir = std::getenv("LAGR_SYNC_LOG");
  if (!dir || !*dir) return false;
  const std::string d = dir;
  ::testing::RegisterTest("ClockSyncLocale", "MeasuredAccuracy", nullptr, nullptr, __FILE__,
                          __LINE__,
                          [d]() -> ::testing::Test* { return new ClockSyncLocaleAccuracy(d); });
  return true;
}();

void ClockSyncLocaleAccuracy::TestBody() {
  const char* dir = dir_.c_str();
  const TrialLog log = ReadTrialLog(dir);
  const ProprioLog p = ReadProprio(dir);
  ASSERT_FALSE(p.robot_clock_board.empty());
  const ClockEstimate est = EstimateClocks(log, p);
  const TrueClocks truth = ReadTrueClocks(dir);
  ASSERT_TRUE(truth.present);
  ASSERT_EQ(est.bang_times_s.size(), 2u);
  for (const BoardSync& b : est.boards) {
    const BoardClock t = truth.Of(b.clock.name);
    auto error = [&](double tr) {
      const double tb = t.clock_offset_s + (1 + t.clock_drift_ppm * 1e-6) * tr;
      return b.clock.RobotTime(tb, 1.0) - tr;
    };
    // Measured on the seven thesis locales (error of the robot time of a board instant, ms,
    // largest |error| over the four boards other than the reference):
    //   locale       at the bang (1 s)   at the end of the trial
    //   bramble1-1   0.55 (audio)        5.09 (labjack, 55 ppm over 89 s)
    //   bush4-1      0.49                3.79
    //   sea2-11      0.52                4.70
    //   tree2-1      0.54                4.31
    //   veg2-1       0.47                4.11
    //   wood1-7      0.53                4.10
    //   wood1-8      0.50                3.59
    // At the bang the reference's own onset dominates: the IMU's 400 Hz samples of a 100 Hz
    // signal whose rigid-body path the simulator smooths further put it ~0.55 ms late, and
    // every board inherits that; the boards agree with each other to ~0.3 ms. At the end the
    // drift, not estimated from bangs 0.5 s apart, adds drift x duration.
    EXPECT_LT(std::fabs(error(1.0)), 1.0e-3) << b.clock.name;
    EXPECT_LT(std::fabs(error(log.duration_s)),
              1.0e-3 + std::fabs(t.clock_drift_ppm) * 1e-6 * log.duration_s)
        << b.clock.name;
    std::printf(
        "%-16s offset %.6f s (true %.6f), error %+.3f ms at the bang, %+.3f ms at the "
        "end (%.1f s)\n",
        b.clock.name.c_str(), b.clock.clock_offset_s, t.clock_offset_s, error(1.0) * 1e3,
        error(log.duration_s) * 1e3, log.duration_s);
  }
}

}  // namespace
}  // namespace lagr::perception
