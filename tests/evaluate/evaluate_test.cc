// evaluate/: the world of each evaluation seed (seed 1 is the YAML, later seeds redraw the
// docs/locales.md priors), the nuisance-off control, the unit markers and the tables.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "evaluate/summary.h"
#include "evaluate/unit.h"
#include "evaluate/world.h"
#include "scenarios/scenario.h"

namespace lagr::evaluate {
namespace {

namespace fs = std::filesystem;

scenarios::Scenario Locale(const std::string& id) {
  return scenarios::LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id +
                                 ".yaml");
}

TEST(EvaluateWorld, SeedOneIsTheLocaleAsWritten) {
  const auto base = Locale("bramble1-1");
  const auto s1 = SeedWorld(base, 1);
  EXPECT_EQ(scenarios::ScenarioToYaml(s1), scenarios::ScenarioToYaml(base));
  // The YAML holds the draws of its own seed (docs/locales.md), so redrawing at the locale's
  // seed changes nothing either: the same priors, the same streams.
  const auto& pri = LocalePriors();
  EXPECT_DOUBLE_EQ(DrawPrior(base.seed, pri[0]), base.locale.terrain.roughness_scale);
  EXPECT_DOUBLE_EQ(DrawPrior(base.seed, pri[3]), base.proprio.air.wind_mps);
  EXPECT_DOUBLE_EQ(DrawPrior(base.seed, pri[6]), base.locale.brush.at(0).fraction);
}

TEST(EvaluateWorld, LaterSeedsRedrawTheSceneSeedAndEveryPrior) {
  const auto base = Locale("bramble1-1");
  const auto s3 = SeedWorld(base, 3);
  EXPECT_EQ(s3.seed, base.seed + 2000);
  EXPECT_EQ(LocaleSeed(11, 2), 1011u);
  for (const auto& p : LocalePriors()) {
    const double want = DrawPrior(s3.seed, p);
    EXPECT_GE(want, p.lo);
    EXPECT_LE(want, p.hi);
  }
  const auto& pri = LocalePriors();
  EXPECT_DOUBLE_EQ(s3.proprio.air.wind_mps, DrawPrior(s3.seed, pri[3]));
  EXPECT_DOUBLE_EQ(s3.locale.terrain.moisture, DrawPrior(s3.seed, pri[2]));
  ASSERT_EQ(s3.locale.inclusions.size(), 1u);
  EXPECT_DOUBLE_EQ(s3.locale.inclusions[0].fraction, DrawPrior(s3.seed, pri[4]));
  ASSERT_EQ(s3.locale.brush.size(), 1u);
  EXPECT_DOUBLE_EQ(s3.locale.brush[0].density_per_m2, DrawPrior(s3.seed, pri[8]));
  // What the thesis gives stays: the classes and the path.
  EXPECT_EQ(s3.locale.path_length_m, base.locale.path_length_m);
  EXPECT_EQ(s3.locale.ground.size(), base.locale.ground.size());
  EXPECT_EQ(s3.locale.above_ground.cls, base.locale.above_ground.cls);
  // A locale without inclusions gets none.
  EXPECT_TRUE(SeedWorld(Locale("bush4-1"), 4).locale.inclusions.empty());
  EXPECT_THROW(SeedWorld(base, 0), std::invalid_argument);
}

TEST(EvaluateWorld, NuisanceOffRemovesEverySource) {
  const auto base = Locale("bramble1-1");
  ASSERT_FALSE(base.locale.inclusions.empty());
  ASSERT_GT(base.proprio.bramble.leafy_stems, 0);
  const auto c = VariantWorld(base, kNuisanceOff, 2);
  EXPECT_TRUE(c.locale.inclusions.empty());
  EXPECT_TRUE(c.locale.brush.empty());
  EXPECT_EQ(c.proprio.air.wind_mps, 0);
  EXPECT_EQ(c.proprio.bramble.leafy_stems, 0);
  EXPECT_EQ(c.proprio.drivetrain.brush_noise_pa, 0);
  // The seed's draw of everything else is kept.
  const auto d = VariantWorld(base, kDefault, 2);
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_EQ(c.locale.terrain.roughness_scale, d.locale.terrain.roughness_scale);
  EXPECT_THROW(VariantWorld(base, "wind-off", 1), std::invalid_argument);
}

TEST(EvaluateUnit, MarkerStates) {
  const fs::path dir = fs::temp_directory_path() / ("evaluate_unit_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  EXPECT_EQ(UnitNotDone(dir, "default/seed001", "abc"), "no completion marker");
  const Metrics m = {{"a", "0.5"}, {"b", "x y"}};
  WriteUnitResult(dir, "default/seed001", "abc", m);
  EXPECT_EQ(UnitNotDone(dir, "default/seed001", "abc"), "");
  EXPECT_EQ(ReadUnitResult(dir), m);
  EXPECT_EQ(UnitNotDone(dir, "default/seed001", "abd"), "its configuration changed");
  std::ofstream(dir / "result.txt", std::ios::app) << "c\t1\n";
  EXPECT_EQ(UnitNotDone(dir, "default/seed001", "abc"),
            "completion marker corrupt or not matching result.txt");
  EXPECT_THROW(ParseResult("no tab here\n", "r.txt"), std::runtime_error);
  fs::remove_all(dir);
  EXPECT_EQ(UnitId({"nuisance-off", 12, false}), "nuisance-off/seed012");
}

TEST(EvaluateSummary, MeanSpreadAndTheThesis) {
  const Stats s = Summarise({0.8, 0.9, 1.0});
  EXPECT_NEAR(s.mean, 0.9, 1e-12);
  EXPECT_NEAR(s.sd, 0.1, 1e-12);
  EXPECT_EQ(s.min, 0.8);
  EXPECT_EQ(s.max, 1.0);
  EXPECT_EQ(Summarise({0.7}).sd, 0);
  EXPECT_EQ(ThesisValue("selection.best.min_of_min"), "0.88");
  EXPECT_EQ(ThesisValue("selection.baseline.min_of_min"), "0.36");
  EXPECT_EQ(ThesisValue("proprio.recall.mean"), "0.81");
  EXPECT_EQ(ThesisValue("floor.recall.mean"), "0.56");
  EXPECT_EQ(ThesisValue("ceiling.recall.mean"), "0.90");
  EXPECT_EQ(ThesisValue("selfsup.recall.mean"), "0.84");
  std::vector<SeedResult> r = {
      {{kDefault, 1, false}, {{"selection.best.min_of_min", "0.8"}, {"w", "a b"}}},
      {{kDefault, 2, false}, {{"selection.best.min_of_min", "1"}, {"w", "a b"}}},
      {{kNuisanceOff, 1, false}, {{"selection.best.min_of_min", "0.5"}, {"w", "c"}}},
  };
  const std::string csv = EvaluationCsv(r);
  EXPECT_NE(csv.find("default,selection.best.min_of_min,\"0.88\",2,0.9,0.1414213562,0.8,1\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("default,w,\"\",2,\"a b\",,,\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("nuisance-off,selection.best.min_of_min,\"0.88\",1,0.5,0,0.5,0.5\n"),
            std::string::npos)
      << csv;
  const std::string md =
      EvaluationMarkdown(r, {"s.yaml", 2, 0, "vae", "", {kDefault, kNuisanceOff}});
  EXPECT_NE(md.find("| selection.best.min_of_min | 0.88 | 0.900 ± 0.141 [0.80, 1.00] (2) | 0.500 ± "
                    "0.000 [0.50, 0.50] (1) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| w |  | a b (2 of 2) | c (1 of 1) |"), std::string::npos) << md;
  EXPECT_NE(md.find("## Per seed: nuisance-off"), std::string::npos);
  EXPECT_EQ(md.find("did not simulate"), std::string::npos);
  // A seed whose world did not simulate is listed, not averaged.
  SeedResult failed;
  failed.unit.variant = kDefault;
  failed.unit.seed = 3;
  failed.metrics.emplace_back(kUnitFailed, "bramble1-1: trial exceeded");
  r.push_back(failed);
  const std::string md3 = EvaluationMarkdown(r, {"s.yaml", 3, 0, "vae", "", {kDefault}});
  EXPECT_NE(md3.find("- default seed 3: bramble1-1: trial exceeded\n"), std::string::npos) << md3;
  EXPECT_NE(md3.find("0.900 ± 0.141 [0.80, 1.00] (2)"), std::string::npos) << md3;
  EXPECT_EQ(md3.find("| unit.failed |"), std::string::npos) << md3;
}

}  // namespace
}  // namespace lagr::evaluate
