// Per-locale values that the thesis does not give are drawn once from the documented priors of
// docs/locales.md with the locale's own seed, never chosen while looking at a score. This test
// redraws every one and checks the locale YAMLs hold exactly the drawn value (rounded to two
// decimals); on a mismatch it prints the value to write.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "scenarios/scenario.h"

namespace lagr::scenarios {
namespace {

struct Prior {
  std::string key;  // documented key; also the Rng component "locale_prior.<key>"
  double lo, hi;
  std::function<bool(const Scenario&)> applies;
  std::function<double(const Scenario&)> get;
};

bool HasStemClass(const Scenario& s) {
  const auto c = s.locale.above_ground.cls;
  return c == TerrainClass::kVegSoft || c == TerrainClass::kBramble;
}
bool HasPavementAndLeaves(const Scenario& s) {
  bool pav = false, leaves = false;
  for (const auto& g : s.locale.ground) {
    pav |= g.cls == TerrainClass::kPavement;
    leaves |= g.cls == TerrainClass::kGrassLeaves;
  }
  return pav && leaves;
}

// The priors of docs/locales.md, in its order.
std::vector<Prior> Priors() {
  auto all = [](const Scenario&) { return true; };
  return {
      {"terrain.roughness_scale", 0.8, 1.25, all,
       [](const Scenario& s) { return s.locale.terrain.roughness_scale; }},
      {"terrain.stem_density_scale", 0.8, 1.25, all,
       [](const Scenario& s) { return s.locale.terrain.stem_density_scale; }},
      {"terrain.moisture", 0.2, 0.8, all,
       [](const Scenario& s) { return s.locale.terrain.moisture; }},
      {"air.wind_mps", 0.5, 5.4, all, [](const Scenario& s) { return s.proprio.air.wind_mps; }},
      {"inclusions.fraction", 0.0, 0.15, HasPavementAndLeaves,
       [](const Scenario& s) { return s.locale.inclusions.at(0).fraction; }},
      {"inclusions.size_m", 0.5, 2.0, HasPavementAndLeaves,
       [](const Scenario& s) { return s.locale.inclusions.at(0).size_m; }},
      {"brush.fraction", 0.0, 0.10, HasStemClass,
       [](const Scenario& s) { return s.locale.brush.at(0).fraction; }},
      {"brush.size_m", 0.5, 2.0, HasStemClass,
       [](const Scenario& s) { return s.locale.brush.at(0).size_m; }},
      {"brush.density_per_m2", 2.0, 10.0, HasStemClass,
       [](const Scenario& s) { return s.locale.brush.at(0).density_per_m2; }},
  };
}

double Draw(uint64_t seed, const std::string& key, double lo, double hi) {
  core::Rng r(seed, "locale_prior." + key);
  return std::round(r.Uniform(lo, hi) * 100) / 100;
}

TEST(LocalePrior, EveryLocaleHoldsItsDrawnValues) {
  for (const char* id :
       {"sea2-11", "wood1-7", "wood1-8", "bush4-1", "tree2-1", "veg2-1", "bramble1-1"}) {
    const Scenario s =
        LoadScenario(std::string(LAGR_SOURCE_DIR) + "/scenarios/locales/" + id + ".yaml");
    for (const auto& p : Priors()) {
      if (!p.applies(s)) continue;
      const double want = Draw(s.seed, p.key, p.lo, p.hi);
      EXPECT_NEAR(p.get(s), want, 1e-9)
          << id << " (seed " << s.seed << "): " << p.key << " must be the drawn " << want;
    }
    // Locales without the class the prior is for carry none of it.
    if (!HasPavementAndLeaves(s)) {
      EXPECT_TRUE(s.locale.inclusions.empty()) << id;
    }
    if (!HasStemClass(s)) {
      EXPECT_TRUE(s.locale.brush.empty()) << id;
    }
  }
}

TEST(LocalePrior, DrawsDependOnTheSeedOnly) {
  EXPECT_EQ(Draw(11, "air.wind_mps", 0.5, 5.4), Draw(11, "air.wind_mps", 0.5, 5.4));
  EXPECT_NE(Draw(11, "air.wind_mps", 0.5, 5.4), Draw(12, "air.wind_mps", 0.5, 5.4));
}

}  // namespace
}  // namespace lagr::scenarios
