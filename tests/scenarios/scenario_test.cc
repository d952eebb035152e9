// The bad-input corpus (tests/data/bad/): every NAME.yaml must be rejected with exactly the
// diagnostic text of NAME.expected, where {FILE} stands for the path the loader was given.
#include "scenarios/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lagr::scenarios {
namespace {

namespace fs = std::filesystem;

const fs::path kBadDir = fs::path(LAGR_TEST_DATA_DIR) / "bad";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}

// Case names (file stems) of the corpus, sorted.
std::vector<std::string> BadCases() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kBadDir, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The loader's full message for `path`, or "" when it loads.
std::string LoadError(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

class BadCorpusTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCorpusTest, ProducesExpectedDiagnostic) {
  const fs::path yaml = kBadDir / (GetParam() + ".yaml");
  const fs::path expected_file = kBadDir / (GetParam() + ".expected");
  ASSERT_TRUE(fs::exists(expected_file)) << expected_file << " is missing";
  std::string expected = ReplaceAll(ReadText(expected_file), "{FILE}", yaml.string());
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  EXPECT_EQ(LoadError(yaml.string()), expected);
}

TEST_P(BadCorpusTest, EveryDiagnosticHasAPosition) {
  const fs::path yaml = kBadDir / (GetParam() + ".yaml");
  try {
    LoadScenario(yaml.string());
    FAIL() << yaml << " was accepted";
  } catch (const ConfigError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    for (const auto& d : e.diagnostics()) {
      EXPECT_EQ(d.file, yaml.string());
      EXPECT_GT(d.line, 0) << d.ToString();
      EXPECT_GT(d.col, 0) << d.ToString();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadCorpusTest, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BadCorpus, IsLargeAndComplete) {
  const auto cases = BadCases();
  EXPECT_GE(cases.size(), 24u);
  // Every .expected belongs to a .yaml.
  for (const auto& e : fs::directory_iterator(kBadDir)) {
    if (e.path().extension() != ".expected") continue;
    EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".yaml"))) << e.path();
  }
}

TEST(LoadScenario, MissingFile) {
  const std::string path = (fs::path(LAGR_TEST_DATA_DIR) / "bad" / "no_such_file.yaml").string();
  EXPECT_EQ(LoadError(path), path + ": error: cannot open file: No such file or directory");
}

TEST(LoadScenario, MissingDirectory) {
  const std::string path = "/nonexistent-lagrsim-dir/x.yaml";
  EXPECT_EQ(LoadError(path), path + ": error: cannot open file: No such file or directory");
}

TEST(LoadScenario, DirectoryIsNotAFile) {
  const std::string path = kBadDir.string();
  EXPECT_EQ(LoadError(path), path + ": error: cannot open file: Is a directory");
}

TEST(LoadScenario, NulByte) {
  const fs::path p = fs::temp_directory_path() /
                     ("lagr_scenario_test_nul_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(p, std::ios::binary);
    using namespace std::string_literals;
    out << "locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}\n"
           "seed: 2\0\n"s;
  }
  EXPECT_EQ(LoadError(p.string()),
            p.string() + ":2:8: error: file contains a NUL byte (not a text file)");
  fs::remove(p);
}

TEST(LoadScenario, MinimalScenarioIsValid) {
  const fs::path p = fs::temp_directory_path() /
                     ("lagr_scenario_test_min_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(p);
    out << "locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}\n";
  }
  const Scenario s = LoadScenario(p.string());
  EXPECT_EQ(s.name, "x");  // defaults to the locale id
  EXPECT_EQ(s.locale.id, "x");
  ASSERT_EQ(s.locale.ground.size(), 1u);
  EXPECT_EQ(s.locale.ground[0].cls, TerrainClass::kGrass);
  EXPECT_EQ(s.locale.above_ground.cls, TerrainClass::kBramble);
  fs::remove(p);
}

}  // namespace
}  // namespace lagr::scenarios
