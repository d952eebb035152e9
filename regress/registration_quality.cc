#include "regress/registration_quality.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "core/format.h"
#include "scenarios/scenario.h"
#include "scenes/scene.h"
#include "triallog/camera_io.h"
#include "triallog/lidar_io.h"
#include "triallog/trial_log.h"

namespace lagr::regress {

using triallog::TerrainClass;

namespace {

// The scene's class map seen from a log's trial frame L: the scene rebuilt from
// truth/scenario.yaml, and X_WL = X_WV(t0) * inverse(X_LV(t0)) in the plane (truth/pose.csv's
// first sample, the pose estimate's first).
class SceneClassMap {
 public:
  explicit SceneClassMap(const std::string& log_dir) {
    const triallog::TrialLog log = triallog::ReadTrialLog(log_dir);
    const auto truth = triallog::ReadTruthPose(log_dir);  // names truth/pose.csv when missing
    scene_ = scenes::BuildScene(scenarios::LoadScenario(log_dir + "/truth/scenario.yaml"));
    const auto& w0 = truth.front();
    const auto& l0 = log.pose.front();
    const double yaw = w0.yaw - l0.yaw;
    c_ = std::cos(yaw), s_ = std::sin(yaw);
    tx_ = w0.x - (c_ * l0.x - s_ * l0.y), ty_ = w0.y - (s_ * l0.x + c_ * l0.y);
    locale_ = log.locale_id;
  }
  /// The class at trial-frame (xl, yl): the above-ground region's where there is one, else the
  /// ground's; -1 outside the scene.
  int ClassAt(double xl, double yl) const {
    const double xw = tx_ + c_ * xl - s_ * yl, yw = ty_ + s_ * xl + c_ * yl;
    const auto& hf = scene_.ground;
    if (!hf.Contains(xw, yw)) return -1;
    scenes::TerrainClass region;
    return static_cast<int>(hf.RegionAt(xw, yw, &region) ? region : hf.GroundAt(xw, yw));
  }
  const std::string& locale() const { return locale_; }

 private:
  scenes::Scene scene_;
  double c_ = 1, s_ = 0, tx_ = 0, ty_ = 0;
  std::string locale_;
};

}  // namespace

RegistrationQuality MeasureRegistration(const perception::VisionLocale& l) {
  RegistrationQuality q;
  q.locale = l.name;
  q.stops = static_cast<int>(l.stops.size());
  const SceneClassMap map(l.log.dir);
  for (size_t si = 0; si < l.stops.size(); ++si) {
    const auto& s = l.stops[si];
    const triallog::LidarCloud cloud = triallog::ReadStopCloud(l.log.dir, s.stop, true);
    for (size_t pi = 0; pi < s.points.size(); ++pi) {
      const auto& p = s.points[pi];
      ++q.points;
      if (!p.inside) continue;
      ++q.inside;
      const int lab = p.labels.empty() ? -1 : p.labels[perception::kHumanLabels];
      if (lab < 0) continue;
      ++q.labelled;
      const int truth = cloud.points.at(p.index).cls;
      ++q.confusion[lab][truth];
      q.agree += lab == truth;
      if (const int under = map.ClassAt(p.p_l[0], p.p_l[1]); under >= 0) {
        ++q.mapped;
        q.agree_map += lab == under;
        ++q.confusion_map[lab][under];
      }
      const uint8_t m = l.painted[si][pi];
      if (m == triallog::kNoClassIndex) continue;
      ++q.painted;
      q.agree_painted += m == lab;
    }
  }
  return q;
}

namespace {

using Confusion = std::array<std::array<int64_t, triallog::kNumClasses>, triallog::kNumClasses>;

std::string Disagreements(const Confusion& c) {
  std::string s;
  for (int a = 0; a < triallog::kNumClasses; ++a)
    for (int b = 0; b < triallog::kNumClasses; ++b)
      if (a != b && c[a][b] > 0) {
        if (!s.empty()) s += ", ";
        s += std::string(triallog::ClassName(static_cast<TerrainClass>(a))) + " -> " +
             std::string(triallog::ClassName(static_cast<TerrainClass>(b))) + ": " +
             std::to_string(c[a][b]);
      }
  return s.empty() ? "none" : s;
}

// "class: agree / labelled" per footprint class.
std::string PerClass(const RegistrationQuality& q) {
  std::string s;
  for (int a = 0; a < triallog::kNumClasses; ++a) {
    int64_t n = 0;
    for (int b = 0; b < triallog::kNumClasses; ++b) n += q.confusion[a][b];
    if (n == 0) continue;
    if (!s.empty()) s += ", ";
    s += std::string(triallog::ClassName(static_cast<TerrainClass>(a))) + " " +
         std::to_string(q.confusion[a][a]) + "/" + std::to_string(n);
  }
  return s.empty() ? "none" : s;
}

}  // namespace

std::string RegistrationQualityMarkdown(const std::vector<RegistrationQuality>& qs) {
  std::ostringstream o;
  o << "| locale | stops | points | inside | labelled | agree | fraction | fraction agreeing with "
       "the painted mask | fraction agreeing with the scene's class map at (x, y) | per footprint "
       "class (agree/labelled) | disagreements (footprint label -> true class: points) | "
       "disagreements with the class map (footprint label -> map class: points) "
       "|\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& q : qs)
    o << "| " << q.locale << " | " << q.stops << " | " << q.points << " | " << q.inside << " | "
      << q.labelled << " | " << q.agree << " | " << core::Fixed(q.Fraction(), 4) << " | "
      << core::Fixed(q.PaintedFraction(), 4) << " (" << q.painted << ") | "
      << core::Fixed(q.MapFraction(), 4) << " (" << q.mapped << ") | " << PerClass(q) << " | "
      << Disagreements(q.confusion) << " | " << Disagreements(q.confusion_map) << " |\n";
  return o.str();
}

namespace {

// Counts one compared cell of a map (predicted index k) against its true class (-1: none).
void CountCell(uint8_t k, int truth, TerrainMapQuality& q) {
  q.map_cells += k != triallog::kNoClassIndex;
  q.truth_cells += truth >= 0;
  if (k == triallog::kNoClassIndex || k >= triallog::kNumClasses || truth < 0) return;
  ++q.compared;
  q.agree += k == truth;
  ++q.confusion[k][truth];
}

struct MapFile {
  double res = 0, x0 = 0, y0 = 0;
  cv::Mat classes;  // CV_8U, row 0 = highest y
};

MapFile ReadMap(const std::string& yaml) {
  MapFile m;
  try {
    const YAML::Node n = YAML::LoadFile(yaml);
    m.res = n["resolution"].as<double>();
    m.x0 = n["origin"][0].as<double>();
    m.y0 = n["origin"][1].as<double>();
    const auto img = std::filesystem::path(yaml).parent_path() / n["image"].as<std::string>();
    m.classes = cv::imread(img.string(), cv::IMREAD_UNCHANGED);
    if (m.classes.empty() || m.classes.type() != CV_8U)
      throw std::runtime_error("image " + img.string() + " is missing or not 8-bit grey");
  } catch (const std::exception& e) {
    throw std::runtime_error(yaml + ": error: not a terrain map: " + e.what());
  }
  if (!(m.res > 0)) throw std::runtime_error(yaml + ": error: resolution must be > 0");
  return m;
}

}  // namespace

TerrainMapQuality MeasureTerrainMap(const perception::VisionLocale& l,
                                    const std::string& map_yaml) {
  const MapFile m = ReadMap(map_yaml);
  const int w = m.classes.cols, h = m.classes.rows;
  std::vector<std::array<int64_t, triallog::kNumClasses>> votes(static_cast<size_t>(w) * h);
  for (const auto& s : l.stops) {
    const triallog::LidarCloud cloud = triallog::ReadStopCloud(l.log.dir, s.stop, true);
    for (const auto& p : s.points) {
      const double c = std::floor((p.p_l[0] - m.x0) / m.res),
                   r = std::floor((p.p_l[1] - m.y0) / m.res);
      if (c < 0 || r < 0 || c >= w || r >= h) continue;
      const int img_row = h - 1 - static_cast<int>(r);
      ++votes[static_cast<size_t>(img_row) * w + static_cast<int>(c)][cloud.points.at(p.index).cls];
    }
  }
  TerrainMapQuality q;
  q.locale = l.name;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const auto& v = votes[static_cast<size_t>(r) * w + c];
      const auto best = std::max_element(v.begin(), v.end());
      const int truth = *best > 0 ? static_cast<int>(best - v.begin()) : -1;
      CountCell(m.classes.at<uint8_t>(r, c), truth, q);
    }
  return q;
}

TerrainMapQuality MeasureTerrainMapAgainstScene(const std::string& log_dir,
                                                const std::string& map_yaml) {
  const MapFile m = ReadMap(map_yaml);
  const SceneClassMap scene(log_dir);
  TerrainMapQuality q;
  q.locale = scene.locale();
  for (int r = 0; r < m.classes.rows; ++r)
    for (int col = 0; col < m.classes.cols; ++col) {
      const double xl = m.x0 + (col + 0.5) * m.res,
                   yl = m.y0 + (m.classes.rows - 1 - r + 0.5) * m.res;
      CountCell(m.classes.at<uint8_t>(r, col), scene.ClassAt(xl, yl), q);
    }
  return q;
}

std::string TerrainMapQualityMarkdown(const TerrainMapQuality& q) {
  std::ostringstream o;
  o << "| locale | map cells | cells with truth | compared | agree | fraction |\n"
       "|---|---|---|---|---|---|\n| "
    << q.locale << " | " << q.map_cells << " | " << q.truth_cells << " | " << q.compared << " | "
    << q.agree << " | " << core::Fixed(q.Fraction(), 4) << " |\n\n"
    << "Cells: map class (rows) against true class (columns).\n\n| map \\ true |";
  for (auto c : triallog::kAllClasses) o << " " << triallog::ClassName(c) << " |";
  o << "\n|---|";
  for (size_t i = 0; i < triallog::kAllClasses.size(); ++i) o << "---|";
  o << "\n";
  for (auto a : triallog::kAllClasses) {
    o << "| " << triallog::ClassName(a) << " |";
    for (auto b : triallog::kAllClasses)
      o << " " << q.confusion[static_cast<int>(a)][static_cast<int>(b)] << " |";
    o << "\n";
  }
  return o.str();
}

}  // namespace lagr::regress
