#include "report/confusion_figure.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/format.h"
#include "report/proprio_figures.h"

namespace lagr::report {
namespace {

using perception::ConfusionMatrix;
using triallog::kAllClasses;
using triallog::kNumClasses;
using triallog::TerrainClass;

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
const cv::Scalar kPaper(255, 255, 255), kInk(30, 30, 30), kMuted(110, 110, 110),
    kAbsent(228, 228, 228), kLine(170, 170, 170), kSummary(236, 246, 250);
constexpr double kNameScale = 0.5, kCountScale = 0.6, kValueScale = 0.45, kTitleScale = 0.7;

cv::Size TextSize(const std::string& s, double scale, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

// align: 0 left at x, 1 centred on x, 2 right at x; y is the baseline.
void Put(cv::Mat& img, const std::string& s, int x, int y, double scale, int align,
         const cv::Scalar& colour, int thick = 1) {
  const int w = TextSize(s, scale, thick).width;
  const int x0 = align == 0 ? x : align == 1 ? x - w / 2 : x - w;
  cv::putText(img, s, {x0, y}, kFont, scale, colour, thick, cv::LINE_AA);
}

// Text turned 90 degrees counter-clockwise, centred on (cx, cy).
void PutVertical(cv::Mat& img, const std::string& s, int cx, int cy, double scale,
                 const cv::Scalar& colour) {
  const cv::Size sz = TextSize(s, scale);
  cv::Mat t(sz.height + 8, sz.width + 4, CV_8UC3, kPaper);
  cv::putText(t, s, {2, sz.height + 2}, kFont, scale, colour, 1, cv::LINE_AA);
  cv::Mat r;
  cv::rotate(t, r, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int x0 = cx - r.cols / 2, y0 = cy - r.rows / 2;
  if (x0 < 0 || y0 < 0 || x0 + r.cols > img.cols || y0 + r.rows > img.rows) return;
  r.copyTo(img(cv::Rect(x0, y0, r.cols, r.rows)));
}

// Two decimals, rounded as the thesis prints its tables.
std::string Fixed(double v) { return core::Rounded(v, 2); }
std::string Fixed(const std::optional<double>& v) { return v ? Fixed(*v) : "NA"; }

// White at 0 to dark blue at 1 (BGR).
cv::Scalar Shade(double v) {
  v = std::clamp(v, 0.0, 1.0);
  const cv::Scalar hi(120, 50, 10);
  return kPaper * (1 - v) + hi * v;
}

}  // namespace

cv::Mat RenderConfusion(const ConfusionMatrix& m, const std::string& title, cv::Rect* cells) {
  std::vector<std::string> names;
  int name_w = 0;
  for (TerrainClass c : kAllClasses) {
    names.emplace_back(triallog::ClassName(c));
    name_w = std::max(name_w, TextSize(names.back(), kNameScale).width);
  }
  const int cw = std::max(96, name_w + 16);  // cell width
  const int ch = 54;                         // cell height
  const int ew = 118;                        // width of the normalised-precision column
  const int x0 = 34 + name_w + 16;           // left edge of the matrix
  const int y0 = 112;                        // top edge of the matrix
  const int W = x0 + kNumClasses * cw + ew + 20;
  const int H = y0 + (kNumClasses + 1) * ch + 58;
  cv::Mat img(H, W, CV_8UC3, kPaper);

  // Title, cut to the width.
  std::string t = title;
  while (t.size() > 4 && TextSize(t, kTitleScale, 2).width > W - 30)
    t.resize(t.size() - 4), t += "...";
  Put(img, t, W / 2, 30, kTitleScale, 1, kInk, 2);

  const auto norm = m.ColumnNormalised();
  const bool any = m.Total() > 0 && !m.PresentClasses().empty();
  std::optional<perception::Metrics> metrics;
  if (any) metrics = perception::ComputeMetrics(m);

  // Axis labels and class names.
  Put(img, "actual class", x0 + kNumClasses * cw / 2, 58, kNameScale, 1, kMuted);
  PutVertical(img, "predicted class", 16, y0 + kNumClasses * ch / 2, kNameScale, kMuted);
  for (int a = 0; a < kNumClasses; ++a) {
    const int cx = x0 + a * cw + cw / 2;
    const int64_t n = m.ActualCount(kAllClasses[a]);
    Put(img, names[a], cx, 84, kNameScale, 1, n > 0 ? kInk : kMuted);
    Put(img, "n = " + std::to_string(n), cx, 102, kValueScale, 1, kMuted);
  }
  for (int r = 0; r < kNumClasses; ++r)
    Put(img, names[r], x0 - 10, y0 + r * ch + ch / 2 + 5, kNameScale, 2, kInk);
  Put(img, "norm.", x0 + kNumClasses * cw + ew / 2, 84, kNameScale, 1, kInk);
  Put(img, "precision", x0 + kNumClasses * cw + ew / 2, 102, kNameScale, 1, kInk);
  Put(img, "recall", x0 - 10, y0 + kNumClasses * ch + ch / 2 + 5, kNameScale, 2, kInk);

  // Cells.
  for (int r = 0; r < kNumClasses; ++r)
    for (int a = 0; a < kNumClasses; ++a) {
      const cv::Rect cell(x0 + a * cw, y0 + r * ch, cw, ch);
      const bool present = m.Present(kAllClasses[a]);
      const double v = norm[r][a];
      cv::rectangle(img, cell, present ? Shade(v) : kAbsent, cv::FILLED);
      const cv::Scalar ink = present && v > 0.5 ? kPaper : kInk;
      const int64_t count = m.counts()[r][a];
      const int cx = cell.x + cw / 2;
      Put(img, std::to_string(count), cx, cell.y + 24, kCountScale, 1,
          count > 0 || present ? ink : kMuted, count > 0 ? 2 : 1);
      if (present) Put(img, Fixed(v), cx, cell.y + 44, kValueScale, 1, ink);
    }
  // Recall row and normalised-precision column.
  for (int i = 0; i < kNumClasses; ++i) {
    const perception::ClassMetrics* cm = metrics ? metrics->Find(kAllClasses[i]) : nullptr;
    const cv::Rect rec(x0 + i * cw, y0 + kNumClasses * ch, cw, ch);
    cv::rectangle(img, rec, kSummary, cv::FILLED);
    Put(img, cm ? Fixed(cm->recall) : "NA", rec.x + cw / 2, rec.y + ch / 2 + 6, kCountScale, 1,
        cm ? kInk : kMuted, cm ? 2 : 1);
    const cv::Rect pre(x0 + kNumClasses * cw, y0 + i * ch, ew, ch);
    cv::rectangle(img, pre, kSummary, cv::FILLED);
    const bool defined = cm && cm->normalised_precision;
    Put(img, cm ? Fixed(cm->normalised_precision) : "NA", pre.x + ew / 2, pre.y + ch / 2 + 6,
        kCountScale, 1, defined ? kInk : kMuted, defined ? 2 : 1);
  }
  // Grid lines; the diagonal outlined.
  for (int i = 0; i <= kNumClasses + 1; ++i) {
    const int x = x0 + std::min(i, kNumClasses) * cw + (i > kNumClasses ? ew : 0);
    cv::line(img, {x, y0}, {x, y0 + kNumClasses * ch + (i < kNumClasses + 1 ? ch : 0)}, kLine, 1);
    const int y = y0 + i * ch;
    cv::line(img, {x0, y}, {x0 + kNumClasses * cw + (i <= kNumClasses ? ew : 0), y}, kLine, 1);
  }
  for (int i = 0; i < kNumClasses; ++i)
    if (m.Present(kAllClasses[i]))
      cv::rectangle(img, cv::Rect(x0 + i * cw, y0 + i * ch, cw, ch) + cv::Size(1, 1), kInk, 2);

  // Summary over the present classes.
  std::string sum = "no data points";
  if (metrics) {
    sum = "over the " + std::to_string(metrics->classes.size()) + " present classes: mean recall " +
          Fixed(metrics->mean_recall) + ", mean norm. precision " +
          Fixed(metrics->mean_normalised_precision) + ", min of min " + Fixed(metrics->min_of_min) +
          "   (" + std::to_string(m.Total()) + " points)";
  }
  Put(img, sum, x0, H - 24, kValueScale, 0, kInk);
  if (cells) *cells = cv::Rect(x0, y0, kNumClasses * cw, kNumClasses * ch);
  return img;
}

void DrawConfusionPng(const ConfusionMatrix& m, const std::string& title, const std::string& path) {
  WritePng(RenderConfusion(m, title), path);
}

}  // namespace lagr::report
