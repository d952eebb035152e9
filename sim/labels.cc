#include "sim/labels.h"

#include <algorithm>
#include <cmath>

namespace lagr::sim {

std::vector<LabelInterval> MakeHumanLabels(const Timeline& tl, const scenes::Scene& scene,
                                           const scenarios::LabelSpec& spec) {
  std::vector<LabelInterval> out;
  for (const auto& mv : tl.moves) {
    if (mv.to_waypoint < 0) continue;
    if (mv.t_cv_end - mv.t_cv_start < spec.min_moving_s) continue;
    const size_t i0 = static_cast<size_t>(std::llround(mv.t_start / tl.dt));
    const size_t i1 =
        std::min(tl.samples.size(), static_cast<size_t>(std::llround(mv.t_end / tl.dt)) + 1);
    if (i0 >= i1) continue;
    // The person names the strip the robot drives on, as seen from the camera stream: a leaf
    // drift under one wheel or weeds at the bumper do not change the label; an interval whose
    // wheels or casters cross a strip boundary is left out.
    const auto& g = scene.ground;
    const auto strip_at = [&](const GroundContact& c) {
      return static_cast<uint8_t>(g.StripAt(c.x, c.y));
    };
    const uint8_t cls = strip_at(tl.samples[i0].contact[0]);
    bool uniform = true;
    for (size_t i = i0; i < i1 && uniform; ++i)
      for (const auto& c : tl.samples[i].contact) uniform &= strip_at(c) == cls;
    if (!uniform) continue;
    out.push_back({mv.t_cv_start, mv.t_cv_end, static_cast<scenarios::TerrainClass>(cls)});
  }
  if (tl.t_first_contact >= 0) {
    const double t_end = std::max(tl.t_rest, tl.t_first_contact + spec.min_contact_s);
    const double t_max = tl.samples.empty() ? 0.0 : tl.samples.back().t;
    out.push_back({tl.t_first_contact, std::min(t_end, t_max), scene.above_ground});
  }
  std::sort(out.begin(), out.end(),
            [](const LabelInterval& a, const LabelInterval& b) { return a.t_start < b.t_start; });
  return out;
}

}  // namespace lagr::sim
