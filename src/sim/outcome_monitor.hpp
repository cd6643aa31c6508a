// The outcome rules of a run (MODEL-NOTES 3, "Outcomes"), tested after each accepted step in
// order of precedence: capsized, flooded, egressed, high_centred, slid_back, stuck, timeout.
#pragma once

#include <string>
#include <vector>

#include "egress/sim/result.hpp"
#include "model/bank.hpp"
#include "model/dynamics.hpp"
#include "sim/position_window.hpp"

namespace egress {

/// x' of the rearmost vehicle point (wheels and body boxes) for the state y.
double rearmost_x(const Vehicle& vehicle, const StateLayout& layout, const double* y);

/// Deepest penetration of the body boxes into the current bank [m] (MODEL-NOTES 2.9: the
/// report ignores body-bank contact; here it is detected), sampled every ~5 cm and at the
/// corners; `at_x` and `box_index` tell where. Only a penetration above `floor` is looked for:
/// samples in bank blocks that cannot give one are passed over, so below `floor` the value
/// returned is only some value below it (-1e300 if every sample was passed over).
double body_penetration(const Vehicle& vehicle, const BankModel& model, const BankState& bank,
                        const double* y, double& at_x, int& box_index, double floor = -1e300);

/// An upper bound of body_penetration, from the box corners and the bank's block bounds: the
/// lowest corner against the highest bank point under the box's x range (cheap; the monitor
/// takes body_penetration only where this bound exceeds the clearance).
double body_penetration_bound(const Vehicle& vehicle, const BankModel& model, const BankState& bank,
                              const double* y);

/// The deepest water under a wheel centre for the state y: the water surface's height above the
/// original bank profile at the x' of each wheel centre (z' down, 0 at the surface: the
/// profile's z' there), the largest over the axles [m], negative where every centre is over
/// dry ground; `axle` and `at_x` tell where. The fording-depth rule (Vehicle::fording_depth).
double water_under_wheels(const Vehicle& vehicle, const StateLayout& layout, const BankModel& model,
                          const double* y, int& axle, double& at_x);

/// "the water reached the fording depth D m: W m deep under axle A at x = X m" (the flooded
/// outcome's reason without its time).
std::string flooded_reason(double fording_depth, double water, int axle, double at_x);

class OutcomeMonitor {
 public:
  OutcomeMonitor(const RunInputs& inputs, const StateLayout& layout, double goal_x, double x0);

  struct Verdict {
    bool done = false;
    Outcome outcome = Outcome::timeout;
    std::string reason;
  };

  /// Tests the rules at the end of an accepted step (time t, state y, bank as it stood).
  Verdict check(double t, const double* y, const BankModel& model, const BankState& bank);

  double goal_x() const { return goal_x_; }

 private:
  const RunInputs& in_;
  const StateLayout& layout_;
  double goal_x_;
  double max_x_;
  PositionWindow stuck_;  ///< x' every stuck_window / 32, for the stuck rule
};

}  // namespace egress
