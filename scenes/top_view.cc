#include "scenes/top_view.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace lagr::scenes {

cv::Mat DrawTopView(const Scene& scene, double ppm, const std::vector<TopViewTrack>& tracks) {
  const HeightField& g = scene.ground;
  const int legend_h = 28;
  const int w = static_cast<int>(std::ceil((g.x1() - g.x0) * ppm)) + 1;
  const int h = static_cast<int>(std::ceil((g.y1() - g.y0) * ppm)) + 1;
  cv::Mat img(h + legend_h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround((x - g.x0) * ppm)),
                     static_cast<int>(std::lround((g.y1() - y) * ppm)));
  };
  // Ground classes shaded by height so the roughness and undulation are visible.
  double zmin = 1e9, zmax = -1e9;
  for (float z : g.z) zmin = std::min<double>(zmin, z), zmax = std::max<double>(zmax, z);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const double x = g.x0 + c / ppm, y = g.y1() - r / ppm;
      TerrainClass cls = g.GroundAt(x, y);
      TerrainClass reg;
      const bool has_region = g.RegionAt(x, y, &reg);
      auto col = ClassColorBgr(has_region ? reg : cls);
      const double shade = 0.8 + 0.4 * (g.Height(x, y) - zmin) / std::max(1e-6, zmax - zmin);
      for (int k = 0; k < 3; ++k)
        img.at<cv::Vec3b>(r, c)[k] =
            cv::saturate_cast<uint8_t>(col[k] * (has_region ? 0.85 : shade));
    }
  for (const auto& st : scene.stems) {
    auto col = ClassColorBgr(st.cls);
    cv::line(img, px(st.base[0], st.base[1]), px(st.tip[0], st.tip[1]),
             cv::Scalar(col[0] * 0.5, col[1] * 0.5, col[2] * 0.5), 1, cv::LINE_AA);
  }
  for (const auto& b : scene.bushes) {
    auto col = ClassColorBgr(TerrainClass::kBush);
    cv::circle(img, px(b.base[0], b.base[1]), static_cast<int>(b.radius * ppm),
               cv::Scalar(col[0], col[1], col[2]), cv::FILLED, cv::LINE_AA);
    cv::circle(img, px(b.base[0], b.base[1]), static_cast<int>(b.core_radius * ppm),
               cv::Scalar(0, 50, 0), 1, cv::LINE_AA);
  }
  for (const auto& t : scene.trees) {
    cv::circle(img, px(t.canopy.center[0], t.canopy.center[1]),
               static_cast<int>(t.canopy.radii[0] * ppm), cv::Scalar(30, 110, 30), 1, cv::LINE_AA);
    auto col = ClassColorBgr(TerrainClass::kTreeBig);
    cv::circle(img, px(t.base[0], t.base[1]), std::max(2, static_cast<int>(t.trunk_radius * ppm)),
               cv::Scalar(col[0], col[1], col[2]), cv::FILLED, cv::LINE_AA);
  }
  cv::line(img, px(0, 0), px(scene.path.length_m, 0), cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (double wx : scene.path.waypoints_x)
    cv::circle(img, px(wx, 0), 4, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  cv::drawMarker(img, px(0, 0), cv::Scalar(0, 0, 0), cv::MARKER_TRIANGLE_UP, 10, 2);
  for (const auto& tr : tracks)
    for (size_t i = 1; i < tr.points.size(); ++i)
      cv::line(img, px(tr.points[i - 1][0], tr.points[i - 1][1]),
               px(tr.points[i][0], tr.points[i][1]), tr.color, 1, cv::LINE_AA);
  // Legend and scale bar.
  int x = 6;
  for (auto c : scenarios::kAllClasses) {
    auto col = ClassColorBgr(c);
    cv::rectangle(img, cv::Rect(x, h + 8, 12, 12), cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
    const std::string name(scenarios::ClassName(c));
    cv::putText(img, name, cv::Point(x + 15, h + 19), cv::FONT_HERSHEY_SIMPLEX, 0.38,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    x += 22 + static_cast<int>(name.size()) * 7;
  }
  const int bar = static_cast<int>(5 * ppm);
  cv::line(img, cv::Point(w - bar - 8, h + 14), cv::Point(w - 8, h + 14), cv::Scalar(0, 0, 0), 2);
  cv::putText(img, "5 m", cv::Point(w - bar - 8, h + 26), cv::FONT_HERSHEY_SIMPLEX, 0.35,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return img;
}

}  // namespace lagr::scenes
