// Engine, gearbox, final drive and driver (report "Driving Forces", eqs. 23-24; MODEL-NOTES
// 2.10-2.11).
#pragma once

#include "egress/model/params.hpp"

namespace egress {

/// choose_gear's highest_allowed when no rule caps the gear.
inline constexpr int kNoGearCap = 1 << 30;

/// Full-throttle engine torque at engine speed e [rad/s]: linear in the map; below the map
/// the clutch slips and the lowest-speed torque is held; above the map a governor lets the
/// torque fall linearly to zero over `governor_band` (MODEL-NOTES 2.11: no abort).
double engine_torque(const Drivetrain& d, double engine_speed);

/// Closed-throttle (motoring) friction torque of the engine at speed e [N m], against the
/// rotation: closed_throttle_drag at |e| >= e_ref, and below it the smoothstep
/// drag (x (3 - x^2) / 2), x = e / e_ref, odd in e, zero at e = 0 and with a continuous
/// derivative everywhere (none of the integrator's error control sees a kink). e_ref is the
/// map's lowest speed (kDragRefSpeed if that is not positive).
double engine_drag_torque(const Drivetrain& d, double engine_speed);
inline constexpr double kDragRefSpeed = 10.0;  // [rad/s], about 100 rpm

/// Engine torque at throttle f in [0, 1]: T = f T_full(E) - (1 - f) T_drag(E). The part-load
/// model of longitudinal vehicle codes when no part-load map is known: a linear interpolation
/// between the wide-open-throttle curve and the motoring curve. f = 1 is T_full exactly.
double engine_torque(const Drivetrain& d, double engine_speed, double throttle);

/// Engine speed in gear g (1-based) for wheel speed q_w: E = G_g G_F q_w (eq. 23).
double engine_speed(const Drivetrain& d, int gear, double q_w);

/// Torque delivered to all wheels together: T_w = T_E G_g eta_G G_F eta_F (eq. 24), T_E at
/// throttle f (the efficiencies also applied to the drag: a simplification, the losses of a
/// driveline driven backward are not known either).
double wheel_torque(const Drivetrain& d, int gear, double q_w, double throttle = 1.0);

/// Rotational inertia of the wheel-spin degree of freedom in gear g [kg m^2]: all wheels,
/// the driveline, and the engine reflected through the overall ratio, I_e (G_g G_F)^2
/// (kinetic energy 1/2 I_e E^2 = 1/2 I_e (G_g G_F)^2 q_w^2).
double spin_inertia(const Vehicle& v, int gear);

/// The slip limiter's rule at one sample (SlipLimit): `limit` the throttle limit in force
/// (DiscreteState::throttle_limit, 1 = none), `slip` the largest slip of the wheels in contact.
/// With f = min(throttle, limit) the throttle in force: slip > target gives
/// max(min_throttle, f - throttle_step) (never above f); otherwise f + throttle_step, or 1 (no
/// limit) once that reaches the driver's throttle. A disabled limiter (target 1) returns 1.
double slip_limited_throttle(const SlipLimit& rule, double throttle, double limit, double slip);

/// The driver's gear for the next step, decided after an accepted step (MODEL-NOTES 2.10).
/// The shift points are per gear: U_g = upshift_speed_in(g), S_g = downshift_speed_in(g).
/// Hysteresis (default): one gear up above U_g, one down below S_g (g the gear engaged), each
/// only after min_time_in_gear. Report rule: the lowest gear i in the range with
/// S_i < E_i <= U_i (eq. 23 text), else the lowest with E_i <= U_i, else the highest.
/// `highest_allowed` caps the range (the hold-gear-on-bank rule): a gear above it is left at
/// once for the cap itself (directly, whatever the time in gear), and no upshift passes it.
int choose_gear(const Driver& driver, const Drivetrain& d, int gear, double time_in_gear,
                double q_w, int highest_allowed = kNoGearCap);

}  // namespace egress
