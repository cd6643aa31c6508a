// PositionWindow (sim/position_window.hpp): the sliding window of positions that the rest
// switch's stall test and the stuck outcome read.
#include <gtest/gtest.h>

#include "sim/position_window.hpp"

namespace egress {
namespace {

// Sampled every 0.1 s over 4 intervals, recorded at step ends that fall between instants: each
// instant a step passes over gets the step end's position, the window is full after 5 instants,
// and its progress is the newest sample less the one 4 intervals before (x = 2 t here, so
// 0.8 m once the instants are recorded at their own times).
TEST(PositionWindow, RecordsEachInstantOnceAndMeasuresTheLastWindow) {
  PositionWindow w(4, 0.1);
  w.record(0.0, 0.0);  // instant 0
  EXPECT_FALSE(w.full());
  w.record(0.25, 0.5);  // instants 1, 2 get the step end's x
  w.record(0.25, 9.0);  // nothing new: instants up to 0.25 s are recorded
  EXPECT_FALSE(w.full());
  w.record(0.45, 0.9);  // instants 3, 4: full
  ASSERT_TRUE(w.full());
  EXPECT_DOUBLE_EQ(w.progress(), 0.9 - 0.0);
  for (int k = 5; k <= 12; ++k) w.record(0.1 * k, 0.2 * k);  // one instant each, x = 2 t
  EXPECT_NEAR(w.progress(), 0.8, 1e-12);
}

}  // namespace
}  // namespace egress
