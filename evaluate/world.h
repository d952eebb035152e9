#pragma once
// The world of one evaluation seed (docs/evaluation.md "What varies per seed"). Evaluation seed
// s = 1 is every locale exactly as its YAML gives it (the main job's world). For s > 1 each
// locale's scenario seed becomes `locale seed + 1000 (s - 1)` — every random stream of the
// scene (strip boundaries, roughness, patches, stems, bushes, trees), the physics, the sensors
// and the pose estimate follows it — and the per-locale values that docs/locales.md draws from a
// prior with the locale's seed are redrawn with that seed (core::Rng(seed, "locale_prior.<key>"),
// rounded to two decimals): terrain.roughness_scale, terrain.stem_density_scale,
// terrain.moisture, proprio.air.wind_mps, and the fraction and size (and brush density) of the
// locale's inclusions and brush where it has them. The values the thesis gives (classes, path
// length) and the cameras' appearance stay.
//
// The nuisance-off control (docs/proprio_model.md "Per-locale variation and nuisance sources")
// removes, after the seed's draw: the included surfaces (locale.inclusions), the short growth on
// the ground strips (locale.brush), the wind (proprio.air.wind_mps = 0), bramble's leafy outer
// shoots (proprio.bramble.leafy_stems = 0: the scrape is always woody) and the motor brush noise
// (proprio.drivetrain.brush_noise_pa = 0).
#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/scenario.h"

namespace lagr::evaluate {

/// The scenario seed of a locale whose YAML seed is `locale_seed` at evaluation seed `s` (>= 1).
uint64_t LocaleSeed(uint64_t locale_seed, int s);

/// One prior of docs/locales.md (uniform on [lo, hi], rounded to two decimals).
struct LocalePrior {
  std::string key;  ///< documented key, also the Rng component "locale_prior.<key>"
  double lo, hi;
};
/// The priors in docs/locales.md's order.
const std::vector<LocalePrior>& LocalePriors();
/// The draw of `p` with `seed`.
double DrawPrior(uint64_t seed, const LocalePrior& p);

/// `base` at evaluation seed `s` (see above); throws std::invalid_argument for s < 1.
scenarios::Scenario SeedWorld(const scenarios::Scenario& base, int s);

/// Turns the nuisance sources off (see above).
void NuisanceOff(scenarios::Scenario& sc);

/// The evaluation's variants: "default" and "nuisance-off".
inline constexpr const char* kDefault = "default";
inline constexpr const char* kNuisanceOff = "nuisance-off";

/// SeedWorld, then NuisanceOff for the nuisance-off variant; throws std::invalid_argument for an
/// unknown variant.
scenarios::Scenario VariantWorld(const scenarios::Scenario& base, const std::string& variant,
                                 int s);

}  // namespace lagr::evaluate
