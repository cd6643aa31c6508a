// What one run returns: outcome, summary metrics, history and the final bank.
// Internal frames and SI units (see model/params.hpp); the io layer converts for files.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace egress {

enum class Outcome {
  egressed,
  stuck,
  slid_back,
  capsized,
  high_centred,
  flooded,  ///< the water reached the vehicle's fording depth (Vehicle::fording_depth)
  timeout,
  numerical_failure,
};

/// The file/output name of an outcome ("egressed", "stuck", ...).
const char* to_string(Outcome o);

/// Per-axle sample of a history row (per axle: both wheels together where a force).
struct AxleSample {
  double x = 0.0;             ///< wheel-centre x' [m]
  double z = 0.0;             ///< wheel-centre z' (down) [m]
  double suspension_z = 0.0;  ///< z_i, wheel centre below the CG in the vehicle frame [m]
  double sinkage = 0.0;       ///< deepest point of the rim below the original bank [m]
  double slip = 0.0;          ///< regularised slip (MODEL-NOTES 2.4) [-]
  double normal_force = 0.0;  ///< soil force normal to the local ground, both wheels [N]
  double thrust = 0.0;        ///< soil force along the local ground, both wheels [N]
  double spin_drag = 0.0;     ///< hydrodynamic spin drag torque, both wheels [N m]
  double buoyancy = 0.0;      ///< wheel buoyancy, both wheels [N]
};

struct HistoryRow {
  double t = 0.0;              ///< [s]
  double x = 0.0;              ///< CG x' [m]
  double z = 0.0;              ///< CG z' (down) [m]
  double pitch = 0.0;          ///< [rad], nose up positive
  double u = 0.0;              ///< surge speed, vehicle frame [m/s]
  double w = 0.0;              ///< heave speed, vehicle frame, down positive [m/s]
  double pitch_rate = 0.0;     ///< Q [rad/s]
  double wheel_speed = 0.0;    ///< q_w [rad/s]
  int gear = 1;                ///< 1-based
  double engine_speed = 0.0;   ///< [rad/s]
  double wheel_torque = 0.0;   ///< T_w, engine-side torque at the wheels, all wheels [N m]
  double body_buoyancy = 0.0;  ///< [N]
  std::vector<AxleSample> axles;
};

/// Bank as it stood at the end of the run: the grid, the original and the rutted profile.
struct BankSnapshot {
  double x0 = 0.0;               ///< x' of the first grid point [m]
  double dx = 0.0;               ///< grid spacing [m]
  std::vector<double> original;  ///< z' (down) [m]
  std::vector<double> current;   ///< z' (down) [m]
};

struct RunResult {
  Outcome outcome = Outcome::numerical_failure;
  std::string reason;  ///< short text: what decided the outcome
  bool egressed = false;
  double egress_time = 0.0;          ///< valid only when egressed [s]
  double end_time = 0.0;             ///< [s]
  double final_x = 0.0;              ///< CG x' at the end [m]
  double max_pitch = 0.0;            ///< [rad]
  double min_pitch = 0.0;            ///< [rad]
  double max_slip = 0.0;             ///< largest |slip| of a wheel in contact [-]
  double max_sinkage = 0.0;          ///< [m]
  double max_engine_speed = 0.0;     ///< [rad/s]
  double first_contact_time = -1.0;  ///< first bank contact after leaving the bed; -1 none [s]
  double goal_x = 0.0;               ///< the goal used [m]
  int gear_changes = 0;
  int rests = 0;           ///< times the stalled vehicle came to rest (MODEL-NOTES 2.23)
  double rest_time = 0.0;  ///< simulated time spent at rest [s]
  long rest_steps = 0;     ///< steps (accepted and rejected) taken at rest
  long steps = 0;          ///< accepted steps
  long rejected_steps = 0;
  long derivative_evaluations = 0;
  int min_gear = 1;  ///< lowest gear engaged during the run, the start gear included
  int max_gear = 1;  ///< highest gear engaged during the run, the start gear included
  /// Lowest surge speed u over the accepted step ends from the first bank contact on, to the
  /// run's end (to the egress instant when egressed); NaN if the vehicle never touched the bank
  /// [m/s].
  double min_climb_speed = std::numeric_limits<double>::quiet_NaN();
  double wall_time = 0.0;           ///< [s], not part of the deterministic result
  std::vector<HistoryRow> history;  ///< one row per output interval (plus the final state)
  BankSnapshot bank;
};

}  // namespace egress
