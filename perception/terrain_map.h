#pragma once
// The semantic terrain map (issue 11 item 5): the class predictions of every registered point of
// every stop (perception/registration.h, inside and outside the path) voted into a grid on the
// floor of the trial frame L. Reads the TrialLog only. Cell (col, row) covers
// [origin_x + col r, origin_x + (col + 1) r) x [origin_y + row r, origin_y + (row + 1) r); row 0
// is the lowest y (ROS map_server's origin is that cell's lower-left corner). Votes are added in
// stop and point order, so the map does not depend on the thread count.
#include <array>
#include <cstdint>
#include <vector>

#include "perception/classifier.h"
#include "perception/patch_features.h"
#include "perception/vision_experiment.h"

namespace lagr::perception {

struct TerrainMap {
  double resolution_m = 0.2;
  double origin_x = 0, origin_y = 0;  ///< lower-left corner of cell (0, 0) in L, m
  int width = 0, height = 0;          ///< cells
  /// votes[row * width + col][class].
  std::vector<std::array<int32_t, triallog::kNumClasses>> votes;
  /// The class with most votes (ties: the lower class index), -1 for a cell without votes.
  int Winner(int col, int row) const;
  /// The cell of (x, y) of L; false outside the grid.
  bool CellOf(double x, double y, int* col, int* row) const;
};

/// Predicts every registered point of `l` with `model` on `features` (camera l.camera) and
/// votes the predictions into a grid of `resolution_m` covering them (one empty cell of margin).
/// Throws std::invalid_argument for resolution_m <= 0 or a locale without registered points.
TerrainMap BuildTerrainMap(const VisionLocale& l, const DagClassifier& model,
                           const PatchFeatures& features, double resolution_m, int threads = 0);

}  // namespace lagr::perception
