#pragma once
// Figures of the registration (perception/registration.h; thesis Figs.
// 4.8-4.10) and the vision experiments' prediction overlays. Reads the TrialLog only (the
// quality check against truth/ is regress/registration_quality.h).
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "perception/vision_experiment.h"
#include "report/proprio_figures.h"  // WritePng

namespace lagr::report {

/// Thesis Figs. 4.8-4.10 for one stop (slot `slot` of l.stops), side by side: the footprints of
/// the path ahead projected onto the image (outlined in their label's colour, unlabelled ones in
/// white), the inside points in their footprint label's colour, the outside points in red.
/// `labelling`: which label set colours the footprints and points.
cv::Mat DrawRegistration(const perception::VisionLocale& l, int slot, int labelling);

/// The test image of stop slot `slot` of the test locale with every test patch's centre drawn in
/// its predicted class's colour (left) and its painted class's colour (right).
cv::Mat DrawPredictions(const perception::VisionLocale& test, const perception::VisionRun& run,
                        int slot);

}  // namespace lagr::report
