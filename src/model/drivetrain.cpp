#include "model/drivetrain.hpp"

#include <algorithm>

namespace egress {

double engine_torque(const Drivetrain& d, double e) {
  const auto& s = d.map_speed;
  const auto& t = d.map_torque;
  if (e <= s.front()) return t.front();  // clutch slip holds the lowest-speed torque
  if (e >= s.back()) {                   // governor
    const double f = 1.0 - (e - s.back()) / d.governor_band;
    return f > 0.0 ? t.back() * f : 0.0;
  }
  const auto it = std::upper_bound(s.begin(), s.end(), e);
  const std::size_t k = static_cast<std::size_t>(it - s.begin()) - 1;
  const double f = (e - s[k]) / (s[k + 1] - s[k]);
  return t[k] + f * (t[k + 1] - t[k]);
}

double engine_drag_torque(const Drivetrain& d, double e) {
  const double e_ref = d.map_speed.front() > 0.0 ? d.map_speed.front() : kDragRefSpeed;
  const double x = e / e_ref;
  if (x >= 1.0) return d.closed_throttle_drag;
  if (x <= -1.0) return -d.closed_throttle_drag;
  return d.closed_throttle_drag * 0.5 * x * (3.0 - x * x);  // C1 at |x| = 1: slope 0 there
}

double engine_torque(const Drivetrain& d, double e, double throttle) {
  const double full = engine_torque(d, e);
  if (throttle == 1.0) return full;  // exactly the full-throttle map
  return throttle * full - (1.0 - throttle) * engine_drag_torque(d, e);
}

double engine_speed(const Drivetrain& d, int gear, double q_w) {
  return d.gear_ratios[gear - 1] * d.final_drive_ratio * q_w;  // eq. 23
}

double wheel_torque(const Drivetrain& d, int gear, double q_w, double throttle) {
  const double g = d.gear_ratios[gear - 1];
  return engine_torque(d, engine_speed(d, gear, q_w), throttle) * g * d.gear_efficiency *
         d.final_drive_ratio * d.final_drive_efficiency;  // eq. 24
}

double spin_inertia(const Vehicle& v, int gear) {
  double wheels = 0.0;
  for (const Axle& a : v.axles) wheels += a.wheel.count * a.wheel.spin_inertia;
  const double ratio = v.drivetrain.gear_ratios[gear - 1] * v.drivetrain.final_drive_ratio;
  return wheels + v.drivetrain.driveline_inertia + v.drivetrain.engine_inertia * ratio * ratio;
}

double slip_limited_throttle(const SlipLimit& rule, double throttle, double limit, double slip) {
  if (!rule.enabled()) return 1.0;
  const double f = std::min(throttle, limit);
  if (slip > rule.target) return std::min(f, std::max(rule.min_throttle, f - rule.throttle_step));
  const double up = f + rule.throttle_step;
  return up >= throttle ? 1.0 : up;
}

int choose_gear(const Driver& driver, const Drivetrain& d, int gear, double time_in_gear,
                double q_w, int highest_allowed) {
  // The hold rule's gear lies in [lowest_gear, highest_gear] (validated).
  const int highest = std::min(driver.highest_gear, highest_allowed);
  if (driver.logic == ShiftLogic::report_rule) {
    int fallback = -1;
    for (int g = driver.lowest_gear; g <= highest; ++g) {
      const double e = engine_speed(d, g, q_w);
      const double up = driver.upshift_speed_in(g);
      if (e > driver.downshift_speed_in(g) && e <= up) return g;
      if (fallback < 0 && e <= up) fallback = g;
    }
    return fallback > 0 ? fallback : highest;
  }
  if (gear > highest) return highest;  // forced: straight to the cap, min_time_in_gear aside
  if (time_in_gear < driver.min_time_in_gear) return gear;
  const double e = engine_speed(d, gear, q_w);
  if (e > driver.upshift_speed_in(gear) && gear < highest) return gear + 1;
  if (e < driver.downshift_speed_in(gear) && gear > driver.lowest_gear) return gear - 1;
  return gear;
}

}  // namespace egress
