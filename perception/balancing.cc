// Labelled points and class balancing (thesis §5.6.1): how many points each class keeps and which.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/format.h"
#include "core/rng.h"
#include "perception/classifier.h"
#include "perception/classifier_internal.h"

namespace lagr::perception {

using classifier_detail::Idx;
using classifier_detail::ValidClass;
using core::Full;
using core::Rng;
using triallog::kNumClasses;
using triallog::TerrainClass;

namespace {

// Uniformly random subset of `count` of 0..n-1 without replacement, sorted.
std::vector<int64_t> ChooseSorted(int64_t n, int64_t count, Rng& rng) {
  std::vector<int64_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  for (int64_t i = 0; i < count; ++i) {
    const int64_t j = i + static_cast<int64_t>(rng.Below(static_cast<uint64_t>(n - i)));
    std::swap(idx[i], idx[j]);
  }
  idx.resize(count);
  std::sort(idx.begin(), idx.end());
  return idx;
}

// The balanced class size of `rule` (not kNone) for these class counts.
int64_t SizeOfCounts(const std::array<int64_t, kNumClasses>& n, BalanceRule rule) {
  int64_t ground = 0, any = 0;
  for (int c = 0; c < kNumClasses; ++c) {
    if (n[c] == 0) continue;
    if (any == 0 || n[c] < any) any = n[c];
    if (triallog::IsGround(static_cast<TerrainClass>(c)) && (ground == 0 || n[c] < ground))
      ground = n[c];
  }
  if (any == 0) throw std::invalid_argument("Balance: no point has a valid class");
  return rule == BalanceRule::kSmallestGround && ground > 0 ? ground : any;
}

}  // namespace

// ---- LabelledPoints ----

void LabelledPoints::Add(std::vector<double> point, TerrainClass cls) {
  if (HasSources()) {
    sequence.push_back(-1 - static_cast<int64_t>(y.size()));
    source.push_back(-1 - static_cast<int64_t>(y.size()));
  }
  x.push_back(std::move(point));
  y.push_back(cls);
}

void LabelledPoints::Add(std::vector<double> point, TerrainClass cls, int64_t sequence_id,
                         int64_t source_id) {
  // Points without sources are their own window and sequence: ids -1 - index, which the
  // non-negative ids of real sources never take.
  for (size_t i = source.size(); i < y.size(); ++i) {
    sequence.push_back(-1 - static_cast<int64_t>(i));
    source.push_back(-1 - static_cast<int64_t>(i));
  }
  x.push_back(std::move(point));
  y.push_back(cls);
  sequence.push_back(sequence_id);
  source.push_back(source_id);
}

std::array<int64_t, kNumClasses> LabelledPoints::CountByClass() const {
  std::array<int64_t, kNumClasses> n{};
  for (TerrainClass c : y)
    if (ValidClass(c)) ++n[Idx(c)];
  return n;
}

void LabelledPoints::ValidateOrThrow() const {
  auto fail = [](size_t i, const std::string& msg) {
    throw std::invalid_argument("LabelledPoints: point " + std::to_string(i) + ": " + msg);
  };
  if (x.size() != y.size())
    throw std::invalid_argument("LabelledPoints: " + std::to_string(x.size()) +
                                " feature vectors but " + std::to_string(y.size()) + " labels");
  for (size_t i = 0; i < x.size(); ++i) {
    if (x[i].empty()) fail(i, "dimension 0");
    if (x[i].size() != x[0].size())
      fail(i, "dimension " + std::to_string(x[i].size()) + ", but point 0 has dimension " +
                  std::to_string(x[0].size()));
    for (size_t j = 0; j < x[i].size(); ++j)
      if (!std::isfinite(x[i][j]))
        fail(i, "component " + std::to_string(j) + " is " + Full(x[i][j]) + " (not finite)");
    if (!ValidClass(y[i])) fail(i, "invalid terrain class " + std::to_string(Idx(y[i])));
  }
  if (!HasSources() && sequence.empty()) return;
  if (source.size() != y.size() || sequence.size() != y.size())
    throw std::invalid_argument("LabelledPoints: " + std::to_string(y.size()) + " labels but " +
                                std::to_string(sequence.size()) + " sequence and " +
                                std::to_string(source.size()) + " source ids");
  std::map<int64_t, size_t> first_of;
  for (size_t i = 0; i < y.size(); ++i) {
    const auto [it, fresh] = first_of.emplace(source[i], i);
    const size_t f = it->second;
    if (!fresh && (y[f] != y[i] || sequence[f] != sequence[i]))
      fail(i, "source window " + std::to_string(source[i]) + " of point " + std::to_string(f) +
                  " has another class or sequence");
  }
}

// ---- balancing ----

std::string_view BalanceRuleName(BalanceRule r) {
  switch (r) {
    case BalanceRule::kNone:
      return "none";
    case BalanceRule::kSmallestGround:
      return "smallest-ground";
    case BalanceRule::kSmallestClass:
      return "smallest-class";
  }
  return "?";
}

std::optional<BalanceRule> ParseBalanceRule(std::string_view name) {
  for (BalanceRule r :
       {BalanceRule::kNone, BalanceRule::kSmallestGround, BalanceRule::kSmallestClass})
    if (BalanceRuleName(r) == name) return r;
  return std::nullopt;
}

int64_t BalancedClassSize(const LabelledPoints& data, BalanceRule rule) {
  if (rule == BalanceRule::kNone) return -1;
  if (data.empty()) throw std::invalid_argument("Balance: no data points");
  return SizeOfCounts(data.CountByClass(), rule);
}

std::vector<int64_t> ResampledIndices(const LabelledPoints& data, std::span<const int64_t> subset,
                                      int64_t per_class, uint64_t seed, uint64_t split) {
  if (per_class < 1)
    throw std::invalid_argument("Balance: points per class must be >= 1, got " +
                                std::to_string(per_class));
  std::array<std::vector<int64_t>, kNumClasses> members;
  for (int64_t i : subset) members[Idx(data.y[i])].push_back(i);
  std::vector<int64_t> out;
  for (int c = 0; c < kNumClasses; ++c) {
    const auto& m = members[c];
    const int64_t n = static_cast<int64_t>(m.size());
    if (n == 0) continue;
    // All data: the stream of ResampleClasses; a training part of split s: its own streams.
    Rng rng = split == kAllData ? Rng(seed, "perception.balance", static_cast<uint64_t>(c))
                                : Rng(seed, "perception.balance.split",
                                      split * static_cast<uint64_t>(kNumClasses) + c);
    if (n >= per_class) {
      for (int64_t l : ChooseSorted(n, per_class, rng)) out.push_back(m[l]);
      continue;
    }
    for (int64_t q = 0; q < per_class / n; ++q)
      for (int64_t l = 0; l < n; ++l) out.push_back(m[l]);
    for (int64_t l : ChooseSorted(n, per_class % n, rng)) out.push_back(m[l]);
  }
  return out;
}

int64_t BalancedClassSize(const LabelledPoints& data, std::span<const int64_t> subset,
                          BalanceRule rule) {
  if (rule == BalanceRule::kNone) return -1;
  std::array<int64_t, kNumClasses> n{};
  for (int64_t i : subset) ++n[Idx(data.y[i])];
  return SizeOfCounts(n, rule);
}

LabelledPoints ResampleClasses(const LabelledPoints& data, int64_t per_class, uint64_t seed) {
  data.ValidateOrThrow();
  std::vector<int64_t> all(data.size());
  std::iota(all.begin(), all.end(), 0);
  const std::vector<int64_t> idx = ResampledIndices(data, all, per_class, seed, kAllData);
  LabelledPoints out;
  const bool ids = data.HasSources();
  for (int64_t i : idx) {
    out.x.push_back(data.x[i]);
    out.y.push_back(data.y[i]);
    if (ids) out.sequence.push_back(data.sequence[i]), out.source.push_back(data.source[i]);
  }
  return out;
}

LabelledPoints Balance(const LabelledPoints& data, BalanceRule rule, uint64_t seed) {
  if (rule == BalanceRule::kNone) {
    data.ValidateOrThrow();
    return data;
  }
  data.ValidateOrThrow();
  return ResampleClasses(data, BalancedClassSize(data, rule), seed);
}

}  // namespace lagr::perception

// ---- splitting ----
namespace lagr::perception {
namespace {

// One class's windows as blocks: indices into `windows` (its distinct source windows in order
// of first appearance), contiguous within a sequence, at most `len` each.
std::vector<std::vector<int>> Blocks(const std::vector<int64_t>& window_sequence, int len) {
  std::vector<std::vector<int>> blocks;
  std::map<int64_t, size_t> open;  // sequence -> its block being filled
  for (int w = 0; w < static_cast<int>(window_sequence.size()); ++w) {
    auto it = open.find(window_sequence[w]);
    if (it == open.end() || static_cast<int>(blocks[it->second].size()) >= len) {
      blocks.emplace_back();
      it = open.insert_or_assign(window_sequence[w], blocks.size() - 1).first;
    }
    blocks[it->second].push_back(w);
  }
  return blocks;
}

}  // namespace

std::vector<int> SplitBySourceWindow(const LabelledPoints& data, int folds, double holdout_fraction,
                                     uint64_t seed) {
  data.ValidateOrThrow();
  if (folds < 2) throw std::invalid_argument("SplitBySourceWindow: folds must be >= 2");
  if (!(holdout_fraction >= 0 && holdout_fraction < 1))
    throw std::invalid_argument("SplitBySourceWindow: holdout_fraction must be in [0, 1)");
  const bool holdout = holdout_fraction > 0;
  const int parts = holdout ? 2 : folds;
  auto seq = [&](size_t i) { return data.HasSources() ? data.sequence[i] : -1 - int64_t(i); };
  auto src = [&](size_t i) { return data.HasSources() ? data.source[i] : -1 - int64_t(i); };
  std::vector<int> split(data.size(), 0);
  for (int c = 0; c < kNumClasses; ++c) {
    std::map<int64_t, int> window_of;  // source id -> index among the class's windows
    std::vector<int64_t> window_sequence;
    std::vector<int> point_window(data.size(), -1);
    for (size_t i = 0; i < data.size(); ++i) {
      if (Idx(data.y[i]) != c) continue;
      const auto [it, fresh] = window_of.emplace(src(i), static_cast<int>(window_sequence.size()));
      if (fresh) window_sequence.push_back(seq(i));
      point_window[i] = it->second;
    }
    const int n = static_cast<int>(window_sequence.size());
    if (n == 0) continue;
    if (n == 1) {  // a single window cannot be held out: it is trained on in every split
      for (size_t i = 0; i < data.size(); ++i)
        if (point_window[i] >= 0) split[i] = kAlwaysTrain;
      continue;
    }
    std::vector<std::vector<int>> blocks = Blocks(window_sequence, std::max(1, n / (4 * parts)));
    Rng rng(seed, "perception.classifier.blocks", static_cast<uint64_t>(c));
    for (size_t i = 0; i + 1 < blocks.size(); ++i)
      std::swap(blocks[i], blocks[i + rng.Below(blocks.size() - i)]);
    std::vector<int> window_split(n, holdout ? 1 : 0);
    std::vector<int> filled(parts, 0);
    const int target = std::clamp(static_cast<int>(std::llround(holdout_fraction * n)), 1, n - 1);
    for (const auto& b : blocks) {
      int part = 0;
      if (holdout) {
        part = filled[0] < target ? 0 : 1;
      } else {
        part = static_cast<int>(std::min_element(filled.begin(), filled.end()) - filled.begin());
      }
      filled[part] += static_cast<int>(b.size());
      for (int w : b) window_split[w] = part;
    }
    for (size_t i = 0; i < data.size(); ++i)
      if (point_window[i] >= 0) split[i] = window_split[point_window[i]];
  }
  return split;
}

}  // namespace lagr::perception
