#include "model/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/buoyancy.hpp"
#include "model/drivetrain.hpp"

namespace egress {

double spring_force(const Suspension& s, double z) {
  if (z < s.bump_stop_position)  // beyond the upper bump stop (eq. 25)
    return (s.free_position - s.bump_stop_position) * s.spring_rate +
           (s.bump_stop_position - z) * s.bump_stop_rate;
  if (z > s.rebound_stop_position)  // beyond the lower (rebound) stop
    return (s.free_position - s.rebound_stop_position) * s.spring_rate -
           (z - s.rebound_stop_position) * s.rebound_stop_rate;
  return (s.free_position - z) * s.spring_rate;
}

double damper_force(const Suspension& s, double zdot) {
  if (zdot < 0.0) return std::max(s.damping_compression * zdot, -s.blowoff_compression);  // eq. 26
  return std::min(s.damping_rebound * zdot, s.blowoff_rebound);
}

VehicleModel::VehicleModel(const RunInputs& inputs)
    : in_(inputs),
      bank_(inputs.bank, inputs.numerics.bank_grid_spacing),
      gauss_(inputs.numerics.soil_quadrature_points) {
  layout_.n_axles = static_cast<int>(in_.vehicle.axles.size());
  if (layout_.n_axles < 1) throw std::invalid_argument("vehicle needs at least one axle");
  soil_settings_.slip_speed_floor = in_.numerics.slip_speed_floor;
  total_mass_ = in_.vehicle.body_mass;
  for (const Axle& a : in_.vehicle.axles) total_mass_ += a.unsprung_mass;
  rho_g_ = in_.numerics.water_density * in_.numerics.gravity;
  for (int g = 1; g <= static_cast<int>(in_.vehicle.drivetrain.gear_ratios.size()); ++g)
    spin_inertia_.push_back(spin_inertia(in_.vehicle, g));
  for (const BodyBox& b : in_.vehicle.boxes)
    full_body_buoyancy_ += rho_g_ * (b.x_front - b.x_rear) * (b.z_bottom - b.z_top) * b.width;
}

BodyPose BodyPose::of(const double* y) {
  const double th = y[StateLayout::theta];
  return {y[StateLayout::x], y[StateLayout::z], std::sin(th), std::cos(th)};
}

AxleForces VehicleModel::axle_forces(const BankState& bank, const DiscreteState& discrete, int i,
                                     const double* y, const BodyPose& pose) const {
  const Axle& ax = in_.vehicle.axles[i];
  const double g = in_.numerics.gravity, s = pose.s, c = pose.c;
  const double u = y[StateLayout::u], w = y[StateLayout::w], Q = y[StateLayout::q];
  const double qw = y[StateLayout::qw];
  const double xi = ax.x, zi = y[layout_.zi(i)], zdi = y[layout_.zdi(i)];
  const double n = ax.wheel.count;
  AxleForces af;
  // Wheel centre in the bank frame (eq. 29) and its velocity (eqs. 49-50).
  af.x = pose.bank_x(xi, zi);
  af.z = pose.bank_z(xi, zi);
  const double vbx = u + Q * zi, vbz = w - Q * xi + zdi;
  af.vx = pose.along_x(vbx, vbz);
  af.vz = pose.along_z(vbx, vbz);
  // The axle's heave rate zdi in the bank frame: (zdi s, zdi c) of (vx, vz).
  double sin_direction = 0.0;
  af.direction = loading_direction(af.vx, af.vz, zdi * s, zdi * c, in_.numerics.loading_arc_speed,
                                   discrete.held_direction[i], &sin_direction);
  const ContactArc arc = loading_arc(af.direction, sin_direction);
  const RimMotion rim{af.x, af.z, af.vx, af.vz, qw, af.direction};
  if (!discrete.standing.empty() && discrete.standing[i]) {
    // A standing wheel (MODEL-NOTES 2.25): the whole interference arc at rest, the loading arc
    // from the loading-arc speed up, continuously between; the shear as far as the wheel has
    // started to turn or move (nothing at rest without spin: the start's static balance holds).
    const double v0 = in_.numerics.loading_arc_speed;
    const double speed = std::hypot(af.vx, af.vz);
    const double rim_speed = ax.wheel.radius * qw;
    af.soil =
        soil_wheel(bank_, bank, ax.wheel, rim, standing_arc(arc, standing_weight(speed, v0)),
                   gauss_, soil_settings_, 1.0 - standing_weight(std::hypot(speed, rim_speed), v0));
  } else {
    af.soil = soil_wheel(bank_, bank, ax.wheel, rim, arc, gauss_, soil_settings_);
  }
  const WheelWater water = wheel_water(ax.wheel, af.z, rho_g_);
  af.buoyancy = n * water.buoyancy;  // eqs. 20-21, up
  const double frac = water.circumference_fraction;
  af.spin_drag = frac > 0.0 ? n * frac * ax.wheel.spin_drag_coefficient *
                                  std::copysign(std::pow(std::abs(qw), ax.wheel.spin_drag_exponent),
                                                qw)  // eq. 22
                            : 0.0;
  // External forces on the axle in the vehicle frame: soil (bank -> vehicle rotation),
  // wheel buoyancy (F s, -F c), weight (-M g s, M g c).
  const double fsx = n * (af.soil.fx * c - af.soil.fz * s);
  const double fsz = n * (af.soil.fx * s + af.soil.fz * c);
  af.fx = fsx + af.buoyancy * s - ax.unsprung_mass * g * s;
  af.fz = fsz - af.buoyancy * c + ax.unsprung_mass * g * c;
  af.suspension = spring_force(ax.suspension, zi) - damper_force(ax.suspension, zdi);  // eq. 27
  return af;
}

double VehicleModel::axle_static_residual(const BankState& bank, const DiscreteState& discrete,
                                          const double* y, int i) const {
  const AxleForces af = axle_forces(bank, discrete, i, y, BodyPose::of(y));
  return af.fz + af.suspension;
}

VehicleModel::BodyForces VehicleModel::body_forces(double zcg, double s, double c, double u) const {
  const Vehicle& veh = in_.vehicle;
  const double g = in_.numerics.gravity;
  // Body buoyancy, boxes (eqs. 28-38): force rho g A w upward (bank -z'), i.e. (F s, -F c)
  // in the vehicle frame, at the centroid (x_FB, z_FB).
  BodyForces b;
  for (const BodyBox& box : veh.boxes) {
    const BoxBuoyancy bb = clip_box(box, zcg, s, c);
    const double f = rho_g_ * bb.area * box.width;
    b.buoyancy += f;
    b.buoyancy_moment += f * (bb.zc * s + bb.xc * c);  // z F_x - x F_z with F = (f s, -f c)
  }
  b.fx = veh.body_mass * (-g * s) + b.buoyancy * s;
  b.fz = veh.body_mass * g * c - b.buoyancy * c;
  if (veh.hull_drag.drag_coefficient > 0.0 && full_body_buoyancy_ > 0.0) {
    // Optional hull drag (MODEL-NOTES 2.14), scaled by the immersed fraction of the boxes.
    const double immersed = b.buoyancy / full_body_buoyancy_;
    b.fx -= 0.5 * in_.numerics.water_density * veh.hull_drag.drag_coefficient *
            veh.hull_drag.frontal_area * u * std::abs(u) * immersed;
  }
  return b;
}

void VehicleModel::write_rates(const double* y, const BodyPose& pose, const Accelerations& a,
                               double* dy) const {
  const double u = y[StateLayout::u], w = y[StateLayout::w], Q = y[StateLayout::q];
  dy[StateLayout::u] = a.udot;
  dy[StateLayout::w] = a.wdot;
  dy[StateLayout::q] = a.qdot;
  dy[StateLayout::qw] = a.qw_dot;           // eq. 47
  dy[StateLayout::x] = pose.along_x(u, w);  // eq. 49
  dy[StateLayout::z] = pose.along_z(u, w);  // eq. 50
  dy[StateLayout::theta] = Q;
  for (int i = 0; i < layout_.n_axles; ++i) {
    const Axle& ax = in_.vehicle.axles[i];
    const double zi = y[layout_.zi(i)];
    dy[layout_.zi(i)] = y[layout_.zdi(i)];  // eq. 63
    // eq. 64 with the body's acceleration terms (MODEL-NOTES 2.19); dy[zdi] holds the axle's
    // net force (set by gather).
    dy[layout_.zdi(i)] =
        dy[layout_.zdi(i)] / ax.unsprung_mass - a.wdot + ax.x * a.qdot + Q * u + Q * Q * zi;
  }
}

Loads VehicleModel::gather(const BankState& bank, const DiscreteState& discrete, const double* y,
                           bool drive, double* axle_net, AxleForces* axles) const {
  return gather(bank, discrete, y, BodyPose::of(y), drive, axle_net, axles);
}

Loads VehicleModel::gather(const BankState& bank, const DiscreteState& discrete, const double* y,
                           const BodyPose& pose, bool drive, double* axle_net,
                           AxleForces* axles) const {
  const Vehicle& veh = in_.vehicle;
  const double u = y[StateLayout::u], w = y[StateLayout::w], Q = y[StateLayout::q];
  Loads l;
  // Drivetrain (eqs. 23-24). The static balance (settling) carries no drive torque: the
  // settled start is the vehicle standing on its wheels before the throttle opens. Part
  // throttle (drivetrain.hpp), as the slip limiter leaves it; nothing while the clutch is open
  // after a shift.
  const double throttle = std::min(in_.driver.throttle, discrete.throttle_limit);
  l.wheel_torque = !drive || discrete.torque_cut
                       ? 0.0
                       : wheel_torque(veh.drivetrain, discrete.gear, y[StateLayout::qw], throttle);
  const BodyForces body = body_forces(pose.z, pose.s, pose.c, u);
  l.body_buoyancy = body.buoyancy;
  double sum_fx = 0.0;   // external x forces on the axles
  double sum_d = 0.0;    // sum D_i
  double sum_dx = 0.0;   // sum D_i x_i
  double sum_zfx = 0.0;  // sum z_i F_xi
  for (int i = 0; i < layout_.n_axles; ++i) {
    const Axle& ax = veh.axles[i];
    const double xi = ax.x, zi = y[layout_.zi(i)], zdi = y[layout_.zdi(i)];
    const AxleForces af = axle_forces(bank, discrete, i, y, pose);
    const double d = af.suspension;
    sum_fx += af.fx;
    sum_d += d;
    sum_dx += d * xi;
    sum_zfx += zi * af.fx;
    const double m = ax.unsprung_mass;
    l.sum_mz += m * zi;
    l.sum_mzz += m * zi * zi;
    const double inert = w * Q + 2.0 * Q * zdi - xi * Q * Q;  // a_xi without udot, Qdot (eq. 40)
    l.inert_x += m * inert;
    l.inert_q += m * zi * inert;
    l.spin_resist += ax.wheel.count * af.soil.shear_moment + af.spin_drag;
    if (axle_net) axle_net[i] = af.fz + d;  // the axle's heave balance (eq. 48)
    if (axles) axles[i] = af;
  }
  l.surge = body.fx + sum_fx;
  l.heave = body.fz - sum_d;                                           // eq. 44 less M_s u Q
  l.pitch = sum_dx + sum_zfx + body.buoyancy_moment + l.wheel_torque;  // eq. 45
  return l;
}

Accelerations VehicleModel::accelerations(const Loads& l, const double* y, int gear) const {
  const Vehicle& veh = in_.vehicle;
  const double u = y[StateLayout::u], w = y[StateLayout::w], Q = y[StateLayout::q];
  const double ms = veh.body_mass;
  // Surge (eqs. 41-42) and pitch (eq. 46, with the sign of its 2 Q M_ui z_i zdot_i term as in
  // eq. 51) as a 2x2 system in (udot, Qdot); heave decouples (eqs. 44, 61).
  const double r_x = l.surge - ms * w * Q - l.inert_x;
  const double r_q = l.pitch - l.inert_q;
  const double i_y = veh.body_pitch_inertia + l.sum_mzz;
  const double det = total_mass_ * i_y - l.sum_mz * l.sum_mz;  // Mbar (eq. 58)
  Accelerations a;
  a.udot = (i_y * r_x - l.sum_mz * r_q) / det;                            // eq. 60
  a.qdot = (total_mass_ * r_q - l.sum_mz * r_x) / det;                    // eq. 62
  a.wdot = l.heave / ms + u * Q;                                          // eq. 61
  a.qw_dot = (l.wheel_torque - l.spin_resist) / spin_inertia_[gear - 1];  // eq. 47
  return a;
}

void VehicleModel::derivatives(const BankState& bank, const DiscreteState& discrete,
                               const double* y, double* dy, Diagnostics* diag) const {
  // dy[zdi] holds each axle's net vertical force until write_rates completes it.
  const BodyPose pose = BodyPose::of(y);
  const Loads loads = gather(bank, discrete, y, pose, true, dy + layout_.zdi(0),
                             diag ? diag->axles.data() : nullptr);
  const Accelerations a = accelerations(loads, y, discrete.gear);
  if (diag) {
    diag->engine_speed = engine_speed(in_.vehicle.drivetrain, discrete.gear, y[StateLayout::qw]);
    diag->wheel_torque = loads.wheel_torque;
    diag->body_buoyancy = loads.body_buoyancy;
    diag->free_surge_acceleration = a.udot;
  }
  if (discrete.resting) {
    // Held by the soil (MODEL-NOTES 2.23): the body and axles keep their state; the wheels
    // spin against the shear moment and spin drag at the pose (eq. 47).
    std::fill(dy, dy + layout_.size(), 0.0);
    dy[StateLayout::qw] = a.qw_dot;
    return;
  }
  write_rates(y, pose, a, dy);
}

void VehicleModel::diagnostics(const BankState& bank, const DiscreteState& discrete,
                               const double* y, Diagnostics& diag) const {
  const Loads loads = gather(bank, discrete, y, true, nullptr, diag.axles.data());
  diag.engine_speed = engine_speed(in_.vehicle.drivetrain, discrete.gear, y[StateLayout::qw]);
  diag.wheel_torque = loads.wheel_torque;
  diag.body_buoyancy = loads.body_buoyancy;
  diag.free_surge_acceleration = accelerations(loads, y, discrete.gear).udot;
}

void VehicleModel::static_residuals(const BankState& bank, const DiscreteState& discrete,
                                    const double* y, double* residual) const {
  const Loads loads = gather(bank, discrete, y, false, residual + 2, nullptr);
  residual[0] = loads.heave;
  residual[1] = loads.pitch;
}

}  // namespace egress
