// Engine, gearbox, final drive and driver (report "Driving Forces", eqs. 23-24; MODEL-NOTES
// 2.10-2.11).
#pragma once

#include "egress/model/params.hpp"

namespace egress {

/// Full-throttle engine torque at engine speed e [rad/s]: linear in the map; below the map
/// the clutch slips and the lowest-speed torque is held; above the map a governor lets the
/// torque fall linearly to zero over `governor_band` (MODEL-NOTES 2.11: no abort).
double engine_torque(const Drivetrain& d, double engine_speed);

/// Engine speed in gear g (1-based) for wheel speed q_w: E = G_g G_F q_w (eq. 23).
double engine_speed(const Drivetrain& d, int gear, double q_w);

/// Torque delivered to all wheels together: T_w = T_E G_g eta_G G_F eta_F (eq. 24).
double wheel_torque(const Drivetrain& d, int gear, double q_w);

/// Rotational inertia of the wheel-spin degree of freedom in gear g [kg m^2]: all wheels,
/// the driveline, and the engine reflected through the overall ratio, I_e (G_g G_F)^2
/// (kinetic energy 1/2 I_e E^2 = 1/2 I_e (G_g G_F)^2 q_w^2).
double spin_inertia(const Vehicle& v, int gear);

/// The driver's gear for the next step, decided after an accepted step (MODEL-NOTES 2.10).
/// Hysteresis (default): one gear up above the upshift speed, one down below the downshift
/// speed, each only after min_time_in_gear. Report rule: the lowest gear i in the range with
/// S_R < E_i <= U_R (eq. 23 text), else the lowest with E_i <= U_R, else the highest.
int choose_gear(const Driver& driver, const Drivetrain& d, int gear, double time_in_gear,
                double q_w);

}  // namespace egress
