// A stalled vehicle at rest (MODEL-NOTES 2.23), switched between accepted steps like a gear
// shift (stick/slip in Karnopp's manner, on the whole vehicle).
//
// The rolling formulation (loading arc from the rim's velocity, shear from slip) has no static
// solution as the wheel-centre speed passes through zero: a stalled vehicle rocks at a few cm/s
// about a fixed place for tens of seconds, held by its own rut (the loading arc turns to the rear
// as it rolls back and the rut wall bears on the rim) while its wheels spin. That rocking is the
// soil holding the vehicle; here it sticks instead:
// - stick: when the surge speed is below `rest_speed`, the CG has moved on average slower than
//   half the stuck speed over the last `kStallWindow` (the rolling formulation has shown that
//   the soil holds the vehicle about where it is), and the forces at rest do not drive it forward
//   by more than
//   `kReleaseAcceleration`. The body and axle velocities are set to zero and held; only the
//   wheels spin, digging with their full shear (slip 1 at zero ground speed);
// - slip: as soon as the forces at rest (surge acceleration a with zero velocities, which change
//   only with the wheel speed and the gear) drive it forward by more than kReleaseAcceleration
//   (a vehicle that can climb drives away), or pull it back by more than that beyond what they
//   did when it stuck (the soil held it against those forces, not against larger ones).
// After a release the vehicle rolls for at least `kStallWindow` before it may stick again.
// The switch restarts the integrator at the step's end: no discontinuity enters the derivative.
#pragma once

#include <functional>

#include "egress/model/params.hpp"
#include "model/dynamics.hpp"
#include "sim/position_window.hpp"

namespace egress {

struct RestRules {
  static constexpr double kReleaseAcceleration = 0.05;  ///< [m/s^2], 0.5 % of g
  static constexpr double kStallWindow = 0.5;           ///< [s]
};

/// Whether a resting vehicle stays at rest: `at_rest` are the diagnostics at the resting pose
/// with zero velocities, `a_stuck` the surge acceleration they gave when it stuck [m/s^2].
bool stays_at_rest(const Diagnostics& at_rest, double a_stuck);

/// Whether a stalled vehicle (slow, and in place over the stall window) may stick: it touches
/// the ground and the forces at rest do not drive it away.
bool may_stick(const Diagnostics& at_rest);

/// The stick/slip switch between accepted steps: the stall window, the latch (when the vehicle
/// last broke away, the surge acceleration it stuck against) and the rules above, in one place.
/// The run applies what it decides (simulate.cpp).
class RestSwitch {
 public:
  explicit RestSwitch(const RunInputs& inputs);
  enum class Change {
    none,
    release,  ///< the resting vehicle breaks away: it rolls on
    stick,    ///< the stalled vehicle sticks: its body's velocities vanish, its wheels stand
    stand,    ///< stalled but driven away at rest: it rolls on, its wheels standing
  };
  /// At the end of an accepted step at time t, with the CG at x' and the surge speed u; `resting`
  /// and `all_standing` as the run stands; `at_rest` the diagnostics at the step end's pose with
  /// zero body velocities (computed only when a rule needs them).
  Change decide(double t, double x, double u, bool resting, bool all_standing,
                const std::function<const Diagnostics&()>& at_rest);

 private:
  /// The CG has moved on average slower than half the stuck speed over the last stall window.
  bool stalled() const;

  const RunInputs& in_;
  PositionWindow stall_;  ///< CG x' every kStallWindow / 10
  double released_at_ = -1e300;
  double a_stuck_ = 0.0;  ///< the surge acceleration at rest when the vehicle stuck [m/s^2]
};

/// The reaction that holds a resting vehicle (MODEL-NOTES 2.26), for its history rows: `diag`
/// holds the diagnostics of the resting state y (zero body and axle velocities) as the model
/// evaluates them; the soil forces of each axle in contact (fx, fz, normal_force, thrust) are
/// replaced by the reaction that holds the frozen vehicle (body and axles as one body: the rest
/// state holds them all) still: its surge, heave and pitch balances about the CG (the model's
/// eqs. 41-46 with every acceleration zero: weight, body and wheel buoyancy, the buoyancy's
/// moment and the drive torque's reaction on the body; the hull drag vanishes at rest). Of the
/// reactions that balance, the one of least change: the tangential forces shared in proportion
/// to each axle's Mohr-Coulomb capacity (c b r (beta_1 - beta_2) + N tan phi on its reported
/// patch) and bounded by it, the normal forces nearest each axle's own heave balance (eq. 48).
/// On level frictionless soil the reaction is vertical and carries the weight. Where the soil
/// cannot hold the vehicle (a slope with c = phi = 0) the bounded reaction is reported and the
/// rows show the unbalanced rest. The frozen body's springs need not balance it (it stuck
/// mid-oscillation): that is inside the vehicle. Nothing of the dynamics changes: the wheel spin
/// still sees the standing contact's shear moment (eq. 47).
void hold_reaction(const VehicleModel& model, const double* y, Diagnostics& diag);

}  // namespace egress
