#pragma once
// Registration quality (issue 11 item 2; thesis §4.2, Figs. 4.8-4.10): how well the footprint
// labels of a log's registration (perception/registration.h, human labels) match the lidar
// points' true classes (truth/lidar/stop_NNN.ply). Evaluation of simulated logs only: it reads
// truth/, so it lives in regress/ (evaluation of simulated logs against their truth), outside
// perception's pipeline; `lagrsim registration-quality` and regression suites' registration.*
// metrics use it.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "perception/vision_experiment.h"

namespace lagr::regress {

/// How well the footprint labels of a locale match the lidar points' true classes.
struct RegistrationQuality {
  std::string locale;
  int stops = 0;
  int64_t points = 0;    ///< registered points (patch inside the image)
  int64_t inside = 0;    ///< of those, inside the path
  int64_t labelled = 0;  ///< of those, in a labelled footprint (human labels)
  int64_t agree = 0;     ///< of those, whose footprint label is the point's true class
  /// Of the labelled points, those whose patch centre is painted (labels/<camera>/) and those
  /// whose painted class is the footprint label: what the camera sees there.
  int64_t painted = 0, agree_painted = 0;
  /// Of the labelled points, those whose (x, y) lies in the scene (truth/scenario.yaml rebuilt,
  /// carried into the trial frame by the true start pose) and those whose footprint label is the
  /// scene's class map there (the above-ground region's class where there is one, else the
  /// ground's): what lies under the point, whatever part of the world the ray hit.
  int64_t mapped = 0, agree_map = 0;
  /// confusion[footprint label][true class] of the labelled points.
  std::array<std::array<int64_t, triallog::kNumClasses>, triallog::kNumClasses> confusion{};
  /// confusion_map[footprint label][class map class] of the mapped points.
  std::array<std::array<int64_t, triallog::kNumClasses>, triallog::kNumClasses> confusion_map{};
  double Fraction() const { return labelled ? static_cast<double>(agree) / labelled : 0.0; }
  double PaintedFraction() const {
    return painted ? static_cast<double>(agree_painted) / painted : 0.0;
  }
  double MapFraction() const { return mapped ? static_cast<double>(agree_map) / mapped : 0.0; }
};

/// Compares the human-label registration of `l` (labelling perception::kHumanLabels) with the
/// true class of each point (truth/lidar/stop_NNN.ply: the part the ray hit) and with the scene's
/// class map at the point's (x, y) (truth/scenario.yaml, truth/pose.csv). Throws
/// triallog::TrialLogError naming the file when the log has no truth.
RegistrationQuality MeasureRegistration(const perception::VisionLocale& l);

/// Markdown table of several locales' qualities, with each locale's disagreements.
std::string RegistrationQualityMarkdown(const std::vector<RegistrationQuality>& q);

/// A semantic terrain map written by `experiment all` (report/terrain_map_io.h) against the
/// true classes of the same log's registered lidar points (truth/lidar/), voted into the map's
/// own grid: the cells both have a class for, and those where the classes agree.
struct TerrainMapQuality {
  std::string locale;
  int64_t map_cells = 0;    ///< cells with a predicted class
  int64_t truth_cells = 0;  ///< cells with a true class
  int64_t compared = 0, agree = 0;
  /// confusion[map class][true class] over the compared cells.
  std::array<std::array<int64_t, triallog::kNumClasses>, triallog::kNumClasses> confusion{};
  double Fraction() const { return compared ? static_cast<double>(agree) / compared : 0.0; }
};

/// Reads the map of `map_yaml` (its `image`, `resolution`, `origin`) and compares it with the
/// truth of `l` (registered without predictions, as the map's test locale). Throws
/// std::runtime_error naming the file for a map that cannot be read.
/// The map against the true classes of the log's registered lidar points (truth/lidar/): each
/// cell's true class is the most frequent true class of the points that fall in it.
TerrainMapQuality MeasureTerrainMap(const perception::VisionLocale& l, const std::string& map_yaml);
/// The map against the scene's own class map, the one the masks are painted from: every map
/// cell's centre is carried from the trial frame L to the locale frame W by the true start pose
/// (truth/pose.csv's first sample composed with the inverse of the pose estimate's first) and
/// compared with the scene's class there (the above-ground region's where there is one, else the
/// ground's), the scene rebuilt from truth/scenario.yaml. Cells outside the scene have no truth.
TerrainMapQuality MeasureTerrainMapAgainstScene(const std::string& log_dir,
                                                const std::string& map_yaml);
/// A Markdown line-up of the result and its confusion.
std::string TerrainMapQualityMarkdown(const TerrainMapQuality& q);

}  // namespace lagr::regress
