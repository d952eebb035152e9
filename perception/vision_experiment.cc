#include "perception/vision_experiment.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/format.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "perception/dataset.h"
#include "triallog/camera_io.h"

namespace lagr::perception {

using triallog::TerrainClass;
using triallog::TrialLogError;

std::unique_ptr<PatchFeatures> MakeSuitePatchFeatures(const VisionSpec& spec) {
  // The one place a suite's feature name becomes an extractor.
  PatchFeatureOptions opt;
  opt.patch_px = spec.patch_px;
  opt.vae_model = spec.vae_model;
  return MakePatchFeatures(spec.features, opt);
}

std::vector<LabelledSpan> HumanSpans(const triallog::TrialLog& log, double window_s,
                                     double overlap) {
  const WindowTable w = MakeWindows(log, window_s, overlap);
  std::vector<LabelledSpan> out;
  for (const auto& lw : w.labelled) out.push_back({lw.t0_s, lw.t1_s, lw.cls});
  return out;
}

std::vector<LabelledSpan> PredictedSpans(const triallog::TrialLog& log, const ProprioResult& r) {
  std::map<int, int> to_waypoint;
  for (const auto& m : log.moves) to_waypoint[m.index] = m.to_waypoint;
  std::vector<LabelledSpan> out;
  for (const auto& p : r.path_predictions) {
    const auto it = to_waypoint.find(p.move_index);
    const bool final_drive = it != to_waypoint.end() && it->second == -1;
    if (p.constant_velocity || final_drive) out.push_back({p.t0_s, p.t1_s, p.filtered});
  }
  return out;
}

namespace {

std::string TrialYaml(const triallog::TrialLog& log) {
  return (std::filesystem::path(log.dir) / "trial.yaml").string();
}

// Every stop must have the camera's image and mask before anything is registered.
void CheckCameras(const triallog::TrialLog& log, const std::string& camera) {
  if (log.extero.empty())
    throw TrialLogError(TrialYaml(log) +
                        ": error: the log has no lidar or cameras (no `extero:` entries); the "
                        "vision experiments need both");
  for (const auto& e : log.extero) {
    const std::string& img = camera == "left" ? e.left : e.right;
    const std::string& mask = camera == "left" ? e.left_label : e.right_label;
    if (img.empty())
      throw TrialLogError(TrialYaml(log) + ": error: extero: stop " + std::to_string(e.stop) +
                          " has no " + camera + " image (the vision experiments need the cameras)");
    if (mask.empty())
      throw TrialLogError(TrialYaml(log) + ": error: extero: stop " + std::to_string(e.stop) +
                          " has no " + camera + " class mask");
  }
}

RegistrationOptions RegOptions(const VisionSpec& s) {
  RegistrationOptions o;
  o.camera = s.camera;
  o.patch_px = s.patch_px;
  o.min_range_m = s.min_range_m;
  o.max_range_m = s.max_range_m;
  o.lidar_window_s = s.lidar_window_s;
  o.hard_extension_m = s.hard_extension_m;
  return o;
}

// A patch of one of the experiment's locales.
struct Ref {
  int locale = 0;
  PatchRef p;
  bool operator<(const Ref& o) const {
    return std::tie(locale, p.stop, p.point) < std::tie(o.locale, o.p.stop, o.p.point);
  }
};

// At most `cap` refs of each class (0: all), chosen at random (partial Fisher-Yates on the
// class's own stream), in (locale, stop, point) order.
std::vector<Ref> CapPerClass(const std::vector<Ref>& refs, int cap, uint64_t seed,
                             const std::string& what) {
  std::array<std::vector<Ref>, triallog::kNumClasses> by;
  for (const auto& r : refs) by[static_cast<int>(r.p.cls)].push_back(r);
  std::vector<Ref> out;
  for (int k = 0; k < triallog::kNumClasses; ++k) {
    auto& v = by[k];
    if (cap > 0 && static_cast<int>(v.size()) > cap) {
      core::Rng rng(seed, "perception.vision." + what, static_cast<uint64_t>(k));
      for (int i = 0; i < cap; ++i) std::swap(v[i], v[i + rng.Below(v.size() - i)]);
      v.resize(cap);
    }
    out.insert(out.end(), v.begin(), v.end());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Feature rows of `refs` (sorted), one image read per stop.
std::vector<std::vector<double>> Features(const std::vector<Ref>& refs,
                                          const std::vector<const VisionLocale*>& locales,
                                          const PatchFeatures& fx, const std::string& camera,
                                          int threads) {
  std::vector<std::vector<double>> out;
  out.reserve(refs.size());
  size_t i = 0;
  while (i < refs.size()) {
    size_t j = i;
    while (j < refs.size() && refs[j].locale == refs[i].locale && refs[j].p.stop == refs[i].p.stop)
      ++j;
    const VisionLocale& l = *locales[refs[i].locale];
    const StopRegistration& s = l.stops[refs[i].p.stop];
    const cv::Mat img = triallog::ReadStopImage(l.log, s.stop, camera);
    std::vector<cv::Point> centres;
    for (size_t k = i; k < j; ++k) {
      const auto& q = s.points[refs[k].p.point];
      centres.emplace_back(q.u, q.v);
    }
    auto rows = fx.Compute(img, centres, threads);
    for (auto& r : rows) out.push_back(std::move(r));
    i = j;
  }
  return out;
}

std::array<int64_t, triallog::kNumClasses> Count(const std::vector<Ref>& refs) {
  std::array<int64_t, triallog::kNumClasses> c{};
  for (const auto& r : refs) ++c[static_cast<int>(r.p.cls)];
  return c;
}

// The experiment's candidate training patches.
std::vector<Ref> TrainRefs(const std::string& which, const std::vector<const VisionLocale*>& ls) {
  std::vector<Ref> refs;
  for (int li = 0; li < static_cast<int>(ls.size()); ++li) {
    const VisionLocale& l = *ls[li];
    for (int s = 0; s < static_cast<int>(l.stops.size()); ++s)
      for (int p = 0; p < static_cast<int>(l.stops[s].points.size()); ++p) {
        int cls = -1;
        if (which == "floor") {
          const uint8_t m = l.painted[s][p];
          cls = m == triallog::kNoClassIndex ? -1 : m;
        } else {
          const auto& lab = l.stops[s].points[p].labels;
          const int k = which == "ceiling" ? kHumanLabels : kProprioLabels;
          cls = k < static_cast<int>(lab.size()) ? lab[k] : -1;
        }
        if (cls >= 0) refs.push_back({li, {s, p, static_cast<TerrainClass>(cls)}});
      }
  }
  return refs;
}

// The test patches of `t`: painted ones outside the path (every painted one when `whole`).
std::vector<Ref> TestRefs(const VisionLocale& t, bool whole) {
  std::vector<Ref> test;
  for (int s = 0; s < static_cast<int>(t.stops.size()); ++s)
    for (int p = 0; p < static_cast<int>(t.stops[s].points.size()); ++p) {
      const uint8_t m = t.painted[s][p];
      if (m == triallog::kNoClassIndex) continue;
      if (!whole && t.stops[s].points[p].inside) continue;
      test.push_back({0, {s, p, static_cast<TerrainClass>(m)}});
    }
  return test;
}

// The forward extension of hard-class footprints from the front axle, m.
double HardExtension(const triallog::TrialLog& log, const VisionSpec& spec) {
  if (spec.hard_extension_from == "axle") return spec.hard_extension_m;
  if (!(log.bumper_front_x_m > 0))
    throw TrialLogError(TrialYaml(log) +
                        ": error: robot.bumper_front_x_m is missing or not > 0 (vision."
                        "hard_extension_from: bumper needs it)");
  return log.bumper_front_x_m + spec.hard_extension_m;
}

// `refs` without the classes of fewer than spec.min_train_per_class patches (a warning each).
std::vector<Ref> DropScarce(const std::vector<Ref>& refs,
                            const std::array<int64_t, triallog::kNumClasses>& counts,
                            const VisionSpec& spec, VisionRun* r) {
  std::vector<Ref> out;
  for (int k = 0; k < triallog::kNumClasses; ++k)
    if (counts[k] > 0 && counts[k] < spec.min_train_per_class)
      r->warnings.push_back(r->title + ": class " +
                            std::string(triallog::ClassName(static_cast<TerrainClass>(k))) +
                            " left out: " + std::to_string(counts[k]) +
                            " training patch(es), fewer than vision.min_train_per_class = " +
                            std::to_string(spec.min_train_per_class));
  for (const auto& x : refs)
    if (counts[static_cast<int>(x.p.cls)] >= spec.min_train_per_class) out.push_back(x);
  return out;
}

}  // namespace

void CheckVisionLog(const triallog::TrialLog& log, const VisionSpec& spec) {
  CheckCameras(log, spec.camera);
  LidarStops(log);
  LogCalibration(log);
}

VisionLocale LoadVisionLocale(const std::string& name, const std::string& role,
                              const std::string& dir, const VisionSpec& spec, double window_s,
                              double overlap, const std::vector<LabelledSpan>* predicted,
                              int threads) {
  VisionLocale l;
  l.name = name;
  l.role = role;
  l.camera = spec.camera;
  l.log = triallog::ReadTrialLog(dir);
  CheckVisionLog(l.log, spec);  // a clear error before any work
  l.path = MakeFootprints(l.log, PathSpans(l.log, window_s, overlap), 0);
  const auto human = HumanSpans(l.log, window_s, overlap);
  const double ext = HardExtension(l.log, spec);
  l.labellings.push_back(MakeFootprints(l.log, human, ext));
  if (predicted) {
    if (predicted->empty())
      throw std::invalid_argument(
          "self-supervision: the proprio experiment predicted no window of " + dir +
          " (empty footprint set)");
    l.labellings.push_back(MakeFootprints(l.log, *predicted, ext));
  }
  l.stops = RegisterLog(l.log, l.path, l.labellings, RegOptions(spec), threads);
  l.painted.resize(l.stops.size());
  core::ParallelFor(static_cast<int64_t>(l.stops.size()), threads, [&](int64_t i, int) {
    const cv::Mat mask = triallog::ReadStopClassMask(l.log, l.stops[i].stop, spec.camera);
    for (const auto& q : l.stops[i].points) l.painted[i].push_back(mask.at<uint8_t>(q.v, q.u));
  });
  return l;
}

VisionRun RunVisionExperiment(const std::string& which, const VisionInputs& in,
                              const ExperimentSuite& suite, int threads) {
  const VisionSpec& spec = suite.vision;
  if (which != "floor" && which != "ceiling" && which != "selfsup")
    throw std::invalid_argument("unknown vision experiment '" + which + "'");
  if (!in.test) throw std::invalid_argument("vision " + which + ": no test locale");
  const std::vector<const VisionLocale*> train_locales =
      which == "floor" ? in.train : std::vector<const VisionLocale*>{in.test};
  if (train_locales.empty()) throw std::invalid_argument("vision floor: no train locale");
  if (which == "selfsup" && in.test->labellings.size() <= kProprioLabels)
    throw std::invalid_argument("self-supervision: " + in.test->name +
                                " was registered without proprio predictions");
  VisionRun r;
  r.name = which;
  r.title = which == "floor"     ? "Vision floor"
            : which == "ceiling" ? "Vision ceiling"
                                 : "Self-supervision";
  const auto fx = MakeSuitePatchFeatures(spec);

  const std::vector<Ref> all_train = TrainRefs(which, train_locales);
  r.train_available = Count(all_train);
  const std::vector<Ref> train =
      CapPerClass(DropScarce(all_train, r.train_available, spec, &r), spec.max_train_per_class,
                  suite.seed, which + ".train");
  LabelledPoints pts;
  {
    auto x = Features(train, train_locales, *fx, spec.camera, threads);
    for (size_t i = 0; i < train.size(); ++i) pts.Add(std::move(x[i]), train[i].p.cls);
  }
  const auto present = pts.CountByClass();
  int n_classes = 0;
  for (auto c : present) n_classes += c > 0;
  if (n_classes < 2) {
    std::string names;
    for (const auto* l : train_locales) names += (names.empty() ? "" : ", ") + l->name;
    throw std::invalid_argument("vision " + which + ": the training patches of " + names +
                                " hold " + std::to_string(n_classes) +
                                " class(es); a classifier needs at least two (empty footprint "
                                "set or a single class in the path?)");
  }
  TrainOptions opt = MakeTrainOptions(spec.classifier, suite.seed, 0, threads);
  opt.balance = BalanceRule::kSmallestClass;
  const auto trained = std::make_shared<const DagClassifier>(TrainDag(pts, opt));
  const DagClassifier& model = *trained;
  r.model = trained;
  r.classes = model.classes();
  const int64_t per_class = BalancedClassSize(pts, opt.balance);
  for (int k = 0; k < triallog::kNumClasses; ++k)
    r.result.train_counts[k] = present[k] ? per_class : 0;

  std::vector<Ref> test = TestRefs(*in.test, which == "floor" && spec.floor_test == "whole");
  test = CapPerClass(test, spec.max_test_per_class, suite.seed, which + ".test");
  if (test.empty())
    throw std::invalid_argument("vision " + which + ": " + in.test->name + " has no test patch");
  r.test_counts = Count(test);
  const auto tx = Features(test, {in.test}, *fx, spec.camera, threads);
  r.predictions = model.Predict(tx, threads);
  std::vector<TerrainClass> actual;
  for (const auto& q : test) {
    actual.push_back(q.p.cls);
    r.test.push_back(q.p);
  }
  r.result.confusion = MakeConfusionMatrix(actual, r.predictions);
  r.result.metrics = ComputeMetrics(r.result.confusion);
  r.result.test_points = static_cast<int64_t>(test.size());
  return r;
}

ComparisonTable MakeComparisonTable(const std::string& which, const RunResult& proprio,
                                    const VisionRun& floor, const VisionRun& selfsup,
                                    const VisionRun& ceiling,
                                    const std::vector<TerrainClass>& classes) {
  if (which != "recall" && which != "precision" && which != "precision-without-treeBig")
    throw std::invalid_argument("unknown comparison table '" + which + "'");
  ComparisonTable t;
  t.columns = {"proprio", "vision floor", "self-sup", "vision ceiling"};
  t.classes = classes;
  const bool no_tree = which == "precision-without-treeBig";
  std::vector<ConfusionMatrix> ms = {proprio.confusion, floor.result.confusion,
                                     selfsup.result.confusion, ceiling.result.confusion};
  if (no_tree)
    for (int c : {2, 3}) ms[c] = ms[c].WithoutActual(TerrainClass::kTreeBig);
  t.values.assign(classes.size(), std::vector<std::optional<double>>(ms.size()));
  for (size_t c = 0; c < ms.size(); ++c) {
    std::vector<TerrainClass> eval;
    for (auto k : classes)
      if (ms[c].Present(k)) eval.push_back(k);
    if (eval.empty()) continue;
    const Metrics m = ComputeMetrics(ms[c], eval);
    for (size_t k = 0; k < classes.size(); ++k) {
      const ClassMetrics* cm = m.Find(classes[k]);
      if (!cm) continue;
      t.values[k][c] =
          which == "recall" ? std::optional<double>(cm->recall) : cm->normalised_precision;
    }
  }
  for (size_t c = 0; c < ms.size(); ++c) {
    std::vector<double> v;
    for (size_t k = 0; k < classes.size(); ++k)
      if (t.values[k][c]) v.push_back(*t.values[k][c]);
    t.average.push_back(v.empty() ? std::nullopt : std::optional<double>(MeanOfRounded(v, 2)));
  }
  return t;
}

std::string ComparisonTable::Markdown() const {
  std::ostringstream o;
  auto cell = [](const std::optional<double>& v) {
    return v ? core::Fixed(RoundTo(*v, 2), 2) : std::string("NA");
  };
  o << "| class |";
  for (const auto& c : columns) o << " " << c << " |";
  o << "\n|---|";
  for (size_t i = 0; i < columns.size(); ++i) o << "---|";
  o << "\n";
  for (size_t k = 0; k < classes.size(); ++k) {
    o << "| " << triallog::ClassName(classes[k]) << " |";
    for (const auto& v : values[k]) o << " " << cell(v) << " |";
    o << "\n";
  }
  o << "| average |";
  for (const auto& v : average) o << " " << cell(v) << " |";
  o << "\n";
  return o.str();
}

std::string ComparisonTable::Csv() const {
  std::ostringstream o;
  auto cell = [](const std::optional<double>& v) { return v ? core::Full(*v) : std::string("NA"); };
  o << "class";
  for (const auto& c : columns) o << "," << c;
  o << "\n";
  for (size_t k = 0; k < classes.size(); ++k) {
    o << triallog::ClassName(classes[k]);
    for (const auto& v : values[k]) o << "," << cell(v);
    o << "\n";
  }
  o << "average";
  for (const auto& v : average) o << "," << cell(v);
  o << "\n";
  return o.str();
}

std::string VisionDataPointsMarkdown(const std::vector<const VisionRun*>& runs) {
  std::ostringstream o;
  o << "| class |";
  for (const auto* r : runs) o << " " << r->title << " training (balanced / available) | test |";
  o << "\n|---|";
  for (size_t i = 0; i < runs.size(); ++i) o << "---|---|";
  o << "\n";
  for (int k = 0; k < triallog::kNumClasses; ++k) {
    bool any = false;
    for (const auto* r : runs) any = any || r->train_available[k] || r->test_counts[k];
    if (!any) continue;
    o << "| " << triallog::ClassName(static_cast<TerrainClass>(k)) << " |";
    for (const auto* r : runs) {
      const auto a = r->train_available[k];
      o << " " << (a ? std::to_string(r->result.train_counts[k]) + " / " + std::to_string(a) : "NA")
        << " | " << (r->test_counts[k] ? std::to_string(r->test_counts[k]) : "NA") << " |";
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace lagr::perception
