#pragma once
// The mode filter of thesis §5.5: a window five predictions long slides over each time sequence
// of window predictions, and the prediction at its centre is relabelled by the window's vote.
#include <vector>

#include "triallog/terrain_class.h"

namespace lagr::perception {

/// Smooths one time sequence of predictions (consecutive windows of one trial). `width` must be
/// odd and >= 1 (the thesis uses 5). Near the ends the window is truncated to the predictions
/// that exist. Ties: the centre's own label wins if it is among the most voted; otherwise the
/// tied label that occurs first in the window. Throws std::invalid_argument for an even width.
std::vector<triallog::TerrainClass> ModeFilter(
    const std::vector<triallog::TerrainClass>& predictions, int width = 5);

}  // namespace lagr::perception
