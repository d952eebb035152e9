// End to end on a short scenario (a 4 m path, a few seconds to simulate): the simulator writes a
// TrialLog of the current version with every part (signals, lidar, cameras, truth), and the
// perception readers read it back. Not `slow`, so the ASan pass runs a whole write and read.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

#include "pipeline/simulate.h"
#include "triallog/lidar_io.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr {
namespace {

namespace fs = std::filesystem;

// The short scenario's text: a 4 m grass path ending at a tree.
const char* kShortYaml =
    "seed: 5\n"
    "locale:\n"
    "  id: short\n"
    "  path_length_m: 4\n"
    "  ground: [{class: grass}]\n"
    "  above_ground: {class: treeBig}\n"
    "  terrain: {behind_m: 2, half_width_m: 5}\n";

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The sensors overlapped across threads (the proprio synthesis in its own thread, each stop
// written while the next is cast and rendered) or one after the other, at 1 or 2 threads: the
// same bytes, every file of the log.
TEST(ShortTrialTest, OverlappedSensorsWriteTheSameBytesAtAnyThreadCount) {
  const fs::path dir =
      fs::temp_directory_path() / ("lagr_short_overlap_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path yaml = dir / "short.yaml";
  std::ofstream(yaml) << kShortYaml;
  scenarios::SuiteSpec suite;
  const auto sc = scenarios::LoadScenario(yaml.string(), &suite);
  struct Variant {
    const char* name;
    int threads;
    bool overlap;
  };
  const Variant variants[] = {
      {"serial_1", 1, false}, {"overlap_1", 1, true}, {"overlap_2", 2, true}};
  int stops = 0;
  for (const auto& v : variants) {
    const auto r = pipeline::SimulateToLog(sc, &suite, (dir / v.name).string(), false, nullptr,
                                           v.threads, v.overlap);
    stops = r.summary.stops;
    ASSERT_GE(stops, 1) << v.name;
  }
  const fs::path ref = dir / "serial_1";
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(ref)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), ref);
    const std::string bytes = Slurp(e.path());
    for (const char* other : {"overlap_1", "overlap_2"}) {
      ASSERT_TRUE(fs::exists(dir / other / rel)) << other << "/" << rel;
      EXPECT_EQ(bytes, Slurp(dir / other / rel)) << other << "/" << rel;
    }
    ++files;
  }
  // trial.yaml, pose, labels, the truth, 19 signals, and a cloud, images and masks per stop.
  EXPECT_GE(files, 10u + 19u + 6u * static_cast<size_t>(stops));
  fs::remove_all(dir);
}

// A sensor that fails at a stop (here the lidar: its range window keeps no return, so the first
// stop's cloud is empty) fails the whole trial with that sensor's error, overlapped or not, and
// leaves nothing behind: no log, no hidden temporary folder.
TEST(ShortTrialTest, AFailingSensorFailsTheTrialWithItsErrorAndWritesNothing) {
  const fs::path dir =
      fs::temp_directory_path() / ("lagr_short_failing_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path yaml = dir / "short.yaml";
  std::ofstream(yaml) << kShortYaml << "lidar: {scanner: {range_min_m: 0.01, range_max_m: 0.02}}\n";
  scenarios::SuiteSpec suite;
  const auto sc = scenarios::LoadScenario(yaml.string(), &suite);
  for (const bool overlap : {false, true}) {
    SCOPED_TRACE(overlap ? "overlapped" : "one after the other");
    const fs::path out = dir / "log";
    try {
      pipeline::SimulateToLog(sc, &suite, out.string(), false, nullptr, 2, overlap);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("empty cloud"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(out));
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir)) entries += e.path() != yaml;
    EXPECT_EQ(entries, 0u);
  }
  fs::remove_all(dir);
}

TEST(ShortTrialTest, WrittenLogReadsBackWhole) {
  const fs::path dir =
      fs::temp_directory_path() / ("lagr_short_trial_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path yaml = dir / "short.yaml";
  std::ofstream(yaml) << kShortYaml;
  scenarios::SuiteSpec suite;
  const auto sc = scenarios::LoadScenario(yaml.string(), &suite);
  const fs::path out = dir / "log";
  const auto r = pipeline::SimulateToLog(sc, &suite, out.string(), false, nullptr, 2);
  ASSERT_GE(r.summary.stops, 1);

  const auto log = triallog::ReadTrialLog(out.string());
  EXPECT_EQ(log.version, 2);  // the oldest version that holds a simulated log (triallog/writer.h)
  EXPECT_EQ(log.locale_id, "short");
  EXPECT_EQ(log.stops.size(), static_cast<size_t>(r.summary.stops));
  EXPECT_GT(log.duration_s, 4.0 / log.speed_mps);
  ASSERT_FALSE(log.pose.empty());
  EXPECT_NEAR(log.pose.back().t, log.duration_s, 0.1);
  std::set<std::string> classes;
  for (const auto& l : log.labels) classes.insert(std::string(scenarios::ClassName(l.cls)));
  EXPECT_EQ(classes, r.summary.label_classes);
  EXPECT_TRUE(classes.count("grass"));

  // Every signal of the suite, covering the trial on its board's clock.
  const auto pl = triallog::ReadProprio(out.string());
  const auto clocks = triallog::ReadTrueClocks(out.string());
  ASSERT_TRUE(clocks.present);
  ASSERT_EQ(pl.sensors.size(), suite.sensors.size());
  ASSERT_FALSE(pl.sensors.empty());
  for (const auto& sen : pl.sensors) {
    const auto sig = triallog::LoadSignal(pl, sen.name);
    const double end = static_cast<double>(sig.samples.size());
    EXPECT_NEAR(clocks.Of(sig.board).RobotTime(end, sig.rate_hz), log.duration_s, 0.01) << sen.name;
  }

  // Each stop's lidar scan with its truth, point for point, and both camera images and masks.
  for (const auto& stop : log.stops) {
    char name[32];
    std::snprintf(name, sizeof name, "stop_%03d", stop.index);
    SCOPED_TRACE(name);
    const fs::path ply = out / "lidar" / (std::string(name) + ".ply");
    auto pts = triallog::ReadLidarPly(ply.string());
    EXPECT_GT(pts.size(), 1000u);
    bool found_truth = false;
    for (const auto& e : fs::directory_iterator(out / "truth" / "lidar"))
      if (e.path().stem() == name) {
        found_truth = true;
        // Throws unless the truth file holds exactly one vertex per point of the cloud.
        EXPECT_NO_THROW(triallog::ReadLidarTruthPly(e.path().string(), &pts));
      }
    EXPECT_TRUE(found_truth);
    for (const char* side : {"left", "right"}) {
      EXPECT_GT(fs::file_size(out / "camera" / side / (std::string(name) + ".png")), 1000u) << side;
      EXPECT_GT(fs::file_size(out / "labels" / side / (std::string(name) + ".png")), 100u) << side;
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lagr
