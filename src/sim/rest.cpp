#include "egress/sim/rest.hpp"

#include <algorithm>
#include <cmath>

namespace egress {

double body_speed(const Vehicle& v, const StateLayout& L, const double* y) {
  double arm = 0.0;
  for (const Axle& a : v.axles) arm = std::max(arm, std::abs(a.x));
  double s = std::max(std::abs(y[StateLayout::u]), std::abs(y[StateLayout::w]));
  s = std::max(s, std::abs(y[StateLayout::q]) * arm);
  for (int i = 0; i < L.n_axles; ++i) s = std::max(s, std::abs(y[L.zdi(i)]));
  return s;
}

double hold_reserve(const Vehicle& v, const Diagnostics& d) {
  double reserve = 0.0;
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const WheelSoil& s = d.axles[i].soil;
    if (s.contact) reserve += v.axles[i].wheel.count * std::max(0.0, s.shear_capacity - s.shear_thrust);
  }
  return reserve;
}

bool soil_holds(const Vehicle& v, const Diagnostics& d, double mass) {
  bool contact = false;
  for (const AxleForces& a : d.axles) contact |= a.soil.contact;
  if (!contact) return false;  // nothing holds a vehicle off the ground
  const double a = d.free_surge_acceleration;
  if (a > RestRules::kReleaseAcceleration) return false;  // it drives away
  if (a >= 0.0) return true;
  return mass * -a <= hold_reserve(v, d);
}

}  // namespace egress
