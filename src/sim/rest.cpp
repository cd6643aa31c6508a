#include "sim/rest.hpp"

#include <Eigen/Dense>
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

RestSwitch::RestSwitch(const RunInputs& inputs)
    : in_(inputs), stall_(10, RestRules::kStallWindow / 10) {}

bool RestSwitch::stalled() const {
  return stall_.full() &&
         std::abs(stall_.progress()) < 0.5 * in_.outcome.stuck_speed * RestRules::kStallWindow;
}

RestSwitch::Change RestSwitch::decide(double t, double x, double u, bool resting, bool all_standing,
                                      const std::function<const Diagnostics&()>& at_rest) {
  stall_.record(t, x);
  if (resting) {
    if (stays_at_rest(at_rest(), a_stuck_)) return Change::none;
    released_at_ = t;  // rolls for a stall window before it may stick again
    return Change::release;
  }
  // A stalled vehicle's speed mostly passes through zero (it rocks), and the step that reaches
  // zero ends there (simulate.cpp, stop_fraction); the rest_speed threshold catches a speed that
  // decays without crossing zero.
  if (!(t - released_at_ >= RestRules::kStallWindow && stalled() &&
        std::abs(u) < in_.numerics.rest_speed))
    return Change::none;
  const Diagnostics& d = at_rest();
  if (may_stick(d)) {
    a_stuck_ = d.free_surge_acceleration;
    return Change::stick;
  }
  return all_standing ? Change::none : Change::stand;
}

void hold_reaction(const VehicleModel& model, const double* y, Diagnostics& diag) {
  const Vehicle& veh = model.inputs().vehicle;
  const BankModel& bank = model.bank();
  const StateLayout& L = model.layout();
  const double g = model.inputs().numerics.gravity;
  const double th = y[StateLayout::theta], s = std::sin(th), c = std::cos(th);
  const int na = L.n_axles;
  // The frozen vehicle as one body in the vehicle frame: the soil's forces (S_x, S_z) on the
  // axles in contact balance everything else in surge, heave and pitch about the CG. Each
  // axle's soil force is (T, N) along and normal to its reported patch (all its wheels):
  //   (fx, fz) = (T ngz - N ngx, -T ngx - N ngz) in the bank frame, rotated by the pitch:
  //   S_x = T (ngz c + ngx s) + N (ngz s - ngx c),  S_z = T (ngz s - ngx c) - N (ngx s + ngz c).
  const VehicleModel::BodyForces body =
      model.body_forces(y[StateLayout::z], s, c, y[StateLayout::u]);
  Eigen::Vector3d rhs(-body.fx, -body.fz, -(body.buoyancy_moment + diag.wheel_torque));
  struct Unknown {
    int axle;
    bool tangential;
  };
  std::vector<Unknown> vars;
  std::vector<double> h, anchor;  // the objective's weights and targets per unknown
  std::vector<double> cap(na, 0.0), n0(na, 0.0);
  double weight = veh.body_mass;
  for (const Axle& a : veh.axles) weight += a.unsprung_mass;
  weight *= g;
  for (int i = 0; i < na; ++i) {
    const AxleForces& af = diag.axles[i];
    const Axle& ax = veh.axles[i];
    const double xi = ax.x, zi = y[L.zi(i)];
    // Wheel buoyancy and the axle's weight (eq. 48's other external forces).
    const double ox = af.buoyancy * s - ax.unsprung_mass * g * s;
    const double oz = -af.buoyancy * c + ax.unsprung_mass * g * c;
    rhs -= Eigen::Vector3d(ox, oz, zi * ox - xi * oz);
    if (!af.soil.contact) continue;
    const double ngx = af.soil.ground_nx, ngz = af.soil.ground_nz;
    // The normal force that balances the axle's own heave with no tangential force (eq. 48 at
    // rest), the anchor of the least change and the load for the capacity.
    const double z_soil = -af.suspension + af.buoyancy * c - ax.unsprung_mass * g * c;
    const double den = ngx * s + ngz * c;
    n0[i] = std::abs(den) > 1e-6 ? std::max(0.0, -z_soil / den) : 0.0;
    const ZoneSoil& zs = bank.zone_soil(bank.zone_at(af.x));
    const double area = ax.wheel.width * ax.wheel.radius *
                        std::max(0.0, af.soil.beta_entry - af.soil.beta_exit) * ax.wheel.count;
    cap[i] = zs.soil.cohesion * area + n0[i] * zs.tan_phi;  // Mohr-Coulomb (eq. 5, j -> inf)
    vars.push_back({i, false});
    h.push_back(1.0 / weight);
    anchor.push_back(n0[i]);
    if (cap[i] > 0.0) {
      vars.push_back({i, true});
      h.push_back(1.0 / cap[i]);
      anchor.push_back(0.0);
    }
  }
  const int nv = static_cast<int>(vars.size());
  if (nv == 0) return;
  // The reaction of least change: min sum h_k (v_k - anchor_k)^2 / 2 (tangential forces weighted
  // by 1 / capacity, so that each axle holds in proportion to what it can; normal forces kept
  // near the axles' own balance) subject to the three balances A v = rhs. Its KKT system, solved
  // by a complete orthogonal decomposition: where the balances cannot all hold (a slope on soil
  // with c = phi = 0, no tangential unknowns), the least-squares reaction.
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nv + 3, nv + 3);
  Eigen::VectorXd b(nv + 3);
  for (int k = 0; k < nv; ++k) {
    const int i = vars[k].axle;
    const double ngx = diag.axles[i].soil.ground_nx, ngz = diag.axles[i].soil.ground_nz;
    const double xi = veh.axles[i].x, zi = y[L.zi(i)];
    const double sx = vars[k].tangential ? ngz * c + ngx * s : ngz * s - ngx * c;
    const double sz = vars[k].tangential ? ngz * s - ngx * c : -(ngx * s + ngz * c);
    const Eigen::Vector3d col(sx, sz, zi * sx - xi * sz);
    kkt(k, k) = h[k];
    kkt.block<3, 1>(nv, k) = col;
    kkt.block<1, 3>(k, nv) = col.transpose();
    b[k] = h[k] * anchor[k];
  }
  b.tail<3>() = rhs;
  const Eigen::VectorXd sol = kkt.completeOrthogonalDecomposition().solve(b);
  std::vector<double> t(na, 0.0), normal(na, 0.0);
  for (int k = 0; k < nv; ++k) (vars[k].tangential ? t : normal)[vars[k].axle] = sol[k];
  for (int i = 0; i < na; ++i) {
    AxleForces& af = diag.axles[i];
    if (!af.soil.contact) continue;
    // Bounded by what the soil can give: beyond it the rows show the unbalanced rest.
    const double ti = std::clamp(t[i], -cap[i], cap[i]);
    const double ni = std::max(0.0, normal[i]);
    const double ngx = af.soil.ground_nx, ngz = af.soil.ground_nz;
    const double per_wheel = 1.0 / veh.axles[i].wheel.count;
    af.soil.thrust = ti * per_wheel;
    af.soil.normal_force = ni * per_wheel;
    af.soil.fx = (ti * ngz - ni * ngx) * per_wheel;
    af.soil.fz = (-ti * ngx - ni * ngz) * per_wheel;
  }
}

}  // namespace egress
