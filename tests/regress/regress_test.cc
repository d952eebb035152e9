// Regression suites (regress/): the loader and its bad-spec corpus, a broken expectation's
// readable diff and JUnit <failure>, well-formed JUnit XML (parsed back), thread independence.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/config_io.h"
#include "regress/metrics.h"
#include "regress/run.h"
#include "regress/suite.h"

namespace {
namespace fs = std::filesystem;
using namespace lagr::regress;

const fs::path kData = LAGR_TEST_DATA;
const fs::path kSource = LAGR_SOURCE_DIR;

std::string ReadText(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lagr_regress_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A suite file over the hand-made TrialLog of tests/data (stops 2, end stall, 3 s).
fs::path WriteLogSuite(const fs::path& dir, const std::string& expect) {
  const fs::path p = dir / "suite.yaml";
  std::ofstream(p) << "name: handmade\ncases:\n  - name: min\n    log: " +
                          (kData / "triallog_min").string() + "\n    expect:\n" + expect;
  return p;
}

// --- A small XML reader: elements, attributes and text, entities decoded; throws when the text
// is not well-formed (unbalanced tags, unquoted attributes, stray '<' or '&').
struct XmlNode {
  std::string name;
  std::map<std::string, std::string> attrs;
  std::vector<XmlNode> children;
  std::string text;
};

class XmlParser {
 public:
  explicit XmlParser(std::string s) : s_(std::move(s)) {}
  XmlNode Document() {
    Skip();
    if (s_.compare(i_, 5, "<?xml") == 0) i_ = s_.find("?>", i_) + 2;
    Skip();
    XmlNode root = Element();
    Skip();
    if (i_ != s_.size()) throw std::runtime_error("content after the root element");
    return root;
  }

 private:
  void Skip() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void Expect(char c) {
    if (i_ >= s_.size() || s_[i_] != c)
      throw std::runtime_error(std::string("expected '") + c + "' at " + std::to_string(i_));
    ++i_;
  }
  std::string Name() {
    const size_t b = i_;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_' ||
                              s_[i_] == '-' || s_[i_] == ':' || s_[i_] == '.'))
      ++i_;
    if (b == i_) throw std::runtime_error("expected a name at " + std::to_string(i_));
    return s_.substr(b, i_ - b);
  }
  std::string Decode(const std::string& raw) {
    static const std::map<std::string, std::string> kEnt = {
        {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}, {"#10", "\n"}};
    std::string o;
    for (size_t k = 0; k < raw.size(); ++k) {
      if (raw[k] == '<') throw std::runtime_error("'<' in text or attribute");
      if (raw[k] != '&') {
        o += raw[k];
        continue;
      }
      const size_t e = raw.find(';', k);
      if (e == std::string::npos || !kEnt.count(raw.substr(k + 1, e - k - 1)))
        throw std::runtime_error("bad entity in '" + raw + "'");
      o += kEnt.at(raw.substr(k + 1, e - k - 1));
      k = e;
    }
    return o;
  }
  XmlNode Element() {
    XmlNode n;
    Expect('<');
    n.name = Name();
    for (;;) {
      Skip();
      if (s_.compare(i_, 2, "/>") == 0) {
        i_ += 2;
        return n;
      }
      if (s_[i_] == '>') break;
      const std::string key = Name();
      Expect('=');
      Expect('"');
      const size_t e = s_.find('"', i_);
      if (e == std::string::npos) throw std::runtime_error("unterminated attribute");
      if (n.attrs.count(key)) throw std::runtime_error("duplicate attribute " + key);
      n.attrs[key] = Decode(s_.substr(i_, e - i_));
      i_ = e + 1;
    }
    ++i_;
    for (;;) {
      const size_t lt = s_.find('<', i_);
      if (lt == std::string::npos) throw std::runtime_error("unclosed <" + n.name + ">");
      n.text += Decode(s_.substr(i_, lt - i_));
      i_ = lt;
      if (s_.compare(i_, 2, "</") == 0) {
        i_ += 2;
        if (Name() != n.name) throw std::runtime_error("mismatched </...> for <" + n.name + ">");
        Skip();
        Expect('>');
        return n;
      }
      n.children.push_back(Element());
    }
  }
  std::string s_;
  size_t i_ = 0;
};

TEST(RegressSuite, LoadsTheShippedSuites) {
  const auto thesis = LoadRegressionSuite((kSource / "scenarios/regression/thesis.yaml").string());
  ASSERT_EQ(thesis.cases.size(), 7u);
  for (const auto& c : thesis.cases) {
    EXPECT_FALSE(c.seeds.empty()) << c.name;
    std::set<std::string> kinds;
    for (const auto& e : c.expect) kinds.insert(e.metric.substr(0, e.metric.find('.')));
    for (const char* k : {"stops", "end_reason", "signal", "lidar", "camera"})
      EXPECT_TRUE(kinds.count(k)) << c.name << " has no " << k << " bound";
    EXPECT_TRUE(fs::exists(c.scenario)) << c.scenario;
  }
  const auto ci = LoadRegressionSuite((kSource / "scenarios/regression/ci.yaml").string());
  EXPECT_GE(ci.cases.size(), 1u);
}

class BadRegressSpec : public testing::TestWithParam<std::string> {};

TEST_P(BadRegressSpec, IsRejectedWithItsDiagnostic) {
  const fs::path yaml = kData / "bad_regress" / (GetParam() + ".yaml");
  std::string expected = ReadText(kData / "bad_regress" / (GetParam() + ".expected"));
  for (size_t i = expected.find("{FILE}"); i != std::string::npos; i = expected.find("{FILE}", i))
    expected.replace(i, 6, yaml.string());
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  std::string got;
  try {
    LoadRegressionSuite(yaml.string());
  } catch (const lagr::core::ConfigError& e) {
    got = e.what();
  }
  EXPECT_EQ(got, expected);
}

std::vector<std::string> BadNames() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kData / "bad_regress"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadRegressSpec, testing::ValuesIn(BadNames()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BadRegressSpec, EveryCorpusFileHasItsExpectedMessage) {
  ASSERT_GE(BadNames().size(), 5u);
  for (const auto& n : BadNames())
    EXPECT_TRUE(fs::exists(kData / "bad_regress" / (n + ".expected"))) << n;
}

RegressResult RunLogSuite(const std::string& name, const std::string& expect, int threads = 1) {
  const fs::path dir = TempDir(name);
  const auto suite = LoadRegressionSuite(WriteLogSuite(dir, expect).string());
  return RunSuites({suite}, (dir / "out").string(), threads, false);
}

const char* kMixed =
    "      - {metric: stops, equals: 2}\n"
    "      - {metric: stops, min: 3}\n"
    "      - {metric: end_reason, one_of: [bumper, distance]}\n"
    "      - {metric: duration_s, min: 2.9, max: 3.1}\n"
    "      - {metric: signal.vt500-bumper.rms, min: 1.0e-4}\n"
    "      - {metric: classes_labelled, min: 1}\n";

TEST(RegressRun, BrokenExpectationFailsWithAReadableDiff) {
  const RegressResult r = RunLogSuite("broken", kMixed);
  ASSERT_EQ(r.checks.size(), 6u);
  EXPECT_EQ(r.Failures(), 3);
  EXPECT_TRUE(r.checks[0].pass);
  EXPECT_FALSE(r.checks[1].pass);
  EXPECT_EQ(r.checks[1].expected, ">= 3");
  EXPECT_EQ(r.checks[1].measured, "2");
  EXPECT_EQ(r.checks[2].measured, "stall");
  EXPECT_FALSE(r.checks[2].pass);
  EXPECT_TRUE(r.checks[3].pass);
  EXPECT_EQ(r.checks[4].measured, "error: the log has no signal 'vt500-bumper'");
  const std::string md = ReportMarkdown(r);
  EXPECT_NE(md.find("| handmade | min | 0 | stops | >= 3 | 2 | **FAIL** |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("- handmade/min seed 0: stops: expected >= 3, measured 2"), std::string::npos);
  EXPECT_NE(md.find("3 of 6 checks passed, 3 failed."), std::string::npos);
}

TEST(RegressRun, JUnitIsWellFormedWithAFailurePerBrokenBound) {
  const RegressResult r = RunLogSuite("junit", kMixed);
  const XmlNode root = XmlParser(JUnitXml(r)).Document();
  EXPECT_EQ(root.name, "testsuites");
  EXPECT_EQ(root.attrs.at("tests"), "6");
  EXPECT_EQ(root.attrs.at("failures"), "3");
  ASSERT_EQ(root.children.size(), 1u);
  const XmlNode& suite = root.children[0];
  EXPECT_EQ(suite.attrs.at("name"), "handmade");
  ASSERT_EQ(suite.children.size(), 6u);
  std::vector<std::string> failures;
  for (const auto& tc : suite.children) {
    EXPECT_EQ(tc.name, "testcase");
    EXPECT_EQ(tc.attrs.at("classname"), "handmade.min");
    for (const auto& f : tc.children)
      failures.push_back(tc.attrs.at("name") + " | " + f.attrs.at("message"));
  }
  ASSERT_EQ(failures.size(), 3u);
  EXPECT_EQ(failures[0], "seed 0: stops | expected >= 3, measured 2");
  EXPECT_EQ(failures[1], "seed 0: end_reason | expected one of {bumper, distance}, measured stall");
  EXPECT_EQ(failures[2],
            "seed 0: signal.vt500-bumper.rms | expected >= 0.0001, measured error: the log has "
            "no signal 'vt500-bumper'");
}

TEST(RegressRun, XmlEscapesWhatItQuotes) {
  RegressResult r;
  r.checks.push_back({"s<&>", "c\"'", 1, "m", "= a&b", "<x>", false});
  const XmlNode root = XmlParser(JUnitXml(r)).Document();
  const XmlNode& tc = root.children.at(0).children.at(0);
  EXPECT_EQ(tc.attrs.at("classname"), "s<&>.c\"'");
  EXPECT_EQ(tc.children.at(0).attrs.at("message"), "expected = a&b, measured <x>");
}

TEST(RegressRun, AllPassingSuitePasses) {
  const RegressResult r = RunLogSuite(
      "pass",
      "      - {metric: stops, min: 1, max: 2}\n      - {metric: end_reason, equals: stall}\n"
      "      - {metric: stall, equals: 1}\n      - {metric: extero_stops, equals: 0}\n");
  EXPECT_EQ(r.Failures(), 0) << ChecksTable(r);
}

TEST(RegressRun, SameResultsAtOneAndTwoThreads) {
  const fs::path dir = TempDir("threads");
  const auto a = LoadRegressionSuite(WriteLogSuite(dir, kMixed).string());
  auto b = a;
  b.name = "second";
  const RegressResult r1 = RunSuites({a, b}, (dir / "o1").string(), 1, false);
  const RegressResult r2 = RunSuites({a, b}, (dir / "o2").string(), 2, false);
  EXPECT_EQ(JUnitXml(r1), JUnitXml(r2));
  EXPECT_EQ(ReportMarkdown(r1), ReportMarkdown(r2));
  WriteReports(r2, (dir / "o2").string());
  EXPECT_EQ(ReadText(dir / "o2" / "junit.xml"), JUnitXml(r1));
}

}  // namespace

namespace {

TEST(RegressRun, ABadScenarioFileStopsTheRunBeforeAnythingIsWritten) {
  const fs::path dir = TempDir("bad_scenario");
  const fs::path p = dir / "suite.yaml";
  std::ofstream(p) << "name: s\ncases:\n  - name: c\n    scenario: " +
                          (kData / "bad" / "above_max.yaml").string() +
                          "\n    seeds: [1]\n    expect:\n      - {metric: stops, min: 1}\n";
  const auto suite = LoadRegressionSuite(p.string());
  std::string what;
  try {
    RunSuites({suite}, (dir / "out").string(), 1, false);
  } catch (const lagr::core::ConfigError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("above_max.yaml:"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace

TEST(BandRms, ASineIsInItsBandAndNotOutside) {
  const double rate = 12500, f = 100, a = 0.5;
  std::vector<float> x(static_cast<size_t>(rate * 2));
  for (size_t i = 0; i < x.size(); ++i)
    x[i] = static_cast<float>(0.25 + a * std::sin(2 * M_PI * f * static_cast<double>(i) / rate));
  // In band: a / sqrt(2) within the Butterworth passband ripple-free response (0.5 % here).
  EXPECT_NEAR(lagr::regress::BandRms(x, rate, 50, 200), a / std::sqrt(2.0), 0.005);
  // The DC offset alone below 1 Hz, and almost nothing two octaves above the sine (4th order:
  // -48 dB per octave past the corner).
  EXPECT_NEAR(lagr::regress::BandRms(x, rate, 0, 1), 0.25, 0.01);
  EXPECT_LT(lagr::regress::BandRms(x, rate, 400, 1000), 0.005);
  EXPECT_THROW(lagr::regress::BandRms(x, rate, 10, 6250), std::invalid_argument);
  EXPECT_THROW(lagr::regress::BandRms(std::vector<float>(100), rate, 10, 100),
               std::invalid_argument);
}

TEST(BandRms, BandNamesParse) {
  double lo = 0, hi = 0;
  EXPECT_TRUE(lagr::regress::ParseBand("band_20_400_hz", &lo, &hi));
  EXPECT_EQ(lo, 20);
  EXPECT_EQ(hi, 400);
  EXPECT_TRUE(lagr::regress::ParseBand("band_0_1_hz", &lo, &hi));
  for (const char* bad : {"band_400_20_hz", "band_20_20_hz", "band_2.5_9_hz", "band_20_400",
                          "band__400_hz", "band_20__hz", "bands_1_2_hz", "band_-1_2_hz"})
    EXPECT_FALSE(lagr::regress::ParseBand(bad, &lo, &hi)) << bad;
  EXPECT_TRUE(lagr::regress::KnownMetric("signal.adxl-axle-up.band_20_400_hz"));
  EXPECT_FALSE(lagr::regress::KnownMetric("signal.adxl-axle-up.band_400_20_hz"));
}

TEST(ProjectionAgreement, ALogWithoutCamerasSaysSo) {
  const auto m = lagr::regress::MeasureLog((kData / "triallog_min").string(),
                                           {"camera.projection_agreement"}, std::nullopt);
  ASSERT_EQ(m.count("camera.projection_agreement"), 1u);
  const auto& v = m.at("camera.projection_agreement");
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.error, "the log has no lidar or cameras");
}
