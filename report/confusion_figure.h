#pragma once
// The confusion matrix as a figure (SPEC.md §10, thesis Tables 5.7, 5.10, 7.14–7.16): columns are
// the actual (human) classes, rows the predicted ones, as the thesis prints them.
#include <opencv2/core.hpp>
#include <string>

#include "perception/metrics.h"

namespace lagr::report {

/// Draws `m` over all seven classes in the thesis's order (grass, grass-leaves, pavement,
/// vegSoft, bramble, bush, treeBig): columns = actual class (with its number of points),
/// rows = predicted class. Each cell prints its count and its column-normalised value
/// N[r][a] = M[r][a] / (column sum of a) and is shaded by N (white 0 to dark blue 1); the
/// columns of absent classes are grey. Below the matrix a "recall" row (per actual class, "NA"
/// when absent); right of it a "norm. precision" column (per predicted class: the precision of
/// the column-normalised matrix, reported for present classes only and "NA" when undefined, see
/// perception/metrics.h); under both a line with the mean recall, the mean normalised precision
/// and "min of min" over the present classes. `title` is printed on top (cut with "..." when too
/// long). Returns a CV_8UC3 (BGR) image whose size does not depend on the data. When `cells` is
/// not null it receives the rectangle of the 7 x 7 cells (row r, column a is the r-th seventh
/// down and the a-th seventh across).
cv::Mat RenderConfusion(const perception::ConfusionMatrix& m, const std::string& title,
                        cv::Rect* cells = nullptr);

/// RenderConfusion written as PNG to `path` (must end in .png) through a temporary file in the
/// same folder renamed into place, so a reader never sees half a file; overwrites. Throws
/// std::runtime_error naming the path when it cannot be written.
void DrawConfusionPng(const perception::ConfusionMatrix& m, const std::string& title,
                      const std::string& path);

}  // namespace lagr::report
