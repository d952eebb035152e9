// Fold assignment of the cross-validated proprio experiments (perception/cross_validation.h).
#include "perception/cross_validation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

namespace lagr::perception {
namespace {

using triallog::TerrainClass;

// `per_locale[l]` windows of class `cls[l]` for each locale l.
std::vector<PoolWindow> MakePool(const std::vector<int>& per_locale, const std::vector<int>& cls) {
  std::vector<PoolWindow> pool;
  for (size_t l = 0; l < per_locale.size(); ++l)
    for (int w = 0; w < per_locale[l]; ++w)
      pool.push_back({static_cast<int>(l), w, 0, static_cast<TerrainClass>(cls[l])});
  return pool;
}

TEST(CrossValidation, ProtocolNamesRoundTrip) {
  for (auto p :
       {CvProtocol::kTrainTest, CvProtocol::kStratifiedWindows, CvProtocol::kGroupedLocales})
    EXPECT_EQ(ParseCvProtocol(CvProtocolName(p)), p);
  EXPECT_FALSE(ParseCvProtocol("grouped").has_value());
}

TEST(CrossValidation, StratifiedFoldsBalanceEveryClass) {
  const auto pool = MakePool({40, 25, 13}, {0, 1, 4});
  const auto fold = AssignFolds(pool, 3, CvProtocol::kStratifiedWindows, 5, 7);
  ASSERT_EQ(fold.size(), pool.size());
  std::map<std::pair<int, int>, int> n;  // (class, fold) -> windows
  for (size_t i = 0; i < pool.size(); ++i) ++n[{static_cast<int>(pool[i].cls), fold[i]}];
  for (int c : {0, 1, 4}) {
    int lo = 1 << 30, hi = 0;
    for (int f = 0; f < 5; ++f) lo = std::min(lo, n[{c, f}]), hi = std::max(hi, n[{c, f}]);
    EXPECT_LE(hi - lo, 1) << "class " << c;
  }
  EXPECT_EQ(fold, AssignFolds(pool, 3, CvProtocol::kStratifiedWindows, 5, 7));
  EXPECT_NE(fold, AssignFolds(pool, 3, CvProtocol::kStratifiedWindows, 5, 8));
}

TEST(CrossValidation, GroupedFoldsKeepEveryLocaleWhole) {
  // Seven locales of class 0, three of class 2, two of class 3.
  const std::vector<int> cls = {0, 0, 0, 0, 0, 0, 0, 2, 2, 2, 3, 3};
  const std::vector<int> sizes = {5, 9, 3, 8, 2, 7, 4, 6, 6, 1, 9, 3};
  const auto pool = MakePool(sizes, cls);
  const auto fold = AssignFolds(pool, 12, CvProtocol::kGroupedLocales, 5, 1);
  std::map<int, std::set<int>> folds_of_locale;
  std::map<int, int> locales_in_fold;
  for (size_t i = 0; i < pool.size(); ++i) folds_of_locale[pool[i].locale].insert(fold[i]);
  for (const auto& [l, f] : folds_of_locale) {
    EXPECT_EQ(f.size(), 1u) << "locale " << l;
    ++locales_in_fold[*f.begin()];
  }
  // Dealt round-robin: 12 locales into 5 folds, 2 or 3 each.
  for (int f = 0; f < 5; ++f) {
    EXPECT_GE(locales_in_fold[f], 2);
    EXPECT_LE(locales_in_fold[f], 3);
  }
  EXPECT_THROW(AssignFolds(pool, 12, CvProtocol::kGroupedLocales, 13, 1), std::invalid_argument);
  EXPECT_THROW(AssignFolds(pool, 12, CvProtocol::kGroupedLocales, 1, 1), std::invalid_argument);
  EXPECT_THROW(AssignFolds(pool, 12, CvProtocol::kTrainTest, 5, 1), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
