#include "triallog/trial_log.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

namespace lagr::triallog {
namespace {

namespace fs = std::filesystem;
const std::string kMin = std::string(LAGR_TEST_DATA) + "/triallog_min";

TEST(TrialLogTest, ReadsAHandWrittenLog) {
  const TrialLog log = ReadTrialLog(kMin);
  EXPECT_EQ(log.locale_id, "handmade");
  EXPECT_EQ(log.version, 1);
  EXPECT_DOUBLE_EQ(log.wheel_track_m, 0.66);
  ASSERT_EQ(log.stops.size(), 2u);
  EXPECT_EQ(log.moves.size(), 2u);
  EXPECT_EQ(log.moves[1].to_waypoint, -1);
  ASSERT_EQ(log.labels.size(), 2u);
  EXPECT_EQ(log.labels[1].cls, triallog::TerrainClass::kBramble);
  EXPECT_EQ(log.pose.size(), 6u);
}

// Copies the minimal log, breaks one file, and checks the error text.
void ExpectBroken(const std::string& file, const std::function<std::string(std::string)>& edit,
                  const std::string& expected) {
  const fs::path dir = fs::temp_directory_path() / ("lagr_bad_log_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(kMin, dir, fs::copy_options::recursive);
  const fs::path p = dir / file;
  std::string text;
  {
    std::ifstream in(p);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text = edit(text);
  if (text == "<delete>") {
    fs::remove(p);
  } else {
    std::ofstream(p) << text;
  }
  try {
    ReadTrialLog(dir.string());
    ADD_FAILURE() << "expected an error for " << file;
  } catch (const TrialLogError& e) {
    std::string msg = e.what();
    const std::string prefix = dir.string() + "/";
    if (msg.rfind(prefix, 0) == 0) msg = msg.substr(prefix.size());
    EXPECT_EQ(msg, expected);
  }
  fs::remove_all(dir);
}

std::string Replace(std::string s, const std::string& a, const std::string& b) {
  const size_t at = s.find(a);
  if (at != std::string::npos) s.replace(at, a.size(), b);
  return s;
}

TEST(TrialLogTest, BadLogsGiveClearErrors) {
  ExpectBroken(
      "trial.yaml", [](std::string) { return "<delete>"; },
      "trial.yaml: error: cannot open file (is this a TrialLog folder?)");
  ExpectBroken(
      "trial.yaml", [](std::string s) { return Replace(s, "version: 1", "version: 7"); },
      "trial.yaml:3: error: unsupported TrialLog version 7 (this reader knows 1, 2 and 3)");
  ExpectBroken(
      "trial.yaml", [](std::string s) { return Replace(s, "  wheel_track_m: 0.66\n", ""); },
      "trial.yaml:6: error: missing key 'wheel_track_m'");
  ExpectBroken(
      "pose.csv", [](std::string s) { return Replace(s, "0.5,", "abc,"); },
      "pose.csv:3: error: t: expected a finite number, got 'abc'");
  ExpectBroken(
      "pose.csv", [](std::string s) { return Replace(s, "1.0,", "nan,"); },
      "pose.csv:4: error: t: expected a finite number, got 'nan'");
  ExpectBroken(
      "pose.csv", [](std::string) { return ""; },
      "pose.csv:1: error: file is empty (expected header 't,x,y,yaw,speed')");
  ExpectBroken(
      "labels/intervals.csv", [](std::string s) { return Replace(s, "bramble", "brambel"); },
      "labels/intervals.csv:3: error: unknown class 'brambel' (expected one of: grass, "
      "grass-leaves, pavement, vegSoft, bramble, bush, treeBig)");
  ExpectBroken(
      "labels/intervals.csv", [](std::string s) { return Replace(s, "2.8", "99.0"); },
      "labels/intervals.csv:3: error: interval [2.2, 99.0] lies outside the recording "
      "[0.000000, 3.000000]");
  ExpectBroken(
      "labels/intervals.csv", [](std::string s) { return Replace(s, "0.6,1.2", "0.6"); },
      "labels/intervals.csv:2: error: expected 3 fields, got 2");
}

}  // namespace
}  // namespace lagr::triallog
