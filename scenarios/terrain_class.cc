#include "scenarios/terrain_class.h"

namespace lagr::scenarios {
namespace {
constexpr std::array<std::string_view, kNumClasses> kNames = {
    "grass", "grass-leaves", "pavement", "vegSoft", "bramble", "bush", "treeBig"};
}

std::string_view ClassName(TerrainClass c) { return kNames[static_cast<int>(c)]; }

std::optional<TerrainClass> ParseClass(std::string_view name) {
  for (int i = 0; i < kNumClasses; ++i)
    if (kNames[i] == name) return static_cast<TerrainClass>(i);
  return std::nullopt;
}

std::string AllClassNames() {
  std::string s;
  for (int i = 0; i < kNumClasses; ++i) {
    if (i) s += ", ";
    s += kNames[i];
  }
  return s;
}

bool IsGround(TerrainClass c) { return static_cast<int>(c) <= 2; }
bool IsHardAboveGround(TerrainClass c) {
  return c == TerrainClass::kBush || c == TerrainClass::kTreeBig;
}

}  // namespace lagr::scenarios
