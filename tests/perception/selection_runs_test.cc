// The runs of the learned sensor selection (perception/proprio_experiment.h SelectionRuns), fast:
// the slow CLI tests run a reduced selection only. With the thesis defaults (19 signals, sets of
// one or two, windows 0.2 and 0.4 s) it is every one of the 190 sets at both windows, once.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "perception/proprio_experiment.h"

namespace lagr::perception {
namespace {

std::vector<std::string> Signals(int n) {
  std::vector<std::string> s;
  for (int i = 0; i < n; ++i) s.push_back("sig" + std::to_string(i));
  return s;
}

TEST(SelectionRunsTest, EverySetOfOneOrTwoAtEveryWindowExactlyOnce) {
  const std::vector<std::string> sensors = Signals(19);
  const perception::SelectionSpec sel;  // the documented defaults: the thesis's selection
  ASSERT_EQ(sel.window_s, (std::vector<double>{0.2, 0.4}));
  ASSERT_EQ(sel.max_sensors, 2);
  const std::vector<RunSpec> runs = SelectionRuns(sensors, sel);
  ASSERT_EQ(runs.size(), 380u);
  std::set<std::pair<std::vector<std::string>, double>> seen;
  for (const RunSpec& r : runs) {
    ASSERT_TRUE(r.sensors.size() == 1 || r.sensors.size() == 2) << r.SensorLabel();
    if (r.sensors.size() == 2) {
      EXPECT_NE(r.sensors[0], r.sensors[1]);
    }
    EXPECT_TRUE(seen.insert({r.sensors, r.window_s}).second)
        << r.SensorLabel() << " at " << r.window_s << " s twice";
  }
  // Every set of the 19 at both windows: 19 singles + 171 pairs = 190 sets, i < j in order.
  for (double w : sel.window_s) {
    int sets = 0;
    for (size_t i = 0; i < sensors.size(); ++i) {
      sets += seen.count({{sensors[i]}, w});
      for (size_t j = i + 1; j < sensors.size(); ++j)
        sets += seen.count({{sensors[i], sensors[j]}, w});
    }
    EXPECT_EQ(sets, 190) << w;
  }
  // The order: window by window, the singles in sensor order, then the pairs (i < j).
  EXPECT_EQ(runs[0].sensors, std::vector<std::string>{"sig0"});
  EXPECT_EQ(runs[0].window_s, 0.2);
  EXPECT_EQ(runs[18].sensors, std::vector<std::string>{"sig18"});
  EXPECT_EQ(runs[19].sensors, (std::vector<std::string>{"sig0", "sig1"}));
  EXPECT_EQ(runs[189].sensors, (std::vector<std::string>{"sig17", "sig18"}));
  EXPECT_EQ(runs[190].sensors, std::vector<std::string>{"sig0"});
  EXPECT_EQ(runs[190].window_s, 0.4);
  EXPECT_EQ(runs[379].window_s, 0.4);
}

TEST(SelectionRunsTest, SinglesOnlyWhenMaxSensorsIsOne) {
  perception::SelectionSpec sel;
  sel.max_sensors = 1;
  sel.window_s = {0.2};
  const std::vector<RunSpec> runs = SelectionRuns(Signals(19), sel);
  ASSERT_EQ(runs.size(), 19u);
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].sensors, std::vector<std::string>{"sig" + std::to_string(i)});
    EXPECT_EQ(runs[i].window_s, 0.2);
  }
}

}  // namespace
}  // namespace lagr::perception
