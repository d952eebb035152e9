// Sweep specs and points (sweep/): the expansion of a grid and of a point list into points (ids,
// order, overrides, seeds, the scenario each point runs), the hash of a point, the states of a
// point's folder (new, killed, corrupted, stale, done) after one real point run, the merged
// table, and the Slurm scripts. The bad-spec corpus is checked end to end by sweep_cli.sh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config_io.h"
#include "sweep/merge.h"
#include "sweep/point.h"
#include "sweep/slurm.h"
#include "sweep/spec.h"

namespace lagr::sweep {
namespace {

namespace fs = std::filesystem;
const fs::path kTiny = fs::path(LAGR_SOURCE_DIR) / "tests" / "sweep";

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lagr_sweep_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy_file(kTiny / "tiny.yaml", dir_ / "tiny.yaml");
    fs::copy_file(kTiny / "tiny_suite.yaml", dir_ / "tiny_suite.yaml");
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Spec(const std::string& body) {
    const fs::path p = dir_ / "spec.yaml";
    std::ofstream(p) << "name: t\nscenario: tiny.yaml\n" << body;
    return p.string();
  }
  fs::path dir_;
};

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(SweepTest, GridExpandsFirstKeySlowestSeedsInnermost) {
  const SweepSpec s = LoadSweepSpec(
      Spec("grid:\n  trial.speed_mps: [0.4, 0.6]\n  vehicle.mounts[2].pos_m: [[0.3, 0, 0.4]]\n"
           "seeds: [7, 8]\nmetrics: [stops, duration_s]\n"));
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.keys, (std::vector<std::string>{"trial.speed_mps", "vehicle.mounts[2].pos_m"}));
  EXPECT_EQ(s.points[0].id, "p000");
  EXPECT_EQ(s.points[3].id, "p003");
  EXPECT_EQ(s.points[1].overrides[0].value, "0.4");
  EXPECT_EQ(s.points[1].seed, 8u);
  EXPECT_EQ(s.points[2].overrides[0].value, "0.6");
  EXPECT_EQ(s.points[2].overrides[1].value, "[0.3, 0, 0.4]");
  EXPECT_EQ(s.points[2].seed, 7u);
  // The point's scenario carries its overrides and seed and loads.
  const YAML::Node y = YAML::Load(s.points[2].scenario_yaml);
  EXPECT_EQ(y["trial"]["speed_mps"].as<double>(), 0.6);
  EXPECT_EQ(y["seed"].as<uint64_t>(), 7u);
  EXPECT_EQ(y["vehicle"]["mounts"][2]["pos_m"][0].as<double>(), 0.3);
  for (size_t i = 0; i < s.points.size(); ++i)
    for (size_t j = 0; j < i; ++j) EXPECT_NE(s.points[i].hash, s.points[j].hash);
  EXPECT_EQ(LoadSweepSpec(s.file).points[3].hash, s.points[3].hash);  // stable
}

TEST_F(SweepTest, PointListAndNoGrid) {
  const SweepSpec s = LoadSweepSpec(Spec(
      "points:\n  - {trial.speed_mps: 0.4}\n  - {trial.final_drive_m: 2, trial.speed_mps: 0.7}\n"
      "seeds: [1]\nmetrics: [stops]\n"));
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.keys, (std::vector<std::string>{"trial.speed_mps", "trial.final_drive_m"}));
  EXPECT_EQ(s.points[1].overrides[0].key, "trial.final_drive_m");
  EXPECT_EQ(LoadSweepSpec(Spec("seeds: [1, 2, 3]\nmetrics: [stops]\n")).points.size(), 3u);
}

TEST_F(SweepTest, ABadValueSharedByPointsIsReportedOnce) {
  try {
    LoadSweepSpec(Spec("grid:\n  trial.speed_mps: [9]\nseeds: [1, 2, 3]\nmetrics: [stops]\n"));
    FAIL() << "accepted";
  } catch (const core::ConfigError& e) {
    ASSERT_EQ(e.diagnostics().size(), 1u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].line, 4);
    EXPECT_EQ(e.diagnostics()[0].key, "grid.trial.speed_mps[0]");
  }
}

TEST_F(SweepTest, PointStatesAfterARealRun) {
  const SweepSpec s =
      LoadSweepSpec(Spec("seeds: [3]\nmetrics: [stops, end_reason]\nkeep_logs: false\n"));
  const std::string out = (dir_ / "out").string();
  const Point& p = s.points[0];
  EXPECT_EQ(CheckPoint(p, out).state, PointState::kNew);
  RunPoint(s, 0, out, 1);
  EXPECT_EQ(CheckPoint(p, out).state, PointState::kDone);
  EXPECT_FALSE(fs::exists(fs::path(PointDir(out, p)) / "log"));  // keep_logs: false
  const auto values = ReadPointResult(s, p, out);
  ASSERT_EQ(values.size(), 2u);
  EXPECT_EQ(values[1], "bumper");
  EXPECT_TRUE(MergeResults(s, out).empty());
  EXPECT_EQ(Read(fs::path(out) / "results.csv"),
            "point,seed,stops,end_reason\np000,3," + values[0] + ",bumper\n");

  const fs::path marker = fs::path(PointDir(out, p)) / "done.json";
  const std::string good = Read(marker);
  std::ofstream(marker) << good.substr(0, good.size() / 2);
  EXPECT_EQ(CheckPoint(p, out).state, PointState::kCorrupt);
  std::ofstream(marker) << good;
  std::ofstream(fs::path(PointDir(out, p)) / "result.txt", std::ios::app) << "x";
  EXPECT_EQ(CheckPoint(p, out).state, PointState::kCorrupt);  // result no longer matches
  fs::remove(marker);
  EXPECT_EQ(CheckPoint(p, out).state, PointState::kIncomplete);
  const auto missing = MergeResults(s, out);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0].id, "p000");
  EXPECT_FALSE(fs::exists(fs::path(out) / "results.csv"));  // nothing that looks complete

  RunPoint(s, 0, out, 1);
  Point changed = p;
  changed.hash = "0123456789abcdef";
  EXPECT_EQ(CheckPoint(changed, out).state, PointState::kStale);
}

TEST(SlurmScriptTest, ArrayRangesAndScripts) {
  EXPECT_EQ(ArrayRanges({0, 1, 2, 4, 6, 7}), "0-2,4,6-7");
  EXPECT_EQ(ArrayRanges({5}), "5");
  SweepSpec s;
  s.name = "x";
  const Launch l{"/bin/lagrsim", "/s/spec.yaml", "/o"};
  SlurmOptions o;
  o.partition = "short";
  const std::string a = ArrayScript(s, {1, 2, 3}, l, o);
  EXPECT_NE(a.find("#SBATCH --array=1-3\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --partition=short\n"), std::string::npos) << a;
  EXPECT_NE(a.find("'/bin/lagrsim' sweep-point '/s/spec.yaml' --out '/o' --index "
                   "\"$SLURM_ARRAY_TASK_ID\""),
            std::string::npos)
      << a;
  const std::string m = MergeScript(s, l, o, "42");
  EXPECT_NE(m.find("#SBATCH --dependency=afterok:42\n"), std::string::npos) << m;
  EXPECT_NE(m.find("sweep-merge '/s/spec.yaml' --out '/o'"), std::string::npos) << m;
}

}  // namespace
}  // namespace lagr::sweep
