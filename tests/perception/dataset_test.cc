// Labelled windows, prediction windows and the feature cache (perception/dataset.h) on a small
// hand-written TrialLog with two boards of different rates and clocks, and the bad-log corpus
// (tests/data/bad_logs/): each NAME.expected holds the exact error of the good log after the
// edit NAME below ({LOG} stands for the log's folder).
#include "perception/dataset.h"

#include <gtest/gtest.h>
#include <sndfile.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "perception/proprio_experiment.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;
using triallog::TerrainClass;
constexpr double kPi = 3.14159265358979323846;
const fs::path kBadDir = fs::path(LAGR_TEST_DATA) / "bad_logs";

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

// The good log. Line numbers matter for the corpus: moving_intervals start at line 9,
// intervals.csv has a blank line 3 (so 'pavement' is on line 4).
const char* kTrialYaml = R"(format: lagrsim-triallog
version: 1
locale: {id: synth-2, role: current}
robot: {wheel_track_m: 0.66, wheel_radius_m: 0.195, bumper_front_x_m: 0.42}
procedure: {speed_mps: 0.5, waypoint_spacing_m: 2.0}
duration_s: 4.0
end: {reason: stall}
stops: []
moving_intervals:
  - {index: 0, to_waypoint: 0, t_start: 0.3, t_end: 1.7, t_cv_start: 0.5, t_cv_end: 1.5}
  - {index: 1, to_waypoint: -1, t_start: 1.9, t_end: 3.4, t_cv_start: 2.0, t_cv_end: 3.0}
sensors:
  - {name: mic-a, type: m, medium: air, unit: Pa, range: 1, gain: 1, mount: a, mount_pos_m: [0.4, 0, 0.4], axis: [0, 0, 1], bandwidth_hz: 3500, board: mics, rate_hz: 8000, file: proprio/mic-a.wav}
  - {name: acc-b, type: a, medium: solid, unit: g, range: 1, gain: 1, mount: b, mount_pos_m: [0, 0.24, 0.2], axis: [0, 0, 1], bandwidth_hz: 5000, board: daq, rate_hz: 12500, file: proprio/acc-b.wav}
  - {name: imu-z, type: i, medium: solid, unit: g, range: 1, gain: 1, mount: imu, mount_pos_m: [-0.3, 0, 0.85], axis: [0, 0, 1], bandwidth_hz: 100, board: xsens, rate_hz: 400, file: proprio/imu-z.wav}
)";
const char* kIntervals = "t_start,t_end,class\n0.5,1.5,grass\n\n2.0,3.0,pavement\n";

struct Board {
  std::string name;
  double rate_hz, offset_s, drift_ppm;
};
const std::vector<Board> kBoards = {
    {"mics", 8000, 0.25, -40}, {"daq", 12500, -0.2, 25}, {"xsens", 400, 0, 0}};

// The same robot-time waveform on every sensor: a chirp whose frequency (Hz) at robot time t is
// ChirpHz(t) (scaled to the sensor's Nyquist), plus a little deterministic noise.
double ChirpHz(double t, double rate) { return rate / 8000 * (400 + 600 * t); }
float ChirpAt(double t, double rate, uint64_t k) {
  const double f0 = rate / 8000 * 400, f1 = rate / 8000 * 600;
  const double phase = 2 * kPi * (f0 * t + 0.5 * f1 * t * t);
  const double noise = static_cast<double>((k * 2654435761u) % 1000) / 1000.0 - 0.5;
  return static_cast<float>(0.5 * std::sin(phase) + 0.01 * noise);
}

// Writes the good log; `end_s`: the robot time each recording ends at (as long as the trial).
void WriteGoodLog(const fs::path& dir, std::vector<Board> boards = kBoards, double end_s = 4.0) {
  fs::remove_all(dir);
  WriteText(dir / "trial.yaml", kTrialYaml);
  std::string pose = "t,x,y,yaw,speed\n";
  for (int i = 0; i <= 40; ++i) pose += std::to_string(i * 0.1) + ",0,0,0,0\n";
  WriteText(dir / "pose.csv", pose);
  WriteText(dir / "labels/intervals.csv", kIntervals);
  WriteText(dir / "proprio/clocks.yaml",
            "boards:\n  - {name: mics, rate_hz: 8000, signals: [mic-a]}\n"
            "  - {name: daq, rate_hz: 12500, signals: [acc-b]}\n"
            "  - {name: xsens, rate_hz: 400, signals: [imu-z]}\nrobot_clock_board: xsens\n");
  std::string truth = "boards:\n";
  for (const Board& b : boards) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  - {name: %s, clock_offset_s: %.6g, clock_drift_ppm: %.6g}\n", b.name.c_str(),
                  b.offset_s, b.drift_ppm);
    truth += line;
  }
  WriteText(dir / "truth/clocks.yaml", truth);
  const std::map<std::string, std::string> sensor_of = {
      {"mics", "mic-a"}, {"daq", "acc-b"}, {"xsens", "imu-z"}};
  for (const Board& b : boards) {
    const double scale = 1 + b.drift_ppm * 1e-6;
    // Board time 0 to the end: sample k at robot time (k / rate - offset) / scale.
    const auto n = static_cast<uint64_t>(std::ceil((b.offset_s + scale * end_s) * b.rate_hz));
    std::vector<float> x(n);
    for (uint64_t k = 0; k < n; ++k)
      x[k] = ChirpAt((k / b.rate_hz - b.offset_s) / scale, b.rate_hz, k);
    triallog::WriteSignalWav((dir / "proprio" / (sensor_of.at(b.name) + ".wav")).string(), x,
                             b.rate_hz);
  }
}

std::vector<BoardClock> TrueClockList(const fs::path& dir) {
  return ReadTrueClocks(dir.string()).boards;
}

class DatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lagr_dataset_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    WriteGoodLog(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  FeatureCache Cache(int threads = 0) {
    DatasetOptions o;
    o.threads = threads;
    return FeatureCache(ReadTrialLog(dir_.string()), ReadProprio(dir_.string()),
                        TrueClockList(dir_), o);
  }
  fs::path dir_;
};

TEST(WindowStartsTest, CountsAndHop) {
  EXPECT_EQ(WindowStarts(0, 1, 0.2).size(), 9u);  // the thesis's 1 s at 200 ms
  EXPECT_EQ(WindowStarts(0, 1, 0.4).size(), 4u);
  EXPECT_EQ(WindowStarts(0, 1, 0.2, 0).size(), 5u);
  EXPECT_EQ(WindowStarts(0, 0.2, 0.2).size(), 1u);
  EXPECT_EQ(WindowStarts(0, 0.19, 0.2).size(), 0u);
  EXPECT_EQ(WindowStarts(2, 1, 0.2).size(), 0u);
  const std::vector<double> t = WindowStarts(4.25, 7.0, 0.2);
  ASSERT_EQ(t.size(), 26u);  // (2.75 - 0.2) / 0.1 + 1
  EXPECT_DOUBLE_EQ(t[0], 4.25);
  EXPECT_NEAR(t[25], 6.75, 1e-12);
  EXPECT_THROW(WindowStarts(0, 1, 0), std::invalid_argument);
  EXPECT_THROW(WindowStarts(0, 1, 0.2, 1.0), std::invalid_argument);
}

TEST_F(DatasetTest, WindowTableOfTheLog) {
  const WindowTable w = MakeWindows(ReadTrialLog(dir_.string()), 0.2);
  EXPECT_DOUBLE_EQ(w.hop_s, 0.1);
  ASSERT_EQ(w.labelled_sequences.size(), 2u);
  EXPECT_EQ(w.labelled_sequences[0].line, 2);
  EXPECT_EQ(w.labelled_sequences[1].line, 4);  // after the blank line
  EXPECT_EQ(w.labelled_sequences[1].row, 1);
  EXPECT_EQ(w.labelled_sequences[0].num_windows, 9);
  EXPECT_EQ(w.labelled_sequences[1].first_window, 9);
  ASSERT_EQ(w.labelled.size(), 18u);
  EXPECT_EQ(w.labelled[0].cls, TerrainClass::kGrass);
  EXPECT_EQ(w.labelled[17].cls, TerrainClass::kPavement);
  EXPECT_EQ(w.labelled[17].sequence, 1);
  EXPECT_NEAR(w.labelled[17].t1_s, 3.0, 1e-12);
  // Prediction windows: every moving interval from t_start to t_end, the final drive included.
  ASSERT_EQ(w.prediction_sequences.size(), 2u);
  EXPECT_EQ(w.prediction_sequences[0].num_windows, 13);  // 1.4 s
  EXPECT_EQ(w.prediction_sequences[1].num_windows, 14);  // 1.5 s
  ASSERT_EQ(w.prediction.size(), 27u);
  EXPECT_FALSE(w.prediction[0].final_drive);
  EXPECT_TRUE(w.prediction[13].final_drive);
  EXPECT_EQ(w.prediction[13].to_waypoint, -1);
  EXPECT_EQ(w.prediction[13].move_index, 1);
  EXPECT_DOUBLE_EQ(w.prediction[0].t0_s, 0.3);
  EXPECT_FALSE(w.prediction[0].constant_velocity);  // [0.3, 0.5] is acceleration
  EXPECT_TRUE(w.prediction[2].constant_velocity);   // [0.5, 0.7]
  int cv = 0;
  for (const PredictionWindow& p : w.prediction) cv += p.constant_velocity;
  EXPECT_EQ(cv, 9 + 9);
  EXPECT_EQ(MakeWindows(ReadTrialLog(dir_.string()), 0.4).labelled.size(), 8u);
}

TEST_F(DatasetTest, WindowsAlignAcrossBoardsOfDifferentRatesAndOffsets) {
  FeatureCache cache = Cache();
  const Dataset d = cache.Get({"mic-a", "acc-b"}, 0.2, FeatureSet::kGianna);
  ASSERT_EQ(d.sensors.size(), 2u);
  EXPECT_EQ(d.sensors[0]->window_samples, 1600);
  EXPECT_EQ(d.sensors[1]->window_samples, 2500);
  for (size_t s = 0; s < 2; ++s) {
    const double rate = s ? 12500 : 8000;
    const SensorFeatures& f = *d.sensors[s];
    ASSERT_EQ(f.labelled.size(), d.windows->labelled.size());
    ASSERT_EQ(f.prediction.size(), d.windows->prediction.size());
    EXPECT_EQ(f.dim, 6);
    // ZCR = 2 x the chirp's mean frequency over the window, which is its frequency at the
    // window's centre in robot time: a board misaligned by 10 ms would be 6-9 Hz off.
    for (size_t i = 0; i < f.labelled.size(); ++i) {
      const LabelledWindow& w = d.windows->labelled[i];
      EXPECT_NEAR(f.labelled[i][0] / 2, ChirpHz(0.5 * (w.t0_s + w.t1_s), rate), 5.0 * rate / 8000)
          << f.sensor << " window " << i;
    }
    for (size_t i = 0; i < f.prediction.size(); ++i) {
      const PredictionWindow& w = d.windows->prediction[i];
      EXPECT_NEAR(f.prediction[i][0] / 2, ChirpHz(0.5 * (w.t0_s + w.t1_s), rate), 5.0 * rate / 8000)
          << f.sensor << " window " << i;
    }
  }
  // With the clocks ignored (all zero), the 'mics' board is 0.25 s off: 150 Hz of chirp.
  std::vector<BoardClock> zero = TrueClockList(dir_);
  for (BoardClock& c : zero) c = BoardClock{c.name, 0, 0};
  FeatureCache wrong(ReadTrialLog(dir_.string()), ReadProprio(dir_.string()), zero);
  const auto f = wrong.Features("mic-a", 0.2, FeatureSet::kGianna);
  const LabelledWindow& w0 = d.windows->labelled[0];
  EXPECT_GT(std::fabs(f->labelled[0][0] / 2 - ChirpHz(0.5 * (w0.t0_s + w0.t1_s), 8000)), 120);
}

TEST_F(DatasetTest, FluxChainsWithinASequence) {
  FeatureCache cache = Cache();
  const auto f = cache.Features("acc-b", 0.2, FeatureSet::kGianna);  // flux is component 5
  const auto table = cache.Windows(0.2);
  // Every window has a flux, the first of a sequence against the window one hop earlier.
  for (const LabelledSequence& s : table->labelled_sequences)
    for (int i = 0; i < s.num_windows; ++i) EXPECT_GT(f->labelled[s.first_window + i][5], 0.0);
  for (const PredictionSequence& s : table->prediction_sequences)
    for (int i = 0; i < s.num_windows; ++i) EXPECT_GT(f->prediction[s.first_window + i][5], 0.0);
  // The vectors are SequenceFeatures of the windows' samples.
  const ProprioLog p = ReadProprio(dir_.string());
  const Signal sig = LoadSignal(p, "acc-b");
  const BoardClock c = ReadTrueClocks(dir_.string()).Of("daq");
  std::vector<SampleRange> r;
  for (int i = 0; i < 9; ++i) {
    const auto b = std::llround(c.SampleIndex(table->labelled[i].t0_s, 12500));
    r.push_back({b, b + 2500});
  }
  const auto b = std::llround(c.SampleIndex(table->labelled[0].t0_s - table->hop_s, 12500));
  const auto want = SequenceFeatures(std::span<const float>(sig.samples), 12500, r,
                                     FeatureSet::kGianna, {}, SampleRange{b, b + 2500});
  for (int i = 0; i < 9; ++i) EXPECT_EQ(f->labelled[i], want[i]) << i;
}

TEST_F(DatasetTest, CacheComputesOnceAndIsThreadCountIndependent) {
  const std::vector<std::string> all = {"mic-a", "acc-b", "imu-z"};
  FeatureCache one = Cache(1), three = Cache(3);
  one.Precompute(all, {0.2, 0.4}, FeatureSet::kGiannaShape);
  three.Precompute(all, {0.2, 0.4}, FeatureSet::kGiannaShape);
  EXPECT_EQ(one.size(), 6u);
  FeatureCache lazy = Cache();
  for (double w : {0.2, 0.4})
    for (const std::string& s : all) {
      const auto a = one.Features(s, w, FeatureSet::kGiannaShape);
      EXPECT_EQ(a, one.Features(s, w, FeatureSet::kGiannaShape));  // the same cached object
      const auto b = three.Features(s, w, FeatureSet::kGiannaShape);
      const auto c = lazy.Features(s, w, FeatureSet::kGiannaShape);
      EXPECT_EQ(a->labelled, b->labelled) << s << " " << w;
      EXPECT_EQ(a->prediction, b->prediction) << s << " " << w;
      EXPECT_EQ(a->labelled, c->labelled) << s << " " << w;
      EXPECT_EQ(a->dim, 9);
    }
  EXPECT_EQ(one.size(), 6u);
  one.Precompute(all, {0.2}, FeatureSet::kShape);
  EXPECT_EQ(one.size(), 9u);
  EXPECT_THROW(one.Features("nope", 0.2, FeatureSet::kShape), TrialLogError);
}

TEST_F(DatasetTest, PointsCombineSensors) {
  FeatureCache cache = Cache();
  const Dataset d = cache.Get({"acc-b", "mic-a"}, 0.2, FeatureSet::kGiannaShape);
  const Points cat = MakeLabelledPoints(d, SensorCombination::kConcatenate);
  ASSERT_EQ(cat.x.size(), 18u);
  EXPECT_EQ(cat.x[0].size(), 18u);
  EXPECT_EQ(cat.cls.size(), 18u);
  EXPECT_EQ(cat.cls[10], TerrainClass::kPavement);
  EXPECT_EQ(cat.window[10], 10);
  for (int k = 0; k < 9; ++k) {
    EXPECT_EQ(cat.x[3][k], d.sensors[0]->labelled[3][k]);
    EXPECT_EQ(cat.x[3][9 + k], d.sensors[1]->labelled[3][k]);
  }
  EXPECT_EQ(MakeLabelledPoints(d, SensorCombination::kAverage).x[0].size(), 9u);
  const Points dbl = MakeLabelledPoints(d, SensorCombination::kDoubleData);
  ASSERT_EQ(dbl.x.size(), 36u);
  EXPECT_EQ(dbl.window[2], 1);
  EXPECT_EQ(dbl.x[3], d.sensors[1]->labelled[1]);
  const Points pred = MakePredictionPoints(d, SensorCombination::kConcatenate);
  EXPECT_EQ(pred.x.size(), 27u);
  EXPECT_TRUE(pred.cls.empty());
  EXPECT_THROW(MakeLabelledPoints(Dataset{d.windows, d.set, {}}, SensorCombination::kConcatenate),
               std::invalid_argument);
}

TEST_F(DatasetTest, ABoardWithoutClockIsAnError) {
  std::vector<BoardClock> c = TrueClockList(dir_);
  c.pop_back();
  try {
    FeatureCache cache(ReadTrialLog(dir_.string()), ReadProprio(dir_.string()), c);
    FAIL() << "no error";
  } catch (const TrialLogError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir_.string() + "/proprio/clocks.yaml: error: no clock given for board 'xsens'");
  }
}

// ---- The bad-log corpus ----

void WriteRawWav(const fs::path& p, int rate, const std::vector<float>& x) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  sf_command(f, SFC_SET_ADD_PEAK_CHUNK, nullptr, SF_FALSE);
  sf_writef_float(f, x.data(), static_cast<sf_count_t>(x.size()));
  sf_close(f);
}

// Each edit turns the good log into one bad log of the corpus.
const std::map<std::string, std::function<void(const fs::path&)>>& Edits() {
  static const std::map<std::string, std::function<void(const fs::path&)>> edits = {
      {"missing_wav", [](const fs::path& d) { fs::remove(d / "proprio/acc-b.wav"); }},
      {"truncated_wav",
       [](const fs::path& d) {
         const fs::path p = d / "proprio/mic-a.wav";
         fs::resize_file(p, fs::file_size(p) / 2);
       }},
      {"wrong_sample_rate",
       [](const fs::path& d) {
         WriteRawWav(d / "proprio/imu-z.wav", 500, std::vector<float>(2000, 0.0f));
       }},
      {"nan_samples",
       [](const fs::path& d) {
         std::vector<float> x(1700, 0.1f);
         x[1234] = std::numeric_limits<float>::quiet_NaN();
         WriteRawWav(d / "proprio/imu-z.wav", 400, x);
       }},
      {"unknown_class",
       [](const fs::path& d) {
         WriteText(d / "labels/intervals.csv", Replace(kIntervals, "pavement", "pavment"));
       }},
      {"robot_clock_board_unknown",
       [](const fs::path& d) {
         const fs::path p = d / "proprio/clocks.yaml";
         WriteText(p, Replace(ReadText(p), "robot_clock_board: xsens", "robot_clock_board: imu"));
       }},
      {"label_outside_recording",
       [](const fs::path& d) {
         // The 'daq' board started 0.6 s after the trial: the grass label begins before it.
         std::vector<Board> b = kBoards;
         b[1].offset_s = -0.6;
         WriteGoodLog(d, b);
       }},
      {"moving_interval_outside_recording",
       [](const fs::path& d) {
         // Every recording stops at 3.2 s, before the final drive ends (3.4 s).
         WriteGoodLog(d, kBoards, 3.2);
       }},
  };
  return edits;
}

// Runs the whole pipeline on a log: read it, then features of every sensor at 0.2 s.
std::string PipelineError(const fs::path& dir) {
  try {
    const TrialLog log = ReadTrialLog(dir.string());
    const ProprioLog p = ReadProprio(dir.string());
    FeatureCache cache(log, p, ReadTrueClocks(dir.string()).boards);
    cache.Precompute({"mic-a", "acc-b", "imu-z"}, {0.2}, FeatureSet::kGiannaShape);
  } catch (const TrialLogError& e) {
    std::string msg = e.what();
    const std::string d = dir.string();
    for (size_t at; (at = msg.find(d)) != std::string::npos;) msg.replace(at, d.size(), "{LOG}");
    return msg;
  }
  return "<no error>";
}

TEST_F(DatasetTest, GoodLogHasNoError) { EXPECT_EQ(PipelineError(dir_), "<no error>"); }

class BadLogTest : public DatasetTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(BadLogTest, GivesTheExpectedError) {
  Edits().at(GetParam())(dir_);
  std::string want = ReadText(kBadDir / (GetParam() + ".expected"));
  while (!want.empty() && want.back() == '\n') want.pop_back();
  EXPECT_EQ(PipelineError(dir_), want);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadLogTest, ::testing::ValuesIn([] {
                           std::vector<std::string> names;
                           for (const auto& [name, edit] : Edits()) names.push_back(name);
                           return names;
                         }()));

TEST(BadLogCorpusTest, EveryExpectedFileHasAnEdit) {
  std::set<std::string> files;
  for (const auto& e : fs::directory_iterator(kBadDir))
    if (e.path().extension() == ".expected") files.insert(e.path().stem().string());
  std::set<std::string> edits;
  for (const auto& [name, edit] : Edits()) edits.insert(name);
  EXPECT_EQ(files, edits);
}

}  // namespace
}  // namespace lagr::perception

namespace lagr::perception {
namespace {

TEST_F(DatasetTest, ProprioTestsTheGivenModelAndScoresPerMovingInterval) {
  LocaleData l;
  l.name = "synth-2";
  l.role = "train";
  l.dir = dir_.string();
  DatasetOptions opt;
  opt.threads = 1;
  l.cache = std::make_shared<FeatureCache>(ReadTrialLog(dir_.string()), ReadProprio(dir_.string()),
                                           TrueClockList(dir_), opt);
  const std::vector<const LocaleData*> train = {&l};
  ExperimentSuite suite;
  suite.proprio.mode_filter = 3;
  const RunSpec spec{{"acc-b"}, 0.2};
  // A model trained elsewhere (here: k-NN, which the suite's rbf classifier would not train).
  TrainOptions o;
  o.kernel = NodeKernel::kKnn;
  auto model = std::make_shared<const DagClassifier>(TrainDag(
      TrainingPoints(train, spec, FeatureSet::kGiannaShape, SensorCombination::kConcatenate), o));
  const ProprioResult r = RunProprio(train, l, spec, suite, model);
  EXPECT_TRUE(r.reused_model);
  EXPECT_EQ(r.model.get(), model.get());
  EXPECT_EQ(r.model->options().kernel, NodeKernel::kKnn);
  EXPECT_EQ(r.filtered.test_points, 18);
  // Per moving interval: the prediction windows inside a labelled interval, 9 of grass in
  // moving interval 0 and 9 of pavement in 1; the rest of the 27 are unlabelled.
  EXPECT_EQ(r.path_predictions.size(), 27u);
  EXPECT_EQ(r.by_move.test_points, 18);
  int64_t total = 0;
  for (int a = 0; a < triallog::kNumClasses; ++a)
    for (int b = 0; b < triallog::kNumClasses; ++b)
      total += r.by_move.confusion.At(static_cast<TerrainClass>(a), static_cast<TerrainClass>(b));
  EXPECT_EQ(total, 18);
  // Without a model the experiment trains its own.
  const ProprioResult own = RunProprio(train, l, spec, suite);
  EXPECT_FALSE(own.reused_model);
  EXPECT_EQ(own.model->options().kernel, NodeKernel::kRbf);
  // A model of another input dimension is refused.
  const RunSpec two{{"acc-b", "mic-a"}, 0.2};
  EXPECT_THROW(RunProprio(train, l, two, suite, model), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
