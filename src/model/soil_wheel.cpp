#include "egress/model/soil_wheel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace egress {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;

struct Interval {
  double lo, hi;
};

// Root X in [xa, xb] of sqrt(r^2 - X^2) = a + m X (rim meets the straight bank piece
// through (xa, za), (xb, zb); z measured from the wheel centre, down positive).
double rim_bank_crossing(double xa, double ga, double za, double xb, double gb, double zb,
                         double r) {
  const double width = xb - xa;
  const double linear = xa + ga * width / (ga - gb);  // fallback: linear in the gap
  if (width <= 0.0) return xa;
  const double m = (zb - za) / width;
  const double a = za - m * xa;
  const double p = 1.0 + m * m;
  const double disc = r * r * p - a * a;
  if (disc < 0.0) return linear;
  const double sq = std::sqrt(disc);
  const double tol = 1e-12 * (r + std::abs(xa) + std::abs(xb));
  for (const double root : {(-a * m + sq) / p, (-a * m - sq) / p}) {
    if (root >= xa - tol && root <= xb + tol && a + m * root >= -tol)
      return std::clamp(root, xa, xb);
  }
  return linear;
}

}  // namespace

GaussRule::GaussRule(int points) : nodes(points), weights(points) {
  if (points < 1) throw std::invalid_argument("Gauss rule needs at least one point");
  // Newton iteration on the Legendre polynomial from Chebyshev initial guesses.
  for (int i = 0; i < points; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (points + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= points; ++k) {
        const double pk = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = pk;
      }
      dp = points * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    nodes[i] = x;
    weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

double loading_direction(double vx, double vz, double phase_speed, double held) {
  if (std::isnan(held)) return held;  // at rest: the whole rim
  const double speed = std::hypot(vx, vz);
  if (speed >= phase_speed) return std::atan2(vz, vx);
  // Below the phase speed: v / v0 + (1 - |v| / v0) d_held, continuous in v (equal to the
  // velocity's direction at |v| = v0, to the held one at rest).
  const double f = 1.0 - speed / phase_speed;
  return std::atan2(vz / phase_speed + f * std::sin(held), vx / phase_speed + f * std::cos(held));
}

ArcSet loading_arc(double psi) {
  ArcSet set;
  if (std::isnan(psi)) {
    set.count = 1;
    set.lo[0] = -kHalfPi;
    set.hi[0] = kHalfPi;
    return set;
  }
  // Rim angle whose outward normal n(beta) = (sin beta, cos beta) points along psi; the arc
  // is the half circle around it, cut to the lower half of the rim.
  const double beta_v = kHalfPi - psi;
  for (int k = -1; k <= 1 && set.count < 2; ++k) {
    const double lo = std::max(beta_v - kHalfPi + 2.0 * kPi * k, -kHalfPi);
    const double hi = std::min(beta_v + kHalfPi + 2.0 * kPi * k, kHalfPi);
    if (hi > lo) {
      set.lo[set.count] = lo;
      set.hi[set.count] = hi;
      ++set.count;
    }
  }
  return set;
}

int contact_runs(const BankProfile& bank, bool current, double xc, double zc, double r,
                 double* run_lo, double* run_hi, int max_runs) {
  const std::vector<double>& z = current ? bank.current() : bank.original();
  int lo = 0, hi = -1;
  bank.index_range(xc - r, xc + r, lo, hi);
  const double r2 = r * r;
  int runs = 0;
  // Samples: the left edge of the rim's span, the grid points inside it, the right edge.
  double x_prev = -r;
  double z_prev = (current ? bank.current_z(xc - r) : bank.original_z(xc - r)) - zc;
  double g_prev = -z_prev;  // sqrt(r^2 - r^2) = 0 at the edge
  bool in_run = g_prev > 0.0;
  if (in_run) run_lo[runs] = -r;
  auto visit = [&](double x, double zrel) {
    const double g = std::sqrt(std::max(0.0, r2 - x * x)) - zrel;  // > 0: bank above the rim
    const bool inside = g > 0.0;
    if (inside != in_run) {
      const double cross = rim_bank_crossing(x_prev, g_prev, z_prev, x, g, zrel, r);
      if (inside) {
        if (runs < max_runs) run_lo[runs] = cross;
      } else {
        if (runs < max_runs) {
          run_hi[runs] = cross;
          ++runs;
        } else {
          run_hi[max_runs - 1] = cross;  // merge extra runs into the last
        }
      }
      in_run = inside;
    }
    x_prev = x;
    z_prev = zrel;
    g_prev = g;
  };
  const double x0 = bank.x0(), dx = bank.dx();
  for (int k = lo; k <= hi; ++k) visit(x0 + dx * k - xc, z[k] - zc);
  visit(r, (current ? bank.current_z(xc + r) : bank.original_z(xc + r)) - zc);
  if (in_run) {
    if (runs < max_runs) {
      run_hi[runs] = r;
      ++runs;
    } else {
      run_hi[max_runs - 1] = r;
    }
  }
  return runs;
}

double regularised_slip(double v_rim, double u_g, double floor) {
  if (v_rim >= u_g) return (v_rim - u_g) / std::max(v_rim, floor);  // driving (eq. 7)
  return (v_rim - u_g) / std::max(u_g, floor);                      // skidding
}

WheelSoil soil_wheel(const BankProfile& bank, const Wheel& wheel, double xc, double zc,
                     double vx, double vz, double q_w, double psi, const GaussRule& rule,
                     const SoilWheelSettings& settings) {
  WheelSoil out;
  const double r = wheel.radius;
  constexpr int kMaxRuns = 8;
  double cur_lo[kMaxRuns], cur_hi[kMaxRuns];
  double org_lo[kMaxRuns], org_hi[kMaxRuns];

  // Where the bank under the wheel is untouched, the current runs are the original runs.
  // (one grid spacing of margin: the span ends are interpolated from neighbouring points)
  const bool untouched = xc + r + bank.dx() < bank.rut_lo || xc - r - bank.dx() > bank.rut_hi;
  const int n_org = contact_runs(bank, false, xc, zc, r, org_lo, org_hi, kMaxRuns);
  int n_cur = 0;
  if (untouched) {
    n_cur = n_org;
    std::copy(org_lo, org_lo + n_org, cur_lo);
    std::copy(org_hi, org_hi + n_org, cur_hi);
  } else {
    n_cur = contact_runs(bank, true, xc, zc, r, cur_lo, cur_hi, kMaxRuns);
  }
  if (n_cur == 0 || n_org == 0) return out;

  // Patch: envelope of the current runs clipped to the loading arc (beta = asin(X / r)).
  const ArcSet arc = loading_arc(psi);
  auto clipped_envelope = [&](const double* lo, const double* hi, int n, Interval& env) {
    bool any = false;
    for (int i = 0; i < n; ++i) {
      const double b_lo = std::asin(std::clamp(lo[i] / r, -1.0, 1.0));
      const double b_hi = std::asin(std::clamp(hi[i] / r, -1.0, 1.0));
      for (int a = 0; a < arc.count; ++a) {
        const double c_lo = std::max(b_lo, arc.lo[a]);
        const double c_hi = std::min(b_hi, arc.hi[a]);
        if (c_hi > c_lo) {
          env.lo = any ? std::min(env.lo, c_lo) : c_lo;
          env.hi = any ? std::max(env.hi, c_hi) : c_hi;
          any = true;
        }
      }
    }
    return any;
  };
  Interval patch{0.0, 0.0};
  if (!clipped_envelope(cur_lo, cur_hi, n_cur, patch)) return out;
  Interval shape = patch;  // stress shape: hull of the patch and the original contact (fig. 6)
  Interval org_arc{0.0, 0.0};
  if (clipped_envelope(org_lo, org_hi, n_org, org_arc)) {
    shape.lo = std::min(shape.lo, org_arc.lo);
    shape.hi = std::max(shape.hi, org_arc.hi);
  }

  // Ground chord through the original bank's exit and entry points: theta_G (eq. 4, fig. 8).
  const double b20 = std::asin(std::clamp(org_lo[0] / r, -1.0, 1.0));
  const double b10 = std::asin(std::clamp(org_hi[n_org - 1] / r, -1.0, 1.0));
  const double p20x = xc + r * std::sin(b20), p20z = zc + r * std::cos(b20);
  const double p10x = xc + r * std::sin(b10), p10z = zc + r * std::cos(b10);
  double theta_g = 0.0;
  if (p10x - p20x > 1e-9 * r) {
    theta_g = std::atan2(-(p10z - p20z), p10x - p20x);
  } else {
    const double h = bank.dx();
    theta_g = std::atan2(-(bank.original_z(xc + h) - bank.original_z(xc - h)), 2.0 * h);
  }
  const double ngx = std::sin(theta_g), ngz = std::cos(theta_g);  // ground normal, into soil
  const double tgx = std::cos(theta_g), tgz = -std::sin(theta_g); // ground tangent, forward

  // Sinkage at the middle of the stress shape, normal to the chord (eq. 4).
  const double beta_m = 0.5 * (shape.lo + shape.hi);
  const double z_m = std::max(
      0.0, (xc + r * std::sin(beta_m) - p10x) * ngx + (zc + r * std::cos(beta_m) - p10z) * ngz);

  // Rolling direction: reverse rolling is the mirror image (x' -> -x', beta -> -beta).
  const double u_g = vx * tgx + vz * tgz;
  const double dir = (q_w > 0.0 || (q_w == 0.0 && u_g >= 0.0)) ? 1.0 : -1.0;
  const double v_rim = dir * r * q_w;
  // Slip saturates at +-1 (full spin, full skid): MODEL-NOTES 2.4 regularisation.
  const double slip = std::clamp(regularised_slip(v_rim, dir * u_g, settings.slip_speed_floor), -1.0, 1.0);
  const double theta_gm = dir * theta_g;
  const double s_lo = dir > 0 ? shape.lo : -shape.hi, s_hi = dir > 0 ? shape.hi : -shape.lo;
  const double p_lo = dir > 0 ? patch.lo : -patch.hi, p_hi = dir > 0 ? patch.hi : -patch.lo;
  const double entry = p_hi;  // points enter the patch at its leading end (eq. 6: gamma_1)
  const double shape_w = s_hi - s_lo;
  const double shape_k = shape_w > 0.0 ? 4.0 / (shape_w * shape_w) : 0.0;  // eq. 2
  const double sin_entry = std::sin(entry - theta_gm);

  // Split the patch where it crosses soil-zone boundaries (MODEL-NOTES 2.7): each part is
  // integrated with its own soil, so forces stay continuous as a boundary passes.
  double cuts[16];
  int n_cuts = 0;
  cuts[n_cuts++] = p_lo;
  const auto& zones = bank.zones();
  for (std::size_t i = 0; i + 1 < zones.size() && n_cuts < 15; ++i) {
    const double xr = (zones[i].end_x - xc) / r;
    if (xr > -1.0 && xr < 1.0) {
      const double b = dir * std::asin(xr);
      if (b > p_lo && b < p_hi) cuts[n_cuts++] = b;
    }
  }
  for (int i = 2; i < n_cuts; ++i)  // insertion sort of the few interior cuts
    for (int k = i; k > 1 && cuts[k - 1] > cuts[k]; --k) std::swap(cuts[k - 1], cuts[k]);
  cuts[n_cuts++] = p_hi;

  double fx = 0.0, fz = 0.0, moment = 0.0;
  const double bw = wheel.width;
  const int npts = static_cast<int>(rule.nodes.size());
  for (int part = 0; part + 1 < n_cuts; ++part) {
    const double a = cuts[part], b = cuts[part + 1];
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    const Soil& soil = zones[bank.zone_at(xc + dir * r * std::sin(mid))].soil;
    const double sigma_max = (soil.kc / bw + soil.kphi) * std::pow(z_m, soil.n);  // eq. 3
    const double tan_phi = std::tan(soil.friction_angle);
    const double inv_k = 1.0 / soil.shear_modulus_k;
    for (int q = 0; q < npts; ++q) {
      const double beta = mid + half * rule.nodes[q];
      const double w = half * rule.weights[q];
      const double sigma = std::max(0.0, sigma_max * shape_k * (beta - s_lo) * (s_hi - beta));  // eq. 1
      const double j = r * ((entry - beta) - (1.0 - slip) * (sin_entry - std::sin(beta - theta_gm)));  // eq. 6
      const double tau = (soil.cohesion + sigma * tan_phi) *
                         std::copysign(1.0 - std::exp(-std::abs(j) * inv_k), j);  // eq. 5
      const double sb = std::sin(beta), cb = std::cos(beta);
      // Normal stress pushes the rim inward (-n), shear drives it along t = (cos, -sin).
      fx += w * (-sigma * sb + tau * cb);  // eqs. 8, 10
      fz += w * (-sigma * cb - tau * sb);  // eqs. 9, 11
      moment += w * tau;                   // eq. 12
    }
  }
  out.contact = true;
  out.fx = dir * bw * r * fx;
  out.fz = bw * r * fz;
  out.shear_moment = dir * bw * r * r * moment;
  out.slip = dir * slip;
  out.ground_slope = theta_g;
  out.sinkage = std::max(0.0, (xc - p10x) * ngx + (zc - p10z) * ngz + r);
  out.normal_force = -(out.fx * ngx + out.fz * ngz);
  out.thrust = out.fx * tgx + out.fz * tgz;
  out.beta_exit = patch.lo;
  out.beta_entry = patch.hi;
  return out;
}

bool rut_bank(BankProfile& bank, const Wheel& wheel, double xc, double zc, double psi,
              double recovery) {
  const double r = wheel.radius;
  const ArcSet arc = loading_arc(psi);
  int lo = 0, hi = -1;
  bank.index_range(xc - r, xc + r, lo, hi);
  std::vector<double>& cur = bank.current_mutable();
  const std::vector<double>& org = bank.original();
  bool changed = false;
  for (int k = lo; k <= hi; ++k) {
    const double x = bank.x_at(k) - xc;
    const double z_rim = zc + std::sqrt(std::max(0.0, r * r - x * x));
    if (cur[k] >= z_rim) continue;  // bank already at or below the rim
    const double beta = std::asin(std::clamp(x / r, -1.0, 1.0));
    bool loading = false;
    for (int a = 0; a < arc.count; ++a) loading |= beta >= arc.lo[a] && beta <= arc.hi[a];
    if (loading) continue;  // soil still under load: rutting it would make the force jump
    const double target = z_rim - recovery * (z_rim - org[k]);
    if (target > cur[k]) {
      cur[k] = target;
      changed = true;
      bank.rut_lo = std::min(bank.rut_lo, bank.x_at(k));
      bank.rut_hi = std::max(bank.rut_hi, bank.x_at(k));
    }
  }
  return changed;
}

}  // namespace egress
