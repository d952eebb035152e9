#include "perception/terrain_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "triallog/camera_io.h"

namespace lagr::perception {

int TerrainMap::Winner(int col, int row) const {
  const auto& v = votes.at(static_cast<size_t>(row) * width + col);
  const auto best = std::max_element(v.begin(), v.end());
  return *best > 0 ? static_cast<int>(best - v.begin()) : -1;
}

bool TerrainMap::CellOf(double x, double y, int* col, int* row) const {
  const double c = std::floor((x - origin_x) / resolution_m);
  const double r = std::floor((y - origin_y) / resolution_m);
  if (c < 0 || r < 0 || c >= width || r >= height) return false;
  *col = static_cast<int>(c);
  *row = static_cast<int>(r);
  return true;
}

namespace {

// The grid covering every registered point of `l`, one cell of margin, origin on a multiple of
// the resolution.
TerrainMap EmptyGrid(const VisionLocale& l, double res) {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& s : l.stops)
    for (const auto& p : s.points) {
      x0 = std::min<double>(x0, p.p_l[0]), x1 = std::max<double>(x1, p.p_l[0]);
      y0 = std::min<double>(y0, p.p_l[1]), y1 = std::max<double>(y1, p.p_l[1]);
    }
  if (!(x0 <= x1))
    throw std::invalid_argument("terrain map: " + l.name + " has no registered point");
  TerrainMap m;
  m.resolution_m = res;
  m.origin_x = (std::floor(x0 / res) - 1) * res;
  m.origin_y = (std::floor(y0 / res) - 1) * res;
  m.width = static_cast<int>(std::floor((x1 - m.origin_x) / res)) + 2;
  m.height = static_cast<int>(std::floor((y1 - m.origin_y) / res)) + 2;
  m.votes.assign(static_cast<size_t>(m.width) * m.height, {});
  return m;
}

}  // namespace

TerrainMap BuildTerrainMap(const VisionLocale& l, const DagClassifier& model,
                           const PatchFeatures& features, double resolution_m, int threads) {
  if (!(resolution_m > 0)) throw std::invalid_argument("terrain map: resolution must be > 0 m");
  TerrainMap m = EmptyGrid(l, resolution_m);
  for (const auto& s : l.stops) {
    if (s.points.empty()) continue;
    const cv::Mat img = triallog::ReadStopImage(l.log, s.stop, l.camera);
    std::vector<cv::Point> centres;
    for (const auto& p : s.points) centres.emplace_back(p.u, p.v);
    const auto pred = model.Predict(features.Compute(img, centres, threads), threads);
    for (size_t i = 0; i < s.points.size(); ++i) {
      int col = 0, row = 0;
      if (m.CellOf(s.points[i].p_l[0], s.points[i].p_l[1], &col, &row))
        ++m.votes[static_cast<size_t>(row) * m.width + col][static_cast<int>(pred[i])];
    }
  }
  return m;
}

}  // namespace lagr::perception
