#pragma once
// The semantic terrain map (perception/terrain_map.h) as files, in the style of ROS
// map_server: <stem>.yaml (image, resolution, origin, negate, thresholds, mode: raw, and the
// class of every pixel value), <stem>_classes.png (8-bit, the winning class index per cell, 255
// = no vote; the top row is the highest y) and <stem>_colour.png (the class colours, black = no
// vote). Written atomically.
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "perception/terrain_map.h"

namespace lagr::report {

/// The class-index image (CV_8U, row 0 = the map's highest y).
cv::Mat TerrainMapClassImage(const perception::TerrainMap& m);
/// The map_server YAML naming `image`.
std::string TerrainMapYaml(const perception::TerrainMap& m, const std::string& image);
/// Writes dir/<stem>.yaml, dir/<stem>_classes.png and dir/<stem>_colour.png.
void WriteTerrainMap(const std::filesystem::path& dir, const std::string& stem,
                     const perception::TerrainMap& m);

}  // namespace lagr::report
