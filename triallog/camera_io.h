#pragma once
// Reader of a TrialLog's camera products (docs/triallog.md, version 2): the image pair of a stop
// (camera/{left,right}/stop_NNN.png, 8-bit BGR) and its painted class masks
// (labels/{left,right}/stop_NNN.png, every pixel one class colour of terrain_class.h or black
// for no class). The files are those trial.yaml's `extero:` entry names; like the rest of
// triallog/ it depends on nothing of the simulator, so images of a real robot read the same way.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "triallog/trial_log.h"

namespace lagr::triallog {

/// Class index of mask pixels that show no class (sky, backdrop): kNoClassBgr in the PNG.
inline constexpr uint8_t kNoClassIndex = 255;

/// The extero entry of stop `stop`; throws TrialLogError "<dir>/trial.yaml: error: ..." when
/// the log has no such stop in `extero:`.
const ExteroStop& FindExteroStop(const TrialLog& log, int stop);

/// The image of camera `camera` ("left" or "right") at stop `stop`: CV_8UC3, BGR. Throws
/// TrialLogError naming the file when the log has no such image, the file is missing or
/// unreadable, or it is not an 8-bit 3-channel image.
cv::Mat ReadStopImage(const TrialLog& log, int stop, const std::string& camera);

/// The painted class mask of the same image as class indices: CV_8UC1, static_cast<int> of the
/// TerrainClass, kNoClassIndex for no class. Throws TrialLogError naming the file (and the
/// first pixel, "pixel (u, v)") for a missing file, a size other than the image's, or a colour
/// that is no class colour.
cv::Mat ReadStopClassMask(const TrialLog& log, int stop, const std::string& camera);

}  // namespace lagr::triallog
