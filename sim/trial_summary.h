#pragma once
// Measurements of a simulated trial against the procedure (SPEC.md §3), from the truth.
#include <set>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "sim/labels.h"
#include "sim/timeline.h"

namespace lagr::sim {

struct TrialSummary {
  int stops = 0;
  double spacing_min_m = 0, spacing_max_m = 0;  ///< true distance between consecutive stops
  double stop_error_max_m = 0;                  ///< max |true stop x - waypoint x|
  double stop_duration_min_s = 0;
  double cv_speed_min = 0, cv_speed_max = 0;  ///< true speed in constant-velocity parts
                                              ///< of the moves between waypoints
  double cv_window_speed_min = 0, cv_window_speed_max = 0;  ///< true distance / time over
                                                            ///< 0.2 s windows in those parts
  double cv_time_s = 0;                                     ///< total constant-velocity time
  std::string end_reason;
  double final_drive_m = 0;      ///< true distance driven after the final waypoint
  double contact_to_rest_m = 0;  ///< true distance from first above-ground contact to rest
  double peak_bumper_n = 0;
  double duration_s = 0;
  double final_pose_error_m = 0;  ///< |estimate - truth| at the end
  std::set<std::string> label_classes;
  std::string Row(const std::string& name) const;  ///< one Markdown table row
  static std::string Header();
};

TrialSummary Summarize(const Timeline& tl, const scenes::Scene& scene,
                       const std::vector<LabelInterval>& labels);

}  // namespace lagr::sim
