// Parameters of one egress run: plain, validated-once structs in SI units.
//
// Frames (the report's, kept inside the engine so that its equations stay recognisable):
//  - bank frame (primed in the report): x' horizontal, positive toward and up the bank,
//    z' vertical, positive DOWN, z' = 0 at the water surface.
//  - vehicle frame: origin at the sprung-mass centre of gravity (CG), x forward, z down
//    (perpendicular to x), rotated by the pitch angle theta (positive nose up).
//  A vehicle-frame vector (x, z) is (x cos th + z sin th, -x sin th + z cos th) in the bank
//  frame (eqs. 29, 49-50).
// Files and outputs use elevation (positive up) and heights above the CG; the io layer
// converts, in one place (io/convert).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace egress {

/// One rectangular buoyancy box of the body (eqs. 28-38), in vehicle coordinates [m].
struct BodyBox {
  double x_front = 0.0;   ///< x of the front face (forward of CG positive) [m]
  double x_rear = 0.0;    ///< x of the rear face [m], x_rear < x_front
  double z_top = 0.0;     ///< z of the top face (z down: top has the smaller z) [m]
  double z_bottom = 0.0;  ///< z of the bottom face [m], z_top < z_bottom
  double width = 0.0;     ///< lateral width [m]
};

/// Rigid wheel of an axle. Quantities are per wheel unless stated.
struct Wheel {
  int count = 2;              ///< wheels on the axle (the report: 2, left and right)
  double radius = 0.0;        ///< tyre radius r_w [m]
  double width = 0.0;         ///< tyre width b [m]
  double rim_radius = 0.0;    ///< rim radius r_R [m] (eq. 20-21: the rim displaces no water)
  double spin_inertia = 0.0;  ///< polar moment of inertia of one wheel [kg m^2]
  double spin_drag_coefficient = 0.0;  ///< a of eq. 22, D_w = a q^b with q in rad/s [N m]
  double spin_drag_exponent = 2.0;     ///< b of eq. 22 [-]
};

/// Suspension of one axle: the sum of both sides (eqs. 25-27). Positions are of the wheel
/// centre along the vehicle z axis below the CG (z down) [m].
struct Suspension {
  double spring_rate = 0.0;         ///< k [N/m]
  double free_position = 0.0;       ///< z_R: wheel-centre z at which the spring force is zero [m]
  double bump_stop_position = 0.0;  ///< z_u: upper (jounce) bump stop first touched [m]
  double bump_stop_rate = 0.0;      ///< k_u [N/m]
  double rebound_stop_position = 0.0;  ///< z_l: lower (rebound) stop first touched [m]
  double rebound_stop_rate = 0.0;      ///< k_l [N/m]
  double damping_compression = 0.0;    ///< d_c [N s/m], for zdot < 0 (wheel moving up)
  double damping_rebound = 0.0;        ///< d_r [N s/m], for zdot >= 0
  double blowoff_compression = 1e300;  ///< F_dc [N]
  double blowoff_rebound = 1e300;      ///< F_dr [N]
};

struct Axle {
  double x = 0.0;              ///< x_i: axle position forward of CG (vehicle frame) [m]
  double unsprung_mass = 0.0;  ///< M_ui: whole axle with its wheels [kg]
  Wheel wheel;
  Suspension suspension;
};

/// Engine at full throttle, gearbox and final drive (eqs. 23-24).
struct Drivetrain {
  std::vector<double> map_speed;    ///< engine speed points [rad/s], strictly increasing
  std::vector<double> map_torque;   ///< full-throttle torque at those points [N m]
  double governor_band = 20.0;      ///< torque falls linearly to 0 this far above the map [rad/s]
  std::vector<double> gear_ratios;  ///< G_i, gear 1 first [-]
  double final_drive_ratio = 1.0;   ///< G_F [-]
  double gear_efficiency = 1.0;     ///< eta_G [-]
  double final_drive_efficiency = 1.0;  ///< eta_F [-]
  double engine_inertia = 0.0;  ///< engine + flywheel + clutch [kg m^2], reflected as I (G_i G_F)^2
  double driveline_inertia = 0.0;  ///< shafts and differentials referred to the wheels [kg m^2]
  /// Friction torque of the engine at closed throttle (motoring), against its rotation [N m];
  /// the part-load torque interpolates between it and the map (drivetrain.hpp).
  double closed_throttle_drag = 0.0;
  /// After each gear change the clutch is open and the wheels get no drive torque for this
  /// long [s]; 0: instantaneous shifts (the report).
  double shift_time = 0.0;
};

/// Optional hull drag 1/2 rho Cd A u|u| afloat (not in the report; MODEL-NOTES 2.14).
struct HullDrag {
  double drag_coefficient = 0.0;  ///< C_d [-]; 0 disables the term
  double frontal_area = 0.0;      ///< A [m^2]
};

struct Vehicle {
  std::string name;
  double body_mass = 0.0;           ///< M_s, sprung mass [kg]
  double body_pitch_inertia = 0.0;  ///< I_ys about the sprung CG [kg m^2]
  std::vector<BodyBox> boxes;
  std::vector<Axle> axles;  ///< front first is not required; any order
  Drivetrain drivetrain;
  HullDrag hull_drag;
  /// Fording depth: the deepest water the engine survives, as the height of the water surface
  /// above the original ground under a wheel centre (x' of the centre; docs/model.md,
  /// "Fording depth"); the run ends as flooded when the water under any wheel centre reaches
  /// it [m]. Infinity (the default, no `fording_depth_m` in the file): no limit.
  double fording_depth = std::numeric_limits<double>::infinity();
};

/// Land-locomotion soil values (Bekker, Janosi-Hanamoto), SI.
struct Soil {
  std::string name;
  double n = 1.0;                  ///< sinkage exponent [-], 0 < n < 2
  double kc = 0.0;                 ///< cohesive modulus [N/m^(n+1)]
  double kphi = 0.0;               ///< frictional modulus [N/m^(n+2)]
  double cohesion = 0.0;           ///< c [Pa]
  double friction_angle = 0.0;     ///< phi [rad]
  double shear_modulus_k = 0.025;  ///< Janosi-Hanamoto K [m]
};

/// Soil zone: applies for x' below `end_x` (the last zone extends to +infinity).
struct SoilZone {
  double end_x = 1e300;
  Soil soil;
};

/// Parametric bank (elevations relative to the water surface, x = 0 where the ramp meets
/// the water at water_level = 0).
struct ParametricBank {
  double bed_depth = 1.0;         ///< stream-bed depth below elevation 0 [m]
  double slope = 0.35;            ///< ramp angle [rad]
  double bank_height = 1.5;       ///< top of the bank above elevation 0 [m]
  double top_length = 10.0;       ///< length of the flat top [m]
  double approach_length = 15.0;  ///< length of flat stream bed before the toe [m]
  double crest_radius = 0.0;      ///< radius of the circular rounding at the crest [m], 0 = sharp
};

struct Bank {
  std::string name;
  bool parametric = false;
  ParametricBank shape;                  ///< used when parametric
  std::vector<double> points_x;          ///< explicit profile: x [m], strictly increasing
  std::vector<double> points_elevation;  ///< explicit profile: elevation [m]
  double water_level = 0.0;              ///< water-surface elevation [m]
  std::vector<SoilZone> zones;           ///< ordered by end_x
};

enum class ShiftLogic { hysteresis, report_rule };

/// A position rule: from `from_toe` before the bank's toe on (BankModel::toe_x), the highest
/// gear allowed is `gear` for the rest of the run.
struct HoldGearOnBank {
  int gear = 0;           ///< 1-based; 0: no such rule
  double from_toe = 0.0;  ///< the rule engages when the CG x' >= toe x' - from_toe [m]
  bool enabled() const { return gear > 0; }
};

/// Slip limiting by the throttle (traction control; not in the report), a rule between steps
/// like the gear shifts: the throttle stays piecewise constant, changed only at the sample
/// instants k interval (step boundaries), so the equations of motion stay smooth inside every
/// step. At each sample, if the largest slip of the wheels in contact exceeds `target`, the
/// throttle drops by `throttle_step` (not below `min_throttle`); at or below the target it
/// comes back by `throttle_step` toward the driver's throttle (drivetrain.hpp,
/// slip_limited_throttle).
struct SlipLimit {
  double target = 1.0;         ///< slip above which the throttle is reduced [-]; 1: never (off)
  double throttle_step = 0.1;  ///< change of the throttle per sample [-]
  double min_throttle = 0.0;   ///< floor of the reduced throttle [-], <= the driver's throttle
  double interval = 0.05;      ///< sample period [s]
  bool enabled() const { return target < 1.0; }
};

struct Driver {
  std::string name;
  int lowest_gear = 1;   ///< 1-based
  int highest_gear = 1;  ///< 1-based
  int start_gear = 1;    ///< 1-based
  /// U_R per gear: entry g - 1 applies while in gear g [rad/s]; highest_gear entries.
  std::vector<double> upshift_speed;
  /// S_R per gear, as upshift_speed [rad/s]; downshift_speed[g - 1] < upshift_speed[g - 1].
  std::vector<double> downshift_speed;
  double min_time_in_gear = 0.0;  ///< [s]
  ShiftLogic logic = ShiftLogic::hysteresis;
  HoldGearOnBank hold_gear_on_bank;  ///< optional position rule
  double throttle = 1.0;             ///< pedal position f in [0, 1], held for the run [-]
  SlipLimit slip_limit;              ///< optional; off by default

  double upshift_speed_in(int gear) const { return upshift_speed[gear - 1]; }
  double downshift_speed_in(int gear) const { return downshift_speed[gear - 1]; }
  /// The same shift points in every gear 1..highest_gear (the report's single U_R and S_R).
  void set_shift_speeds(double upshift, double downshift) {
    upshift_speed.assign(highest_gear, upshift);
    downshift_speed.assign(highest_gear, downshift);
  }
};

struct InitialState {
  double x = -8.0;     ///< x' of the CG [m]
  double speed = 1.0;  ///< surge speed [m/s]; the wheels start rolling at speed / r
  bool settle = true;  ///< find static equilibrium; else use z_cg and pitch below
  double z_cg = 0.0;   ///< z' of the CG (down positive) when settle == false [m]
  double pitch = 0.0;  ///< [rad] when settle == false
};

/// The integrator's embedded Runge-Kutta pair (src/sim/integrator.hpp): Bogacki-Shampine 3(2)
/// (3 evaluations per step; the default: cheapest at engineering tolerances) or
/// Dormand-Prince 5(4) (6 per step; cheaper at tight ones, rel_tol ~1e-8).
enum class Integrator { bs3, dopri5 };

struct Numerics {
  Integrator integrator = Integrator::bs3;
  double time_limit = 60.0;       ///< [s]
  double output_interval = 0.05;  ///< history row spacing [s]
  double rel_tol = 1e-4;          // converged (docs/model.md, "Integrator")
  double abs_tol = 1e-6;          // state units (m, rad, m/s, rad/s)
  double min_step = 1e-9;         ///< [s]
  double max_step = 0.02;         ///< [s] (converged: docs/model.md, "Integrator")
  long max_steps = 2000000;
  double bank_grid_spacing = 0.01;  ///< [m]
  int soil_quadrature_points = 6;   ///< Gauss-Legendre points per patch part (docs/model.md)
  double slip_speed_floor = 0.05;   ///< denominator floor of the regularised slip [m/s]
  double loading_arc_speed = 0.2;   ///< below this wheel speed the loading direction is held [m/s]
  double rut_recovery = 0.0;        ///< elastic recovery, fraction of rut depth [-]
  double rest_speed = 0.002;        ///< a stalled vehicle sticks below this body speed [m/s]
  double rest_max_step = 0.1;       ///< step-size cap while the vehicle is at rest [s]
  double gravity = 9.80665;         ///< [m/s^2]
  double water_density = 1000.0;    ///< [kg/m^3]
};

struct OutcomeRules {
  /// The rearmost vehicle point must pass this x' [m]. NaN: the bank's crest (the first
  /// profile point of maximum elevation).
  double goal_x = std::numeric_limits<double>::quiet_NaN();
  double stuck_speed = 0.05;                ///< mean forward speed below this over the window [m/s]
  double stuck_window = 3.0;                ///< [s]
  double slide_back_distance = 0.5;         ///< retreat from the farthest x reached [m]
  double pitch_limit = 1.0471975511965976;  ///< |theta| beyond this is capsized [rad]
  double body_clearance = 0.02;  ///< bank above the body bottom by more: high_centred [m]
};

struct RunInputs {
  std::string name;
  Vehicle vehicle;
  Bank bank;
  Driver driver;
  InitialState initial;
  Numerics numerics;
  OutcomeRules outcome;
};

}  // namespace egress
