#include "sim/trial_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace lagr::sim {

TrialSummary Summarize(const Timeline& tl, const scenes::Scene& scene,
                       const std::vector<LabelInterval>& labels) {
  TrialSummary s;
  auto at = [&](double t) -> const StateSample& {
    return tl
        .samples[std::min(tl.samples.size() - 1, static_cast<size_t>(std::llround(t / tl.dt)))];
  };
  s.stops = static_cast<int>(tl.stops.size());
  s.spacing_min_m = 1e9, s.spacing_max_m = -1e9, s.stop_duration_min_s = 1e9;
  for (size_t i = 0; i < tl.stops.size(); ++i) {
    const auto& st = tl.stops[i];
    const auto& a = at(st.t_start);
    s.stop_duration_min_s = std::min(s.stop_duration_min_s, st.t_end - st.t_start);
    if (st.waypoint < static_cast<int>(scene.path.waypoints_x.size()))
      s.stop_error_max_m =
          std::max(s.stop_error_max_m, std::abs(a.x - scene.path.waypoints_x[st.waypoint]));
    if (i > 0) {
      const auto& b = at(tl.stops[i - 1].t_start);
      const double d = std::hypot(a.x - b.x, a.y - b.y);
      s.spacing_min_m = std::min(s.spacing_min_m, d),
      s.spacing_max_m = std::max(s.spacing_max_m, d);
    }
  }
  if (tl.stops.size() < 2) s.spacing_min_m = s.spacing_max_m = 0;
  if (tl.stops.empty()) s.stop_duration_min_s = 0;
  s.cv_speed_min = 1e9, s.cv_speed_max = -1e9;
  s.cv_window_speed_min = 1e9, s.cv_window_speed_max = -1e9;
  for (const auto& m : tl.moves) {
    if (m.t_cv_end <= m.t_cv_start || m.to_waypoint < 0) continue;
    s.cv_time_s += m.t_cv_end - m.t_cv_start;
    for (double t = m.t_cv_start; t <= m.t_cv_end; t += tl.dt) {
      const double v = at(t).v_forward;
      s.cv_speed_min = std::min(s.cv_speed_min, v), s.cv_speed_max = std::max(s.cv_speed_max, v);
    }
    for (double t = m.t_cv_start; t + 0.2 <= m.t_cv_end; t += 0.1) {
      const auto& a = at(t);
      const auto& b = at(t + 0.2);
      const double w = std::hypot(b.x - a.x, b.y - a.y) / 0.2;
      s.cv_window_speed_min = std::min(s.cv_window_speed_min, w);
      s.cv_window_speed_max = std::max(s.cv_window_speed_max, w);
    }
  }
  if (s.cv_time_s == 0) s.cv_speed_min = s.cv_speed_max = 0;
  if (s.cv_window_speed_min > s.cv_window_speed_max)
    s.cv_window_speed_min = s.cv_window_speed_max = 0;
  s.end_reason = tl.end_reason;
  s.final_drive_m = tl.final_drive_m;
  if (tl.t_first_contact >= 0) {
    const auto& a = at(tl.t_first_contact);
    const auto& b = at(tl.t_rest);
    s.contact_to_rest_m = std::hypot(b.x - a.x, b.y - a.y);
  }
  for (const auto& x : tl.samples)
    s.peak_bumper_n = std::max<double>(s.peak_bumper_n, x.bumper_force_n);
  if (!tl.samples.empty()) {
    s.duration_s = tl.samples.back().t + tl.dt;
    const auto& e = tl.samples.back();
    s.final_pose_error_m = std::hypot(e.est_x - e.x, e.est_y - e.y);
  }
  for (const auto& l : labels) s.label_classes.insert(std::string(scenarios::ClassName(l.cls)));
  return s;
}

std::string TrialSummary::Header() {
  return "| trial | stops | stop spacing (m) | stop error max (m) | min stop (s) | cv speed (m/s) "
         "| "
         "cv speed, 0.2 s windows (m/s) | "
         "end | final drive (m) | contact to rest (m) | peak bumper (N) | pose error (m) | "
         "duration (s) | labelled classes |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

std::string TrialSummary::Row(const std::string& name) const {
  std::string cls;
  for (const auto& c : label_classes) cls += (cls.empty() ? "" : ", ") + c;
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "| %s | %d | %.3f-%.3f | %.3f | %.2f | %.3f-%.3f | %.3f-%.3f | %s | %.2f | %.2f | "
                "%.0f | %.3f | "
                "%.1f | %s |\n",
                name.c_str(), stops, spacing_min_m, spacing_max_m, stop_error_max_m,
                stop_duration_min_s, cv_speed_min, cv_speed_max, cv_window_speed_min,
                cv_window_speed_max, end_reason.c_str(), final_drive_m, contact_to_rest_m,
                peak_bumper_n, final_pose_error_m, duration_s, cls.c_str());
  return buf;
}

}  // namespace lagr::sim
