#include "perception/cross_validation.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/format.h"
#include "core/rng.h"
#include "perception/mode_filter.h"

namespace lagr::perception {

using triallog::TerrainClass;

std::string_view CvProtocolName(CvProtocol p) {
  switch (p) {
    case CvProtocol::kTrainTest:
      return "train-test";
    case CvProtocol::kStratifiedWindows:
      return "stratified-windows";
    case CvProtocol::kGroupedLocales:
      return "grouped-locales";
  }
  return "?";
}

std::optional<CvProtocol> ParseCvProtocol(std::string_view name) {
  for (CvProtocol p :
       {CvProtocol::kTrainTest, CvProtocol::kStratifiedWindows, CvProtocol::kGroupedLocales})
    if (CvProtocolName(p) == name) return p;
  return std::nullopt;
}

namespace {

// Fisher-Yates with the project's seeded stream.
void Shuffle(std::vector<int>& v, core::Rng& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.Below(i)]);
}

// Deals the members of each class (shuffled) to k folds round-robin, continuing across classes.
std::vector<int> Deal(std::array<std::vector<int>, triallog::kNumClasses> by_class, size_t n, int k,
                      uint64_t seed, const char* stream) {
  std::vector<int> fold(n, 0);
  int next = 0;
  for (int c = 0; c < triallog::kNumClasses; ++c) {
    core::Rng rng(seed, stream, static_cast<uint64_t>(c));
    Shuffle(by_class[static_cast<size_t>(c)], rng);
    for (int m : by_class[static_cast<size_t>(c)]) {
      fold[static_cast<size_t>(m)] = next;
      next = (next + 1) % k;
    }
  }
  return fold;
}

}  // namespace

std::vector<int> AssignFolds(const std::vector<PoolWindow>& pool, int num_locales,
                             CvProtocol protocol, int k, uint64_t seed) {
  if (k < 2) throw std::invalid_argument("cross-validation: folds must be at least 2");
  std::array<std::vector<int>, triallog::kNumClasses> by_class;
  if (protocol == CvProtocol::kStratifiedWindows) {
    if (pool.size() < static_cast<size_t>(k))
      throw std::invalid_argument("cross-validation: " + std::to_string(pool.size()) +
                                  " windows for " + std::to_string(k) + " folds");
    for (size_t i = 0; i < pool.size(); ++i)
      by_class[static_cast<size_t>(pool[i].cls)].push_back(static_cast<int>(i));
    return Deal(by_class, pool.size(), k, seed, "perception.cv.windows");
  }
  if (protocol != CvProtocol::kGroupedLocales)
    throw std::invalid_argument("cross-validation: protocol train-test has no folds");
  std::vector<std::array<int64_t, triallog::kNumClasses>> counts(static_cast<size_t>(num_locales));
  for (const PoolWindow& w : pool)
    ++counts[static_cast<size_t>(w.locale)][static_cast<size_t>(w.cls)];
  int used = 0;
  for (int l = 0; l < num_locales; ++l) {
    const auto& c = counts[static_cast<size_t>(l)];
    const auto top = std::max_element(c.begin(), c.end()) - c.begin();
    if (c[static_cast<size_t>(top)] == 0) continue;  // no labelled window: never tested
    by_class[static_cast<size_t>(top)].push_back(l);
    ++used;
  }
  if (used < k)
    throw std::invalid_argument("cross-validation: " + std::to_string(used) +
                                " locales with labelled windows for " + std::to_string(k) +
                                " folds (grouped-locales needs at least one per fold)");
  const std::vector<int> locale_fold =
      Deal(by_class, static_cast<size_t>(num_locales), k, seed, "perception.cv.locales");
  std::vector<int> fold(pool.size());
  for (size_t i = 0; i < pool.size(); ++i)
    fold[i] = locale_fold[static_cast<size_t>(pool[i].locale)];
  return fold;
}

namespace {

struct Pooled {
  std::vector<Points> points;              // per locale, MakeLabelledPoints
  std::vector<std::vector<int>> sequence;  // per locale, per labelled window
  std::vector<std::vector<int>> fold;      // per locale, per labelled window
};

Pooled Pool(const std::vector<const LocaleData*>& locales, const RunSpec& spec, FeatureSet set,
            SensorCombination comb, CvProtocol protocol, int k, uint64_t seed) {
  Pooled p;
  std::vector<PoolWindow> pool;
  for (size_t l = 0; l < locales.size(); ++l) {
    const Dataset d = locales[l]->cache->Get(spec.sensors, spec.window_s, set);
    p.points.push_back(MakeLabelledPoints(d, comb));
    std::vector<int> seq;
    for (size_t w = 0; w < d.windows->labelled.size(); ++w) {
      const LabelledWindow& lw = d.windows->labelled[w];
      seq.push_back(lw.sequence);
      pool.push_back({static_cast<int>(l), static_cast<int>(w), lw.sequence, lw.cls});
    }
    p.sequence.push_back(std::move(seq));
  }
  const std::vector<int> fold =
      AssignFolds(pool, static_cast<int>(locales.size()), protocol, k, seed);
  p.fold.resize(locales.size());
  for (size_t l = 0; l < locales.size(); ++l) p.fold[l].resize(p.sequence[l].size());
  for (size_t i = 0; i < pool.size(); ++i)
    p.fold[static_cast<size_t>(pool[i].locale)][static_cast<size_t>(pool[i].window)] = fold[i];
  return p;
}

// One fold: train on the other folds' points, predict this fold's, mode-filter each
// (locale, labelled sequence, sensor stream) in time order.
CvFold RunFold(const Pooled& p, const std::vector<const LocaleData*>& locales, int f,
               const TrainOptions& opt, int mode_filter) {
  LabelledPoints train;
  std::vector<std::vector<double>> test_x;
  std::vector<TerrainClass> test_y;
  std::map<std::tuple<size_t, int, int>, std::vector<size_t>> streams;
  CvFold r;
  for (size_t l = 0; l < p.points.size(); ++l) {
    const Points& pts = p.points[l];
    bool tested = false;
    int last_window = -1, stream = 0;
    for (size_t i = 0; i < pts.x.size(); ++i) {
      const auto w = static_cast<size_t>(pts.window[i]);
      stream = pts.window[i] == last_window ? stream + 1 : 0;
      last_window = pts.window[i];
      if (p.fold[l][w] != f) {
        train.Add(pts.x[i], pts.cls[i]);
        continue;
      }
      tested = true;
      streams[{l, p.sequence[l][w], stream}].push_back(test_x.size());
      test_x.push_back(pts.x[i]);
      test_y.push_back(pts.cls[i]);
    }
    if (tested) r.test_locales.push_back(locales[l]->name);
  }
  r.train_counts = Balance(train, opt.balance, opt.seed).CountByClass();
  const DagClassifier model = TrainDag(train, opt);
  const std::vector<TerrainClass> raw = model.Predict(test_x, opt.threads);
  std::vector<TerrainClass> filtered = raw;
  if (mode_filter > 1)
    for (const auto& [key, idx] : streams) {
      std::vector<TerrainClass> s;
      for (size_t i : idx) s.push_back(raw[i]);
      const std::vector<TerrainClass> m = ModeFilter(s, mode_filter);
      for (size_t j = 0; j < idx.size(); ++j) filtered[idx[j]] = m[j];
    }
  r.confusion = MakeConfusionMatrix(test_y, filtered);
  r.test_points = static_cast<int64_t>(test_y.size());
  return r;
}

}  // namespace

CvResult RunCrossValidation(const std::vector<const LocaleData*>& locales, const RunSpec& spec,
                            const ExperimentSuite& suite, CvProtocol protocol,
                            const RunProgress& progress) {
  if (locales.empty()) throw std::invalid_argument("cross-validation: no locales");
  CvResult r;
  r.protocol = protocol;
  r.spec = spec;
  r.mode_filter = suite.proprio.mode_filter;
  r.class_names = locales[0]->cache->log().classes;
  for (const LocaleData* l : locales)
    if (l->cache->log().classes != r.class_names)
      throw std::invalid_argument("cross-validation: locale '" + l->name +
                                  "' has another class vocabulary than '" + locales[0]->name + "'");
  const auto set = ParseFeatureSet(suite.pipeline.features);
  const auto comb = ParseSensorCombination(suite.pipeline.combination);
  if (!set || !comb) throw std::invalid_argument("cross-validation: bad pipeline settings");
  const int k = suite.proprio.folds;
  const Pooled p = Pool(locales, spec, *set, *comb, protocol, k, suite.seed);
  const TrainOptions opt = MakeTrainOptions(suite.classifier, suite.seed, 0, 0);
  for (int f = 0; f < k; ++f) {
    r.folds.push_back(RunFold(p, locales, f, opt, r.mode_filter));
    const auto& c = r.folds.back().confusion.counts();
    for (int a = 0; a < triallog::kNumClasses; ++a)
      for (int b = 0; b < triallog::kNumClasses; ++b)
        r.confusion.Add(static_cast<TerrainClass>(b), static_cast<TerrainClass>(a),
                        c[static_cast<size_t>(a)][static_cast<size_t>(b)]);
    if (progress) progress(f + 1, k);
  }
  r.metrics = ComputeMetrics(r.confusion);
  int64_t diag = 0;
  for (int c = 0; c < triallog::kNumClasses; ++c)
    diag += r.confusion.At(static_cast<TerrainClass>(c), static_cast<TerrainClass>(c));
  r.accuracy =
      static_cast<double>(diag) / static_cast<double>(std::max<int64_t>(1, r.confusion.Total()));
  return r;
}

namespace {

std::string Pct(double v) { return core::Fixed(100 * v, 1) + " %"; }

void ConfusionTable(const CvResult& r, std::ostringstream& o) {
  const auto present = r.confusion.PresentClasses();
  o << "| predicted \\ actual |";
  for (TerrainClass a : present) o << " " << triallog::ClassLabel(r.class_names, a) << " |";
  o << "\n|---|";
  for (size_t i = 0; i < present.size(); ++i) o << "---|";
  o << "\n";
  for (TerrainClass p : present) {
    o << "| " << triallog::ClassLabel(r.class_names, p) << " |";
    for (TerrainClass a : present) o << " " << r.confusion.At(p, a) << " |";
    o << "\n";
  }
}

}  // namespace

std::string CvReportMarkdown(const CvResult& r) {
  std::ostringstream o;
  o << "# Proprio experiment, protocol " << CvProtocolName(r.protocol) << "\n\n";
  o << "Sensors: " << r.spec.SensorLabel() << "; window " << core::Fixed(r.spec.window_s, 2)
    << " s; " << r.folds.size() << " folds; mode filter " << r.mode_filter << ".\n\n";
  o << "**Accuracy " << Pct(r.accuracy) << "** over " << r.confusion.Total()
    << " test points; mean recall " << Pct(r.metrics.mean_recall) << ", min recall "
    << Pct(r.metrics.min_recall) << ".\n\n";
  o << "| class | test points | recall | precision |\n|---|---|---|---|\n";
  for (const ClassMetrics& c : r.metrics.classes)
    o << "| " << triallog::ClassLabel(r.class_names, c.cls) << " | " << c.actual_count << " | "
      << Pct(c.recall) << " | " << (c.precision ? Pct(*c.precision) : std::string("NA")) << " |\n";
  o << "\nConfusion matrix (summed over the folds; rows predicted, columns actual):\n\n";
  ConfusionTable(r, o);
  o << "\n| fold | test points | accuracy | test locales |\n|---|---|---|---|\n";
  for (size_t f = 0; f < r.folds.size(); ++f) {
    const CvFold& x = r.folds[f];
    int64_t diag = 0;
    for (int c = 0; c < triallog::kNumClasses; ++c)
      diag += x.confusion.At(static_cast<TerrainClass>(c), static_cast<TerrainClass>(c));
    std::string names;
    if (r.protocol == CvProtocol::kGroupedLocales)
      for (const auto& n : x.test_locales) names.append(names.empty() ? "" : ", ").append(n);
    else
      names = std::string("(windows of ")
                  .append(std::to_string(x.test_locales.size()))
                  .append(" locales)");
    o << "| " << f + 1 << " | " << x.test_points << " | "
      << Pct(static_cast<double>(diag) / static_cast<double>(std::max<int64_t>(1, x.test_points)))
      << " | " << names << " |\n";
  }
  return o.str();
}

std::string CvConfusionCsv(const CvResult& r) {
  const auto present = r.confusion.PresentClasses();
  std::string o = "predicted";
  for (TerrainClass a : present) o.append(",").append(triallog::ClassLabel(r.class_names, a));
  o += "\n";
  for (TerrainClass p : present) {
    o += triallog::ClassLabel(r.class_names, p);
    for (TerrainClass a : present) o.append(",").append(std::to_string(r.confusion.At(p, a)));
    o += "\n";
  }
  return o;
}

}  // namespace lagr::perception
