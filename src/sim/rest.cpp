#include "sim/rest.hpp"

namespace egress {

bool may_stick(const Diagnostics& at_rest) {
  bool contact = false;
  for (const AxleForces& a : at_rest.axles) contact |= a.soil.contact;
  return contact && at_rest.free_surge_acceleration <= RestRules::kReleaseAcceleration;
}

bool stays_at_rest(const Diagnostics& at_rest, double a_stuck) {
  const double a = at_rest.free_surge_acceleration;
  return may_stick(at_rest) && a >= a_stuck - RestRules::kReleaseAcceleration;
}

}  // namespace egress
