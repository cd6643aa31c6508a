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
  /// No balance before the body reaches the bank: lowered at the bank's pitch and let go, the
  /// vehicle turns the way its pitch moment (the heave and axles balanced at each pitch) turns
  /// it, and a body box reaches the bank before that moment changes sign (or is in it at the
  /// bank's pitch already). The pose is the first touch (outcome_monitor.hpp's
  /// body_penetration = 0 to 1e-6 rad of pitch, the march's steps bisected). `converged` is
  /// false; the run starts high-centred on that pose.
  bool tipped = false;
  /// With `tipped`: the body is in the bank at the bank's pitch already (no turning needed).
  bool lowered_onto_body = false;
  /// Newton's balance is unstable in pitch (the vehicle would tip away from it) and, lowered at
  /// the bank's pitch, the vehicle neither finds a stable one nor reaches the bank with its
  /// body within the search: the start is that unstable balance (`converged` true).
  bool unstable = false;
  std::string message;
};

/// Finds (z'_CG, theta, z_i) with the CG at x'_CG = y[x] such that body heave, pitch and every
/// axle's heave balance under the forces the run starts with (the velocities in y and the
/// contact of `start`): wheels on the bed or afloat, suspension loaded, buoyancy included.
///
/// The vertical balance has regions where its Jacobian vanishes (body fully submerged or clear
/// of the water, wheels clear of the ground), so a Newton step from the wrong side can stay in
/// them; and it can have several roots (the M151 under deep water balances on both axles, and,
/// unstably, on its front wheels with its buoyant tail afloat). Hence: (1) each axle's heave is a
/// bracketed root (decreasing in z_i); (2) at the bank's pitch the body heave is bracketed
/// between "clear above the water and the bank" (the whole weight unbalanced) and "lowered into
/// the bed" (the soil carries more than the weight), the bracket grown geometrically, and solved
/// by the Illinois method; (3) Newton on all 2 + n_A unknowns with a finite-difference Jacobian
/// solved by Eigen (column-pivoting QR), steps limited to the bracket and backtracked on the
/// residual norm, stopped where 5 iterations have not halved the norm (a start without a smooth
/// root on the wheels, which (4) settles); its root is the start if it is stable in pitch (the
/// pitch moment, heave and axles re-balanced, falls as the pitch rises); (4) otherwise the march
/// (MODEL-NOTES 2.24, 2.27): from the bank's pitch, in the direction the pitch moment turns the
/// vehicle, with the heave and axles balanced at each pitch, to the first sign change of the moment
/// (bracketed, solved as a 1-D root, then polished by Newton safeguarded by the bracket) or the
/// first pitch where the body reaches the bank (EquilibriumResult::tipped); (5) where the bracketed
/// root leaves residuals, each across a jump of the soil force (EquilibriumResult::at_jump),
/// the pose inside the jumps. Where the march reaches the edge of its search (the capsize pitch
/// limit, OutcomeRules::pitch_limit, or 0.5 rad from the bank's pitch if farther) with the body
/// clear, there is no equilibrium (Newton's unstable one aside,
/// EquilibriumResult::unstable).
///
/// Cost (bench/bench_settle.cpp): the nested roots are warm-started (the heave at the bank's
/// pitch from where a wheel first touches the ground, every later root from the last one within
/// twice its last move), and at each pitch of (4) the heave and axles are balanced first by a
/// Newton solve on (z, z_i) from the neighbouring pitch's balance, the bracketed roots only where
/// that does not converge. The same roots to their tolerances: the starts agree with the
/// unaccelerated solve's to 5e-11 (m, rad) on studies/scenario_sample.json, except inside a jump
/// of the soil force (EquilibriumResult::at_jump), where the pose is any point of the jump the
/// nested solve ends at.
/// `y` (size layout().size()) holds x'_CG and the velocities on entry; on return also the pose:
/// Newton's where it is stable, the march's balance (polished) or the pose inside a jump, the
/// one where the body reaches the bank (EquilibriumResult::tipped), otherwise Newton's best.
EquilibriumResult settle(const VehicleModel& model, const BankState& bank,
                         const DiscreteState& start, std::vector<double>& y);

}  // namespace egress
