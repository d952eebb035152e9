// core::StageProfile: per-stage wall-clock times, in first-seen order, nested stages apart.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "core/profile.h"

namespace lagr::core {
namespace {

TEST(StageProfile, SumsCallsInFirstSeenOrder) {
  StageProfile p;
  p.Add("physics", 1.0);
  p.Add("synthesis", 2.0);
  p.Add("physics", 0.5);
  p.Add("wav", 0.25, "synthesis");
  const auto s = p.Stages();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "physics");
  EXPECT_DOUBLE_EQ(s[0].seconds, 1.5);
  EXPECT_EQ(s[0].calls, 2);
  EXPECT_EQ(s[2].within, "synthesis");
  EXPECT_DOUBLE_EQ(p.TopLevelSeconds(), 3.5);  // the nested stage is not counted twice
}

TEST(StageProfile, TimeReturnsTheResultAndCountsEvenOnException) {
  StageProfile p;
  EXPECT_EQ(p.Time("a", [] { return 42; }), 42);
  EXPECT_THROW(p.Time("b", []() -> int { throw std::runtime_error("x"); }), std::runtime_error);
  const auto s = p.Stages();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].calls, 1);
  EXPECT_GE(s[0].seconds, 0);
}

TEST(StageProfile, ThreadSafeAdd) {
  StageProfile p;
  std::vector<std::thread> t;
  for (int i = 0; i < 4; ++i)
    t.emplace_back([&] {
      for (int k = 0; k < 1000; ++k) p.Add("w", 0.001, "top");
    });
  for (auto& th : t) th.join();
  EXPECT_EQ(p.Stages()[0].calls, 4000);
  EXPECT_NEAR(p.Stages()[0].seconds, 4.0, 1e-9);
}

TEST(StageProfile, TableHasSharesOtherAndReference) {
  StageProfile p;
  p.Add("physics", 1.0);
  p.Add("synthesis", 2.0);
  p.Add("wav", 0.5, "synthesis");
  const std::string t = p.Table(4.0, 40.0);
  EXPECT_NE(t.find("| physics | 1.000 | 25.0 % | 40.0 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| of which wav | 0.500 | 25.0 % | |"), std::string::npos) << t;
  EXPECT_NE(t.find("| other | 1.000 | 25.0 % | 40.0 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| **whole** | 4.000 | 100.0 % | 10.0 |"), std::string::npos) << t;
  // The nested stage comes right after its parent.
  EXPECT_LT(t.find("synthesis"), t.find("of which wav"));
}

}  // namespace
}  // namespace lagr::core
