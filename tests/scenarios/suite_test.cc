// Sensor suites (scenarios/suite.h): the bundled thesis19 suite against SPEC.md §4, suite
// resolution and user edits, and the bad-suite corpus (tests/data/bad_suites/): every
// NAME.scenario.yaml must be rejected with exactly the text of NAME.expected, where {FILE}
// stands for NAME.yaml beside it (the suite the scenario names), {SCENARIO} for the scenario
// file and {SUITES} for the bundled scenarios/suites/ folder.
#include "scenarios/suite.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace lagr::scenarios {
namespace {

namespace fs = std::filesystem;

const fs::path kBadDir = fs::path(LAGR_TEST_DATA_DIR) / "bad_suites";
const fs::path kSuitesDir = fs::path(LAGR_SOURCE_DIR) / "scenarios" / "suites";
const fs::path kLocalesDir = fs::path(LAGR_SOURCE_DIR) / "scenarios" / "locales";
constexpr char kScenarioExt[] = ".scenario.yaml";
constexpr char kMinimalLocale[] =
    "locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}\n";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t i = s.find(from); i != std::string::npos; i = s.find(from, i + to.size()))
    s.replace(i, from.size(), to);
  return s;
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// Case names of the corpus (NAME of NAME.scenario.yaml), sorted.
std::vector<std::string> BadCases() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kBadDir, ec)) {
    const std::string f = e.path().filename().string();
    if (EndsWith(f, kScenarioExt))
      names.push_back(f.substr(0, f.size() - sizeof(kScenarioExt) + 1));
  }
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

// A fresh temporary folder, removed with the object.
class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : path_(fs::temp_directory_path() /
              ("lagr_suite_test_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::vector<std::string> DefaultMountNames() {
  std::vector<std::string> names;
  for (const auto& m : VehicleSpec::DefaultMounts()) names.push_back(m.name);
  return names;
}

// ---------------------------------------------------------------------------------------------
// The bad-suite corpus.

class BadSuiteCorpusTest : public ::testing::TestWithParam<std::string> {};

TEST_P(BadSuiteCorpusTest, ProducesExpectedDiagnostic) {
  const fs::path scenario = kBadDir / (GetParam() + kScenarioExt);
  const fs::path suite = kBadDir / (GetParam() + ".yaml");
  const fs::path expected_file = kBadDir / (GetParam() + ".expected");
  ASSERT_TRUE(fs::exists(expected_file)) << expected_file << " is missing";
  std::string expected = ReadText(expected_file);
  expected = ReplaceAll(expected, "{SCENARIO}", scenario.string());
  expected = ReplaceAll(expected, "{FILE}", suite.string());
  expected = ReplaceAll(expected, "{SUITES}", kSuitesDir.string());
  while (!expected.empty() && expected.back() == '\n') expected.pop_back();
  EXPECT_EQ(LoadError(scenario.string()), expected);
}

TEST_P(BadSuiteCorpusTest, EveryDiagnosticNamesAFileAndAPosition) {
  const fs::path scenario = kBadDir / (GetParam() + kScenarioExt);
  const fs::path suite = kBadDir / (GetParam() + ".yaml");
  try {
    LoadScenario(scenario.string());
    FAIL() << scenario << " was accepted";
  } catch (const ConfigError& e) {
    ASSERT_FALSE(e.diagnostics().empty());
    for (const auto& d : e.diagnostics()) {
      EXPECT_TRUE(d.file == suite.string() || d.file == scenario.string()) << d.ToString();
      EXPECT_GT(d.line, 0) << d.ToString();
      EXPECT_GT(d.col, 0) << d.ToString();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadSuiteCorpusTest, ::testing::ValuesIn(BadCases()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BadSuiteCorpus, IsLargeAndComplete) {
  const auto cases = BadCases();
  const std::set<std::string> names(cases.begin(), cases.end());
  size_t suite_errors = 0, scenario_errors = 0;
  for (const auto& n : cases) {
    const std::string expected = ReadText(kBadDir / (n + ".expected"));
    suite_errors += expected.rfind("{FILE}:", 0) == 0;
    scenario_errors += expected.rfind("{SCENARIO}:", 0) == 0;
    // Each case's scenario names its own suite beside it.
    EXPECT_NE(ReadText(kBadDir / (n + kScenarioExt)).find("suite: "), std::string::npos) << n;
  }
  EXPECT_GE(suite_errors, 14u);
  EXPECT_GE(scenario_errors, 3u);
  // Every other file belongs to a case.
  for (const auto& e : fs::directory_iterator(kBadDir)) {
    const std::string f = e.path().filename().string();
    if (EndsWith(f, kScenarioExt)) continue;
    const std::string stem = e.path().stem().string();
    EXPECT_TRUE(e.path().extension() == ".yaml" || e.path().extension() == ".expected") << f;
    EXPECT_TRUE(names.count(stem)) << f << " has no " << stem << kScenarioExt;
  }
}

// The mount cases the corpus must keep (vehicle mount sites and the suite's references to them).
TEST(BadSuiteCorpus, CoversMountSites) {
  auto expected = [](const std::string& n) { return ReadText(kBadDir / (n + ".expected")); };
  EXPECT_NE(expected("mount_outside_vehicle").find("lies outside the vehicle"), std::string::npos);
  EXPECT_NE(expected("mount_structure_unknown").find("structure: must be axle"), std::string::npos);
  EXPECT_NE(expected("unknown_mount_site").find("unknown mount site 'roof'"), std::string::npos);
  EXPECT_NE(expected("vehicle_without_mounts").find("vehicle.mounts is empty"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// The bundled thesis19 suite (SPEC.md §4).

struct ExpectedSignal {
  const char* name;
  const char* mount;
  const char* medium;
  double bandwidth_hz;
  double range;  // 0 = not pinned by the SPEC
  const char* board;
};

// The thesis's 19 signals in its order, with the SPEC's bandwidths and ranges.
const ExpectedSignal kThesis19[] = {
    {"snowball", "snowball", "air", 10000, 0, "snowball-usb"},
    {"imu-xAccel", "imu", "solid", 100, 0, "lagr-lowlevel"},
    {"imu-yAccel", "imu", "solid", 100, 0, "lagr-lowlevel"},
    {"imu-zAccel", "imu", "solid", 100, 0, "lagr-lowlevel"},
    {"vt500-axle", "vt500-axle", "air", 20000, 0, "audio-interface"},
    {"adxl-axle-forward", "axle-suite", "solid", 500, 3, "labjack"},
    {"adxl-axle-up", "axle-suite", "solid", 500, 3, "labjack"},
    {"contact-axle-up", "axle-suite", "solid", 10000, 0, "ni9234"},
    {"iepe10g-axle-up", "axle-suite", "solid", 10000, 10, "ni9234"},
    {"iepe50g-axle-up", "axle-suite", "solid", 10000, 50, "ni9234"},
    {"vt500-bumper", "vt500-bumper", "air", 20000, 0, "audio-interface"},
    {"adxl-bumper-forward", "bumper-suite", "solid", 500, 3, "labjack"},
    {"adxl-bumper-up", "bumper-suite", "solid", 500, 3, "labjack"},
    {"contact-bumper-forward", "bumper-suite", "solid", 10000, 0, "ni9234"},
    {"contact-bumper-up", "bumper-suite", "solid", 10000, 0, "ni9234"},
    {"iepe10g-bumper-forward", "bumper-suite", "solid", 10000, 10, "ni9234"},
    {"iepe10g-bumper-up", "bumper-suite", "solid", 10000, 10, "ni9234"},
    {"iepe50g-bumper-forward", "bumper-suite", "solid", 10000, 50, "ni9234"},
    {"iepe50g-bumper-up", "bumper-suite", "solid", 10000, 50, "ni9234"},
};

double EffectiveBandwidth(const SuiteSpec& s, const SensorSpec& x) {
  return x.bandwidth_hz > 0 ? x.bandwidth_hz : s.Type(x.type).bandwidth_hz;
}
double EffectiveRange(const SuiteSpec& s, const SensorSpec& x) {
  return x.range > 0 ? x.range : s.Type(x.type).range;
}

TEST(Thesis19, HasTheSpecsNineteenSignalsInOrder) {
  const SuiteSpec s = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  EXPECT_EQ(s.name, "thesis19");
  ASSERT_EQ(s.sensors.size(), std::size(kThesis19));
  for (size_t i = 0; i < s.sensors.size(); ++i) {
    const SensorSpec& x = s.sensors[i];
    const ExpectedSignal& e = kThesis19[i];
    SCOPED_TRACE(e.name);
    EXPECT_EQ(x.name, e.name);
    EXPECT_EQ(x.mount, e.mount);
    EXPECT_EQ(x.board, e.board);
    EXPECT_EQ(s.Type(x.type).medium, e.medium);
    EXPECT_EQ(EffectiveBandwidth(s, x), e.bandwidth_hz);
    if (e.range > 0) {
      EXPECT_EQ(EffectiveRange(s, x), e.range);
      EXPECT_EQ(s.Type(x.type).unit, "g");
    }
    // The name says the axis: -forward is V's x, -up its z, imu-xAccel its x, ...
    const std::string n = x.name;
    std::array<double, 3> axis = {0, 0, 1};
    if (EndsWith(n, "-forward") || n == "imu-xAccel") axis = {1, 0, 0};
    if (n == "imu-yAccel") axis = {0, 1, 0};
    if (s.Type(x.type).medium == "solid") {
      EXPECT_EQ(x.axis, axis);
    }
  }
}

TEST(Thesis19, EveryBandwidthIsBelowItsBoardsNyquist) {
  const SuiteSpec s = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  for (const auto& x : s.sensors) {
    const BoardSpec& b = s.Board(x.board);
    EXPECT_LT(EffectiveBandwidth(s, x), b.rate_hz / 2) << x.name << " on " << b.name;
    EXPECT_GT(EffectiveBandwidth(s, x), s.Type(x.type).highpass_hz) << x.name;
  }
  // SPEC.md §4: mics at 44.1 kHz, the NI 9234 at 51.2 kHz, the LabJack (ADXLs) at 12.5 kHz.
  EXPECT_EQ(s.Board("snowball-usb").rate_hz, 44100);
  EXPECT_EQ(s.Board("audio-interface").rate_hz, 44100);
  EXPECT_EQ(s.Board("ni9234").rate_hz, 51200);
  EXPECT_EQ(s.Board("labjack").rate_hz, 12500);
}

TEST(Thesis19, TypeDetailsFollowTheSpec) {
  const SuiteSpec s = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  EXPECT_TRUE(s.Type("imu_accel").remove_gravity);  // gravity removed from the IMU's z
  EXPECT_EQ(s.Type("mems_accel").range, 3);         // ADXL335 +-3 g
  EXPECT_EQ(s.Type("piezo_contact").unit, "V");     // uncalibrated gain
  EXPECT_NE(s.Type("piezo_contact").gain, 1);
  EXPECT_EQ(s.Type("iepe_accel_10g").range, 10);
  EXPECT_EQ(s.Type("iepe_accel_50g").range, 50);
  EXPECT_EQ(s.Type("condenser_mic").unit, "Pa");
  EXPECT_THROW(s.Type("no_such_type"), std::out_of_range);
  EXPECT_THROW(s.Board("no_such_board"), std::out_of_range);
}

// Axle sensors sit before the suspension, bumper sensors on the bumper (SPEC.md §4).
TEST(Thesis19, MountSitesHaveTheirStructures) {
  const VehicleSpec v;
  auto site = [&](const std::string& n) {
    for (const auto& m : v.mounts)
      if (m.name == n) return m;
    ADD_FAILURE() << "no mount site " << n;
    return MountSite{};
  };
  EXPECT_EQ(site("axle-suite").structure, "axle");
  EXPECT_NE(site("axle-suite").body, "chassis");
  EXPECT_EQ(site("bumper-suite").structure, "bumper");
  EXPECT_EQ(site("vt500-bumper").structure, "bumper");
  EXPECT_EQ(site("snowball").structure, "mast");
  EXPECT_EQ(site("imu").structure, "mast");
}

TEST(Thesis19, EveryLocaleLoadsItsSuite) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(kLocalesDir)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    SuiteSpec suite;
    const Scenario sc = LoadScenario(e.path().string(), &suite);
    ASSERT_FALSE(sc.suite.empty());
    EXPECT_FALSE(suite.sensors.empty());
    // Every sensor sits on a mount site of the locale's vehicle.
    for (const auto& x : suite.sensors) {
      bool found = false;
      for (const auto& m : sc.vehicle.mounts) found |= m.name == x.mount;
      EXPECT_TRUE(found) << x.name << " on " << x.mount;
    }
    if (sc.suite == "thesis19.yaml") {
      EXPECT_EQ(suite.sensors.size(), 19u);
    }
    ++n;
  }
  EXPECT_GE(n, 7u);
}

// ---------------------------------------------------------------------------------------------
// Resolution and loading through the scenario.

TEST(ResolveSuitePath, PrefersAFileBesideTheScenario) {
  TempDir dir("resolve");
  const std::string scenario = (dir.path() / "s.yaml").string();
  // Not beside: the bundled suite.
  EXPECT_EQ(ResolveSuitePath(scenario, "thesis19.yaml"), (kSuitesDir / "thesis19.yaml").string());
  // Beside: that one.
  WriteText(dir.path() / "thesis19.yaml", "");
  EXPECT_EQ(ResolveSuitePath(scenario, "thesis19.yaml"), (dir.path() / "thesis19.yaml").string());
  // In a subfolder beside the scenario.
  fs::create_directories(dir.path() / "mine");
  WriteText(dir.path() / "mine" / "s.yaml", "");
  EXPECT_EQ(ResolveSuitePath(scenario, "mine/s.yaml"), (dir.path() / "mine" / "s.yaml").string());
  // Absolute paths are taken as they are; an empty name means no suite.
  EXPECT_EQ(ResolveSuitePath(scenario, "/abs/x.yaml"), "/abs/x.yaml");
  EXPECT_EQ(ResolveSuitePath(scenario, ""), "");
}

TEST(LoadScenario, LoadsTheSuiteBesideTheScenario) {
  TempDir dir("beside");
  // A local thesis19.yaml shadows the bundled one.
  WriteText(dir.path() / "thesis19.yaml",
            "name: local\n"
            "boards: [{name: daq, rate_hz: 2000}]\n"
            "types: [{name: mems, bandwidth_hz: 500}]\n"
            "sensors: [{name: adxl-axle-up, type: mems, mount: axle-suite, board: daq}]\n");
  WriteText(dir.path() / "s.yaml", kMinimalLocale);
  SuiteSpec suite;
  LoadScenario((dir.path() / "s.yaml").string(), &suite);
  EXPECT_EQ(suite.name, "local");
  ASSERT_EQ(suite.sensors.size(), 1u);
}

TEST(LoadScenario, DefaultSuiteIsThesis19) {
  TempDir dir("default");
  WriteText(dir.path() / "s.yaml", kMinimalLocale);
  SuiteSpec suite;
  const Scenario sc = LoadScenario((dir.path() / "s.yaml").string(), &suite);
  EXPECT_EQ(sc.suite, "thesis19.yaml");
  EXPECT_EQ(suite.name, "thesis19");
  EXPECT_EQ(suite.sensors.size(), 19u);
}

TEST(LoadScenario, EmptySuiteMeansNoSignals) {
  TempDir dir("nosuite");
  WriteText(dir.path() / "s.yaml", std::string("suite: \"\"\n") + kMinimalLocale);
  SuiteSpec suite;
  suite.name = "untouched";
  const Scenario sc = LoadScenario((dir.path() / "s.yaml").string(), &suite);
  EXPECT_EQ(sc.suite, "");
  EXPECT_EQ(suite.name, "untouched");
}

TEST(LoadSuite, EmptyMountListAdmitsNoMount) {
  const std::string path = (kSuitesDir / "thesis19.yaml").string();
  try {
    LoadSuite(path, {});
    FAIL() << "accepted with no mount sites";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 19u);
    EXPECT_NE(std::string(e.what()).find("sensors[0].mount: unknown mount site 'snowball' "
                                         "(vehicle.mounts is empty)"),
              std::string::npos)
        << e.what();
  }
}

TEST(LoadSuite, MissingFileNamesThePath) {
  const std::string path = (kBadDir / "no_such_suite.yaml").string();
  try {
    LoadSuite(path, DefaultMountNames());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": error: cannot open file: No such file or directory");
  }
}

// A user adds a type and a sensor and moves a sensor to another mount site, in YAML alone: the
// bundled thesis19.yaml edited in three places and kept beside the scenario, whose vehicle adds
// a mount site for the new sensor.
TEST(LoadScenario, UserEditsASuiteInYamlAlone) {
  TempDir dir("user");
  std::string text = ReadText(kSuitesDir / "thesis19.yaml");
  // 1. Move adxl-axle-forward from the axle suite to the bumper suite.
  const std::string old_line =
      "{name: adxl-axle-forward, type: mems_accel, mount: axle-suite, board: labjack, "
      "axis: [1, 0, 0]}";
  ASSERT_NE(text.find(old_line), std::string::npos);
  text =
      ReplaceAll(text, old_line,
                 "{name: adxl-axle-forward, type: mems_accel, mount: bumper-suite, board: labjack, "
                 "axis: [1, 0, 0]}");
  // 2. A new board and type: an Xsens MTi-300 (SIGNALS.md §5: +-20 g, 60 ug/sqrt(Hz), 375 Hz).
  text = ReplaceAll(text, "types:\n",
                    "  - {name: mti300-usb, rate_hz: 2000, bits: 16}\n"
                    "types:\n"
                    "  - {name: mti300_accel, medium: solid, bandwidth_hz: 375, lowpass_order: 2,\n"
                    "     noise_density: 6.0e-5, range: 20, unit: g}\n");
  // 3. A new sensor of that type on a new mount site.
  const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
  text += "  - {name: mti300-mast-up, type: mti300_accel, mount: mast-top, board: mti300-usb}\n";
  WriteText(dir.path() / "my_suite.yaml", text);

  // vehicle.mounts merges by name with the defaults: the new site alone.
  const std::string mounts =
      "vehicle:\n  mounts:\n    - {name: mast-top, structure: mast, pos_m: [-0.30, 0.0, 1.25]}\n";
  WriteText(dir.path() / "s.yaml", std::string("suite: my_suite.yaml\n") + kMinimalLocale + mounts);

  SuiteSpec suite;
  const Scenario sc = LoadScenario((dir.path() / "s.yaml").string(), &suite);
  ASSERT_EQ(suite.sensors.size(), 20u);
  EXPECT_EQ(suite.sensors[5].name, "adxl-axle-forward");
  EXPECT_EQ(suite.sensors[5].mount, "bumper-suite");
  EXPECT_EQ(suite.sensors.back().name, "mti300-mast-up");
  EXPECT_EQ(suite.sensors.back().mount, "mast-top");
  EXPECT_EQ(suite.Type("mti300_accel").bandwidth_hz, 375);
  EXPECT_EQ(suite.Board("mti300-usb").rate_hz, 2000);
  EXPECT_EQ(sc.vehicle.mounts.back().name, "mast-top");
  EXPECT_EQ(sc.vehicle.mounts.size(), VehicleSpec::DefaultMounts().size() + 1);

  // The same sensor on the 400 Hz lagr-lowlevel board is rejected: 375 Hz is above its Nyquist.
  WriteText(dir.path() / "my_suite.yaml", ReplaceAll(text, "mount: mast-top, board: mti300-usb",
                                                     "mount: mast-top, board: lagr-lowlevel"));
  const std::string err = LoadError((dir.path() / "s.yaml").string());
  // The message docs/sensor_suites.md shows.
  EXPECT_EQ(err, (dir.path() / "my_suite.yaml").string() + ":" + std::to_string(line) +
                     ":5: error: sensors[19].bandwidth_hz: bandwidth 375 Hz is not below the "
                     "Nyquist frequency 200 Hz of board 'lagr-lowlevel'");
}

// docs/sensor_suites.md holds the current key reference and the thesis19 table.
TEST(SensorSuitesDoc, IsUpToDate) {
  const std::string doc = ReadText(fs::path(LAGR_SOURCE_DIR) / "docs" / "sensor_suites.md");
  SuiteSpec schema;
  SchemaWriter w;
  const std::string table = w.Document(schema);
  EXPECT_TRUE(EndsWith(doc, table)) << "the key reference at the end should be:\n" << table;

  const SuiteSpec s = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  const VehicleSpec v;
  std::string rows;
  for (const auto& x : s.sensors) {
    const SensorTypeSpec& t = s.Type(x.type);
    const BoardSpec& b = s.Board(x.board);
    std::string structure;
    for (const auto& m : v.mounts)
      if (m.name == x.mount) structure = m.structure;
    const std::string axis = t.medium == "air"
                                 ? "—"
                                 : "[" + FormatNumber(x.axis[0]) + ", " + FormatNumber(x.axis[1]) +
                                       ", " + FormatNumber(x.axis[2]) + "]";
    rows += "| `" + x.name + "` | `" + x.type + "` | `" + x.mount + "` (" + structure + ") | " +
            axis + " | " + FormatNumber(EffectiveBandwidth(s, x)) + " Hz | " +
            FormatNumber(EffectiveRange(s, x)) + " " + t.unit + " | `" + b.name + "` | " +
            FormatNumber(b.rate_hz) + " Hz |\n";
  }
  EXPECT_NE(doc.find(rows), std::string::npos) << "the thesis19 table should be:\n" << rows;
  for (const auto& b : s.boards)  // a clock value the file leaves out is drawn per seed
    EXPECT_NE(doc.find("| `" + b.name + "` | " + FormatNumber(b.rate_hz) + " Hz | " +
                       std::to_string(b.bits) + " | " +
                       (b.offset_given ? FormatNumber(b.clock_offset_s) : "per seed") + " | " +
                       (b.drift_given ? FormatNumber(b.clock_drift_ppm) : "per seed") + " | "),
              std::string::npos)
        << b.name;
}

// The schema of a suite: every field documented, required ones marked.
TEST(SuiteSpec, SchemaListsEveryField) {
  SuiteSpec s;
  SchemaWriter w;
  const std::string doc = w.Document(s);
  for (const char* key :
       {"`boards`", "`types`", "`sensors`", "`boards[].rate_hz`", "`boards[].clock_drift_ppm`",
        "`types[].bandwidth_hz`", "`sensors[].axis`", "`sensors[].mount`"})
    EXPECT_NE(doc.find(key), std::string::npos) << key;
}

// Writing a suite back gives a file that loads to the same suite.
TEST(SuiteSpec, RoundTripsThroughYaml) {
  const SuiteSpec a = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  TempDir dir("roundtrip");
  WriteText(dir.path() / "out.yaml", ToYaml(a));
  const SuiteSpec b = LoadSuite((dir.path() / "out.yaml").string(), DefaultMountNames());
  ASSERT_EQ(a.sensors.size(), b.sensors.size());
  for (size_t i = 0; i < a.sensors.size(); ++i) {
    EXPECT_EQ(a.sensors[i].name, b.sensors[i].name);
    EXPECT_EQ(a.sensors[i].axis, b.sensors[i].axis);
  }
  ASSERT_EQ(a.boards.size(), b.boards.size());
  for (size_t i = 0; i < a.boards.size(); ++i) {
    EXPECT_EQ(a.boards[i].clock_offset_s, b.boards[i].clock_offset_s);
    EXPECT_EQ(a.boards[i].clock_drift_ppm, b.boards[i].clock_drift_ppm);
  }
}

// Clock values a suite file leaves out are drawn per seed from its ranges, the same for the same
// seed, different across seeds; given values stay.
TEST(SuiteSpec, BoardClocksLeftOutAreDrawnPerSeedFromTheRanges) {
  const SuiteSpec s = LoadSuite((kSuitesDir / "thesis19.yaml").string(), DefaultMountNames());
  const SuiteSpec a = DrawBoardClocks(s, 1), a2 = DrawBoardClocks(s, 1), b = DrawBoardClocks(s, 2);
  int drawn = 0;
  for (size_t i = 0; i < s.boards.size(); ++i) {
    const BoardSpec& x = a.boards[i];
    EXPECT_EQ(x.clock_offset_s, a2.boards[i].clock_offset_s);
    EXPECT_EQ(x.clock_drift_ppm, a2.boards[i].clock_drift_ppm);
    if (s.boards[i].offset_given) {
      EXPECT_EQ(x.clock_offset_s, s.boards[i].clock_offset_s) << x.name;
      EXPECT_EQ(b.boards[i].clock_offset_s, s.boards[i].clock_offset_s) << x.name;
    } else {
      ++drawn;
      EXPECT_GE(x.clock_offset_s, s.clock_offset_range_s[0]) << x.name;
      EXPECT_LE(x.clock_offset_s, s.clock_offset_range_s[1]) << x.name;
      EXPECT_NE(x.clock_offset_s, b.boards[i].clock_offset_s) << x.name;
    }
    if (!s.boards[i].drift_given) {
      EXPECT_GE(x.clock_drift_ppm, s.clock_drift_range_ppm[0]) << x.name;
      EXPECT_LE(x.clock_drift_ppm, s.clock_drift_range_ppm[1]) << x.name;
      EXPECT_NE(x.clock_drift_ppm, b.boards[i].clock_drift_ppm) << x.name;
    }
  }
  EXPECT_EQ(drawn, 4);  // every board but the robot's own low-level board
  EXPECT_EQ(a.Board("lagr-lowlevel").clock_offset_s, 0);
  EXPECT_EQ(a.Board("lagr-lowlevel").clock_drift_ppm, 0);
}

}  // namespace
}  // namespace lagr::scenarios
