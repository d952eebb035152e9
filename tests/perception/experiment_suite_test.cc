// Experiment suites (perception/experiment_suite.h): the bundled thesis suite, path resolution,
// and the bad-suite corpus tests/data/bad_experiments/ (NAME.yaml with its exact diagnostic in
// NAME.expected, {FILE} standing for the file's path).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "perception/experiment_suite.h"

namespace lagr::perception {
namespace {

namespace fs = std::filesystem;
const fs::path kBadDir = fs::path(LAGR_TEST_DATA) / "bad_experiments";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ExperimentSuite, ThesisSuiteHasTheThesisRoles) {
  const auto s =
      LoadExperimentSuite(std::string(LAGR_SOURCE_DIR) + "/scenarios/experiments/thesis.yaml");
  EXPECT_EQ(s.name, "thesis");
  std::vector<std::string> train;
  for (const auto* l : s.WithRole("train")) train.push_back(l->name);
  EXPECT_EQ(train, (std::vector<std::string>{"sea2-11", "wood1-7", "bush4-1", "tree2-1"}));
  ASSERT_EQ(s.WithRole("validation").size(), 1u);
  EXPECT_EQ(s.WithRole("validation")[0]->name, "veg2-1");
  ASSERT_EQ(s.WithRole("test").size(), 1u);
  EXPECT_EQ(s.WithRole("test")[0]->name, "bramble1-1");
  for (const auto& l : s.locales) {
    EXPECT_TRUE(fs::exists(l.scenario)) << l.scenario;  // resolved against the suite's folder
    EXPECT_TRUE(l.log.empty());
  }
  EXPECT_EQ(s.selection.window_s, (std::vector<double>{0.2, 0.4}));
  EXPECT_EQ(s.proprio.sensors, (std::vector<std::string>{"vt500-bumper", "adxl-axle-up"}));
}

TEST(ExperimentSuite, DefaultsRoundTripThroughYaml) {
  ExperimentSuite s;
  s.name = "x";
  const std::string yaml = core::ToYaml(s);
  EXPECT_NE(yaml.find("holdout_fraction: 0.5"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode_filter: 5"), std::string::npos) << yaml;
}

std::vector<std::string> BadCases() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kBadDir))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class BadExperimentTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BadExperimentTest, ProducesExpectedDiagnostic) {
  const fs::path yaml = kBadDir / (GetParam() + ".yaml");
  const fs::path exp = kBadDir / (GetParam() + ".expected");
  ASSERT_TRUE(fs::exists(exp)) << exp;
  std::string expected = ReadText(exp);
  for (size_t i = expected.find("{FILE}"); i != std::string::npos; i = expected.find("{FILE}", i))
    expected.replace(i, 6, yaml.string());
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  std::string got;
  try {
    LoadExperimentSuite(yaml.string());
  } catch (const core::ConfigError& e) {
    got = e.what();
    for (const auto& d : e.diagnostics()) EXPECT_GT(d.line, 0) << d.ToString();
  }
  EXPECT_EQ(got, expected);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadExperimentTest, ::testing::ValuesIn(BadCases()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace lagr::perception
