// Tests of the Visit() reflection: YAML reading with diagnostics, writing, and the schema table.
#include "core/config_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace lagr::scenarios {
namespace {

namespace fs = std::filesystem;

// A small config exercising every field type the reader supports.
struct Part {
  std::string name;
  double mass_kg = 1.0;
  template <class V>
  void Visit(V& v) {
    v.Field("name", name, {"part name", "", {}, true});
    v.Field("mass_kg", mass_kg, {"mass", "kg", Positive()});
  }
};
struct Toy {
  double length_m = 2.5;
  int count = 3;
  uint64_t seed = 7;
  bool enabled = false;
  std::string label = "toy";
  TerrainClass cls = TerrainClass::kBush;
  std::array<double, 2> span_m = {1.0, 2.0};
  std::vector<Part> parts;
  Part main{"main", 4.0};
  template <class V>
  void Visit(V& v) {
    v.Field("length_m", length_m, {"a length", "m", Between(0, 10)});
    v.Field("count", count, {"a count", "", Between(0, 100)});
    v.Field("seed", seed, {"a seed"});
    v.Field("enabled", enabled, {"a switch"});
    v.Field("label", label, {"a label"});
    v.Field("class", cls, {"a class"});
    v.Field("span_m", span_m, {"[min, max]", "m", NonNegative()});
    v.Field("parts", parts, {"parts"});
    v.Field("main", main, {"the main part"});
    v.Require(span_m[0] <= span_m[1], "span_m", "min must be <= max");
  }
};

// Writes files into a fresh directory per test and removes it afterwards.
class ConfigIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("lagr_config_io_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& text, const std::string& name = "in.yaml") {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  // Loads `text` into a Toy and returns the diagnostics as text (with the file shown as "F").
  std::vector<std::string> ToyErrors(const std::string& text, Toy* out = nullptr) {
    const std::string path = Write(text);
    Toy toy;
    std::vector<std::string> lines;
    try {
      LoadConfigFile(path, toy);
    } catch (const ConfigError& e) {
      for (auto d : e.diagnostics()) {
        d.file = "F";
        lines.push_back(d.ToString());
      }
    }
    if (out) *out = toy;
    return lines;
  }
  fs::path dir_;
};

constexpr char kMinimal[] =
    "locale: {id: x, ground: [{class: grass}], above_ground: {class: bramble}}\n";

TEST_F(ConfigIoTest, DefaultsKeptWhenKeysAbsent) {
  const Scenario s = LoadScenario(Write(kMinimal));
  const Scenario d;
  EXPECT_EQ(s.seed, d.seed);
  EXPECT_EQ(s.locale.role, "previous");
  EXPECT_EQ(s.locale.path_length_m, d.locale.path_length_m);
  EXPECT_EQ(s.locale.ground[0].length_m, 0.0);
  EXPECT_EQ(s.locale.above_ground.depth_m, d.locale.above_ground.depth_m);
  EXPECT_TRUE(s.locale.patches.empty());
  EXPECT_EQ(s.locale.terrain.cell_m, d.locale.terrain.cell_m);
  EXPECT_EQ(s.classes.bramble.entangle_probability, d.classes.bramble.entangle_probability);
  EXPECT_EQ(s.vehicle.mounts.size(), d.vehicle.mounts.size());
  EXPECT_EQ(s.trial.speed_mps, d.trial.speed_mps);
  EXPECT_EQ(s.physics.solver_iterations, d.physics.solver_iterations);
  // Everything but the name (which defaults to the locale id) and the given keys is default.
  Scenario expected;
  expected.name = "x";
  expected.locale.id = "x";
  EXPECT_EQ(ToYaml(s), ToYaml(expected));
}

TEST_F(ConfigIoTest, ValuesRead) {
  const Scenario s = LoadScenario(Write(R"(name: wood1-7 run 3
seed: 12345678901234567890
locale:
  id: wood1-7
  role: current
  description: "dense bramble: behind a row of trees"
  path_length_m: 18.5
  ground:
    - {class: pavement, length_m: 6}
    - {class: grass-leaves}
  above_ground: {class: treeBig, depth_m: 3, gap_m: 0}
  patches:
    - {class: grass, count: 7, radius_m: [0.5, 0.75]}
  terrain:
    cell_m: 0.1
classes:
  treeBig: {trunk_radius_m: [0.2, 0.3]}
suite: ""
vehicle:
  mounts:
    - {name: lidar, body: axle_right, pos_m: [-0.1, 0, 1.05]}
physics:
  solver_iterations: 50
)"));
  EXPECT_EQ(s.name, "wood1-7 run 3");
  EXPECT_EQ(s.seed, 12345678901234567890ULL);
  EXPECT_EQ(s.locale.role, "current");
  EXPECT_EQ(s.locale.description, "dense bramble: behind a row of trees");
  EXPECT_EQ(s.locale.path_length_m, 18.5);
  ASSERT_EQ(s.locale.ground.size(), 2u);
  EXPECT_EQ(s.locale.ground[0].cls, TerrainClass::kPavement);
  EXPECT_EQ(s.locale.ground[0].length_m, 6.0);
  EXPECT_EQ(s.locale.ground[1].cls, TerrainClass::kGrassLeaves);
  EXPECT_EQ(s.locale.above_ground.cls, TerrainClass::kTreeBig);
  EXPECT_EQ(s.locale.above_ground.depth_m, 3.0);
  EXPECT_EQ(s.locale.above_ground.gap_m, 0.0);
  EXPECT_EQ(s.locale.above_ground.width_m, AboveGroundSpec{}.width_m);
  ASSERT_EQ(s.locale.patches.size(), 1u);
  EXPECT_EQ(s.locale.patches[0].count, 7);
  EXPECT_EQ(s.locale.patches[0].radius_m, (Vec2{0.5, 0.75}));
  EXPECT_EQ(s.locale.patches[0].max_offset_m, GroundPatchSpec{}.max_offset_m);
  EXPECT_EQ(s.locale.terrain.cell_m, 0.1);
  EXPECT_EQ(s.classes.tree_big.trunk_radius_m, (Vec2{0.2, 0.3}));
  // The given mounts merge by name with the defaults: the lidar's keys given change, the rest
  // stay, and the other eight defaults are kept.
  const auto defaults = VehicleSpec::DefaultMounts();
  ASSERT_EQ(s.vehicle.mounts.size(), defaults.size());
  for (size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(s.vehicle.mounts[i].name, defaults[i].name);
    if (defaults[i].name != "lidar") {
      EXPECT_EQ(s.vehicle.mounts[i].pos_m, defaults[i].pos_m);
    }
  }
  const MountSite& lidar = s.vehicle.mounts[6];
  EXPECT_EQ(lidar.name, "lidar");
  EXPECT_EQ(lidar.body, "axle_right");
  EXPECT_EQ(lidar.structure, "mast");  // not given: the default's
  EXPECT_EQ(lidar.pos_m, (Vec3{-0.1, 0, 1.05}));
  EXPECT_EQ(s.physics.solver_iterations, 50);
}

// vehicle.mounts merges by name: override some keys of a default, add a site, remove one.
TEST_F(ConfigIoTest, MountsMergeByNameWithTheDefaults) {
  const Scenario s = LoadScenario(Write(R"(locale:
  id: x
  ground: [{class: grass}]
  above_ground: {class: bramble}
suite: ""
vehicle:
  mounts:
    - {name: imu, pos_m: [-0.25, 0.0, 0.9]}
    - {name: mast-top, structure: mast, pos_m: [-0.30, 0.0, 1.25]}
    - {name: vt500-axle, remove: true}
)"));
  const auto defaults = VehicleSpec::DefaultMounts();
  ASSERT_EQ(s.vehicle.mounts.size(), defaults.size());  // one added, one removed
  std::vector<std::string> names;
  for (const auto& m : s.vehicle.mounts) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"snowball", "vt500-bumper", "imu", "axle-suite",
                                             "bumper-suite", "lidar", "camera-left", "camera-right",
                                             "mast-top"}));
  EXPECT_EQ(s.vehicle.mounts[2].pos_m, (Vec3{-0.25, 0.0, 0.9}));
  EXPECT_EQ(s.vehicle.mounts[2].structure, "mast");  // the default's
  EXPECT_EQ(s.vehicle.mounts[8].structure, "mast");
  EXPECT_EQ(s.vehicle.mounts[8].body, "chassis");  // a new site's defaults
}

TEST_F(ConfigIoTest, EveryFieldTypeRead) {
  Toy t;
  EXPECT_TRUE(ToyErrors(R"(length_m: 1e-1
count: -0
seed: 18446744073709551615
enabled: yes
label: 42
class: vegSoft
span_m: [0, 0]
parts: [{name: a}, {name: b, mass_kg: 2}]
main: {name: m}
)",
                        &t)
                  .empty());
  EXPECT_EQ(t.length_m, 0.1);
  EXPECT_EQ(t.count, 0);
  EXPECT_EQ(t.seed, std::numeric_limits<uint64_t>::max());
  EXPECT_TRUE(t.enabled);
  EXPECT_EQ(t.label, "42");
  EXPECT_EQ(t.cls, TerrainClass::kVegSoft);
  EXPECT_EQ(t.span_m, (std::array<double, 2>{0, 0}));
  ASSERT_EQ(t.parts.size(), 2u);
  EXPECT_EQ(t.parts[0].name, "a");
  EXPECT_EQ(t.parts[0].mass_kg, 1.0);
  EXPECT_EQ(t.parts[1].mass_kg, 2.0);
  EXPECT_EQ(t.main.name, "m");
  EXPECT_EQ(t.main.mass_kg, 4.0);  // keys not given keep the enclosing struct's default
}

TEST_F(ConfigIoTest, EveryProblemReportedInFileOrder) {
  EXPECT_EQ(ToyErrors(R"(enabled: maybe
parts:
  - {mass_kg: 0}
  - name: [x]
count: 1.5
span_m: [3, 2]
lenght_m: 1
main: ~
class: mud
seed: 0x10
)"),
            (std::vector<std::string>{
                "F:1:10: error: enabled: expected true or false, got 'maybe'",
                "F:3:5: error: parts[0].name: required key is missing",
                "F:3:15: error: parts[0].mass_kg: must be > 0, got 0 kg",
                "F:4:11: error: parts[1].name: expected a string, got a list",
                "F:5:8: error: count: expected an integer, got '1.5'",
                "F:6:1: error: span_m: min must be <= max",
                "F:7:1: error: lenght_m: unknown key (did you mean 'length_m'?)",
                "F:8:1: error: main: expected a mapping, got nothing",
                "F:9:8: error: class: unknown terrain class 'mud' (expected one of: grass, "
                "grass-leaves, pavement, vegSoft, bramble, bush, treeBig)",
                "F:10:7: error: seed: expected a non-negative integer, got '0x10'",
            }));
}

TEST_F(ConfigIoTest, ConfigErrorJoinsDiagnosticsOnePerLine) {
  const std::string path = Write("count: x\nlabel: [1]\n");
  Toy toy;
  try {
    LoadConfigFile(path, toy);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.diagnostics().size(), 2u);
    EXPECT_EQ(std::string(e.what()), path + ":1:8: error: count: expected an integer, got 'x'\n" +
                                         path +
                                         ":2:8: error: label: expected a string, got a list");
    EXPECT_EQ(e.diagnostics()[1].key, "label");
    EXPECT_EQ(e.diagnostics()[1].line, 2);
    EXPECT_EQ(e.diagnostics()[1].col, 8);
  }
}

TEST_F(ConfigIoTest, FailedValueIsNotCrossCheckedWithItsDefault) {
  // span_m[1] is rejected; the min <= max check must not then run on the default [1, 2] mixed
  // with the given 5 (nor report anything else about span_m).
  EXPECT_EQ(ToyErrors("span_m: [5, -1]\n"),
            (std::vector<std::string>{"F:1:13: error: span_m[1]: must be >= 0, got -1 m"}));
  // A cross check on a value that was read is still made.
  EXPECT_EQ(ToyErrors("span_m: [5, 1]\ncount: -1\n"),
            (std::vector<std::string>{"F:1:1: error: span_m: min must be <= max",
                                      "F:2:8: error: count: must be in [0, 100], got -1"}));
}

TEST_F(ConfigIoTest, NumbersAndIntegersAtTheirLimits) {
  EXPECT_EQ(ToyErrors("length_m: 1e400\n"),
            (std::vector<std::string>{"F:1:11: error: length_m: does not fit in a double, got "
                                      "'1e400'"}));
  EXPECT_EQ(ToyErrors("length_m: -.Inf\n"),
            (std::vector<std::string>{"F:1:11: error: length_m: must be a finite number, got "
                                      "'-.Inf'"}));
  EXPECT_EQ(ToyErrors("length_m: .NaN\n"),
            (std::vector<std::string>{"F:1:11: error: length_m: must be a finite number, got "
                                      "'.NaN'"}));
  EXPECT_EQ(ToyErrors("length_m: ''\n"),
            (std::vector<std::string>{"F:1:11: error: length_m: expected a number, got ''"}));
  EXPECT_EQ(ToyErrors("count: 99999999999999999999\n"),
            (std::vector<std::string>{"F:1:8: error: count: must be in [0, 100], got "
                                      "99999999999999999999"}));
  EXPECT_EQ(ToyErrors("seed: 18446744073709551616\n"),
            (std::vector<std::string>{"F:1:7: error: seed: does not fit in a 64-bit integer, got "
                                      "18446744073709551616"}));
  EXPECT_EQ(ToyErrors("span_m: []\n"),
            (std::vector<std::string>{"F:1:9: error: span_m: expected a list of 2 numbers, got a "
                                      "list of 0"}));
  Toy t;
  EXPECT_TRUE(ToyErrors("length_m: 1e-400\ncount: 100\n", &t).empty());  // underflows to 0
  EXPECT_EQ(t.length_m, 0.0);
  EXPECT_EQ(t.count, 100);
}

TEST_F(ConfigIoTest, EmptyValueReportedAtItsKey) {
  // "main:" has no value; yaml-cpp marks the empty value at the next line, the key is clearer.
  EXPECT_EQ(ToyErrors("main:\ncount: 2\n"),
            (std::vector<std::string>{"F:1:1: error: main: expected a mapping, got nothing"}));
}

TEST_F(ConfigIoTest, UnknownKeySuggestions) {
  // Close to a known key: one suggestion; far from all: the full list.
  EXPECT_EQ(
      ToyErrors("main: {nmae: a}\n"),
      (std::vector<std::string>{"F:1:7: error: main.name: required key is missing",
                                "F:1:8: error: main.nmae: unknown key (did you mean 'name'?)"}));
  EXPECT_EQ(ToyErrors("main: {name: a, weight: 3}\n"),
            (std::vector<std::string>{"F:1:17: error: main.weight: unknown key (expected one "
                                      "of: mass_kg, name)"}));
}

TEST_F(ConfigIoTest, RoundTripThroughYamlIsExact) {
  Scenario s = LoadScenario(Write(R"(seed: 18446744073709551615
locale:
  id: sea2-11
  role: validation
  description: "quotes \" and colons: and # hashes"
  path_length_m: 14.3
  ground:
    - {class: pavement, length_m: 5.1}
    - {class: grass}
  above_ground: {class: vegSoft}
  patches:
    - {class: grass-leaves, count: 2}
  off_path:
    - {class: bush}
trial:
  speed_mps: 0.30000000000000004
)"));
  s.vehicle.mounts[3].pos_m = {1.0 / 3.0 - 0.5, -2e-9, 0.1 + 1.0 / 7.0};
  s.classes.bush.lobes = 7;
  const std::string first = ToYaml(s);
  const Scenario back = LoadScenario(Write(first, "back.yaml"));
  const std::string second = ToYaml(back);
  EXPECT_EQ(first, second);
  EXPECT_EQ(back.seed, s.seed);
  EXPECT_EQ(back.locale.description, s.locale.description);
  EXPECT_EQ(back.trial.speed_mps, s.trial.speed_mps);
  EXPECT_EQ(back.vehicle.mounts[3].pos_m, s.vehicle.mounts[3].pos_m);
  EXPECT_EQ(back.locale.off_path.size(), 1u);
  EXPECT_EQ(ScenarioToYaml(s), first);
}

TEST_F(ConfigIoTest, WriterListsEveryField) {
  Scenario s;
  s.locale.id = "x";
  const std::string y = ToYaml(s);
  EXPECT_NE(y.find("seed: 1\n"), std::string::npos) << y;
  EXPECT_NE(y.find("cell_m: 0.050000000000000003"), std::string::npos) << y;
  EXPECT_NE(y.find("path_length_m: 16.0"), std::string::npos) << y;  // doubles keep a '.'
  EXPECT_NE(y.find("class: bramble"), std::string::npos) << y;
  EXPECT_NE(y.find("name: \"snowball\""), std::string::npos) << y;
  EXPECT_NE(y.find("pos_m: [-0.29999999999999999, 0.0, 1.2"), std::string::npos) << y;
}

TEST(SchemaWriter, HasRowsForNestedKeys) {
  const std::string md = ScenarioReferenceMarkdown();
  EXPECT_EQ(md.rfind("| key | type | default | unit | range | meaning |\n|---|", 0), 0u);
  EXPECT_NE(md.find("| `locale.terrain.cell_m` | number | 0.05 | m | must be in [0.01, 0.5] | "
                    "height-field grid spacing |"),
            std::string::npos);
  EXPECT_NE(md.find("| `vehicle.mounts[].pos_m` | list of numbers | [-0.3, 0, 1.2] | m |  | "),
            std::string::npos);
  EXPECT_NE(md.find("| `vehicle.mounts` | list | 9 items |"), std::string::npos);
  EXPECT_NE(md.find("| `locale.ground[].class` | class | (required) |"), std::string::npos);
  EXPECT_NE(md.find("| `locale.id` | string | (required) |"), std::string::npos);
  EXPECT_NE(md.find("| `seed` | integer | 1 |"), std::string::npos);
  EXPECT_NE(md.find("| `classes.grass-leaves.friction` | number | 0.65 |"), std::string::npos);
  EXPECT_NE(md.find("| `pose_estimate.encoder_ticks_per_rev` | integer | 4096 |  | must be in "
                    "[16, 1000000] |"),
            std::string::npos);
  // Patches default to an empty list; their element keys are still documented.
  EXPECT_NE(md.find("| `locale.patches[].max_offset_m` | number | 9 | m | must be > 0 |"),
            std::string::npos);
  // No row breaks the table: every line has the 7 column separators, and the text ends with a
  // newline (a last line without one is still checked, and the loop always ends).
  ASSERT_FALSE(md.empty());
  EXPECT_EQ(md.back(), '\n');
  size_t begin = 0, rows = 0;
  while (begin < md.size()) {
    const size_t end = std::min(md.find('\n', begin), md.size());
    const std::string line = md.substr(begin, end - begin);
    EXPECT_EQ(std::count(line.begin(), line.end(), '|'), 7) << line;
    ++rows;
    begin = end + 1;
  }
  EXPECT_GT(rows, 100u);
}

TEST(Range, Describe) {
  EXPECT_EQ(Positive().Describe(), "must be > 0");
  EXPECT_EQ(NonNegative().Describe(), "must be >= 0");
  EXPECT_EQ(AtLeast(3).Describe(), "must be >= 3");
  EXPECT_EQ(Between(0, 1).Describe(), "must be in [0, 1]");
  EXPECT_EQ(Between(0.0001, 0.005).Describe(), "must be in [0.0001, 0.005]");
  EXPECT_EQ(Between(16, 1000000).Describe(), "must be in [16, 1000000]");
  EXPECT_EQ(Between(-30, 30).Describe(), "must be in [-30, 30]");
  EXPECT_EQ((Range{0, 1, true, true}).Describe(), "must be in (0, 1)");
  EXPECT_EQ((Range{0, 1, false, true}).Describe(), "must be in [0, 1)");
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ((Range{-inf, 5, false, true}).Describe(), "must be < 5");
  EXPECT_EQ((Range{-inf, 5, false, false}).Describe(), "must be <= 5");
  EXPECT_EQ(Range{}.Describe(), "");
}

TEST(Range, Contains) {
  EXPECT_FALSE(Positive().Contains(0));
  EXPECT_TRUE(Positive().Contains(1e-300));
  EXPECT_TRUE(NonNegative().Contains(0));
  EXPECT_FALSE(NonNegative().Contains(-1e-300));
  EXPECT_TRUE(Between(0, 1).Contains(1));
  EXPECT_FALSE((Range{0, 1, false, true}).Contains(1));
  EXPECT_FALSE(Between(0, 1).Contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(Range{}.Contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(Range{}.Contains(-1e308));
}

TEST(Diagnostic, ToString) {
  EXPECT_EQ((Diagnostic{"a.yaml", 3, 5, "x.y", "bad"}).ToString(), "a.yaml:3:5: error: x.y: bad");
  EXPECT_EQ((Diagnostic{"a.yaml", 0, 0, "x", "bad"}).ToString(), "a.yaml: error: x: bad");
  EXPECT_EQ((Diagnostic{"a.yaml", 1, 1, "", "bad"}).ToString(), "a.yaml:1:1: error: bad");
}

TEST(Diagnostic, SortedByPositionIsStableWithUnknownLast) {
  const std::vector<Diagnostic> d = SortedByPosition({{"f", 0, 0, "", "none"},
                                                      {"f", 2, 1, "", "b"},
                                                      {"f", 1, 9, "", "a2"},
                                                      {"f", 1, 9, "", "a3"},
                                                      {"f", 1, 1, "", "a1"}});
  std::vector<std::string> order;
  for (const auto& x : d) order.push_back(x.message);
  EXPECT_EQ(order, (std::vector<std::string>{"a1", "a2", "a3", "b", "none"}));
}

TEST(FormatNumber, ShortAndExactEnough) {
  EXPECT_EQ(FormatNumber(0), "0");
  EXPECT_EQ(FormatNumber(1000000), "1000000");
  EXPECT_EQ(FormatNumber(0.05), "0.05");
  EXPECT_EQ(FormatNumber(-2.5), "-2.5");
  EXPECT_EQ(FormatNumber(13.000000000000002), "13");
}

}  // namespace
}  // namespace lagr::scenarios
