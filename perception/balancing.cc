// Labelled points and class balancing (thesis §5.6.1): how many points each class keeps and which.
#include <algorithm>
#include <cmath>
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

}  // namespace

// ---- LabelledPoints ----

void LabelledPoints::Add(std::vector<double> point, TerrainClass cls) {
  x.push_back(std::move(point));
  y.push_back(cls);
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
  const auto n = data.CountByClass();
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

LabelledPoints ResampleClasses(const LabelledPoints& data, int64_t per_class, uint64_t seed) {
  data.ValidateOrThrow();
  if (per_class < 1)
    throw std::invalid_argument("Balance: points per class must be >= 1, got " +
                                std::to_string(per_class));
  std::array<std::vector<int64_t>, kNumClasses> members;
  for (size_t i = 0; i < data.size(); ++i)
    members[Idx(data.y[i])].push_back(static_cast<int64_t>(i));
  LabelledPoints out;
  for (int c = 0; c < kNumClasses; ++c) {
    const auto& m = members[c];
    const int64_t n = static_cast<int64_t>(m.size());
    if (n == 0) continue;
    Rng rng(seed, "perception.balance", static_cast<uint64_t>(c));
    auto take = [&](int64_t local) { out.Add(data.x[m[local]], data.y[m[local]]); };
    if (n >= per_class) {
      for (int64_t l : ChooseSorted(n, per_class, rng)) take(l);
      continue;
    }
    for (int64_t q = 0; q < per_class / n; ++q)
      for (int64_t l = 0; l < n; ++l) take(l);
    for (int64_t l : ChooseSorted(n, per_class % n, rng)) take(l);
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
