// The BorealTC importer (importers/borealtc.h) on a small generated copy: what a log holds, the
// round trip through triallog's reader and perception's dataset code, the bad-CSV corpus
// (tests/importers/bad_csv/: NAME.imu.csv or NAME.pro.csv replaces ASPHALT's run 00 and
// NAME.expected is the exact error, {COPY} standing for the copy's folder), and the committed
// excerpt (tests/data/borealtc_excerpt/).
#include "importers/borealtc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "perception/clock_sync.h"
#include "perception/dataset.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr::importers {
namespace {

namespace fs = std::filesystem;
const fs::path kBadDir = fs::path(LAGR_SOURCE_DIR) / "tests/importers/bad_csv";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
void WriteText(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lagr_borealtc_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// One run: 100 Hz IMU and 6.5 Hz wheels for `seconds`; the robot stands for 1 s, ramps to
// `speed` over 1 s, cruises, stands for the last 1 s. `wiggle` scales the vibration.
void WriteRun(const fs::path& folder, const std::string& nn, double seconds, double speed,
              double wiggle) {
  auto v_at = [&](double t) {
    if (t < 1 || t > seconds - 1) return 0.0;
    return t < 2 ? speed * (t - 1) : speed;
  };
  std::ostringstream imu, pro;
  imu << "time,wx,wy,wz,ax,ay,az\n";
  for (int k = 0; k < static_cast<int>(seconds * 100); ++k) {
    const double t = k / 100.0, m = v_at(t) > 0 ? 1 : 0.05;
    imu << t << "," << m * wiggle * std::sin(7.0 * k) << "," << m * 0.1 * std::cos(3.0 * k) << ","
        << 0.01 * std::sin(0.1 * k) << "," << m * wiggle * std::sin(5.0 * k) << ","
        << m * std::cos(11.0 * k) << "," << 9.8 + m * wiggle * std::sin(13.0 * k) << "\n";
  }
  pro << "time,curL,curR,velL,velR\n";
  for (int k = 0; k < static_cast<int>(seconds * 6.5); ++k) {
    const double t = k / 6.5, v = v_at(t);
    pro << t << "," << 2 + 10 * v * wiggle << "," << 2 + 9 * v * wiggle << "," << v << "," << v
        << "\n";
  }
  WriteText(folder / ("imu_" + nn + ".csv"), imu.str());
  WriteText(folder / ("pro_" + nn + ".csv"), pro.str());
}

fs::path WriteCopy(const std::string& name) {
  const fs::path d = TempDir(name) / "copy";
  WriteRun(d / "ASPHALT", "00", 12, 0.5, 0.2);
  WriteRun(d / "ASPHALT", "01", 10, 0.4, 0.25);
  WriteRun(d / "SNOW", "00", 14, 0.3, 1.0);
  return d;
}

TEST(BorealTc, FindsRunsInOrder) {
  const fs::path copy = WriteCopy("find");
  WriteText(copy / "README.md", "ignored\n");
  const auto runs = FindBorealRuns(copy.string());
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].name(), "asphalt-00");
  EXPECT_EQ(runs[1].name(), "asphalt-01");
  EXPECT_EQ(runs[2].name(), "snow-00");
  fs::remove(copy / "SNOW/pro_00.csv");
  try {
    FindBorealRuns(copy.string());
    ADD_FAILURE() << "expected an error";
  } catch (const ImportError& e) {
    EXPECT_EQ(std::string(e.what()),
              (copy / "SNOW/imu_00.csv").string() + ": error: no matching pro_00.csv");
  }
}

TEST(BorealTc, CutsTheConstantVelocityPart) {
  std::vector<double> t, v;
  for (int k = 0; k < 65; ++k) {
    t.push_back(k / 6.5);
    const double s = t.back();
    v.push_back(s < 1 || s > 9 ? 0 : (s < 2 ? 0.5 * (s - 1) : 0.5));
  }
  const CvCut c = CutConstantVelocity(t, v, 6.5, "x");
  EXPECT_TRUE(c.settled);
  EXPECT_DOUBLE_EQ(c.cruise_mps, 0.5);
  EXPECT_NEAR(c.t_move_start, 1.1, 0.16);  // the first wheel sample at >= 0.05 m/s
  EXPECT_NEAR(c.t_move_end, 9, 0.16);
  EXPECT_GE(c.t_cv_start, 1.7);
  EXPECT_LE(c.t_cv_start, 2.0);
  EXPECT_NEAR(c.t_cv_end, 9, 0.16);
  std::vector<double> still(t.size(), 0);
  EXPECT_THROW(CutConstantVelocity(t, still, 6.5, "x"), ImportError);
}

TEST(BorealTc, ImportsAndRoundTripsThroughTheReaders) {
  const fs::path copy = WriteCopy("roundtrip");
  const fs::path out = copy.parent_path() / "logs";
  const auto r = ImportBorealTc(copy.string(), out.string(), {2, false});
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_EQ(r.classes, (std::vector<std::string>{"asphalt", "snow"}));
  EXPECT_TRUE(fs::exists(out / "runs.csv"));
  EXPECT_FALSE(fs::exists(out / "asphalt-00/truth"));

  const triallog::TrialLog log = triallog::ReadTrialLog((out / "snow-00").string());
  EXPECT_EQ(log.version, 3);
  EXPECT_EQ(log.classes, r.classes);
  ASSERT_EQ(log.labels.size(), 1u);
  EXPECT_EQ(log.labels[0].cls, static_cast<triallog::TerrainClass>(1));
  EXPECT_GE(log.labels[0].t_start, 1.5);  // late in the ramp from 1 s to 2 s
  EXPECT_LE(log.labels[0].t_start, 2.1);
  EXPECT_NEAR(log.labels[0].t_end, 13, 0.2);
  const triallog::ProprioLog p = triallog::ReadProprio((out / "snow-00").string());
  ASSERT_EQ(p.sensors.size(), 10u);
  EXPECT_TRUE(p.boards_synchronised);
  EXPECT_DOUBLE_EQ(p.FindSensor("imu-az")->rate_hz, 100);
  EXPECT_DOUBLE_EQ(p.FindSensor("vel-left")->rate_hz, 6.5);

  // Perception's own path: clocks (no bang searched: the boards are synchronised), windows and
  // features of every channel at the 6.5 Hz and the 100 Hz rate.
  perception::ClockEstimate clocks;
  const auto cache = perception::OpenFeatureCache((out / "snow-00").string(), {}, {}, &clocks);
  for (const auto& b : clocks.boards) {
    EXPECT_EQ(b.clock.clock_offset_s, 0);
    EXPECT_EQ(b.clock.clock_drift_ppm, 0);
  }
  const auto d =
      cache->Get({"imu-az", "cur-left", "vel-right"}, 2.0, perception::FeatureSet::kGiannaShape);
  EXPECT_GT(d.windows->labelled.size(), 7u);
  for (const auto& s : d.sensors) EXPECT_EQ(s->labelled.size(), d.windows->labelled.size());
}

TEST(BorealTc, SameBytesAtAnyThreadCount) {
  const fs::path copy = WriteCopy("threads");
  const fs::path a = copy.parent_path() / "a", b = copy.parent_path() / "b";
  ImportBorealTc(copy.string(), a.string(), {1, false});
  ImportBorealTc(copy.string(), b.string(), {3, false});
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    EXPECT_EQ(ReadText(e.path()), ReadText(b / rel)) << rel;
  }
}

TEST(BorealTc, BadCsvCorpus) {
  int cases = 0;
  for (const auto& e : fs::directory_iterator(kBadDir)) {
    const std::string f = e.path().filename().string();
    if (e.path().extension() != ".csv") continue;
    const std::string name = f.substr(0, f.find('.'));
    const std::string kind = f.substr(name.size() + 1, 3);  // imu or pro
    SCOPED_TRACE(name);
    const fs::path copy = WriteCopy("bad_" + name);
    const fs::path out = copy.parent_path() / "logs";
    fs::copy_file(e.path(), copy / "ASPHALT" / (kind + "_00.csv"),
                  fs::copy_options::overwrite_existing);
    std::string expected = ReadText(kBadDir / (name + ".expected"));
    while (!expected.empty() && expected.back() == '\n') expected.pop_back();
    const size_t at = expected.find("{COPY}");
    ASSERT_NE(at, std::string::npos);
    expected.replace(at, 6, copy.string());
    try {
      ImportBorealTc(copy.string(), out.string(), {2, false});
      ADD_FAILURE() << "expected an error";
    } catch (const ImportError& err) {
      EXPECT_EQ(std::string(err.what()), expected);
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing is written after an error";
    ++cases;
  }
  EXPECT_GE(cases, 7);
}

TEST(BorealTc, RefusesAnExistingOutputUnlessReplacing) {
  const fs::path copy = WriteCopy("replace");
  const fs::path out = copy.parent_path() / "logs";
  ImportBorealTc(copy.string(), out.string(), {1, false});
  EXPECT_ANY_THROW(ImportBorealTc(copy.string(), out.string(), {1, false}));
  EXPECT_NO_THROW(ImportBorealTc(copy.string(), out.string(), {1, true}));
}

}  // namespace
}  // namespace lagr::importers
