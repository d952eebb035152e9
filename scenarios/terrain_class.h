#pragma once
// The seven terrain classes of the thesis (SPEC.md §1) and their names as written in YAML, CSV
// and on disk. Shared by every folder, including perception/ (it is part of the log format).
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace lagr::scenarios {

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

}  // namespace lagr::scenarios
