#include "sim/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace egress {

RunMetrics::RunMetrics(const double* y0, const Diagnostics& d0)
    : max_pitch_(y0[StateLayout::theta]), min_pitch_(y0[StateLayout::theta]) {
  bounds(d0);
  // A start already on the bank (a wheel on a chord steeper than the bed's): first contact at
  // t = 0, and the climb speeds count from the start's.
  contact(0.0, d0);
  climb_speed(y0[StateLayout::u]);
}

void RunMetrics::contact(double t, const Diagnostics& diag) {
  for (const AxleForces& a : diag.axles) {
    const WheelSoil& s = a.soil;
    if (s.contact && first_contact_time_ < 0.0 && s.ground_slope() > kBankContactSlope)
      first_contact_time_ = t;
  }
}

void RunMetrics::bounds(const Diagnostics& diag) {
  max_engine_speed_ = std::max(max_engine_speed_, diag.engine_speed);
  for (const AxleForces& a : diag.axles) {
    const WheelSoil& s = a.soil;
    if (!s.contact) continue;
    max_slip_ = std::max(max_slip_, std::abs(s.slip));
    max_sinkage_ = std::max(max_sinkage_, s.sinkage);
  }
}

void RunMetrics::update(double t, const double* y, const Diagnostics& diag) {
  const double th = y[StateLayout::theta];
  max_pitch_ = std::max(max_pitch_, th);
  min_pitch_ = std::min(min_pitch_, th);
  bounds(diag);
  contact(t, diag);
}

void RunMetrics::write(RunResult& r) const {
  r.max_pitch = max_pitch_;
  r.min_pitch = min_pitch_;
  r.max_slip = max_slip_;
  r.max_sinkage = max_sinkage_;
  r.max_engine_speed = max_engine_speed_;
  r.first_contact_time = first_contact_time_;
  r.min_climb_speed = min_climb_speed_;
}

}  // namespace egress
