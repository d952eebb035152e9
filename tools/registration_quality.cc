#include "tools/registration_quality.h"

#include <sstream>

#include "core/format.h"
#include "triallog/camera_io.h"
#include "triallog/lidar_io.h"

namespace lagr::tools {

using triallog::TerrainClass;

RegistrationQuality MeasureRegistration(const perception::VisionLocale& l) {
  RegistrationQuality q;
  q.locale = l.name;
  q.stops = static_cast<int>(l.stops.size());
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
      const uint8_t m = l.painted[si][pi];
      if (m == triallog::kNoClassIndex) continue;
      ++q.painted;
      q.agree_painted += m == lab;
    }
  }
  return q;
}

namespace {

std::string Disagreements(const RegistrationQuality& q) {
  std::string s;
  for (int a = 0; a < triallog::kNumClasses; ++a)
    for (int b = 0; b < triallog::kNumClasses; ++b)
      if (a != b && q.confusion[a][b] > 0) {
        if (!s.empty()) s += ", ";
        s += std::string(triallog::ClassName(static_cast<TerrainClass>(a))) + " -> " +
             std::string(triallog::ClassName(static_cast<TerrainClass>(b))) + ": " +
             std::to_string(q.confusion[a][b]);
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
       "the painted mask | per footprint class (agree/labelled) | disagreements (footprint label "
       "-> true class: points) "
       "|\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& q : qs)
    o << "| " << q.locale << " | " << q.stops << " | " << q.points << " | " << q.inside << " | "
      << q.labelled << " | " << q.agree << " | " << core::Fixed(q.Fraction(), 4) << " | "
      << core::Fixed(q.PaintedFraction(), 4) << " (" << q.painted << ") | " << PerClass(q) << " | "
      << Disagreements(q) << " |\n";
  return o.str();
}

}  // namespace lagr::tools
