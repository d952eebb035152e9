#include "evaluate/world.h"

#include <cmath>
#include <stdexcept>

#include "core/rng.h"

namespace lagr::evaluate {

uint64_t LocaleSeed(uint64_t locale_seed, int s) {
  if (s < 1) throw std::invalid_argument("evaluation seeds start at 1, got " + std::to_string(s));
  return locale_seed + 1000ull * static_cast<uint64_t>(s - 1);
}

const std::vector<LocalePrior>& LocalePriors() {
  static const std::vector<LocalePrior> p = {
      {"terrain.roughness_scale", 0.8, 1.25}, {"terrain.stem_density_scale", 0.8, 1.25},
      {"terrain.moisture", 0.2, 0.8},         {"air.wind_mps", 0.5, 5.4},
      {"inclusions.fraction", 0.0, 0.15},     {"inclusions.size_m", 0.5, 2.0},
      {"brush.fraction", 0.0, 0.10},          {"brush.size_m", 0.5, 2.0},
      {"brush.density_per_m2", 2.0, 10.0},
  };
  return p;
}

double DrawPrior(uint64_t seed, const LocalePrior& p) {
  core::Rng r(seed, "locale_prior." + p.key);
  return std::round(r.Uniform(p.lo, p.hi) * 100) / 100;
}

namespace {

// Where each prior's value lives in a scenario (nullptr: the locale has none of it).
double* PriorSlot(scenarios::Scenario& sc, const std::string& key) {
  auto& t = sc.locale.terrain;
  if (key == "terrain.roughness_scale") return &t.roughness_scale;
  if (key == "terrain.stem_density_scale") return &t.stem_density_scale;
  if (key == "terrain.moisture") return &t.moisture;
  if (key == "air.wind_mps") return &sc.proprio.air.wind_mps;
  auto& inc = sc.locale.inclusions;
  if (key == "inclusions.fraction") return inc.empty() ? nullptr : &inc[0].fraction;
  if (key == "inclusions.size_m") return inc.empty() ? nullptr : &inc[0].size_m;
  auto& br = sc.locale.brush;
  if (key == "brush.fraction") return br.empty() ? nullptr : &br[0].fraction;
  if (key == "brush.size_m") return br.empty() ? nullptr : &br[0].size_m;
  if (key == "brush.density_per_m2") return br.empty() ? nullptr : &br[0].density_per_m2;
  throw std::logic_error("unknown locale prior " + key);
}

}  // namespace

scenarios::Scenario SeedWorld(const scenarios::Scenario& base, int s) {
  scenarios::Scenario sc = base;
  sc.seed = LocaleSeed(base.seed, s);
  if (s == 1) return sc;
  for (const auto& p : LocalePriors())
    if (double* v = PriorSlot(sc, p.key)) *v = DrawPrior(sc.seed, p);
  return sc;
}

void NuisanceOff(scenarios::Scenario& sc) {
  sc.locale.inclusions.clear();
  sc.locale.brush.clear();
  sc.proprio.air.wind_mps = 0;
  sc.proprio.bramble.leafy_stems = 0;
  sc.proprio.drivetrain.brush_noise_pa = 0;
}

scenarios::Scenario VariantWorld(const scenarios::Scenario& base, const std::string& variant,
                                 int s) {
  if (variant != kDefault && variant != kNuisanceOff)
    throw std::invalid_argument("unknown variant '" + variant + "' (default or nuisance-off)");
  scenarios::Scenario sc = SeedWorld(base, s);
  if (variant == kNuisanceOff) NuisanceOff(sc);
  return sc;
}

}  // namespace lagr::evaluate
