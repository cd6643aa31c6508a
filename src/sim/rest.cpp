#include "sim/rest.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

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

void hold_reaction(const VehicleModel& model, const double* y, Diagnostics& diag) {
  const Vehicle& veh = model.inputs().vehicle;
  const BankModel& bank = model.bank();
  const double g = model.inputs().numerics.gravity;
  const double th = y[StateLayout::theta], s = std::sin(th), c = std::cos(th);
  const int na = static_cast<int>(veh.axles.size());
  // Per axle (all its wheels) in contact: the soil force in the bank frame is
  //   (fx, fz) = (T ngz - N ngx, -T ngx - N ngz)
  // with (ngx, ngz) the reported patch's ground normal (into the soil), N the normal force (up)
  // and T the thrust (forward along the ground). The heave balance fx s + fz c = Z fixes N for
  // a given T: N = (T (ngz s - ngx c) - Z) / (ngx s + ngz c), so fx = a T + e.
  // Rows only (not per derivative): the small vectors are of no account.
  std::vector<double> a(na, 0.0), e(na, 0.0), ka(na, 0.0), kb(na, 0.0), cap(na, 0.0);
  std::vector<char> held(na, 0);
  double sum_e = 0.0, sum_w = 0.0;
  for (int i = 0; i < na; ++i) {
    AxleForces& af = diag.axles[i];
    if (!af.soil.contact) continue;
    const Axle& ax = veh.axles[i];
    const double ngx = af.soil.ground_nx, ngz = af.soil.ground_nz;
    // Z: the vehicle-z soil force that balances the axle: F_zi + D_i = 0 with
    // F_zi = soil_z - buoyancy c + M_u g c.
    const double z_soil = -af.suspension + af.buoyancy * c - ax.unsprung_mass * g * c;
    const double den = ngx * s + ngz * c;
    if (std::abs(den) < 1e-6) continue;  // the ground normal across the vehicle's z axis
    held[i] = 1;
    ka[i] = (ngz * s - ngx * c) / den;  // N = ka T + kb
    kb[i] = -z_soil / den;
    a[i] = ngz - ngx * ka[i];
    e[i] = -ngx * kb[i];
    const double normal = std::max(0.0, kb[i]);
    const ZoneSoil& zs = bank.zone_soil(bank.zone_at(af.x));
    const double area = ax.wheel.width * ax.wheel.radius *
                        std::max(0.0, af.soil.beta_entry - af.soil.beta_exit) * ax.wheel.count;
    cap[i] = zs.soil.cohesion * area + normal * zs.tan_phi;
    sum_e += e[i];
    sum_w += a[i] * a[i] * cap[i];
  }
  // The tangential forces of least capacity-weighted square sum (T_i = lambda cap_i a_i) with
  // sum fx = 0, each bounded by its capacity.
  const double lambda = sum_w > 0.0 ? -sum_e / sum_w : 0.0;
  for (int i = 0; i < na; ++i) {
    if (!held[i]) continue;
    AxleForces& af = diag.axles[i];
    const double ngx = af.soil.ground_nx, ngz = af.soil.ground_nz;
    const double t = std::clamp(lambda * cap[i] * a[i], -cap[i], cap[i]);
    const double normal = ka[i] * t + kb[i];
    const double per_wheel = 1.0 / veh.axles[i].wheel.count;
    af.soil.thrust = t * per_wheel;
    af.soil.normal_force = normal * per_wheel;
    af.soil.fx = (t * ngz - normal * ngx) * per_wheel;
    af.soil.fz = (-t * ngx - normal * ngz) * per_wheel;
  }
}

}  // namespace egress
