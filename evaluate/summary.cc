#include "evaluate/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "core/format.h"

namespace lagr::evaluate {
namespace {

// SPEC.md §7 (Table 5.9) and §9 (Tables 7.14-7.16); thesis text lines quoted in
// docs/evaluation.md.
const std::map<std::string, std::string>& Thesis() {
  static const std::map<std::string, std::string> t = {
      {"selection.best.min_of_min", "0.88"},
      {"selection.best.sensors", "vt500-bumper, adxl-axle-up"},
      {"selection.best.window_s", "0.20"},
      {"selection.best.mic_plus_vibration", "1"},
      {"selection.baseline.min_of_min", "0.36"},
      {"proprio.recall.mean", "0.81"},
      {"proprio.recall.grass-leaves", "0.71"},
      {"proprio.recall.pavement", "0.72"},
      {"proprio.recall.bramble", "1.00"},
      {"proprio.norm_precision.mean", "0.88"},
      {"floor.recall.mean", "0.56"},
      {"floor.recall.grass-leaves", "0.55"},
      {"floor.recall.pavement", "0.76"},
      {"floor.recall.bramble", "0.36"},
      {"selfsup.recall.mean", "0.84"},
      {"selfsup.recall.grass-leaves", "0.81"},
      {"selfsup.recall.pavement", "0.96"},
      {"selfsup.recall.bramble", "0.76"},
      {"ceiling.recall.mean", "0.90"},
      {"ceiling.recall.grass-leaves", "0.89"},
      {"ceiling.recall.pavement", "0.96"},
      {"ceiling.recall.bramble", "0.85"},
      {"floor.norm_precision.mean", "0.71"},
      {"selfsup.norm_precision.mean", "0.68"},
      {"ceiling.norm_precision.mean", "0.73"},
  };
  return t;
}

bool Numeric(const std::string& v, double* out) {
  if (v.empty() || v == "NA") return false;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end == v.c_str() || *end != '\0') return false;
  *out = d;
  return true;
}

// Metric names in first-seen order over the units (units in run order).
std::vector<std::string> MetricOrder(const std::vector<SeedResult>& r) {
  std::vector<std::string> names;
  for (const auto& u : r)
    for (const auto& [k, v] : u.metrics)
      if (std::find(names.begin(), names.end(), k) == names.end()) names.push_back(k);
  return names;
}

std::vector<std::string> Variants(const std::vector<SeedResult>& r) {
  std::vector<std::string> v;
  for (const auto& u : r)
    if (std::find(v.begin(), v.end(), u.unit.variant) == v.end()) v.push_back(u.unit.variant);
  return v;
}

// The values of `metric` over the seeds of `variant` (absent ones skipped).
std::vector<std::string> Values(const std::vector<SeedResult>& r, const std::string& variant,
                                const std::string& metric) {
  std::vector<std::string> vals;
  for (const auto& u : r) {
    if (u.unit.variant != variant) continue;
    for (const auto& [k, v] : u.metrics)
      if (k == metric && v != "NA") vals.push_back(v);
  }
  return vals;
}

// One cell of a variant's summary: numbers or the most frequent text.
struct Cell {
  bool numeric = false;
  Stats s;
  std::string mode;
  int mode_count = 0, n = 0;
};

Cell Summary(const std::vector<std::string>& vals) {
  Cell c;
  c.n = static_cast<int>(vals.size());
  std::vector<double> nums;
  for (const auto& v : vals) {
    double d;
    if (Numeric(v, &d)) nums.push_back(d);
  }
  if (!vals.empty() && nums.size() == vals.size()) {
    c.numeric = true;
    c.s = Summarise(nums);
    return c;
  }
  std::map<std::string, int> count;
  for (const auto& v : vals) ++count[v];
  for (const auto& v : vals)  // first-seen wins ties
    if (count[v] > c.mode_count) c.mode = v, c.mode_count = count[v];
  return c;
}

std::string MarkdownCell(const Cell& c) {
  if (c.n == 0) return "NA";
  if (!c.numeric)
    return c.mode + " (" + std::to_string(c.mode_count) + " of " + std::to_string(c.n) + ")";
  return core::Fixed(c.s.mean, 3) + " ± " + core::Fixed(c.s.sd, 3) + " [" +
         core::Fixed(c.s.min, 2) + ", " + core::Fixed(c.s.max, 2) + "] (" + std::to_string(c.n) +
         ")";
}

}  // namespace

std::string ThesisValue(const std::string& metric) {
  const auto it = Thesis().find(metric);
  return it == Thesis().end() ? std::string() : it->second;
}

Stats Summarise(const std::vector<double>& v) {
  Stats s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / s.n;
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string EvaluationCsv(const std::vector<SeedResult>& r) {
  std::string o = "variant,metric,thesis,n,mean,sd,min,max\n";
  for (const auto& variant : Variants(r))
    for (const auto& m : MetricOrder(r)) {
      const Cell c = Summary(Values(r, variant, m));
      o += variant + "," + m + ",\"" + ThesisValue(m) + "\"," + std::to_string(c.n) + ",";
      if (c.numeric)
        o += core::General(c.s.mean, 10) + "," + core::General(c.s.sd, 10) + "," +
             core::General(c.s.min, 10) + "," + core::General(c.s.max, 10) + "\n";
      else
        o += "\"" + c.mode + "\",,,\n";
    }
  return o;
}

std::string EvaluationSeedsCsv(const std::vector<SeedResult>& r) {
  std::string o = "variant,seed,metric,value\n";
  for (const auto& u : r)
    for (const auto& [k, v] : u.metrics)
      o += u.unit.variant + "," + std::to_string(u.unit.seed) + "," + k + ",\"" + v + "\"\n";
  return o;
}

namespace {

std::string Header(const EvaluationInfo& info) {
  std::ostringstream o;
  o << "# Evaluation of " << info.suite << " over " << info.seeds << " seeds\n\n"
    << "Variants: ";
  for (size_t i = 0; i < info.variants.size(); ++i) o << (i ? ", " : "") << info.variants[i];
  o << ". Selection and proprio experiment on every seed; ";
  if (info.vision_seeds == 0)
    o << "no vision experiments";
  else
    o << "vision experiments (features " << info.features
      << (info.vae.empty() ? "" : ", VAE " + info.vae) << ") on seeds 1-" << info.vision_seeds
      << " of the default variant";
  o << "; registration quality on the default variant's seeds unless proprio-only. What varies per "
       "seed and what the control turns off: docs/evaluation.md.\n\n"
    << "Cells: mean ± sample standard deviation [min, max] (seeds); text: the most frequent "
       "value (seeds with it of seeds).\n\n";
  return o.str();
}

// Per seed: one row per unit of `variant`, one column per metric of `cols` that it has.
std::string SeedTable(const std::vector<SeedResult>& r, const std::string& variant,
                      const std::vector<std::string>& cols) {
  std::string o = "| seed |";
  for (const auto& c : cols) o += " " + c + " |";
  o += "\n|---|";
  for (size_t i = 0; i < cols.size(); ++i) o += "---|";
  o += "\n";
  for (const auto& u : r) {
    if (u.unit.variant != variant) continue;
    o += "| " + std::to_string(u.unit.seed) + " |";
    for (const auto& c : cols) {
      std::string v = "NA";
      for (const auto& [k, val] : u.metrics)
        if (k == c) v = val;
      double d;
      const std::string shown =
          Numeric(v, &d) && v.find('.') != std::string::npos ? core::Fixed(d, 3) : v;
      o.append(" ").append(shown).append(" |");
    }
    o += "\n";
  }
  return o;
}

}  // namespace

std::string EvaluationMarkdown(const std::vector<SeedResult>& r, const EvaluationInfo& info) {
  std::string o = Header(info);
  const auto variants = Variants(r);
  o += "## The thesis's findings beside ours\n\n| metric | thesis |";
  for (const auto& v : variants) o += " " + v + " |";
  o += "\n|---|---|";
  for (size_t i = 0; i < variants.size(); ++i) o += "---|";
  o += "\n";
  auto metrics = MetricOrder(r);
  std::erase(metrics, std::string(kUnitFailed));
  for (const auto& m : metrics) {
    const std::string t = ThesisValue(m);
    o.append("| ").append(m).append(" | ").append(t).append(" |");
    for (const auto& v : variants) {
      const std::string cell = MarkdownCell(Summary(Values(r, v, m)));
      o.append(" ").append(cell).append(" |");
    }
    o += "\n";
  }
  // Per seed: the headline metrics (every metric of every seed: evaluation_seeds.csv).
  std::vector<std::string> cols;
  for (const auto& m : metrics) {
    const bool per_class = m.find(".recall.") != std::string::npos && !m.ends_with(".mean");
    const bool reg = m.rfind("registration.", 0) == 0;
    if ((!ThesisValue(m).empty() && !per_class) || (reg && m.ends_with(".mean"))) cols.push_back(m);
  }
  for (const auto& v : variants) o += "\n## Per seed: " + v + "\n\n" + SeedTable(r, v, cols);
  std::string failed;
  for (const auto& u : r)
    for (const auto& [k, val] : u.metrics)
      if (k == kUnitFailed)
        failed +=
            "- " + u.unit.variant + " seed " + std::to_string(u.unit.seed) + ": " + val + "\n";
  if (!failed.empty())
    o += "\n## Seeds whose world did not simulate (no metrics; not in the means)\n\n" + failed;
  return o;
}

}  // namespace lagr::evaluate
