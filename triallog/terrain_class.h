#pragma once
// The seven terrain classes of the thesis (SPEC.md §1) and their names as written in YAML, CSV
// and on disk. Part of the TrialLog format (labels/intervals.csv names, the colours of the
// painted masks, docs/triallog.md), so it lives here and every folder uses it.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/enum_names.h"

namespace lagr::triallog {

/// Terrain class. Ground classes first, then above-ground classes in descending compliance.
enum class TerrainClass : int {
  kGrass = 0,
  kGrassLeaves = 1,
  kPavement = 2,
  kVegSoft = 3,
  kBramble = 4,
  kBush = 5,
  kTreeBig = 6,
};

inline constexpr int kNumClasses = 7;
inline constexpr std::array<TerrainClass, kNumClasses> kAllClasses = {
    TerrainClass::kGrass,   TerrainClass::kGrassLeaves, TerrainClass::kPavement,
    TerrainClass::kVegSoft, TerrainClass::kBramble,     TerrainClass::kBush,
    TerrainClass::kTreeBig};

/// The thesis's name of a class: "grass", "grass-leaves", "pavement", "vegSoft", "bramble",
/// "bush", "treeBig".
std::string_view ClassName(TerrainClass c);
/// Parses a class name (exact, case-sensitive); nullopt when unknown.
std::optional<TerrainClass> ParseClass(std::string_view name);
/// "grass, grass-leaves, ..." for error messages.
std::string AllClassNames();
/// True for grass, grass-leaves and pavement.
bool IsGround(TerrainClass c);
/// True for bush and treeBig, whose footprints are extended forward (SPEC.md §6).
bool IsHardAboveGround(TerrainClass c);

/// The documented display colour of each class (B, G, R), shared by every figure and by the
/// painted label masks of the TrialLog (labels/{left,right}/stop_NNN.png; docs/triallog.md):
/// grass (40, 170, 60), grass-leaves (30, 120, 170), pavement (150, 150, 150), vegSoft
/// (140, 230, 140), bramble (110, 40, 150), bush (20, 90, 20), treeBig (20, 50, 90). Pixels of
/// no class are kNoClassBgr.
std::array<uint8_t, 3> ClassColorBgr(TerrainClass c);
/// Mask colour of pixels that show no class (sky, the backdrop beyond the terrain): black.
inline constexpr std::array<uint8_t, 3> kNoClassBgr = {0, 0, 0};
/// The class whose colour is `bgr`; nullopt for kNoClassBgr or any other colour.
std::optional<TerrainClass> ClassOfColorBgr(const std::array<uint8_t, 3>& bgr);

}  // namespace lagr::triallog

/// Terrain-class fields of configuration files (core/config_io.h).
template <>
struct lagr::core::EnumNames<lagr::triallog::TerrainClass> {
  static constexpr const char* kNoun = "terrain class";
  static constexpr const char* kType = "class";
  static std::string_view Name(triallog::TerrainClass c) { return triallog::ClassName(c); }
  static std::optional<triallog::TerrainClass> Parse(std::string_view name) {
    return triallog::ParseClass(name);
  }
  static std::string AllNames() { return triallog::AllClassNames(); }
};
