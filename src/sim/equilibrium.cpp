#include "egress/sim/equilibrium.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "egress/model/dynamics.hpp"

namespace egress {
namespace {

// Root of a decreasing function on [lo, hi] by the Illinois variant of regula falsi,
// widening the bracket first. Returns the end value if no sign change can be found.
double decreasing_root(const std::function<double(double)>& f, double lo, double hi, double tol) {
  double flo = f(lo), fhi = f(hi);
  for (int k = 0; k < 20 && flo < 0.0; ++k) { hi = lo; fhi = flo; lo -= (hi - lo) + 0.05; flo = f(lo); }
  for (int k = 0; k < 20 && fhi > 0.0; ++k) { lo = hi; flo = fhi; hi += (hi - lo) + 0.05; fhi = f(hi); }
  if (flo < 0.0) return lo;
  if (fhi > 0.0) return hi;
  int side = 0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100 && hi - lo > tol; ++it) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx > 0.0) {
      lo = x; flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = x; fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
    if (fx == 0.0) break;
  }
  return x;
}

}  // namespace

EquilibriumResult settle(const VehicleModel& model, const BankProfile& bank, std::vector<double>& y) {
  const RunInputs& in = model.inputs();
  const Vehicle& veh = in.vehicle;
  const StateLayout& L = model.layout();
  const int na = L.n_axles;
  const double g = in.numerics.gravity;
  double mass = veh.body_mass, span = 1.0, r_max = 0.0;
  for (const Axle& a : veh.axles) {
    mass += a.unsprung_mass;
    span = std::max(span, std::abs(a.x));
    r_max = std::max(r_max, a.wheel.radius);
  }
  const double weight = mass * g;
  constexpr double kPosTol = 1e-10;  // [m] inner solves: far below any sinkage of interest

  std::fill(y.begin(), y.end(), 0.0);
  const double x_cg = in.initial.x;
  y[StateLayout::x] = x_cg;

  // Each axle settles alone for a given body pose: its heave residual decreases with z_i.
  auto settle_axles = [&]() {
    for (int i = 0; i < na; ++i) {
      const Suspension& s = veh.axles[i].suspension;
      double& zi = y[L.zi(i)];
      zi = decreasing_root([&](double z) { zi = z; return model.axle_static_residual(bank, y.data(), i); },
                           s.bump_stop_position - 0.1, s.rebound_stop_position + 0.1, kPosTol);
    }
  };
  // Body residuals (heave [N], pitch / span [N]) with the axles settled.
  std::vector<double> full(2 + na);
  auto body = [&](double z, double th, double& rh, double& rp) {
    y[StateLayout::z] = z;
    y[StateLayout::theta] = th;
    settle_axles();
    model.static_residuals(bank, y.data(), full.data());
    rh = full[0];
    rp = full[1] / span;
  };

  // Start: pitch along the bank under the axles; heave by bracketing at that pitch (the
  // heave residual decreases as the vehicle is lowered).
  double xa = x_cg, xb = x_cg;
  for (const Axle& a : veh.axles) { xa = std::min(xa, x_cg + a.x); xb = std::max(xb, x_cg + a.x); }
  double th = xb > xa ? std::atan2(-(bank.original_z(xb) - bank.original_z(xa)), xb - xa) : 0.0;
  const double z_bank = bank.original_z(x_cg);
  double rh = 0.0, rp = 0.0;
  double z = decreasing_root([&](double zz) { body(zz, th, rh, rp); return rh; },
                             z_bank - 3.0 * r_max - 1.0, z_bank + r_max, kPosTol);

  // 2-D Newton on (z'_CG, theta) with a finite-difference Jacobian and backtracking.
  EquilibriumResult out;
  body(z, th, rh, rp);
  double norm = std::hypot(rh, rp) / weight;
  constexpr double kTol = 1e-9;  // of the weight: about 10 mN for the M151
  for (int it = 0; it < 60 && norm > kTol; ++it) {
    out.iterations = it + 1;
    const double hz = 1e-6, ht = 1e-6;
    double rh_z, rp_z, rh_t, rp_t;
    body(z + hz, th, rh_z, rp_z);
    body(z, th + ht, rh_t, rp_t);
    const double j11 = (rh_z - rh) / hz, j12 = (rh_t - rh) / ht;
    const double j21 = (rp_z - rp) / hz, j22 = (rp_t - rp) / ht;
    const double det = j11 * j22 - j12 * j21;
    if (!(std::abs(det) > 0.0)) break;
    double dz = (-rh * j22 + rp * j12) / det;
    double dt = (-rp * j11 + rh * j21) / det;
    const double limit = std::min({1.0, 0.05 / std::max(std::abs(dz), 1e-300), 0.05 / std::max(std::abs(dt), 1e-300)});
    dz *= limit;
    dt *= limit;
    bool improved = false;
    for (int ls = 0; ls < 40; ++ls) {
      double rh2, rp2;
      body(z + dz, th + dt, rh2, rp2);
      const double n2 = std::hypot(rh2, rp2) / weight;
      if (std::isfinite(n2) && n2 < norm) {
        z += dz; th += dt; rh = rh2; rp = rp2; norm = n2;
        improved = true;
        break;
      }
      dz *= 0.5;
      dt *= 0.5;
    }
    if (!improved) break;
  }
  body(z, th, rh, rp);  // leave y at the final pose
  out.residual = norm;
  out.converged = norm <= 1e-6;  // accepted: 1e-6 of the weight
  if (!out.converged)
    out.message = "static equilibrium not found (residual " + std::to_string(norm) +
                  " of the weight after " + std::to_string(out.iterations) + " Newton iterations)";
  return out;
}

}  // namespace egress
