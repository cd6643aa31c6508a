// Initial state: the vehicle settled into static equilibrium at a given x' (MODEL-NOTES 2.24).
#pragma once

#include <string>
#include <vector>

#include "model/bank.hpp"
#include "model/dynamics.hpp"

namespace egress {

struct EquilibriumResult {
  bool converged = false;
  int iterations = 0;      ///< Newton iterations (after the bracketing start)
  bool bracketed = false;  ///< the nested bracketing solve was needed (Newton alone stalled)
  double residual = 0.0;   ///< scaled residual norm at the end [-]
  /// Settled at a jump of the soil force (a wheel's two contact patches merging, whose ground
  /// chord, eq. 4, changes at once), where the balance has no root: at the nested solve's pose
  /// every residual above the acceptance changes sign, by more than 10 times the acceptance,
  /// within 1e-9 m (or rad) of its own unknown. The pose is then that one, `residual` its
  /// residual (the part of the jump that no side of it balances), and `converged` true. Each
  /// residual's own sign change is checked, not that one split of the jump balances them all.
  bool at_jump = false;
  /// No balance, and none of the pitch within the search range (the nested solve's pitch ran
  /// to the edge, the moment of one sign at every pitch it tried: the vehicle tips): the pose
  /// is where, tipping from Newton's best pose towards that edge, a body box first reaches the
  /// bank (outcome_monitor.hpp's body_penetration = 0 to 1e-6 rad of pitch; the first of 20
  /// pitches scanned, then bisected), the heave and axles balanced at each pitch. Not set if the
  /// body touches at the best pose already or nowhere up to the edge (the pose is then the
  /// best). `converged` is false; the run starts high-centred on that pose.
  bool tipped = false;
  std::string message;
};

/// Finds (z'_CG, theta, z_i) with the CG at x'_CG = y[x] such that body heave, pitch and every
/// axle's heave balance under the forces the run starts with (the velocities in y and the
/// contact of `start`): wheels on the bed or afloat, suspension loaded, buoyancy included.
///
/// The vertical balance has regions where its Jacobian vanishes (body fully submerged or clear
/// of the water, wheels clear of the ground), so a Newton step from the wrong side can stay in
/// them. Hence: (1) each axle's heave is a bracketed root (decreasing in z_i); (2) at the
/// bank's pitch the body heave is bracketed between "clear above the water and the bank" (the
/// whole weight unbalanced) and "lowered into the bed" (the soil carries more than the weight),
/// the bracket grown geometrically, and solved by the Illinois method; (3) Newton on all
/// 2 + n_A unknowns with a finite-difference Jacobian solved by Eigen (column-pivoting QR),
/// steps limited to the bracket and backtracked on the residual norm; (4) if Newton stalls
/// (non-smooth soil terms near zero sinkage), the nested bracketed solve: pitch bracketed, and
/// for each pitch the heave bracketed, each axle bracketed, to the acceptance tolerance;
/// (5) where that leaves residuals, each across a jump of the soil force (EquilibriumResult::
/// at_jump), the pose inside the jumps.
/// (6) where the pitch has no balance within its search range, the pose where the tipping
/// vehicle's body reaches the bank (EquilibriumResult::tipped).
/// `y` (size layout().size()) holds x'_CG and the velocities on entry; on return also the pose:
/// Newton's or the polished one where they converge, the nested solve's at a jump, the one where
/// the body reaches the bank for a vehicle that tips (EquilibriumResult::tipped), otherwise the
/// best found (polished).
EquilibriumResult settle(const VehicleModel& model, const BankState& bank,
                         const DiscreteState& start, std::vector<double>& y);

}  // namespace egress
