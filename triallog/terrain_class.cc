#include "triallog/terrain_class.h"

namespace lagr::triallog {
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

std::array<uint8_t, 3> ClassColorBgr(TerrainClass c) {
  switch (c) {
    case TerrainClass::kGrass:
      return {40, 170, 60};
    case TerrainClass::kGrassLeaves:
      return {30, 120, 170};
    case TerrainClass::kPavement:
      return {150, 150, 150};
    case TerrainClass::kVegSoft:
      return {140, 230, 140};
    case TerrainClass::kBramble:
      return {110, 40, 150};
    case TerrainClass::kBush:
      return {20, 90, 20};
    case TerrainClass::kTreeBig:
      return {20, 50, 90};
  }
  return kNoClassBgr;
}

std::optional<TerrainClass> ClassOfColorBgr(const std::array<uint8_t, 3>& bgr) {
  for (TerrainClass c : kAllClasses)
    if (ClassColorBgr(c) == bgr) return c;
  return std::nullopt;
}

}  // namespace lagr::triallog
