// Rigid wheel on Bekker/Janosi soil: contact angles, pre-compaction, normal and shear
// stress, forces and the shear moment (report eqs. 1-19, "Soil-Wheel Interactions").
//
// Angles beta are measured at the wheel centre from the downward vertical, positive toward
// the front (+x'): the rim point at beta is c + r (sin beta, cos beta) in the bank frame
// (z' down). The report's gamma (from the horizontal) is pi/2 - beta up to its orientation;
// the formulas below are the report's, rewritten for beta.
//
// Contact (MODEL-NOTES 2.17): the soil is loaded only on the part of the rim moving into it,
// the loading arc {beta : n(beta) . d > 0}, d the direction of the wheel-centre velocity v.
// Below `loading_arc_speed` v0 the direction blends, continuously in v, into the one held
// from the last accepted step at which the wheel moved faster (a discrete state, changed
// between steps only), and below kHeavePhaseBand v0 the axle's own heave rate h counts only in
// part in v (loading_direction has the formula). Widening the
// arc at low speed instead, as MODEL-NOTES suggests, brings the rutted soil behind a
// stalling wheel into the patch, where it touches the rim tangentially: the patch then
// flickers and the step size collapses (seen: 10^6 steps for 1 s of a stalled climb). Contact runs
// are where the current bank is above the rim, their ends found exactly on the piecewise-linear
// profile; the envelope of the runs clipped to the loading arc is the patch [beta_2, beta_1] (eqs.
// 8-12 integrate over it); the original bank gives [beta_20, beta_10], the ground chord (theta_G,
// eq. 4) and, with the patch, the stress shape interval (eqs. 1-2: from the current exit to the
// original entry, pre-compaction, fig. 6).
#pragma once

#include <limits>
#include <optional>
#include <vector>

#include "egress/model/params.hpp"
#include "model/bank.hpp"

namespace egress {

/// Gauss-Legendre rule on [-1, 1].
struct GaussRule {
  static constexpr int kMaxPoints = 64;  ///< the most a run file may ask for
  explicit GaussRule(int points);
  std::vector<double> nodes;
  std::vector<double> weights;
};

/// A beta-interval [lo, hi] inside the lower half [-pi/2, pi/2] of the rim.
struct Arc {
  double lo = 0.0, hi = 0.0;
  double sin_lo = 0.0, sin_hi = 0.0;  ///< sin(lo), sin(hi): the arc's x extent / r
};
/// A contact arc: one piece of the lower rim, or none (a wheel moving straight up).
using ContactArc = std::optional<Arc>;

/// The band of speeds over which the axle's own heave rate phases into the loading direction,
/// as a multiple of the phase speed v0: below kHeavePhaseBand v0 (loading_direction).
inline constexpr double kHeavePhaseBand = 1.5;
static_assert(kHeavePhaseBand >= 1.0, "the heave band must hold the held-direction blend below v0");

/// Direction that sets the loading arc from the wheel centre's velocity v = (vx, vz), of which
/// h = (hx, hz) is the suspension's own heave rate: atan2(vz, vx) when |v| >= v_h =
/// kHeavePhaseBand v0 (v0 = phase_speed); below v_h the direction of v - (1 - w) h, the heave
/// rate counted with the weight w = 1 - (1 - |v|^2 / v_h^2)^2 (0 at rest, 1 from v_h up); below
/// v0 besides, the held direction enters with the weight f = 1 - |v|^2 / v0^2 (1 at rest): the
/// direction of (v - (1 - w) h) / v0 + f (cos held, sin held). A heave rate at full weight made
/// the soil an unsprung damper F' / |v| (F' the force's change per radian of direction, about
/// 2 F) and held slow rolling at the explicit stability limit (docs/model.md); the weight w
/// bounds it by 1.09 F' / v_h.
/// NaN held gives NaN (the whole rim).
/// `sin_psi` (may be null) gets sin of the direction, from the direction's vector (no sine).
double loading_direction(double vx, double vz, double hx, double hz, double phase_speed,
                         double held, double* sin_psi = nullptr);

/// The loading arc for a loading direction psi (angle of v in the bank frame, atan2(vz, vx)),
/// intersected with the lower half of the rim: the half of the rim facing the direction.
/// NaN psi: the whole lower half (a wheel at rest, for the static equilibrium).
ContactArc loading_arc(double psi);
/// The same given sin(psi) (loading_direction's).
ContactArc loading_arc(double psi, double sin_psi);

/// The x range [wa, wb] (relative to the wheel centre) of a loading arc on a rim of radius r:
/// on the lower half x = r sin(beta) is monotone, so the arc spans r sin(lo)..r sin(hi) (no
/// arc: an empty range, wa > wb).
void loading_window(const ContactArc& arc, double r, double& wa, double& wb);

/// Loading direction of a wheel at rest: every rim point may be loaded.
inline constexpr double kRestDirection = std::numeric_limits<double>::quiet_NaN();

/// How much of the standing contact a standing wheel keeps at speed `speed` (MODEL-NOTES 2.25):
/// (1 - s^2 / v_s^2)^2 below the blend speed v_s, 0 from it up. 1 at rest, C1 at v_s and smooth
/// (a function of s^2) where the speed passes through zero.
double standing_weight(double speed, double blend_speed);

/// The contact arc of a standing wheel (one that has not rolled since it was put down or stuck,
/// DiscreteState::standing): the loading arc widened toward the whole lower rim by `weight`
/// (standing_weight of the wheel-centre speed): each end moves the fraction `weight` of the way
/// to its end of the lower half. weight 1: the whole lower rim, the report's contact over the
/// whole interference arc (eqs. 1-4) for a wheel that has not moved; weight 0: `loading`
/// unchanged, bit for bit. An empty loading arc (moving straight up) widens about the rim's
/// bottom.
ContactArc standing_arc(const ContactArc& loading, double weight);

/// Result for ONE wheel.
struct WheelSoil {
  bool contact = false;
  double fx = 0.0;            ///< soil force on the wheel, bank x' [N]
  double fz = 0.0;            ///< soil force on the wheel, bank z' (down) [N]
  double shear_moment = 0.0;  ///< T_tau = b r^2 int tau (eq. 12), opposing forward spin [N m]
  double slip = 0.0;          ///< regularised slip (MODEL-NOTES 2.4) [-]
  double sinkage = 0.0;       ///< deepest rim point below the original ground chord [m]
  /// The ground normal (into the soil, bank frame) of the patch the outputs describe: (sin,
  /// cos) of theta_G. Kept rather than the angle, which only outputs need.
  double ground_nx = 0.0, ground_nz = 1.0;
  /// theta_G, uphill positive [rad]
  double ground_slope() const;
  double normal_force = 0.0;  ///< force component along the ground normal (up) [N]
  double thrust = 0.0;        ///< force component along the ground, forward [N]
  double beta_exit = 0.0;     ///< patch [beta_2, beta_1] (valid with contact) [rad]
  double beta_entry = 0.0;
};

struct SoilWheelSettings {
  double slip_speed_floor = 0.05;  ///< [m/s]
};

/// Contact runs of a circle of radius r centred at (xc, zc) with a profile on the bank grid
/// inside the window X = x - xc in [wa, wb] (-r <= wa < wb <= r; the whole lower semicircle is
/// [-r, r]), as X of the run ends; a run reaching an end of the window ends there. Returns the
/// number of runs (at most max_runs; further runs are merged into the last). `profile` is the
/// original or a current profile on the model's grid.
int contact_runs(const BankModel& model, const ProfileRef& profile, double xc, double zc, double r,
                 double wa, double wb, double* run_lo, double* run_hi, int max_runs);

/// Where a straight profile is inside a circle of radius r (the bank above the lower rim, as
/// contact_runs counts it): for the line through (xa, za) and (xb, zb), xa < xb (X relative to
/// the centre, zrel = z' - zc, down positive), the open interval (lo, hi) of X in which zrel < 0
/// or X^2 + zrel^2 < r^2; one interval within |X| <= r (infinite ends where unbounded, lo >= hi
/// where empty). contact_runs solves straight blocks with it.
void rim_line_interval(double r, double xa, double za, double xb, double zb, double& lo,
                       double& hi);

/// How a wheel's rim moves: its centre, the centre's velocity, its spin and its loading
/// direction.
struct RimMotion {
  double x = 0.0, z = 0.0;    ///< wheel centre, bank frame [m]
  double vx = 0.0, vz = 0.0;  ///< its velocity, bank frame [m/s]
  double spin = 0.0;          ///< q_w, forward rolling positive [rad/s]
  /// Loading direction psi (loading_direction; kRestDirection: at rest, the whole rim) [rad]
  double direction = 0.0;
};

/// Soil forces on one wheel moving as `rim`. Pure: reads the bank as it stands.
WheelSoil soil_wheel(const BankModel& model, const BankState& state, const Wheel& wheel,
                     const RimMotion& rim, const GaussRule& rule,
                     const SoilWheelSettings& settings);
/// The same with the contact arc given (loading_arc(psi, sin psi): the derivative has the
/// direction's sine without a library call; or a standing_arc) and the shear scaled by
/// `shear_weight` (1: the rolling law, eqs. 5-6; a standing wheel that has not yet turned or
/// moved has sheared nothing: 1 - standing_weight of its rim and centre speeds). A NaN
/// direction (at rest, the static equilibrium) gives no shear whatever `shear_weight` is.
WheelSoil soil_wheel(const BankModel& model, const BankState& state, const Wheel& wheel,
                     const RimMotion& rim, const ContactArc& arc, const GaussRule& rule,
                     const SoilWheelSettings& settings, double shear_weight = 1.0);

/// Regularised longitudinal slip (eq. 7 and MODEL-NOTES 2.4) for rim speed v_rim = r q_w and
/// ground-parallel centre speed u_g, both for forward rolling: driving (v_rim >= u_g)
/// s = (v_rim - u_g) / max(v_rim, floor); skidding s = (v_rim - u_g) / max(u_g, floor).
double regularised_slip(double v_rim, double u_g, double floor);

}  // namespace egress
