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

double engine_speed(const Drivetrain& d, int gear, double q_w) {
  return d.gear_ratios[gear - 1] * d.final_drive_ratio * q_w;  // eq. 23
}

double wheel_torque(const Drivetrain& d, int gear, double q_w) {
  const double g = d.gear_ratios[gear - 1];
  return engine_torque(d, engine_speed(d, gear, q_w)) * g * d.gear_efficiency *
         d.final_drive_ratio * d.final_drive_efficiency;  // eq. 24
}

double spin_inertia(const Vehicle& v, int gear) {
  double wheels = 0.0;
  for (const Axle& a : v.axles) wheels += a.wheel.count * a.wheel.spin_inertia;
  const double ratio = v.drivetrain.gear_ratios[gear - 1] * v.drivetrain.final_drive_ratio;
  return wheels + v.drivetrain.driveline_inertia + v.drivetrain.engine_inertia * ratio * ratio;
}

int choose_gear(const Driver& driver, const Drivetrain& d, int gear, double time_in_gear,
                double q_w) {
  if (driver.logic == ShiftLogic::report_rule) {
    int fallback = -1;
    for (int g = driver.lowest_gear; g <= driver.highest_gear; ++g) {
      const double e = engine_speed(d, g, q_w);
      if (e > driver.downshift_speed && e <= driver.upshift_speed) return g;
      if (fallback < 0 && e <= driver.upshift_speed) fallback = g;
    }
    return fallback > 0 ? fallback : driver.highest_gear;
  }
  if (time_in_gear < driver.min_time_in_gear) return gear;
  const double e = engine_speed(d, gear, q_w);
  if (e > driver.upshift_speed && gear < driver.highest_gear) return gear + 1;
  if (e < driver.downshift_speed && gear > driver.lowest_gear) return gear - 1;
  return gear;
}

}  // namespace egress
