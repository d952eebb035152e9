#include "triallog/proprio_io.h"

#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;

// A hand-written TrialLog with two boards and three signals. Line numbers matter: the error
// tests pin them (sensors start at line 11).
const char* kTrialYaml = R"(format: lagrsim-triallog
version: 1
locale: {id: synth-1, role: current}
robot: {wheel_track_m: 0.66, wheel_radius_m: 0.195, bumper_front_x_m: 0.42}
procedure: {speed_mps: 0.5, waypoint_spacing_m: 2.0}
duration_s: 2.0
end: {reason: stall}
stops: []
moving_intervals: []
sensors:
  - {name: snowball, type: BlueSnowball, medium: air, unit: Pa, range: 20, gain: 1, mount: mast, mount_pos_m: [0.1, 0, 1.2], axis: [1, 0, 0], bandwidth_hz: 10000, board: mics, rate_hz: 8000, file: proprio/snowball.wav}
  - {name: imu-zAccel, type: XsensMTi, medium: solid, unit: g, range: 5, gain: 1, mount: mast, mount_pos_m: [0, 0, 1], axis: [0, 0, 1], bandwidth_hz: 100, board: xsens, rate_hz: 400, file: proprio/imu-zAccel.wav}
  - name: vt500-bumper
    type: VT500Water
    medium: air
    unit: Pa
    range: 50
    gain: 2.5
    mount: bumper
    mount_pos_m: [0.45, 0, 0.3]
    axis: [1, 0, 0]
    bandwidth_hz: 20000
    board: mics
    rate_hz: 8000
    file: proprio/vt500-bumper.wav
    samples: 16100
    clipped: 3
)";
const char* kClocksYaml = R"(boards:
  - {name: mics, rate_hz: 8000, bits: 24, signals: [snowball, vt500-bumper]}
  - {name: xsens, rate_hz: 400, signals: [imu-zAccel]}
)";
const char* kTruthClocksYaml = R"(boards:
  - {name: mics, clock_offset_s: 0.25, clock_drift_ppm: -40}
  - {name: xsens, clock_offset_s: -0.125, clock_drift_ppm: 100}
)";

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Replace(std::string s, const std::string& a, const std::string& b) {
  const size_t at = s.find(a);
  EXPECT_NE(at, std::string::npos) << "test edit: '" << a << "' not found";
  if (at != std::string::npos) s.replace(at, a.size(), b);
  return s;
}

// Sample k of a test signal: a ramp, so that a sample's index can be told from its value.
float Ramp(size_t k, size_t n) { return static_cast<float>(k) / static_cast<float>(n); }

// Writes a WAV with any channel count, format and values (for the bad files).
void WriteRawWav(const fs::path& p, int rate, int channels, int format,
                 const std::vector<float>& interleaved) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size()) / channels);
  sf_close(f);
}

class ProprioIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lagr_proprio_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    WriteText(dir_ / "trial.yaml", kTrialYaml);
    WriteText(dir_ / "pose.csv", "t,x,y,yaw,speed\n0.0,0,0,0,0\n1.0,0.5,0,0,0.5\n2.0,1.0,0,0,0\n");
    WriteText(dir_ / "labels/intervals.csv", "t_start,t_end,class\n0.5,1.5,grass\n");
    WriteText(dir_ / "proprio/clocks.yaml", kClocksYaml);
    WriteText(dir_ / "truth/clocks.yaml", kTruthClocksYaml);
    for (auto [name, rate] : {std::pair<const char*, int>{"snowball", 8000},
                              {"imu-zAccel", 400},
                              {"vt500-bumper", 8000}}) {
      const size_t n = 2 * rate + 100;
      std::vector<float> x(n);
      for (size_t k = 0; k < n; ++k) x[k] = Ramp(k, n);
      WriteSignalWav((dir_ / "proprio" / (std::string(name) + ".wav")).string(), x, rate);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The error of reading the log (ReadProprio, then LoadSignal of `signal`), paths made
  // relative to the log.
  std::string ErrorOf(const std::string& signal = "snowball") {
    try {
      const ProprioLog p = ReadProprio(dir_.string());
      LoadSignal(p, signal);
    } catch (const TrialLogError& e) {
      std::string msg = e.what();
      const std::string prefix = dir_.string() + "/";
      for (size_t at; (at = msg.find(prefix)) != std::string::npos;) msg.erase(at, prefix.size());
      return msg;
    }
    return "<no error>";
  }
  void EditFile(const std::string& file, const std::function<std::string(std::string)>& edit) {
    WriteText(dir_ / file, edit(ReadText(dir_ / file)));
  }

  fs::path dir_;
};

TEST_F(ProprioIoTest, ReadsSensorsBoardsAndSignals) {
  ASSERT_NO_THROW(ReadTrialLog(dir_.string()));  // the sensors: key does not disturb it
  const ProprioLog p = ReadProprio(dir_.string());
  ASSERT_EQ(p.sensors.size(), 3u);
  const SensorInfo& s = p.sensors[2];
  EXPECT_EQ(s.name, "vt500-bumper");
  EXPECT_EQ(s.type, "VT500Water");
  EXPECT_EQ(s.medium, "air");
  EXPECT_EQ(s.unit, "Pa");
  EXPECT_DOUBLE_EQ(s.range, 50);
  EXPECT_DOUBLE_EQ(s.gain, 2.5);
  EXPECT_EQ(s.mount, "bumper");
  EXPECT_EQ(s.mount_pos_m, (std::array<double, 3>{0.45, 0, 0.3}));
  EXPECT_EQ(s.axis, (std::array<double, 3>{1, 0, 0}));
  EXPECT_DOUBLE_EQ(s.bandwidth_hz, 20000);
  EXPECT_EQ(s.board, "mics");
  EXPECT_DOUBLE_EQ(s.rate_hz, 8000);
  EXPECT_EQ(s.file, "proprio/vt500-bumper.wav");
  EXPECT_EQ(s.samples, 16100u);  // optional keys
  EXPECT_EQ(s.clipped, 3u);
  EXPECT_EQ(p.sensors[1].samples, 0u);
  EXPECT_EQ(p.sensors[1].medium, "solid");
  ASSERT_EQ(p.boards.size(), 2u);
  EXPECT_EQ(p.boards[0].name, "mics");
  EXPECT_DOUBLE_EQ(p.boards[1].rate_hz, 400);
  EXPECT_EQ(p.boards[0].bits, 24);
  EXPECT_EQ(p.boards[1].bits, 0);
  EXPECT_EQ(p.boards[0].signals, (std::vector<std::string>{"snowball", "vt500-bumper"}));
  EXPECT_EQ(&p.Sensor("imu-zAccel"), &p.sensors[1]);
  EXPECT_EQ(p.FindSensor("nope"), nullptr);

  const Signal imu = LoadSignal(p, "imu-zAccel");
  EXPECT_EQ(imu.name, "imu-zAccel");
  EXPECT_EQ(imu.board, "xsens");
  EXPECT_DOUBLE_EQ(imu.rate_hz, 400);
  ASSERT_EQ(imu.samples.size(), 900u);
  for (size_t k = 0; k < imu.samples.size(); ++k) ASSERT_EQ(imu.samples[k], Ramp(k, 900));

  const TrueClocks truth = ReadTrueClocks(dir_.string());
  EXPECT_TRUE(truth.present);
  const BoardClock c = truth.Of("xsens");
  EXPECT_DOUBLE_EQ(c.clock_offset_s, -0.125);
  EXPECT_DOUBLE_EQ(c.clock_drift_ppm, 100);
  EXPECT_THROW(truth.Of("labjack"), TrialLogError);
}

TEST_F(ProprioIoTest, ASignalRoundTripsThroughTheWriter) {
  std::vector<float> x = {0.0f, 1.0f, -1.0f, 0.25f, -0.333333f, 1e-30f};
  WriteSignalWav((dir_ / "proprio/snowball.wav").string(), x, 8000);
  const Signal s = LoadSignal(ReadProprio(dir_.string()), "snowball");
  EXPECT_EQ(s.samples, x);  // exact: float in, float out
  EXPECT_THROW(WriteSignalWav((dir_ / "x.wav").string(), {1.5f}, 8000), std::runtime_error);
  EXPECT_THROW(WriteSignalWav((dir_ / "x.wav").string(), {NAN}, 8000), std::runtime_error);
  EXPECT_THROW(WriteSignalWav((dir_ / "x.wav").string(), {0.f}, 0.3), std::runtime_error);
  // A fractional rate (version 3: a 6.5 Hz wheel service) is written; the header holds it
  // rounded, trial.yaml's rate_hz is the authority.
  EXPECT_EQ(WavHeaderRate(6.5), 7);
  EXPECT_EQ(WavHeaderRate(8000), 8000);
  EXPECT_EQ(WavHeaderRate(0.3), 0);
  EXPECT_NO_THROW(WriteSignalWav((dir_ / "x.wav").string(), {0.f}, 6.5));
  EXPECT_THROW(WriteSignalWav((dir_ / "no/such/dir/x.wav").string(), {0.f}, 8000),
               std::runtime_error);
}

TEST_F(ProprioIoTest, ClockConversionsInvertEachOther) {
  const BoardClock c{"ni9234", 1.337, -40};
  const double rate = 51200;
  // t_board = offset + (1 + drift) t_robot and sample k at t_board = k / rate.
  EXPECT_NEAR(c.SampleIndex(10.0, rate), rate * (1.337 + (1 - 40e-6) * 10.0), 1e-6);
  EXPECT_NEAR(c.RobotTime(rate * 1.337, rate), 0.0, 1e-12);
  for (double t : {0.0, 0.1, 12.345, 600.0})
    EXPECT_NEAR(c.RobotTime(c.SampleIndex(t, rate), rate), t, 1e-9);
  for (double k : {0.0, 1.0, 123456.0})
    EXPECT_NEAR(c.SampleIndex(c.RobotTime(k, rate), rate), k, 1e-6);
  const BoardClock unknown;  // offset 0, drift 0: robot time is board time
  EXPECT_DOUBLE_EQ(unknown.RobotTime(400, 400), 1.0);
  const TrueClocks none;
  EXPECT_FALSE(none.present);
  EXPECT_EQ(none.Of("mics").clock_offset_s, 0);
  EXPECT_EQ(none.Of("mics").clock_drift_ppm, 0);
}

TEST_F(ProprioIoTest, IntervalsSelectTheSamplesOfRobotTime) {
  const ProprioLog p = ReadProprio(dir_.string());
  const Signal s = LoadSignal(p, "snowball");
  const BoardClock c = ReadTrueClocks(dir_.string()).Of("mics");  // 0.25 s, -40 ppm
  const SampleRange r = IntervalSamples(s, c, 0.5, 1.5);
  // First sample at or after robot time 0.5: k >= 8000 (0.25 + (1 - 40e-6) 0.5) = 5999.84.
  EXPECT_EQ(r.begin, 6000);
  EXPECT_EQ(r.end, 14000);  // k < 8000 (0.25 + (1 - 40e-6) 1.5) = 13999.52
  EXPECT_GE(c.RobotTime(r.begin, s.rate_hz), 0.5);
  EXPECT_LT(c.RobotTime(r.begin - 1, s.rate_hz), 0.5);
  EXPECT_LT(c.RobotTime(r.end - 1, s.rate_hz), 1.5);
  EXPECT_GE(c.RobotTime(r.end, s.rate_hz), 1.5);
  const std::vector<float> x = ExtractInterval(s, c, 0.5, 1.5);
  ASSERT_EQ(static_cast<int64_t>(x.size()), r.size());
  EXPECT_EQ(x.front(), s.samples[6000]);
  EXPECT_EQ(x.back(), s.samples[13999]);
  // Clipped to the recording; empty outside it or for an empty interval.
  EXPECT_EQ(IntervalSamples(s, c, -5, 0.1).begin, 0);
  EXPECT_EQ(IntervalSamples(s, c, 1.5, 99).end, static_cast<int64_t>(s.samples.size()));
  EXPECT_EQ(IntervalSamples(s, c, 50, 60).size(), 0);
  EXPECT_EQ(IntervalSamples(s, c, -9, -8).size(), 0);
  EXPECT_EQ(IntervalSamples(s, c, 1.0, 1.0).size(), 0);
  EXPECT_EQ(IntervalSamples(s, c, 1.0, 0.9).size(), 0);
  // With the clock unknown (0 s, 0 ppm) the interval is board time.
  EXPECT_EQ(IntervalSamples(s, BoardClock{}, 0.5, 1.5).begin, 4000);
  EXPECT_EQ(IntervalSamples(s, BoardClock{}, 0.5, 1.5).end, 12000);
}

TEST_F(ProprioIoTest, ALogWithoutSensorsHasNone) {
  EditFile("trial.yaml", [](std::string s) { return s.substr(0, s.find("sensors:")); });
  fs::remove(dir_ / "proprio/clocks.yaml");
  fs::remove(dir_ / "truth/clocks.yaml");
  const ProprioLog p = ReadProprio(dir_.string());
  EXPECT_TRUE(p.sensors.empty());
  EXPECT_FALSE(ReadTrueClocks(dir_.string()).present);
  EXPECT_EQ(ErrorOf(), "trial.yaml: error: no sensor 'snowball' (sensors: none)");
}

TEST_F(ProprioIoTest, MissingAndUnreadableWavs) {
  fs::remove(dir_ / "proprio/imu-zAccel.wav");
  EXPECT_EQ(ErrorOf(),
            "trial.yaml:12:5: error: sensors[1].file: signal 'imu-zAccel' has no file "
            "('proprio/imu-zAccel.wav' does not exist)");
  WriteText(dir_ / "proprio/imu-zAccel.wav", "this is not a WAV file at all, just text\n");
  EXPECT_EQ(ErrorOf(), "proprio/imu-zAccel.wav: error: cannot read WAV: Format not recognised.");
  WriteText(dir_ / "proprio/imu-zAccel.wav", "");
  EXPECT_EQ(ErrorOf(), "proprio/imu-zAccel.wav: error: cannot read WAV: Format not recognised.");
}

TEST_F(ProprioIoTest, TruncatedWav) {
  const std::string wav = ReadText(dir_ / "proprio/snowball.wav");  // 16100 samples
  WriteText(dir_ / "proprio/snowball.wav", wav.substr(0, 2000));
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: truncated WAV: its header promises 16100 samples, the "
            "file holds 480");
}

TEST_F(ProprioIoTest, WavDisagreeingWithTrialYaml) {
  WriteRawWav(dir_ / "proprio/snowball.wav", 44100, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT, {0, 0.5f});
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: sample rate 44100 Hz differs from sensors 'snowball' "
            "rate_hz 8000 (trial.yaml:11:5)");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 2, SF_FORMAT_WAV | SF_FORMAT_FLOAT,
              {0, 0, 0, 0});
  EXPECT_EQ(ErrorOf(), "proprio/snowball.wav: error: expected a mono file, got 2 channels");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16, {0, 0.5f});
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: samples must be 32-bit float (SF_FORMAT_FLOAT)");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_AIFF | SF_FORMAT_FLOAT, {0, 0.5f});
  EXPECT_EQ(ErrorOf(), "proprio/snowball.wav: error: not a WAV file (libsndfile format 0x20000)");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT, {});
  EXPECT_EQ(ErrorOf(), "proprio/snowball.wav: error: no samples");
}

TEST_F(ProprioIoTest, SampleCountGivenInTrialYaml) {
  EditFile("trial.yaml",
           [](std::string s) { return Replace(s, "samples: 16100", "samples: 16000"); });
  EXPECT_EQ(ErrorOf(),
            "proprio/vt500-bumper.wav: error: holds 16100 samples, but sensors 'vt500-bumper' says "
            "samples: 16000 (trial.yaml:13:5)");
  EditFile("trial.yaml", [](std::string s) { return Replace(s, "samples: 16000", "samples: -1"); });
  EXPECT_EQ(ErrorOf(),
            "trial.yaml:26:14: error: sensors[2].samples: expected a non-negative integer, got "
            "'-1'");
}

TEST_F(ProprioIoTest, BadSamples) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT,
              {0, 0.1f, nan, 0.2f, nan});
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: sample 2 (board time 0.000250 s) is NaN (2 bad samples "
            "in all)");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT,
              {0, -INFINITY});
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: sample 1 (board time 0.000125 s) is infinite (1 bad "
            "samples in all)");
  WriteRawWav(dir_ / "proprio/snowball.wav", 8000, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT,
              {0, 0, 0, 1.5f});
  EXPECT_EQ(ErrorOf(),
            "proprio/snowball.wav: error: sample 3 (board time 0.000375 s) is 1.5, beyond full "
            "scale (|v| <= 1) (1 bad samples in all)");
  EXPECT_EQ(ErrorOf("imu-zAccel"), "<no error>");  // only the signal loaded is read in full
  EXPECT_EQ(ErrorOf("nope"),
            "trial.yaml: error: no sensor 'nope' (sensors: snowball, imu-zAccel, vt500-bumper)");
}

TEST_F(ProprioIoTest, BadSensorEntriesReportEveryProblem) {
  EditFile("trial.yaml", [](std::string s) {
    s = Replace(s, "medium: air, unit: Pa, range: 20", "medium: gas, unit: Pa, range: -20");
    s = Replace(s, "file: proprio/imu-zAccel.wav}", "fiel: proprio/imu-zAccel.wav}");
    s = Replace(s, "    axis: [1, 0, 0]\n", "    axis: [0, 0]\n");
    return s;
  });
  EXPECT_EQ(ErrorOf(),
            "trial.yaml:11:42: error: sensors[0].medium: must be 'air' or 'solid', got 'gas'\n"
            "trial.yaml:11:72: error: sensors[0].range: must be > 0, got -20\n"
            "trial.yaml:12:5: error: sensors[1].file: required key is missing\n"
            "trial.yaml:12:184: error: sensors[1].fiel: unknown key (did you mean 'file'?)\n"
            "trial.yaml:21:11: error: sensors[2].axis: expected a list of 3 numbers, got a list "
            "of 2");
}

TEST_F(ProprioIoTest, FileOutsideTheLogAndDuplicates) {
  EditFile("trial.yaml", [](std::string s) {
    s = Replace(s, "file: proprio/snowball.wav", "file: ../snowball.wav");
    return Replace(s, "name: vt500-bumper", "name: imu-zAccel");
  });
  EXPECT_EQ(ErrorOf(),
            "trial.yaml:11:5: error: sensors[0].file: must be a path inside the log, got "
            "'../snowball.wav'\n"
            "trial.yaml:13:5: error: sensors[2].name: duplicate sensor 'imu-zAccel'\n"
            "proprio/clocks.yaml:2:5: error: boards[0].signals: 'vt500-bumper' is not a sensor of "
            "trial.yaml\n"
            "trial.yaml:13:5: error: sensors[2].board: board 'mics' in proprio/clocks.yaml does "
            "not list 'imu-zAccel' in its signals");  // the first 'imu-zAccel' is the one found
}

TEST_F(ProprioIoTest, BoardsMustAgreeWithSensors) {
  fs::rename(dir_ / "proprio/clocks.yaml", dir_ / "clocks.yaml.away");
  EXPECT_EQ(ErrorOf(),
            "proprio/clocks.yaml: error: missing (trial.yaml lists sensors; their boards are "
            "described here)");
  fs::rename(dir_ / "clocks.yaml.away", dir_ / "proprio/clocks.yaml");
  EditFile("proprio/clocks.yaml", [](std::string s) {
    s = Replace(s, "{name: mics, rate_hz: 8000, bits: 24, signals: [snowball, vt500-bumper]}",
                "{name: mics, rate_hz: 8000, bits: 24, signals: [snowball, imu-zAccel]}");
    return Replace(s, "name: xsens, rate_hz: 400", "name: xsens, rate_hz: 100");
  });
  EXPECT_EQ(ErrorOf(),
            "proprio/clocks.yaml:2:5: error: boards[0].signals: 'imu-zAccel' is on board 'xsens' "
            "in trial.yaml\n"
            "trial.yaml:12:5: error: sensors[1].rate_hz: 400 differs from board 'xsens' rate_hz "
            "100 in proprio/clocks.yaml\n"
            "trial.yaml:13:5: error: sensors[2].board: board 'mics' in proprio/clocks.yaml does "
            "not list 'vt500-bumper' in its signals");
  EditFile("proprio/clocks.yaml",
           [](std::string s) { return Replace(s, "name: xsens", "name: mti"); });
  EXPECT_EQ(ErrorOf(),
            "proprio/clocks.yaml:2:5: error: boards[0].signals: 'imu-zAccel' is on board 'xsens' "
            "in trial.yaml\n"
            "proprio/clocks.yaml:3:5: error: boards[1].signals: 'imu-zAccel' is on board 'xsens' "
            "in trial.yaml\n"
            "trial.yaml:12:5: error: sensors[1].board: board 'xsens' is not in "
            "proprio/clocks.yaml\n"
            "trial.yaml:13:5: error: sensors[2].board: board 'mics' in proprio/clocks.yaml does "
            "not list 'vt500-bumper' in its signals");
  WriteText(dir_ / "proprio/clocks.yaml", "boards:\n  - {name: mics, rate_hz: 8000, signal: []}\n");
  EXPECT_EQ(ErrorOf(),
            "proprio/clocks.yaml:2:5: error: boards[0].signals: required key is missing\n"
            "proprio/clocks.yaml:2:33: error: boards[0].signal: unknown key (did you mean "
            "'signals'?)");
}

TEST_F(ProprioIoTest, BadTruthClocks) {
  auto error = [&] {
    try {
      ReadTrueClocks(dir_.string());
    } catch (const TrialLogError& e) {
      std::string msg = e.what();
      const std::string prefix = dir_.string() + "/";
      for (size_t at; (at = msg.find(prefix)) != std::string::npos;) msg.erase(at, prefix.size());
      return msg;
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(error(), "<no error>");
  EditFile("truth/clocks.yaml", [](std::string s) {
    s = Replace(s, "clock_drift_ppm: -40", "clock_drift_ppm: -4e6");
    return Replace(s, "name: xsens", "name: mics");
  });
  EXPECT_EQ(error(),
            "truth/clocks.yaml:2:57: error: boards[0].clock_drift_ppm: must be in "
            "[-100000, 100000], got -4e6 ppm");
  EditFile("truth/clocks.yaml", [](std::string s) { return Replace(s, "-4e6", "-40"); });
  EXPECT_EQ(error(), "truth/clocks.yaml:3:5: error: boards[1].name: duplicate board 'mics'");
  WriteText(dir_ / "truth/clocks.yaml", "boards: [{name: mics, offset_s: 1}]\n");
  EXPECT_EQ(error(),
            "truth/clocks.yaml:1:10: error: boards[0].clock_offset_s: required key is missing\n"
            "truth/clocks.yaml:1:10: error: boards[0].clock_drift_ppm: required key is missing\n"
            "truth/clocks.yaml:1:23: error: boards[0].offset_s: unknown key (expected one of: "
            "clock_drift_ppm, clock_offset_s, name)");
  WriteText(dir_ / "truth/clocks.yaml", "boards: [{name: mics\n");
  EXPECT_NE(error().find("truth/clocks.yaml:"), std::string::npos);
}

}  // namespace
}  // namespace lagr::triallog
