// The experiments' output folders (report/experiment_report.h).
#include "report/experiment_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace lagr::report {
namespace {

namespace fs = std::filesystem;

class ExperimentReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("lagr_report_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& text) { std::ofstream(dir_ / "winner.yaml") << text; }
  fs::path dir_;
};

TEST_F(ExperimentReportTest, ReadsTheWinnerWrittenBySelection) {
  Write("sensors: [vt500-bumper, adxl-axle-up]\nwindow_s: 0.2\nmin_of_min: 0.5\n");
  const perception::RunSpec s = ReadWinner(dir_.string());
  EXPECT_EQ(s.sensors, (std::vector<std::string>{"vt500-bumper", "adxl-axle-up"}));
  EXPECT_EQ(s.window_s, 0.2);
}

TEST_F(ExperimentReportTest, BadWinnersNameTheFile) {
  const std::string p = (dir_ / "winner.yaml").string();
  try {
    ReadWinner(dir_.string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), p + ": not found (run lagrsim select-sensors first)");
  }
  Write("sensors: []\nwindow_s: 0.2\n");
  try {
    ReadWinner(dir_.string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), p + ": error: sensors: empty");
  }
  Write("sensors: [a]\nwindow_s: [1, 2]\n");
  try {
    ReadWinner(dir_.string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":"), std::string::npos) << e.what();
  }
}

TEST(LocaleNamesTest, JoinsWithCommas) {
  perception::LocaleData a, b;
  a.name = "bramble1-1";
  b.name = "tree2-1";
  EXPECT_EQ(LocaleNames({}), "");
  EXPECT_EQ(LocaleNames({&a}), "bramble1-1");
  EXPECT_EQ(LocaleNames({&a, &b}), "bramble1-1, tree2-1");
}

}  // namespace
}  // namespace lagr::report
