// Equations of motion of the vehicle (report eqs. 39-64) and the state layout.
//
// State y (size 7 + 2 n_A), the report's storage scheme in Y:
//   index        name        meaning                                            unit  frame
//   0            u           surge velocity of the sprung CG                    m/s   vehicle x
//   1            w           heave velocity of the sprung CG (down positive)    m/s   vehicle z
//   2            Q           pitch rate, nose up positive                       rad/s
//   3            q_w         wheel spin rate, forward rolling positive          rad/s
//   4            x'_CG       CG position                                        m     bank x'
//   5            z'_CG       CG depth below the water surface                   m     bank z'
//   6            theta       pitch angle, nose up positive                      rad
//   7 + i        z_i         wheel-centre offset of axle i below the CG         m     vehicle z
//   7 + n_A + i  zdot_i      its rate                                           m/s   vehicle z
//
// Derivation (free-body diagrams, MODEL-NOTES 2.3, 2.19, 2.20). Bodies: the sprung body
// (M_s, I_ys about its CG), axles as point masses M_ui sliding along the vehicle z axis at
// x_i, and the wheel-spin rotor (all wheels and the drivetrain, one degree of freedom).
// Axle acceleration in the vehicle frame (a = dv/dt + Omega x v, Etkin):
//   a_xi = udot + w Q + 2 Q zdot_i - x_i Q^2 + z_i Qdot                       (eq. 40)
//   a_zi = wdot - u Q - x_i Qdot + zddot_i - z_i Q^2      (eq. 48 lacks these; 2.19)
// Surge of the whole vehicle: M_s (udot + w Q) + sum M_ui a_xi = sum of external x forces.
// Heave of the body alone:    M_s (wdot - u Q) = body external z force - sum D_i (eq. 43).
// Pitch about the sprung CG of body + axles, with M_ui a_zi = F_zi + D_i substituted:
//   I_ys Qdot + sum M_ui z_i a_xi = sum D_i x_i + sum z_i F_xi + body-box buoyancy moments
//                                   + T_w                                     (eq. 45)
// where F_xi, F_zi are the external forces on axle i (soil at the wheel centre, wheel
// buoyancy, its weight). The drivetrain twists the wheels forward and the body nose-up
// (+T_w, as eq. 46 has it; eq. 45's -T_w is the misprint). The soil shear moment T_tau and
// the spin drag D_w act on the rotor only (eq. 47): they reach the body through the rotor's
// reaction T_w and the forces at the wheel centres, so they are NOT added to the pitch
// equation again (eqs. 45-46 count them twice; 2.20). The moment of a force (F_x, F_z) at
// (x, z) about the y axis (nose up positive) is z F_x - x F_z.
// Neglected, as in the report: the gyroscopic coupling of wheel spin with pitch (I_w Qdot)
// and the engine's (its crankshaft lies along x, so it has none in pitch).
#pragma once

#include <vector>

#include "egress/model/params.hpp"
#include "model/bank.hpp"
#include "model/soil_wheel.hpp"

namespace egress {

/// Named access to the state vector (see the table above).
struct StateLayout {
  int n_axles = 0;
  static constexpr int u = 0, w = 1, q = 2, qw = 3, x = 4, z = 5, theta = 6;
  int size() const { return 7 + 2 * n_axles; }
  int zi(int i) const { return 7 + i; }
  int zdi(int i) const { return 7 + n_axles + i; }
};

/// The body's pose in the bank frame: the CG's position and the pitch's sine and cosine, with
/// the frame transform of eq. 29 (vehicle-frame points and vectors into the bank frame).
struct BodyPose {
  double x = 0.0;  ///< x'_CG [m]
  double z = 0.0;  ///< z'_CG [m]
  double s = 0.0;  ///< sin(theta)
  double c = 1.0;  ///< cos(theta)
  /// The pose of state y.
  static BodyPose of(const double* y);
  /// Bank-frame position of the vehicle-frame point (px, pz) (eq. 29).
  double bank_x(double px, double pz) const { return x + px * c + pz * s; }
  double bank_z(double px, double pz) const { return z - px * s + pz * c; }
  /// Bank-frame components of the vehicle-frame vector (vx, vz) (eqs. 49-50).
  double along_x(double vx, double vz) const { return vx * c + vz * s; }
  double along_z(double vx, double vz) const { return -vx * s + vz * c; }
};

/// What changes only between accepted steps (MODEL-NOTES 2.10, 2.12).
struct DiscreteState {
  int gear = 1;
  double time_in_gear = 0.0;
  /// The clutch is open after a gear change (Drivetrain::shift_time): no drive torque until
  /// t = torque_cut_until [s], a step boundary (simulate.cpp).
  bool torque_cut = false;
  double torque_cut_until = 0.0;
  /// The slip limiter's throttle (Driver::slip_limit), piecewise constant between its samples:
  /// the engine sees min(driver's throttle, throttle_limit); 1: not limited.
  double throttle_limit = 1.0;
  /// The hold-gear-on-bank rule has engaged (Driver::hold_gear_on_bank): it stays engaged.
  bool holding = false;
  /// The vehicle is at rest, held by the soil (MODEL-NOTES 2.23; simulate.cpp decides when):
  /// the body and axle states do not change, only the wheels spin.
  bool resting = false;
  /// Per axle: the loading direction held for speeds below loading_arc_speed [rad]
  /// (soil_wheel.hpp). kRestDirection (NaN): the wheel is at rest, the whole rim loads.
  std::vector<double> held_direction;
  /// Per axle: the wheel stands (MODEL-NOTES 2.25): it has not rolled since the run started
  /// from rest or the vehicle stuck (simulate.cpp sets and clears it between steps). Its
  /// contact is the whole interference arc, blended into the loading arc as the wheel centre
  /// reaches the loading-arc speed (standing_arc), and it shears the soil only as it starts to
  /// turn or move. Empty: no wheel stands.
  std::vector<char> standing;
};

/// Per-axle quantities of one derivative evaluation (for outputs and outcome tests).
struct AxleForces {
  double x = 0.0, z = 0.0;    ///< wheel centre, bank frame [m]
  double vx = 0.0, vz = 0.0;  ///< wheel-centre velocity, bank frame [m/s]
  double direction = 0.0;     ///< loading direction used [rad]
  WheelSoil soil;             ///< one wheel
  double buoyancy = 0.0;      ///< all wheels of the axle [N]
  double spin_drag = 0.0;     ///< all wheels of the axle, signed with q_w [N m]
  double suspension = 0.0;    ///< D_i (eq. 27) [N]
  /// External force on the axle (soil, wheel buoyancy, its weight), vehicle frame [N]
  double fx = 0.0, fz = 0.0;
};

/// The forces of one evaluation, gathered once (VehicleModel::gather, the first stage: MuJoCo's
/// position and velocity stages): the sums over the axles that the equations of motion and the
/// static balance read. Each axle's heave balance F_zi + D_i goes to the caller's array.
struct Loads {
  double wheel_torque = 0.0;   ///< T_w (none in the static balance) [N m]
  double surge = 0.0;          ///< external x forces on body and axles, vehicle frame [N]
  double heave = 0.0;          ///< the body's z force less sum D_i (eq. 44's right side) [N]
  double pitch = 0.0;          ///< applied pitch moment (eq. 45's right side) [N m]
  double spin_resist = 0.0;    ///< sum over the wheels of T_tau + D_w [N m]
  double body_buoyancy = 0.0;  ///< [N]
  double sum_mz = 0.0;         ///< Mbar_u = sum M_ui z_i [kg m]
  double sum_mzz = 0.0;        ///< sum M_ui z_i^2 [kg m^2]
  double inert_x = 0.0;        ///< sum M_ui (w Q + 2 Q zdot_i - x_i Q^2) [N]
  double inert_q = 0.0;        ///< sum M_ui z_i (w Q + 2 Q zdot_i - x_i Q^2) [N m]
};

/// The body's accelerations from the loads (eqs. 58-62) and the wheel spin's (eq. 47).
struct Accelerations {
  double udot = 0.0, wdot = 0.0, qdot = 0.0, qw_dot = 0.0;
};

struct Diagnostics {
  std::vector<AxleForces> axles;
  double engine_speed = 0.0;   ///< [rad/s]
  double wheel_torque = 0.0;   ///< T_w [N m]
  double body_buoyancy = 0.0;  ///< [N]
  /// Surge acceleration the forces give, also while resting (then the soil holds it) [m/s^2]
  double free_surge_acceleration = 0.0;
};

/// The const description of one run (MuJoCo's mjModel): the vehicle, its inputs and the bank
/// model. What a run changes (bank state, discrete state) is passed to each call.
class VehicleModel {
 public:
  /// Keeps a reference to `inputs`, which must outlive the model; builds the bank model.
  explicit VehicleModel(const RunInputs& inputs);

  const StateLayout& layout() const { return layout_; }
  const RunInputs& inputs() const { return in_; }
  const BankModel& bank() const { return bank_; }

  /// dy/dt at (y, bank state, discrete): gather, accelerations, the state rates. Pure:
  /// allocates nothing, changes nothing. `diag` may be null; when given it must have one entry
  /// per axle.
  void derivatives(const BankState& bank, const DiscreteState& discrete, const double* y,
                   double* dy, Diagnostics* diag) const;

  /// The diagnostics of derivatives() at (y, bank state, discrete) without the state rates
  /// (`diag` with one entry per axle).
  void diagnostics(const BankState& bank, const DiscreteState& discrete, const double* y,
                   Diagnostics& diag) const;

  /// Stage 1: the forces at (y, bank state, discrete), with the drive torque or without it (the
  /// static balance). Each axle's heave balance F_zi + D_i into axle_net[i] (may be null); each
  /// axle's forces into axles[i] (may be null).
  Loads gather(const BankState& bank, const DiscreteState& discrete, const double* y, bool drive,
               double* axle_net, AxleForces* axles) const;
  /// Stage 2: the accelerations the loads give at y (the surge-pitch 2x2 system, eqs. 58-62;
  /// the wheel spin, eq. 47, in gear `gear`).
  Accelerations accelerations(const Loads& loads, const double* y, int gear) const;

  /// Residuals of the vertical balance for the equilibrium search: body heave, pitch, each
  /// axle's heave [N, N m] at the pose (z'_CG, theta, z_i) in y, with y's velocities and the
  /// contact of `discrete` (the run's start: its loading direction and wheel speed, so that the
  /// settled start is in vertical balance under the soil forces the run starts with), without
  /// the drive torque.
  void static_residuals(const BankState& bank, const DiscreteState& discrete, const double* y,
                        double* residual) const;

  /// Heave balance of axle i alone (F_zi + D_i of eq. 48) with the body pose in y [N];
  /// decreasing in z_i. For the equilibrium search.
  double axle_static_residual(const BankState& bank, const DiscreteState& discrete, const double* y,
                              int i) const;

  /// Full-immersion buoyancy of the body boxes [N] (for scaling the hull drag).
  double full_body_buoyancy() const { return full_body_buoyancy_; }
  const GaussRule& gauss() const { return gauss_; }
  SoilWheelSettings soil_settings() const { return soil_settings_; }

  /// Weight, buoyancy of the body boxes (eqs. 28-38) and the optional hull drag, in the
  /// vehicle frame, with the buoyancy's moment about the CG (z F_x - x F_z).
  struct BodyForces {
    double fx = 0.0, fz = 0.0, buoyancy = 0.0, buoyancy_moment = 0.0;
  };
  /// The body's forces at CG depth zcg, pitch sine and cosine s, c and surge speed u.
  BodyForces body_forces(double zcg, double s, double c, double u) const;

 private:
  /// Stage 3: the state rates from the accelerations (eqs. 47, 49-50, 63-64); dy[zdi] holds
  /// each axle's net vertical force on entry.
  void write_rates(const double* y, const BodyPose& pose, const Accelerations& a, double* dy) const;
  /// gather() at the body pose of y, `pose`.
  Loads gather(const BankState& bank, const DiscreteState& discrete, const double* y,
               const BodyPose& pose, bool drive, double* axle_net, AxleForces* axles) const;
  /// The forces on axle i at (y, bank state, discrete) for the body pose `pose`.
  AxleForces axle_forces(const BankState& bank, const DiscreteState& discrete, int i,
                         const double* y, const BodyPose& pose) const;

  const RunInputs& in_;
  BankModel bank_;
  StateLayout layout_;
  GaussRule gauss_;
  SoilWheelSettings soil_settings_;
  std::vector<double> spin_inertia_;  ///< per gear, eq. 47's I_w (drivetrain.hpp) [kg m^2]
  double total_mass_ = 0.0;
  double rho_g_ = 0.0;
  double full_body_buoyancy_ = 0.0;
};

/// Suspension spring force S_p at wheel-centre offset z (eq. 25): k_u and k_l replace k
/// beyond the stops. Positive separates wheel and body.
double spring_force(const Suspension& s, double z);
/// Damper force S_d at wheel-centre rate zdot (eq. 26), with blow-off.
double damper_force(const Suspension& s, double zdot);

}  // namespace egress
