#include "perception/mode_filter.h"

#include <gtest/gtest.h>

namespace lagr::perception {
namespace {

using triallog::TerrainClass;
constexpr TerrainClass G = TerrainClass::kGrass, L = TerrainClass::kGrassLeaves,
                       B = TerrainClass::kBramble;

TEST(ModeFilterTest, IsolatedErrorsAreRelabelledByTheirNeighbours) {
  EXPECT_EQ(ModeFilter({G, G, L, G, G, G, B, G, G}),
            (std::vector<TerrainClass>{G, G, G, G, G, G, G, G, G}));
}

TEST(ModeFilterTest, ABoundaryBetweenRunsStays) {
  const std::vector<TerrainClass> p = {G, G, G, G, B, B, B, B};
  EXPECT_EQ(ModeFilter(p), p);
}

TEST(ModeFilterTest, TiesKeepTheCentreAndEndsUseTruncatedWindows) {
  // Window of the centre (index 2): G L L G B -> G and L tie with 2 votes; the centre is L.
  EXPECT_EQ(ModeFilter({G, L, L, G, B})[2], L);
  // First element: window {G, L, L}: L wins.
  EXPECT_EQ(ModeFilter({G, L, L, G, B})[0], L);
  EXPECT_TRUE(ModeFilter({}).empty());
  EXPECT_EQ(ModeFilter({B}), (std::vector<TerrainClass>{B}));
}

TEST(ModeFilterTest, WidthOneIsTheIdentityAndEvenWidthsAreRejected) {
  const std::vector<TerrainClass> p = {G, L, B, L};
  EXPECT_EQ(ModeFilter(p, 1), p);
  EXPECT_THROW(ModeFilter(p, 4), std::invalid_argument);
}

}  // namespace
}  // namespace lagr::perception
