#pragma once
// A top view of a scene for people to look at: class map, objects, path, waypoints and
// optional trajectories.
#include <opencv2/core.hpp>

#include <vector>

#include "scenes/scene.h"

namespace lagr::scenes {

/// A polyline in W (x, y pairs, m) drawn over the map in a BGR colour.
struct TopViewTrack {
  std::vector<std::array<double, 2>> points;
  cv::Scalar color;
};

/// Renders the scene at `px_per_m` pixels per metre, x to the right and y up, with a legend.
cv::Mat DrawTopView(const Scene& scene, double px_per_m,
                    const std::vector<TopViewTrack>& tracks = {});

}  // namespace lagr::scenes
