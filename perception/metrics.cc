#include "perception/metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace lagr::perception {
namespace {

using triallog::ClassName;
using triallog::kAllClasses;
using triallog::kNumClasses;
using triallog::TerrainClass;

int Idx(TerrainClass c) {
  const int i = static_cast<int>(c);
  if (i < 0 || i >= kNumClasses)
    throw std::invalid_argument("metrics: invalid terrain class " + std::to_string(i));
  return i;
}

// The tables' numbers: rounded as the thesis prints them, or exact; "NA" for no value.
std::string Fixed(double v, int decimals) { return core::Rounded(v, decimals); }
std::string Fixed(const std::optional<double>& v, int decimals) {
  return v ? Fixed(*v, decimals) : "NA";
}
std::string Full(double v) { return core::Full(v); }
std::string Full(const std::optional<double>& v) { return v ? Full(*v) : "NA"; }

}  // namespace

ConfusionMatrix::ConfusionMatrix(const Counts& predicted_by_actual) : counts_(predicted_by_actual) {
  for (const auto& row : counts_)
    for (int64_t n : row)
      if (n < 0)
        throw std::invalid_argument("metrics: negative count " + std::to_string(n) +
                                    " in a confusion matrix");
}

void ConfusionMatrix::Add(TerrainClass actual, TerrainClass predicted, int64_t n) {
  if (n < 0) throw std::invalid_argument("metrics: cannot add " + std::to_string(n) + " points");
  counts_[Idx(predicted)][Idx(actual)] += n;
}

int64_t ConfusionMatrix::At(TerrainClass predicted, TerrainClass actual) const {
  return counts_[Idx(predicted)][Idx(actual)];
}

int64_t ConfusionMatrix::ActualCount(TerrainClass actual) const {
  const int a = Idx(actual);
  int64_t s = 0;
  for (const auto& row : counts_) s += row[a];
  return s;
}

int64_t ConfusionMatrix::PredictedCount(TerrainClass predicted) const {
  int64_t s = 0;
  for (int64_t n : counts_[Idx(predicted)]) s += n;
  return s;
}

int64_t ConfusionMatrix::Total() const {
  int64_t s = 0;
  for (const auto& row : counts_)
    for (int64_t n : row) s += n;
  return s;
}

std::vector<TerrainClass> ConfusionMatrix::PresentClasses() const {
  std::vector<TerrainClass> out;
  for (TerrainClass c : kAllClasses)
    if (Present(c)) out.push_back(c);
  return out;
}

ConfusionMatrix ConfusionMatrix::WithoutActual(TerrainClass actual) const {
  ConfusionMatrix m = *this;
  const int a = Idx(actual);
  for (auto& row : m.counts_) row[a] = 0;
  return m;
}

std::array<std::array<double, kNumClasses>, kNumClasses> ConfusionMatrix::ColumnNormalised() const {
  std::array<std::array<double, kNumClasses>, kNumClasses> out{};
  for (TerrainClass ca : kAllClasses) {
    const int64_t sum = ActualCount(ca);
    if (sum == 0) continue;
    const int a = Idx(ca);
    for (int r = 0; r < kNumClasses; ++r)
      out[r][a] = static_cast<double>(counts_[r][a]) / static_cast<double>(sum);
  }
  return out;
}

ConfusionMatrix MakeConfusionMatrix(std::span<const TerrainClass> actual,
                                    std::span<const TerrainClass> predicted) {
  if (actual.size() != predicted.size())
    throw std::invalid_argument("metrics: " + std::to_string(actual.size()) +
                                " actual labels but " + std::to_string(predicted.size()) +
                                " predictions");
  ConfusionMatrix m;
  for (size_t i = 0; i < actual.size(); ++i) m.Add(actual[i], predicted[i]);
  return m;
}

const ClassMetrics* Metrics::Find(TerrainClass c) const {
  for (const ClassMetrics& m : classes)
    if (m.cls == c) return &m;
  return nullptr;
}

Metrics ComputeMetrics(const ConfusionMatrix& m) {
  const std::vector<TerrainClass> present = m.PresentClasses();
  if (present.empty())
    throw std::invalid_argument("metrics: the confusion matrix has no data points");
  return ComputeMetrics(m, present);
}

Metrics ComputeMetrics(const ConfusionMatrix& m, std::span<const TerrainClass> evaluated) {
  if (evaluated.empty()) throw std::invalid_argument("metrics: no classes to evaluate");
  std::array<bool, kNumClasses> want{};
  for (TerrainClass c : evaluated) {
    if (!m.Present(c))
      throw std::invalid_argument("metrics: class " + std::string(ClassName(c)) +
                                  " has no data points in the confusion matrix");
    want[Idx(c)] = true;
  }
  const auto norm = m.ColumnNormalised();
  Metrics out;
  for (TerrainClass c : kAllClasses) {
    if (!want[Idx(c)]) continue;
    const int i = Idx(c);
    ClassMetrics cm;
    cm.cls = c;
    cm.actual_count = m.ActualCount(c);
    cm.predicted_count = m.PredictedCount(c);
    const double diag = static_cast<double>(m.At(c, c));
    cm.recall = diag / static_cast<double>(cm.actual_count);
    if (cm.predicted_count > 0) {
      cm.precision = diag / static_cast<double>(cm.predicted_count);
      double row = 0;
      for (int a = 0; a < kNumClasses; ++a) row += norm[i][a];
      cm.normalised_precision =
          norm[i][i] / row;  // row > 0: predicted points lie in present columns
    }
    out.classes.push_back(cm);
  }
  double sum_r = 0, sum_p = 0, sum_np = 0;
  int n_p = 0, n_np = 0;
  out.min_recall = 1;
  for (const ClassMetrics& cm : out.classes) {
    sum_r += cm.recall;
    out.min_recall = std::min(out.min_recall, cm.recall);
    if (cm.precision) {
      sum_p += *cm.precision;
      ++n_p;
    }
    if (cm.normalised_precision) {
      sum_np += *cm.normalised_precision;
      ++n_np;
      out.min_normalised_precision =
          std::min(out.min_normalised_precision.value_or(1.0), *cm.normalised_precision);
    }
  }
  out.mean_recall = sum_r / static_cast<double>(out.classes.size());
  if (n_p) out.mean_precision = sum_p / n_p;
  if (n_np) out.mean_normalised_precision = sum_np / n_np;
  out.min_of_min = std::min(out.min_recall, out.min_normalised_precision.value_or(1.0));
  return out;
}

double MeanOfRounded(std::span<const double> values, int decimals) {
  if (values.empty()) throw std::invalid_argument("metrics: no values to average");
  double s = 0;
  for (double v : values) s += RoundTo(v, decimals);
  return RoundTo(s / static_cast<double>(values.size()), decimals);
}

void WriteConfusionCsv(std::ostream& os, const ConfusionMatrix& m) {
  os << "predicted/actual";
  for (TerrainClass a : kAllClasses) os << ',' << ClassName(a);
  os << '\n';
  for (TerrainClass p : kAllClasses) {
    os << ClassName(p);
    for (TerrainClass a : kAllClasses) os << ',' << m.At(p, a);
    os << '\n';
  }
}

void WriteConfusionMarkdown(std::ostream& os, const ConfusionMatrix& m) {
  os << "| predicted \\ actual |";
  for (TerrainClass a : kAllClasses) os << ' ' << ClassName(a) << " |";
  os << "\n|---|";
  for (int i = 0; i < kNumClasses; ++i) os << "---:|";
  os << '\n';
  for (TerrainClass p : kAllClasses) {
    os << "| " << ClassName(p) << " |";
    for (TerrainClass a : kAllClasses) os << ' ' << m.At(p, a) << " |";
    os << '\n';
  }
}

void WriteMetricsCsv(std::ostream& os, const Metrics& metrics) {
  os << "class,actual_count,predicted_count,recall,precision,normalised_precision\n";
  for (const ClassMetrics& c : metrics.classes)
    os << ClassName(c.cls) << ',' << c.actual_count << ',' << c.predicted_count << ','
       << Full(c.recall) << ',' << Full(c.precision) << ',' << Full(c.normalised_precision) << '\n';
  os << "mean,,," << Full(metrics.mean_recall) << ',' << Full(metrics.mean_precision) << ','
     << Full(metrics.mean_normalised_precision) << '\n';
  os << "min,,," << Full(metrics.min_recall) << ",," << Full(metrics.min_normalised_precision)
     << '\n';
  os << "min_of_min,,," << Full(metrics.min_of_min) << ",,\n";
}

void WriteMetricsMarkdown(std::ostream& os, const Metrics& metrics, const TableOptions& opt) {
  const int d = opt.decimals;
  os << "| class | recall | precision | normalized precision |\n|---|---:|---:|---:|\n";
  std::vector<double> r, p, np;
  for (const ClassMetrics& c : metrics.classes) {
    os << "| " << ClassName(c.cls) << " | " << Fixed(c.recall, d) << " | " << Fixed(c.precision, d)
       << " | " << Fixed(c.normalised_precision, d) << " |\n";
    r.push_back(c.recall);
    if (c.precision) p.push_back(*c.precision);
    if (c.normalised_precision) np.push_back(*c.normalised_precision);
  }
  auto average = [&](const std::vector<double>& v, const std::optional<double>& exact) {
    if (!exact || v.empty()) return std::string("NA");
    return opt.thesis_averages ? Fixed(MeanOfRounded(v, d), d) : Fixed(*exact, d);
  };
  os << "| average | " << average(r, metrics.mean_recall) << " | "
     << average(p, metrics.mean_precision) << " | "
     << average(np, metrics.mean_normalised_precision) << " |\n";
  os << "\nmin of min: " << Fixed(metrics.min_of_min, d) << '\n';
}

}  // namespace lagr::perception
