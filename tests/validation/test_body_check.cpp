// The body-bank check's shortcut (body_penetration with a floor): bank blocks that cannot give a
// penetration above the floor are passed over. Against the whole check (no floor) on the M151
// over the default run's ramp (bed, toe, 20 deg ramp, rounded crest) and on a rutted copy.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "model/bank.hpp"
#include "model/dynamics.hpp"
#include "sim/outcome_monitor.hpp"

namespace egress {
namespace {

// Poses from 0.3 m clear of the bank to 0.15 m into it, pitched -0.4..0.5 rad, over the toe, the
// ramp and the crest; floor = the run's body clearance (0.02 m). Where the whole check finds more
// than the floor, the shortcut finds exactly the same value at the same place (it samples the
// same points); elsewhere it reports no more than the floor. Both kinds of pose occur (counted).
TEST(BodyCheck, TheFloorShortcutFindsEveryPenetrationAboveIt) {
  const RunInputs in = io::load_run(std::string(EGRESS_SOURCE_DIR) + "/studies/run.json");
  const VehicleModel model(in);
  const BankModel& bank = model.bank();
  for (const bool rutted : {false, true}) {
    BankState state(bank);
    if (rutted) {  // a 5 cm rut, 1 m long, every 3 m: blocks with and without straight bank
      for (int k = 0; k < bank.size(); ++k)
        if (static_cast<long>(bank.x_at(k) * 1000.0 + 1e6) % 3000 < 1000) state.current[k] += 0.05;
      state.current_blocks.update(state.current);
    }
    const double floor = in.outcome.body_clearance;
    int above = 0, below = 0;
    std::vector<double> y(model.layout().size(), 0.0);
    for (double x = -4.0; x <= 5.0; x += 0.25)
      for (double th = -0.4; th <= 0.5; th += 0.15)
        for (double sink = -0.3; sink <= 0.15; sink += 0.05) {
          y[StateLayout::x] = x;
          y[StateLayout::theta] = th;
          // Depth of the CG such that the body's lowest corner is `sink` below the bank under it.
          y[StateLayout::z] = 0.0;
          double ax = 0.0, fx = 0.0;
          int ab = 0, fb = 0;
          const double at_zero = body_penetration(in.vehicle, bank, state, y.data(), ax, ab);
          y[StateLayout::z] = sink - at_zero;
          const double all = body_penetration(in.vehicle, bank, state, y.data(), ax, ab);
          const double fast = body_penetration(in.vehicle, bank, state, y.data(), fx, fb, floor);
          if (all > floor) {
            ++above;
            EXPECT_EQ(fast, all) << x << " " << th << " " << sink;
            EXPECT_EQ(fx, ax);
            EXPECT_EQ(fb, ab);
          } else {
            ++below;
            EXPECT_LE(fast, floor) << x << " " << th << " " << sink;
          }
        }
    EXPECT_GT(above, 100) << rutted;
    EXPECT_GT(below, 100) << rutted;
  }
}

}  // namespace
}  // namespace egress
