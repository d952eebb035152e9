// regress/registration_quality.h MeasureTerrainMapAgainstScene: a terrain map in the trial frame
// against the scene's own class map. The map here comes from an independent source, the log's
// human labels laid along the robot's own pose estimate (each pose sample inside a labelled
// interval votes its label into the cell under the front axle): it must agree with the scene
// wherever the robot drove, and a map shifted or mislabelled must not.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/simulate.h"
#include "regress/registration_quality.h"
#include "scenarios/scenario.h"
#include "triallog/camera_io.h"
#include "triallog/trial_log.h"

namespace fs = std::filesystem;
using lagr::regress::MeasureTerrainMapAgainstScene;

namespace {

constexpr double kRes = 0.5;  // m: coarse enough for the pose estimate's drift over a trial

class TerrainMapScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each case in its own process, in parallel.
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("lagr_terrain_map_scene_test_" + std::to_string(::getpid())));
    fs::remove_all(*dir_);
    auto sc = lagr::scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) +
                                            "/scenarios/locales/wood1-8.yaml");
    // Seed 109: the robot completes the path into the thicket (seed 108 stalls on a brush
    // patch at 8 m, before the class changes).
    sc.seed = 109;
    sc.lidar.enabled = false;
    sc.cameras.enabled = false;
    lagr::pipeline::SimulateToLog(sc, nullptr, (*dir_ / "log").string(), true, nullptr, 1);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  // The labels along the pose estimate as a map (shifted by dx m in the trial frame), its class
  // indices replaced by `relabel` when >= 0; returns the map's YAML path.
  static std::string WriteLabelMap(const std::string& name, double dx, int relabel) {
    const auto log = lagr::triallog::ReadTrialLog((*dir_ / "log").string());
    const double x0 = -2, y0 = -6;
    const int w = 60, h = 24;
    cv::Mat img(h, w, CV_8U, cv::Scalar(lagr::triallog::kNoClassIndex));
    for (const auto& p : log.pose)
      for (const auto& l : log.labels) {
        if (p.t < l.t_start || p.t >= l.t_end) continue;
        const int c = static_cast<int>(std::floor((p.x + dx - x0) / kRes));
        const int r = h - 1 - static_cast<int>(std::floor((p.y - y0) / kRes));
        if (c < 0 || r < 0 || c >= w || r >= h) continue;
        img.at<uint8_t>(r, c) =
            static_cast<uint8_t>(relabel >= 0 ? relabel : static_cast<int>(l.cls));
      }
    const fs::path png = *dir_ / (name + ".png"), yaml = *dir_ / (name + ".yaml");
    EXPECT_TRUE(cv::imwrite(png.string(), img));
    std::ofstream(yaml) << "image: " << png.filename().string() << "\nresolution: " << kRes
                        << "\norigin: [" << x0 << ", " << y0 << ", 0.0]\n";
    return yaml.string();
  }
  static fs::path* dir_;
};
fs::path* TerrainMapScene::dir_ = nullptr;

}  // namespace

TEST_F(TerrainMapScene, LabelsAlongThePoseEstimateAgreeWithTheScene) {
  const auto q =
      MeasureTerrainMapAgainstScene((*dir_ / "log").string(), WriteLabelMap("map", 0, -1));
  EXPECT_EQ(q.locale, "wood1-8");
  ASSERT_GT(q.compared, 20);  // the ~20 m path in 0.5 m cells
  EXPECT_EQ(q.compared, q.map_cells) << "every cell the robot drove over lies in the scene";
  // Disagreement only where a cell straddles a boundary between two labelled intervals.
  EXPECT_GE(q.Fraction(), 0.85) << q.agree << " of " << q.compared;
}

TEST_F(TerrainMapScene, AShiftedOrMislabelledMapDisagrees) {
  const std::string log = (*dir_ / "log").string();
  const double good = MeasureTerrainMapAgainstScene(log, WriteLabelMap("map", 0, -1)).Fraction();
  // Along the path the classes change once (grass to bramble): 6 m forward moves the bramble
  // cells onto open ground and past the scene's end.
  const double shifted =
      MeasureTerrainMapAgainstScene(log, WriteLabelMap("shift", 6, -1)).Fraction();
  std::printf("agreement: labels along the estimate %.3f, shifted 6 m %.3f\n", good, shifted);
  EXPECT_LT(shifted, good - 0.2);
  // Every cell called pavement, a class the locale does not have.
  const auto wrong = MeasureTerrainMapAgainstScene(
      log, WriteLabelMap("wrong", 0, static_cast<int>(lagr::triallog::TerrainClass::kPavement)));
  EXPECT_EQ(wrong.agree, 0);
  EXPECT_GT(wrong.compared, 20);
}

TEST_F(TerrainMapScene, ALogWithoutTruthIsRefusedNamingTheFile) {
  const fs::path copy = *dir_ / "no_truth";
  fs::copy(*dir_ / "log", copy, fs::copy_options::recursive);
  fs::remove_all(copy / "truth");
  try {
    MeasureTerrainMapAgainstScene(copy.string(), WriteLabelMap("map", 0, -1));
    FAIL() << "a log without truth/ was accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("truth/pose.csv"), std::string::npos) << e.what();
  }
}
