#include "report/registration_figures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "triallog/camera_io.h"

namespace lagr::report {

using perception::VisionLocale;
using triallog::TerrainClass;

namespace {

cv::Scalar ColourOf(int cls) {
  if (cls < 0) return cv::Scalar(255, 255, 255);
  const auto c = triallog::ClassColorBgr(static_cast<TerrainClass>(cls));
  return cv::Scalar(c[0], c[1], c[2]);
}

void Caption(cv::Mat& img, const std::string& text) {
  cv::rectangle(img, cv::Rect(0, 0, img.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(img, text, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
}

// A class-colour legend along the bottom of `img`.
void Legend(cv::Mat& img) {
  int x = 6;
  const int y = img.rows - 8;
  cv::rectangle(img, cv::Rect(0, img.rows - 22, img.cols, 22), cv::Scalar(0, 0, 0), cv::FILLED);
  for (auto c : triallog::kAllClasses) {
    cv::rectangle(img, cv::Rect(x, y - 10, 10, 10), ColourOf(static_cast<int>(c)), cv::FILLED);
    const std::string n(triallog::ClassName(c));
    cv::putText(img, n, cv::Point(x + 13, y), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    x += 18 + 8 * static_cast<int>(n.size());
  }
}

// The outline of footprint `f` on the ground (z = 0 of V at `pose`), each edge sampled so
// that the parts outside the camera's view (where the distortion model is meaningless) are
// left out.
void DrawFootprint(cv::Mat& img, const triallog::CameraCalibration& cam,
                   const perception::Pose2& pose, const perception::Footprint& f,
                   const cv::Scalar& colour) {
  constexpr int kSteps = 24;
  const auto k = f.Corners();
  const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  for (int e = 0; e < 4; ++e) {
    const auto& a = k[e];
    const auto& b = k[(e + 1) % 4];
    std::optional<cv::Point> prev;
    for (int i = 0; i <= kSteps; ++i) {
      const double t = static_cast<double>(i) / kSteps;
      const double dx = a[0] + t * (b[0] - a[0]) - pose.x, dy = a[1] + t * (b[1] - a[1]) - pose.y;
      const triallog::Vec3 pv = {c * dx + sn * dy, -sn * dx + c * dy, 0.0};
      const triallog::Vec3 pc = cam.CameraFromVehicle(pv);
      std::optional<cv::Point> cur;
      if (pc[2] > 0.05) {
        const double u0 = cam.fx * pc[0] / pc[2] + cam.cx, v0 = cam.fy * pc[1] / pc[2] + cam.cy;
        double u = 0, v = 0;
        if (u0 > -0.25 * cam.width && u0 < 1.25 * cam.width && v0 > -0.25 * cam.height &&
            v0 < 1.25 * cam.height && cam.Project(pv, &u, &v))
          cur = cv::Point(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
      }
      if (prev && cur) cv::line(img, *prev, *cur, colour, 1, cv::LINE_AA);
      prev = cur;
    }
  }
}

}  // namespace

cv::Mat DrawRegistration(const VisionLocale& l, int slot, int labelling) {
  const perception::StopRegistration& s = l.stops.at(slot);
  const cv::Mat img = triallog::ReadStopImage(l.log, s.stop, l.camera);
  const auto cams = perception::LogCalibration(l.log);
  const auto& cam = triallog::FindCamera(cams, l.camera);
  double t_end = s.t_image_s;
  for (const auto& st : l.log.stops)
    if (st.index == s.stop) t_end = st.t_end;
  cv::Mat feet = img.clone(), in = img.clone(), out = img.clone();
  // Footprints of the path ahead: unlabelled path windows in white, labelled in their class.
  auto draw = [&](const std::vector<perception::Footprint>& fs, bool labelled) {
    for (const auto& f : fs) {
      if (f.t0_s < t_end || f.length_m <= 0) continue;
      if (labelled && !f.cls) continue;
      DrawFootprint(feet, cam, s.pose, f, ColourOf(labelled ? static_cast<int>(*f.cls) : -1));
    }
  };
  draw(l.path, false);
  if (labelling < static_cast<int>(l.labellings.size())) draw(l.labellings[labelling], true);
  for (const auto& p : s.points) {
    const cv::Point q(p.u, p.v);
    if (p.inside) {
      const int lab = labelling < static_cast<int>(p.labels.size()) ? p.labels[labelling] : -1;
      cv::circle(in, q, 1, ColourOf(lab), cv::FILLED);
    } else {
      cv::circle(out, q, 1, cv::Scalar(0, 0, 255), cv::FILLED);
    }
  }
  const std::string which = labelling == perception::kHumanLabels ? "human" : "proprio";
  Caption(feet, l.name + " stop " + std::to_string(s.stop) + ": footprints (" + which + ")");
  Caption(in, "inside the path: " + std::to_string(s.Inside()) + " points, " + which + " labels");
  Caption(out, "outside the path: " + std::to_string(s.points.size() - s.Inside()) + " points");
  Legend(in);
  cv::Mat all;
  cv::hconcat(std::vector<cv::Mat>{feet, in, out}, all);
  return all;
}

cv::Mat DrawPredictions(const VisionLocale& test, const perception::VisionRun& run, int slot) {
  const perception::StopRegistration& s = test.stops.at(slot);
  const cv::Mat img = triallog::ReadStopImage(test.log, s.stop, test.camera);
  cv::Mat pred = img.clone(), truth = img.clone();
  int n = 0;
  for (size_t i = 0; i < run.test.size(); ++i) {
    if (run.test[i].stop != slot) continue;
    const auto& p = s.points[run.test[i].point];
    cv::circle(pred, cv::Point(p.u, p.v), 1, ColourOf(static_cast<int>(run.predictions[i])),
               cv::FILLED);
    cv::circle(truth, cv::Point(p.u, p.v), 1, ColourOf(static_cast<int>(run.test[i].cls)),
               cv::FILLED);
    ++n;
  }
  Caption(pred, run.title + ": " + test.name + " stop " + std::to_string(s.stop) + ", " +
                    std::to_string(n) + " test patches, predicted");
  Caption(truth, "painted label");
  Legend(pred);
  cv::Mat all;
  cv::hconcat(std::vector<cv::Mat>{pred, truth}, all);
  return all;
}

}  // namespace lagr::report
