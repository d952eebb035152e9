#pragma once
// Evaluation metrics of the thesis (SPEC.md §10, thesis §5.6.1): confusion matrix, recall,
// precision, normalised precision, their averages and the sensor-selection score "min of min";
// CSV and Markdown writers.
//
// How the thesis computes its tables (checked against Tables 5.8, 5.11, 5.16, 5.17, 7.14–7.16,
// see tests/perception/metrics_test.cc):
// - the confusion matrix has one column per actual (human) class and one row per predicted
//   class, over all seven classes; a class is *present* when its column is non-zero;
// - recall of class c = M[c][c] / (column sum of c);
// - precision of c = M[c][c] / (row sum of c);
// - normalised precision of c = precision of c in the column-normalised matrix
//   N[r][a] = M[r][a] / (column sum of a) (absent columns are all zero in N);
// - metrics are reported only for the evaluated classes, by default the present ones: for an
//   absent class recall is undefined, and the thesis does not report precision for it either
//   ("we cannot compute a precision or normalized precision value for it", §5.6.2), even when it
//   is predicted (Table 5.7's vegSoft row);
// - a present class that is never predicted has recall 0 and an undefined (nullopt) precision
//   and normalised precision; averages and minima of precisions skip undefined values, so
//   "min of min" is then 0 through the recall. (The thesis never prints such a case; in
//   Tables 7.14–7.16 it evaluates only the classes present inside the robot's path, although the
//   test data also holds treeBig, which is never predicted: use the overload with an explicit
//   class list for that.)
// - the averages printed in the thesis are the means of the per-class values *as printed*
//   (rounded to two decimals), then rounded: Table 7.14's vision-floor average recall is 0.56 =
//   round((0.55 + 0.76 + 0.36) / 3), whereas the exact mean (0.5539) prints 0.55. Every other
//   printed average agrees with both. Metrics holds exact means; TableOptions selects the
//   thesis's convention for printing.
#include <array>
#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

#include "core/format.h"
#include "triallog/terrain_class.h"

namespace lagr::perception {

/// Counts of data points by predicted class (row) and actual class (column), over the seven
/// classes of triallog/terrain_class.h in their enum order (the thesis's table order: grass,
/// grass-leaves, pavement, vegSoft, bramble, bush, treeBig).
class ConfusionMatrix {
 public:
  /// counts[predicted][actual], indexed by static_cast<int>(TerrainClass).
  using Counts = std::array<std::array<int64_t, triallog::kNumClasses>, triallog::kNumClasses>;

  /// All zero.
  ConfusionMatrix() = default;
  /// From a table as printed in the thesis: rows = predicted, columns = actual. Throws
  /// std::invalid_argument for a negative count.
  explicit ConfusionMatrix(const Counts& predicted_by_actual);

  /// Adds n >= 0 data points of class `actual` predicted as `predicted`. Throws
  /// std::invalid_argument for n < 0.
  void Add(triallog::TerrainClass actual, triallog::TerrainClass predicted, int64_t n = 1);
  /// The count of points of class `actual` predicted as `predicted`.
  int64_t At(triallog::TerrainClass predicted, triallog::TerrainClass actual) const;
  /// Column sum: the number of points whose actual class is `actual`.
  int64_t ActualCount(triallog::TerrainClass actual) const;
  /// Row sum: the number of points predicted as `predicted`.
  int64_t PredictedCount(triallog::TerrainClass predicted) const;
  /// The number of points.
  int64_t Total() const;
  /// True when some point's actual class is `actual` (a non-zero column).
  bool Present(triallog::TerrainClass actual) const { return ActualCount(actual) > 0; }
  /// The present classes in enum order.
  std::vector<triallog::TerrainClass> PresentClasses() const;
  /// A copy with the column of `actual` zeroed, i.e. its points ignored (Table 7.16 "without
  /// tree").
  ConfusionMatrix WithoutActual(triallog::TerrainClass actual) const;
  /// The column-normalised matrix [predicted][actual]: each present column divided by its sum
  /// (sums to 1); absent columns are zero.
  std::array<std::array<double, triallog::kNumClasses>, triallog::kNumClasses> ColumnNormalised()
      const;
  /// The counts [predicted][actual].
  const Counts& counts() const { return counts_; }

  bool operator==(const ConfusionMatrix&) const = default;

 private:
  Counts counts_{};
};

/// Tallies paired labels. Throws std::invalid_argument when the sizes differ.
ConfusionMatrix MakeConfusionMatrix(std::span<const triallog::TerrainClass> actual,
                                    std::span<const triallog::TerrainClass> predicted);

/// The metrics of one evaluated class. Rates are fractions in [0, 1].
struct ClassMetrics {
  triallog::TerrainClass cls{};
  int64_t actual_count = 0;                    ///< column sum (> 0: evaluated classes are present)
  int64_t predicted_count = 0;                 ///< row sum
  double recall = 0;                           ///< M[c][c] / column sum
  std::optional<double> precision;             ///< M[c][c] / row sum; nullopt: never predicted
  std::optional<double> normalised_precision;  ///< precision in the column-normalised matrix
};

/// Per-class metrics and their summaries over the evaluated classes.
struct Metrics {
  std::vector<ClassMetrics> classes;  ///< the evaluated classes, in enum order
  double mean_recall = 0;             ///< exact mean over the evaluated classes
  /// Exact means over the evaluated classes whose value is defined; nullopt when none is.
  std::optional<double> mean_precision, mean_normalised_precision;
  double min_recall = 0;                           ///< minimum over the evaluated classes
  std::optional<double> min_normalised_precision;  ///< minimum over the defined values
  /// "min of min" (§5.6.1, Table 5.9): min(min_recall, min_normalised_precision), the latter
  /// left out when undefined.
  double min_of_min = 0;

  /// The metrics of class c, or nullptr when c was not evaluated.
  const ClassMetrics* Find(triallog::TerrainClass c) const;
};

/// Metrics over the classes present in `m` (SPEC.md §10). Throws std::invalid_argument when
/// no class is present.
Metrics ComputeMetrics(const ConfusionMatrix& m);
/// Metrics over the given classes (duplicates ignored; reported in enum order), e.g. the three
/// classes of Tables 7.14–7.16. The normalisation still uses every present column. Throws
/// std::invalid_argument when the list is empty or names a class absent from `m`.
Metrics ComputeMetrics(const ConfusionMatrix& m, std::span<const triallog::TerrainClass> evaluated);

/// v rounded half away from zero to `decimals` decimal places (the tables' rounding): core's, so
/// a binary value just below a printed half (0.885 stored as 0.88499999...) rounds up.
using core::RoundTo;
/// The thesis's printed average: round(mean of RoundTo(v_i, decimals)). Throws
/// std::invalid_argument for no values.
double MeanOfRounded(std::span<const double> values, int decimals = 2);

/// How the Markdown metrics table is printed.
struct TableOptions {
  int decimals = 2;  ///< decimal places of rates (the thesis prints 2)
  /// Print the average row as the thesis does (MeanOfRounded of the printed per-class values)
  /// instead of the exact mean rounded.
  bool thesis_averages = false;
};

/// CSV of the counts: header "predicted/actual,grass,grass-leaves,...,treeBig", then one row
/// per predicted class "grass,46,0,..." (all seven rows and columns, thesis order).
void WriteConfusionCsv(std::ostream& os, const ConfusionMatrix& m);
/// The same as a Markdown table (first column: predicted class; header: actual class).
void WriteConfusionMarkdown(std::ostream& os, const ConfusionMatrix& m);
/// CSV of the metrics at full precision (17 significant digits): header
/// "class,actual_count,predicted_count,recall,precision,normalised_precision", one row per
/// evaluated class, then "mean,,,..." (exact means) and "min,,,<min recall>,,<min normalised
/// precision>", and "min_of_min,,,<value>,,". Undefined values are written "NA".
void WriteMetricsCsv(std::ostream& os, const Metrics& metrics);
/// Markdown table "| class | recall | precision | normalized precision |" (Tables 5.8, 5.11 add
/// the precision column) with one row per evaluated class and an "average" row, followed by a
/// line "min of min: 0.36". Undefined values print "NA".
void WriteMetricsMarkdown(std::ostream& os, const Metrics& metrics, const TableOptions& opt = {});

}  // namespace lagr::perception
