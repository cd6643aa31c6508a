// A stalled vehicle at rest (MODEL-NOTES 2.23): a stick/slip treatment of the soil reaction on
// the whole vehicle, in Karnopp's manner, switched between accepted steps like a gear shift.
//
// The rolling formulation (loading arc from the rim's velocity, shear from slip) has no static
// solution as the wheel-centre speed passes through zero, and a stalled vehicle rocks at a few
// cm/s. Here, when every point of the body moves slower than `rest_speed` and the soil can hold
// the vehicle against the forces acting on it, the vehicle sticks: its body and axle states are
// held (velocities zero) and only the wheels spin, digging with their full shear (slip 1 at zero
// ground speed). It slips again as soon as the soil can no longer hold it:
// - backward, when the reaction needed to hold it, M |a| (a: the surge acceleration the forces
//   give at rest), exceeds what the soil has not yet mobilised, sum over the wheels in contact
//   of (Mohr-Coulomb limit c A + int sigma tan phi, minus the shear thrust already mobilised);
// - forward, when the forces drive it forward by more than `kReleaseAcceleration` (a vehicle
//   that can climb drives away; the small threshold keeps a vehicle balanced at a ~0 net force
//   from toggling at every step).
// After a release the vehicle rolls for at least `kRestHoldoff` before it may stick again.
#pragma once

#include "egress/model/dynamics.hpp"

namespace egress {

struct RestRules {
  static constexpr double kReleaseAcceleration = 0.05;  ///< [m/s^2], 0.5 % of g
  static constexpr double kRestHoldoff = 0.5;           ///< [s]
};

/// Largest speed of a point of the body in y: CG surge and heave, pitch rate times the
/// farthest axle, axle heave rates [m/s].
double body_speed(const Vehicle& vehicle, const StateLayout& layout, const double* y);

/// Tangential reaction the soil can still add in the forward direction: sum over axles in
/// contact of wheel count x (shear capacity - shear thrust), at least 0 [N].
double hold_reserve(const Vehicle& vehicle, const Diagnostics& diag);

/// Whether the soil holds a vehicle of total mass `mass` at rest against the forces in `diag`
/// (evaluated at the resting pose with zero velocities).
bool soil_holds(const Vehicle& vehicle, const Diagnostics& diag, double mass);

}  // namespace egress
