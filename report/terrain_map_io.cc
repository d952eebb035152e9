#include "report/terrain_map_io.h"

#include <sstream>

#include "core/atomic_file.h"
#include "core/format.h"
#include "triallog/camera_io.h"
#include "triallog/writer.h"

namespace lagr::report {

cv::Mat TerrainMapClassImage(const perception::TerrainMap& m) {
  cv::Mat img(m.height, m.width, CV_8U, cv::Scalar(triallog::kNoClassIndex));
  for (int row = 0; row < m.height; ++row)
    for (int col = 0; col < m.width; ++col) {
      const int w = m.Winner(col, row);
      if (w >= 0) img.at<uint8_t>(m.height - 1 - row, col) = static_cast<uint8_t>(w);
    }
  return img;
}

std::string TerrainMapYaml(const perception::TerrainMap& m, const std::string& image) {
  std::ostringstream o;
  o << "# Semantic terrain map (lagrsim; ROS map_server layout, mode raw: pixel = class index)\n"
    << "image: " << image << "\n"
    << "resolution: " << core::Fixed(m.resolution_m, 4) << "\n"
    << "origin: [" << core::Fixed(m.origin_x, 4) << ", " << core::Fixed(m.origin_y, 4) << ", 0.0]\n"
    << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n"
    << "unknown: " << static_cast<int>(triallog::kNoClassIndex) << "\nclasses:\n";
  for (auto c : triallog::kAllClasses)
    o << "  " << static_cast<int>(c) << ": " << triallog::ClassName(c) << "\n";
  return o.str();
}

void WriteTerrainMap(const std::filesystem::path& dir, const std::string& stem,
                     const perception::TerrainMap& m) {
  const cv::Mat cls = TerrainMapClassImage(m);
  cv::Mat colour(cls.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < cls.rows; ++r)
    for (int c = 0; c < cls.cols; ++c) {
      const uint8_t k = cls.at<uint8_t>(r, c);
      if (k == triallog::kNoClassIndex) continue;
      const auto b = triallog::ClassColorBgr(static_cast<triallog::TerrainClass>(k));
      colour.at<cv::Vec3b>(r, c) = {b[0], b[1], b[2]};
    }
  triallog::WritePng(dir / (stem + "_classes.png"), cls);
  triallog::WritePng(dir / (stem + "_colour.png"), colour);
  core::WriteFileAtomic(dir / (stem + ".yaml"), TerrainMapYaml(m, stem + "_classes.png"));
}

}  // namespace lagr::report
