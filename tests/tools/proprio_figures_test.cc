#include "report/proprio_figures.h"

#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "triallog/proprio_io.h"

namespace lagr::report {
namespace {

namespace fs = std::filesystem;
using triallog::BoardClock;
using triallog::TerrainClass;
constexpr double kPi = std::numbers::pi;

void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A synthetic TrialLog of 10 s: a 44.1 kHz microphone ("snowball": a 1 kHz tone while on grass
// [1, 4) s, white noise on bramble [5, 8) s, a 3 kHz tone elsewhere, all in robot time) and a
// 400 Hz IMU ("imu-zAccel": 50 Hz and 150 Hz throughout). `truth`: write truth/clocks.yaml (the
// mic board's clock is 0.25 s ahead and 40 ppm slow); the signals follow those clocks anyway.
void MakeLog(const fs::path& dir, const std::string& locale, bool truth, unsigned seed) {
  fs::remove_all(dir);
  WriteText(dir / "trial.yaml", R"(format: lagrsim-triallog
version: 1
locale: {id: )" + locale + R"(, role: current}
robot: {wheel_track_m: 0.66, wheel_radius_m: 0.195, bumper_front_x_m: 0.42}
procedure: {speed_mps: 0.5, waypoint_spacing_m: 2.0}
duration_s: 10.0
end: {reason: bumper}
stops: []
moving_intervals: []
sensors:
  - {name: snowball, type: BlueSnowball, medium: air, unit: Pa, range: 20, gain: 1, mount: mast, mount_pos_m: [0.1, 0, 1.2], axis: [1, 0, 0], bandwidth_hz: 10000, board: mics, rate_hz: 44100, file: proprio/snowball.wav}
  - {name: imu-zAccel, type: XsensMTi, medium: solid, unit: g, range: 5, gain: 1, mount: mast, mount_pos_m: [0, 0, 1], axis: [0, 0, 1], bandwidth_hz: 100, board: xsens, rate_hz: 400, file: proprio/imu-zAccel.wav}
)");
  WriteText(dir / "pose.csv", "t,x,y,yaw,speed\n0.0,0,0,0,0\n5.0,2.5,0,0,0.5\n10.0,5.0,0,0,0\n");
  WriteText(dir / "labels/intervals.csv",
            "t_start,t_end,class\n1.0,4.0,grass\n5.0,8.0,bramble\n9.0,9.1,bush\n");
  WriteText(dir / "proprio/clocks.yaml", R"(boards:
  - {name: mics, rate_hz: 44100, signals: [snowball]}
  - {name: xsens, rate_hz: 400, signals: [imu-zAccel]}
)");
  const BoardClock mics{"mics", truth ? 0.25 : 0, truth ? -40.0 : 0};
  if (truth)
    WriteText(dir / "truth/clocks.yaml", R"(boards:
  - {name: mics, clock_offset_s: 0.25, clock_drift_ppm: -40}
  - {name: xsens, clock_offset_s: 0, clock_drift_ppm: 0}
)");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-0.5f, 0.5f);
  std::vector<float> mic(static_cast<size_t>(10.5 * 44100));
  for (size_t k = 0; k < mic.size(); ++k) {
    const double t = mics.RobotTime(static_cast<double>(k), 44100);
    if (t >= 1 && t < 4) {
      mic[k] = static_cast<float>(0.5 * std::sin(2 * kPi * 1000 * t));
    } else if (t >= 5 && t < 8) {
      mic[k] = noise(rng);
    } else {
      mic[k] = static_cast<float>(0.3 * std::sin(2 * kPi * 3000 * t));
    }
  }
  triallog::WriteSignalWav((dir / "proprio/snowball.wav").string(), mic, 44100);
  std::vector<float> imu(4000);
  for (size_t k = 0; k < imu.size(); ++k) {
    const double t = k / 400.0;
    imu[k] =
        static_cast<float>(0.3 * std::sin(2 * kPi * 50 * t) + 0.2 * std::sin(2 * kPi * 150 * t));
  }
  triallog::WriteSignalWav((dir / "proprio/imu-zAccel.wav").string(), imu, 400);
}

// Amplitude of the component at f_hz in x[a, b) (Hann window, so leakage falls off fast).
double Amplitude(const std::vector<float>& x, double rate, double f_hz, size_t a, size_t b) {
  std::complex<double> acc = 0;
  double wsum = 0;
  for (size_t k = a; k < b; ++k) {
    const double w = 0.5 - 0.5 * std::cos(2 * kPi * (k - a) / (b - a - 1));
    acc += w * static_cast<double>(x[k]) * std::polar(1.0, -2 * kPi * f_hz * k / rate);
    wsum += w;
  }
  return 2 * std::abs(acc) / wsum;
}

struct Wav {
  SF_INFO info{};
  std::vector<float> x;
};
Wav ReadWav(const std::string& path) {
  Wav w;
  SNDFILE* f = sf_open(path.c_str(), SFM_READ, &w.info);
  if (!f) {
    ADD_FAILURE() << path << ": " << sf_strerror(nullptr);
    return w;
  }
  w.x.resize(static_cast<size_t>(w.info.frames * w.info.channels));
  sf_readf_float(f, w.x.data(), w.info.frames);
  sf_close(f);
  return w;
}

class ProprioFiguresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lagr_figures_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    MakeLog(dir_ / "log_a", "synth-a", true, 1);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string A() const { return (dir_ / "log_a").string(); }
  fs::path dir_;
};

// Argmax over the rows of column c.
int PeakRow(const cv::Mat& m, int c) {
  cv::Point at;
  cv::minMaxLoc(m.col(c), nullptr, nullptr, nullptr, &at);
  return at.y;
}

TEST_F(ProprioFiguresTest, SpectraPerClassFollowTheLabelsAndTheTrueClock) {
  const ClassSpectrogram sp = ComputeClassSpectrogram({A()}, "snowball");
  EXPECT_EQ(sp.rate_hz, 44100);
  EXPECT_EQ(sp.window_samples, 8820);  // 200 ms
  EXPECT_EQ(sp.hop_samples, 4410);     // 50 % overlap
  EXPECT_DOUBLE_EQ(sp.bin_hz, 5);
  EXPECT_DOUBLE_EQ(sp.fmax_hz, 5000);  // below the 22.05 kHz Nyquist frequency
  EXPECT_EQ(sp.percent.rows, 1001);
  EXPECT_EQ(sp.logs_with_true_clocks, 1);
  EXPECT_EQ(sp.locales, (std::vector<std::string>{"synth-a"}));
  ASSERT_EQ(sp.classes.size(), 2u);
  EXPECT_EQ(sp.classes[0].cls, TerrainClass::kGrass);
  EXPECT_EQ(sp.classes[1].cls, TerrainClass::kBramble);
  EXPECT_EQ(sp.classes_without_windows, (std::vector<TerrainClass>{TerrainClass::kBush}));
  const ClassSegment& grass = sp.classes[0];
  // 1 + (3 s - 0.2 s) / 0.1 s, less the 5 samples the slow clock (-40 ppm) does not take.
  EXPECT_EQ(grass.num_cols, 28);
  EXPECT_EQ(grass.num_sequences, 1);
  EXPECT_NEAR(grass.duration_s, 3.0, 1e-3);
  EXPECT_EQ(sp.percent.cols, 56);

  // Tone class: every column peaks at the 1 kHz row; no trace of the 3 kHz tone around the
  // labelled interval (it would show if the board's clock offset were ignored).
  for (int c = grass.first_col; c < grass.first_col + grass.num_cols; ++c) {
    EXPECT_EQ(PeakRow(sp.percent, c), 200) << "column " << c;
    EXPECT_LT(sp.percent.at<float>(600, c), 1e-3 * sp.percent.at<float>(200, c)) << "column " << c;
  }
  // Noise class: flat. Mean over the columns, in 20 bands of 250 Hz (DC left out).
  const ClassSegment& bramble = sp.classes[1];
  cv::Mat mean;
  cv::reduce(sp.percent.colRange(bramble.first_col, bramble.first_col + bramble.num_cols), mean, 1,
             cv::REDUCE_AVG);
  const double overall = cv::mean(mean.rowRange(3, 1001))[0];
  EXPECT_NEAR(overall, 100.0 / 4411, 0.1 * 100.0 / 4411);  // spread evenly up to Nyquist
  for (int b = 0; b < 20; ++b) {
    const double band = cv::mean(mean.rowRange(std::max(3, b * 50), b * 50 + 50))[0];
    EXPECT_NEAR(band / overall, 1.0, 0.08) << "band " << b;
  }
  for (int c = bramble.first_col; c < bramble.first_col + bramble.num_cols; ++c)
    EXPECT_LT(sp.percent.at<float>(200, c), 5 * overall) << "no tone in the noise, column " << c;
}

TEST_F(ProprioFiguresTest, WithoutTrueClocksRobotTimeIsBoardTime) {
  fs::remove(dir_ / "log_a/truth/clocks.yaml");
  const ClassSpectrogram sp = ComputeClassSpectrogram({A()}, "snowball");
  EXPECT_EQ(sp.logs_with_true_clocks, 0);
  // Board time [1, 4) is robot time [0.75, 3.75): the first windows hold the 3 kHz tone.
  EXPECT_EQ(PeakRow(sp.percent, 0), 600);
  EXPECT_EQ(PeakRow(sp.percent, 20), 200);
}

TEST_F(ProprioFiguresTest, SeveralLogsConcatenatePerClass) {
  MakeLog(dir_ / "log_b", "synth-b", false, 2);
  const std::string b = (dir_ / "log_b").string();
  const ClassSpectrogram sp = ComputeClassSpectrogram({A(), b, A()}, "snowball");
  EXPECT_EQ(sp.num_logs, 3);
  EXPECT_EQ(sp.logs_with_true_clocks, 2);
  EXPECT_EQ(sp.locales, (std::vector<std::string>{"synth-a", "synth-b"}));
  ASSERT_EQ(sp.classes.size(), 2u);
  EXPECT_EQ(sp.classes[0].num_sequences, 3);
  EXPECT_EQ(sp.classes[0].sequence_cols, (std::vector<int>{0, 28, 57}));  // log_b's clock is exact
  EXPECT_EQ(sp.classes[1].first_col, 85);
  for (int c = 0; c < 85; ++c) EXPECT_EQ(PeakRow(sp.percent, c), 200) << "column " << c;

  // The same signal at another rate in another log is an error naming both logs.
  WriteText(dir_ / "log_b/trial.yaml", [&] {
    std::ifstream in(dir_ / "log_b/trial.yaml");
    std::string s(std::istreambuf_iterator<char>(in), {});
    return s.replace(s.find("rate_hz: 44100"), 14, "rate_hz: 22050");
  }());
  WriteText(dir_ / "log_b/proprio/clocks.yaml",
            "boards:\n  - {name: mics, rate_hz: 22050, signals: [snowball]}\n"
            "  - {name: xsens, rate_hz: 400, signals: [imu-zAccel]}\n");
  triallog::WriteSignalWav((dir_ / "log_b/proprio/snowball.wav").string(),
                           std::vector<float>(22050, 0.f), 22050);
  try {
    ComputeClassSpectrogram({A(), b}, "snowball");
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), b +
                                         ": error: signal 'snowball' is sampled at 22050 Hz here "
                                         "but at 44100 Hz in " +
                                         A());
  }
}

TEST_F(ProprioFiguresTest, ALowRateSignal) {
  const ClassSpectrogram sp = ComputeClassSpectrogram({A()}, "imu-zAccel");
  EXPECT_DOUBLE_EQ(sp.fmax_hz, 200);  // the Nyquist frequency, below 5 kHz
  EXPECT_EQ(sp.window_samples, 80);
  EXPECT_EQ(sp.percent.rows, 41);
  for (int c = 0; c < sp.percent.cols; ++c) {
    EXPECT_EQ(PeakRow(sp.percent, c), 10);                                      // 50 Hz
    EXPECT_GT(sp.percent.at<float>(30, c), 0.5 * sp.percent.at<float>(10, c));  // 150 Hz
  }
  // The whole spectrum is shown: each column sums to 100 %.
  for (int c = 0; c < sp.percent.cols; ++c) EXPECT_NEAR(cv::sum(sp.percent.col(c))[0], 100, 1e-3);
}

TEST_F(ProprioFiguresTest, BadRequests) {
  auto error = [&](const std::vector<std::string>& logs, const std::string& sig,
                   SpectrogramOptions o = {}) {
    try {
      ComputeClassSpectrogram(logs, sig, o);
    } catch (const std::runtime_error& e) {
      std::string m = e.what();
      for (size_t at; (at = m.find(dir_.string() + "/")) != std::string::npos;)
        m.erase(at, dir_.string().size() + 1);
      return m;
    }
    return std::string("<no error>");
  };
  EXPECT_EQ(error({A()}, "lidar"),
            "log_a/trial.yaml: error: no sensor 'lidar' (sensors: snowball, imu-zAccel)");
  EXPECT_EQ(error({}, "snowball"), "spectrogram: error: no TrialLog given");
  EXPECT_EQ(error({(dir_ / "nope").string()}, "snowball"),
            "nope/trial.yaml: error: cannot open file (is this a TrialLog folder?)");
  SpectrogramOptions o;
  o.fmax_hz = 300;
  EXPECT_EQ(error({A()}, "imu-zAccel", o),
            "log_a: error: fmax 300 Hz is above the Nyquist frequency 200 Hz of 'imu-zAccel'");
  o = {};
  o.window_s = 0.02;
  EXPECT_EQ(error({A()}, "imu-zAccel", o),
            "log_a: error: a 0.02 s window holds only 8 samples of 'imu-zAccel' at 400 Hz (need "
            ">= 16)");
  o = {};
  o.overlap = 1;
  o.width_px = 10;
  EXPECT_EQ(error({A()}, "snowball", o),
            "spectrogram: error: bad options: overlap must be in [0, 0.95]; width_px must be in "
            "[500, 20000]");
  o = {};
  o.window_s = 5;
  EXPECT_EQ(error({A()}, "snowball", o),
            "spectrogram: error: no labelled sequence of 'snowball' is as long as one 5 s window "
            "in log_a");
}

// Pixel of the plot at the row showing frequency f (linear axis) and x offset dx.
cv::Vec3b PixelAt(const cv::Mat& img, const cv::Rect& plot, double f, double fmax, int dx) {
  const int row = plot.y + plot.height - 1 - static_cast<int>(std::floor(f / fmax * plot.height));
  return img.at<cv::Vec3b>(row, plot.x + dx);
}

TEST_F(ProprioFiguresTest, FigureIsDrawnAndWritten) {
  const ClassSpectrogram sp = ComputeClassSpectrogram({A()}, "snowball");
  cv::Rect plot;
  const cv::Mat img = RenderSpectrogram(sp, {}, &plot);
  EXPECT_EQ(img.cols, 1400);
  EXPECT_EQ(img.rows, 700);
  EXPECT_EQ(img.type(), CV_8UC3);
  ASSERT_GT(plot.width, 1000);
  ASSERT_GT(plot.height, 450);
  // Grass is drawn first: red (BGR; jet's top is dark red) at 1 kHz, deep blue at 2 kHz.
  const cv::Vec3b tone = PixelAt(img, plot, 1000, 5000, 20);
  EXPECT_GT(tone[2], 120) << tone;
  EXPECT_LT(tone[0], 30) << tone;
  EXPECT_LT(tone[1], 100) << tone;
  const cv::Vec3b off = PixelAt(img, plot, 2000, 5000, 20);
  EXPECT_GT(off[0], 100) << off;
  EXPECT_LT(off[2], 30) << off;
  // Bramble, at the right end: one colour from bottom to top.
  const cv::Vec3b n1 = PixelAt(img, plot, 500, 5000, plot.width - 20);
  const cv::Vec3b n2 = PixelAt(img, plot, 4500, 5000, plot.width - 20);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(n1[ch], n2[ch], 40) << n1 << " " << n2;

  const std::string png = (dir_ / "spec.png").string();
  WritePng(img, png);
  const cv::Mat back = cv::imread(png);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0);
  for (const auto& e : fs::directory_iterator(dir_))  // no temporary left behind
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  if (const char* out = std::getenv("LAGR_FIGURES_OUT")) {  // for a person to look at
    WritePng(img, std::string(out) + "/spectrogram_linear.png");
    SpectrogramOptions o;
    o.log_freq = true;
    WritePng(SpectrogramFigure({A()}, "snowball", o), std::string(out) + "/spectrogram_log.png");
    WritePng(SpectrogramFigure({A()}, "imu-zAccel"), std::string(out) + "/spectrogram_imu.png");
  }

  try {
    WritePng(img, (dir_ / "no/such/dir/spec.png").string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "no/such/dir/spec.png").string() +
                                         ": error: cannot write PNG (does the "
                                         "folder exist?)");
  }
  EXPECT_THROW(WritePng(img, (dir_ / "spec.jpg").string()), std::runtime_error);
  EXPECT_THROW(WritePng(cv::Mat(), png), std::runtime_error);
}

TEST_F(ProprioFiguresTest, LogFrequencyAxis) {
  SpectrogramOptions o;
  o.log_freq = true;
  cv::Rect plot;
  const cv::Mat img = RenderSpectrogram(ComputeClassSpectrogram({A()}, "snowball", o), o, &plot);
  EXPECT_EQ(img.size(), cv::Size(1400, 700));
  // 10 Hz at the bottom, 5 kHz at the top: 1 kHz at log(100) / log(500) of the height.
  const double u = std::log(100.0) / std::log(500.0);
  const int row = plot.y + plot.height - 1 - static_cast<int>(std::floor(u * plot.height));
  EXPECT_GT(img.at<cv::Vec3b>(row, plot.x + 20)[2], 120);
  EXPECT_LT(img.at<cv::Vec3b>(row, plot.x + 20)[0], 30);
  o.fmin_log_hz = 6000;
  EXPECT_THROW(SpectrogramFigure({A()}, "snowball", o), std::runtime_error);
}

TEST(ResampleTest, UpsamplingKeepsContentBelowNyquistAndLeavesNoImages) {
  const double in = 400, out = 44100;
  std::vector<float> x(4000);
  for (size_t k = 0; k < x.size(); ++k)
    x[k] = static_cast<float>(0.3 * std::sin(2 * kPi * 50 * k / in) +
                              0.2 * std::sin(2 * kPi * 150 * k / in) +
                              0.1 * std::sin(2 * kPi * 180 * k / in));
  const std::vector<float> y = Resample(x, in, out);
  ASSERT_EQ(y.size(), static_cast<size_t>(std::floor(3999 * out / in)) + 1);
  const size_t a = 44100, b = 8 * 44100;  // away from the ends
  EXPECT_NEAR(Amplitude(y, out, 50, a, b), 0.3, 0.003);
  EXPECT_NEAR(Amplitude(y, out, 150, a, b), 0.2, 0.002);
  EXPECT_NEAR(Amplitude(y, out, 180, a, b), 0.1, 0.001);
  for (double image : {220.0, 250.0, 350.0, 450.0, 550.0, 750.0, 850.0})
    EXPECT_LT(Amplitude(y, out, image, a, b), 3e-4) << image << " Hz";
  // The samples on the input grid are kept: y(k / in) = x[k].
  for (size_t k = 400; k < 3600; k += 37) {
    const double j = k * out / in;
    if (j == std::floor(j)) {
      EXPECT_NEAR(y[static_cast<size_t>(j)], x[k], 2e-4);
    }
  }
}

TEST(ResampleTest, DownsamplingIsAntiAliased) {
  const double in = 51200, out = 44100;
  std::vector<float> x(static_cast<size_t>(in) * 2);
  for (size_t k = 0; k < x.size(); ++k)
    x[k] = static_cast<float>(0.5 * std::sin(2 * kPi * 1000 * k / in) +
                              0.4 * std::sin(2 * kPi * 24000 * k / in));  // above 22.05 kHz
  const std::vector<float> y = Resample(x, in, out);
  EXPECT_NEAR(Amplitude(y, out, 1000, 4410, y.size() - 4410), 0.5, 0.002);
  // 24 kHz would fold to 44.1 - 24 = 20.1 kHz.
  EXPECT_LT(Amplitude(y, out, 20100, 4410, y.size() - 4410), 4e-4);
  EXPECT_EQ(Resample({}, in, out).size(), 0u);
  const std::vector<float> dc = Resample(std::vector<float>(5000, 0.5f), in, out);
  EXPECT_NEAR(dc[dc.size() / 2], 0.5, 1e-4);  // unity gain at 0 Hz
  EXPECT_THROW(Resample(x, 0, out), std::invalid_argument);
}

TEST(ResampleTest, RatesWithoutASmallRatioGiveTheSameResult) {
  std::vector<float> x(2000);
  for (size_t k = 0; k < x.size(); ++k)
    x[k] = static_cast<float>(0.5 * std::sin(0.3 * k) + 0.3 * std::cos(1.1 * k + 0.2));
  const std::vector<float> poly = Resample(x, 400, 44100);        // one kernel per phase
  const std::vector<float> table = Resample(x, 400, 44100.0001);  // interpolated kernel table
  ASSERT_EQ(poly.size(), table.size());
  for (size_t j = 0; j < poly.size(); j += 101) EXPECT_NEAR(poly[j], table[j], 2e-4) << j;
}

TEST(ResampleTest, AccelerometerRate) {
  const double in = 12500, out = 44100;
  std::vector<float> x(25000);
  for (size_t k = 0; k < x.size(); ++k)
    x[k] = static_cast<float>(0.7 * std::sin(2 * kPi * 440 * k / in));
  const std::vector<float> y = Resample(x, in, out);
  EXPECT_NEAR(Amplitude(y, out, 440, 4410, y.size() - 4410), 0.7, 0.003);
  EXPECT_LT(Amplitude(y, out, 12500 - 440, 4410, y.size() - 4410), 3e-4);  // first image
}

TEST_F(ProprioFiguresTest, ListenWavIsPlayable) {
  const std::string wav = (dir_ / "snowball.wav").string();
  const ListenInfo info = WriteListenWav(A(), "snowball", wav);
  const Wav w = ReadWav(wav);
  EXPECT_EQ(w.info.samplerate, 44100);
  EXPECT_EQ(w.info.channels, 1);
  EXPECT_EQ(w.info.format, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  EXPECT_NEAR(info.duration_s, 10.5, 1e-3);
  EXPECT_EQ(w.x.size(), static_cast<size_t>(10.5 * 44100));
  float peak = 0;
  for (float v : w.x) peak = std::max(peak, std::fabs(v));
  EXPECT_NEAR(peak, std::pow(10.0, -1 / 20.0), 1e-3);  // -1 dBFS
  EXPECT_NEAR(info.gain_db, 20 * std::log10(0.891 / 0.5), 0.2);
  // Still a 1 kHz tone on grass (board time [1.25, 4.25) s): 2000 zero crossings per second.
  int crossings = 0;
  for (size_t k = 2 * 44100; k < 3 * 44100; ++k) crossings += (w.x[k] < 0) != (w.x[k + 1] < 0);
  EXPECT_NEAR(crossings, 2000, 2);
  EXPECT_NEAR(Amplitude(w.x, 44100, 1000, 2 * 44100, 3 * 44100), peak * 0.5 / 0.5, 0.01);
  // Fades at both ends.
  EXPECT_EQ(w.x.front(), 0);
  EXPECT_LT(std::fabs(w.x.back()), 0.01);
}

TEST_F(ProprioFiguresTest, ListenWavOfA400HzImu) {
  const std::string wav = (dir_ / "imu.wav").string();
  WriteListenWav(A(), "imu-zAccel", wav);
  const Wav w = ReadWav(wav);
  EXPECT_EQ(w.info.samplerate, 44100);
  EXPECT_NEAR(w.x.size() / 44100.0, 10.0, 0.01);
  const size_t a = 44100, b = 9 * 44100;
  const double a50 = Amplitude(w.x, 44100, 50, a, b), a150 = Amplitude(w.x, 44100, 150, a, b);
  EXPECT_NEAR(a150 / a50, 0.2 / 0.3, 0.005);  // content below 200 Hz kept as it was
  EXPECT_GT(a50, 0.4);
  for (double image : {250.0, 350.0, 450.0, 550.0})
    EXPECT_LT(Amplitude(w.x, 44100, image, a, b), 1e-3 * a50) << image << " Hz";
  EXPECT_THROW(WriteListenWav(A(), "imu-zAccel", (dir_ / "imu.mp3").string()), std::runtime_error);
  EXPECT_THROW(WriteListenWav(A(), "imu-zAccel", (dir_ / "no/dir/imu.wav").string()),
               std::runtime_error);
  EXPECT_THROW(WriteListenWav(A(), "nope", wav), triallog::TrialLogError);
}

}  // namespace
}  // namespace lagr::report
