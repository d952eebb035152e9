// Every thesis locale end to end (SPEC.md §2-§3): procedure, end of the run as the class
// dictates, labels with exactly the locale's path classes, byte-identical TrialLogs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "pipeline/simulate.h"
#include "triallog/proprio_io.h"
#include "triallog/trial_log.h"

namespace lagr {
namespace {

namespace fs = std::filesystem;
using scenarios::TerrainClass;

struct Expect {
  const char* id;
  std::set<std::string> classes;
  std::set<std::string> end;
};

fs::path Tmp(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("lagrsim_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(p);
  return p;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class LocaleTest : public ::testing::TestWithParam<Expect> {};

TEST_P(LocaleTest, RunsTheThesisProcedure) {
  const Expect& e = GetParam();
  scenarios::SuiteSpec suite;
  const auto sc = scenarios::LoadScenario(
      std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + e.id + ".yaml", &suite);
  const fs::path out = Tmp(e.id);
  const auto r = pipeline::SimulateToLog(sc, &suite, out.string(), false);
  const auto& s = r.summary;
  EXPECT_NEAR(s.spacing_min_m, 2.0, 0.05);
  EXPECT_NEAR(s.spacing_max_m, 2.0, 0.05);
  EXPECT_GE(s.stop_duration_min_s, 3.0);
  EXPECT_NEAR(s.cv_window_speed_min, 0.5, 0.02);
  EXPECT_NEAR(s.cv_window_speed_max, 0.5, 0.02);
  EXPECT_TRUE(e.end.count(s.end_reason)) << "ended by " << s.end_reason;
  EXPECT_EQ(s.label_classes, e.classes);
  // A stall on the way to a waypoint ends the trial before its final drive (final drive 0):
  // wood1-8 (seed 108) is held by a bramble brush patch on the path at 8 m, the only locale where
  // the strips' growth does that today.
  const bool completed_path = s.final_drive_m > 0;
  EXPECT_TRUE(completed_path || std::string(e.id) == "wood1-8") << "stalled before the final drive";
  if (!completed_path) {
    EXPECT_EQ(s.end_reason, "stall");
  } else if (s.end_reason == "stall" ||
             (std::string(e.id) != "tree2-1" && std::string(e.id) != "bush4-1" &&
              std::string(e.id) != "sea2-11")) {
    EXPECT_GT(s.final_drive_m, 0.3);  // drove into the bramble ...
    EXPECT_LT(s.final_drive_m, 3.9);  // ... and got stuck within a few metres
  }
  if (std::string(e.id) == "tree2-1") {
    EXPECT_LT(s.contact_to_rest_m, 0.03);
  }
  if (std::string(e.id) == "bush4-1") {
    EXPECT_LT(s.contact_to_rest_m, 0.10);
  }
  if (std::string(e.id) == "sea2-11") {
    EXPECT_NEAR(s.final_drive_m, 4.0, 0.1);
  }

  // The perception side reads it back without the simulator.
  const auto log = triallog::ReadTrialLog(out.string());
  std::set<std::string> read;
  for (const auto& l : log.labels) read.insert(std::string(scenarios::ClassName(l.cls)));
  EXPECT_EQ(read, e.classes);
  EXPECT_EQ(log.locale_id, e.id);
  EXPECT_EQ(log.stops.size(), static_cast<size_t>(s.stops));
  // The 19 signals at their rates, each covering the whole trial on its board's clock.
  const auto pl = triallog::ReadProprio(out.string());
  const auto clocks = triallog::ReadTrueClocks(out.string());
  ASSERT_EQ(pl.sensors.size(), 19u);
  for (const auto& sen : pl.sensors) {
    const auto sig = triallog::LoadSignal(pl, sen.name);
    const auto clock = clocks.Of(sig.board);
    EXPECT_LE(clock.RobotTime(0, sig.rate_hz), 0.0) << sen.name;
    EXPECT_NEAR(clock.RobotTime(static_cast<double>(sig.samples.size()), sig.rate_hz),
                log.duration_s, 0.01)
        << sen.name;
  }
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Thesis, LocaleTest,
    ::testing::Values(
        Expect{"sea2-11", {"grass", "vegSoft"}, {"distance"}},
        Expect{"wood1-7", {"grass", "bramble"}, {"stall", "bumper"}},
        Expect{"wood1-8", {"grass", "bramble"}, {"stall", "bumper"}},
        Expect{"bush4-1", {"grass", "bush"}, {"bumper"}},
        Expect{"tree2-1", {"pavement", "grass-leaves", "treeBig"}, {"bumper"}},
        Expect{"veg2-1", {"grass", "bramble"}, {"stall", "bumper"}},
        Expect{"bramble1-1", {"pavement", "grass-leaves", "bramble"}, {"stall", "bumper"}}),
    [](const auto& info) {
      std::string n = info.param.id;
      for (auto& c : n)
        if (c == '-') c = '_';
      return n;
    });

TEST(DeterminismTest, SameScenarioAndSeedGiveByteIdenticalTrialLogs) {
  scenarios::SuiteSpec suite;
  const auto sc = scenarios::LoadScenario(
      std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/wood1-7.yaml", &suite);
  const fs::path a = Tmp("det_a"), b = Tmp("det_b"), c = Tmp("det_c");
  // Same seed at 1 and 2 synthesis threads: byte-identical, signals included.
  pipeline::SimulateToLog(sc, &suite, a.string(), false, nullptr, 1);
  pipeline::SimulateToLog(sc, &suite, b.string(), false, nullptr, 2);
  auto other = sc;
  other.seed += 1;
  pipeline::SimulateToLog(other, &suite, c.string(), false, nullptr, 2);
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), a);
    EXPECT_EQ(Slurp(entry.path()), Slurp(b / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 9u + 19u);
  EXPECT_NE(Slurp(a / "truth" / "objects.csv"), Slurp(c / "truth" / "objects.csv"));
  EXPECT_NE(Slurp(a / "pose.csv"), Slurp(c / "pose.csv"));
  fs::remove_all(a.parent_path());
}

}  // namespace
}  // namespace lagr
