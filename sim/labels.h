#pragma once
// The "human" time labels of a trial (labels/intervals.csv), marked as a person would
// (thesis §3.4): each moving interval wholly on one ground strip is labelled with the strip's
// class over its constant-velocity part, whatever patches of other ground or short growth lie
// in it (the person labels the site, the world holds the confusion); moving intervals that
// cross a strip boundary are left out;
// the interaction with the above-ground class is one sequence from first contact until the
// robot is at rest. The person's knowledge of which class the robot was on comes from the
// simulator's truth, as the real person's came from the camera stream.
#include <vector>

#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "sim/timeline.h"

namespace lagr::sim {

struct LabelInterval {
  double t_start = 0, t_end = 0;
  scenarios::TerrainClass cls = scenarios::TerrainClass::kGrass;
};

/// Labels in time order, marked as `spec` says.
std::vector<LabelInterval> MakeHumanLabels(const Timeline& tl, const scenes::Scene& scene,
                                           const scenarios::LabelSpec& spec);

}  // namespace lagr::sim
