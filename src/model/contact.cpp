// The contact search of a rim with a profile on the bank grid (contact_runs, soil_wheel.hpp):
// samples at the grid points under the rim, blocks wholly on one side passed over, run ends on
// the cell's cubic, runs hidden between two samples found (docs/model.md, "Contact runs").
#include <algorithm>
#include <cmath>
#include <limits>

#include "model/bank.hpp"
#include "model/soil_wheel.hpp"

namespace egress {
namespace {

// The sign of the rim-bank gap without a square root: G(X, zrel) = r^2 - X^2 - zrel |zrel| is
// positive iff the bank point (X, zrel = z' - zc) is above the lower rim (above the centre, or
// inside the circle), for |X| <= r. It has the sign of g = sqrt(r^2 - X^2) - zrel, vanishes
// where g does (there zrel >= 0 and G = r^2 - X^2 - zrel^2), and is C1, also at the rim's
// equator X = +-r where g's slope is infinite.
inline double rim_gap(double x, double zrel, double r2) {
  return r2 - x * x - zrel * std::abs(zrel);
}

// Root X in [xa, xb] of G(X) = rim_gap(X, z(xc + X) - zc), the rim meeting the profile, given
// G(xa) = ga and G(xb) = gb of opposite signs. [xa, xb] lies inside one grid cell
// (contact_runs samples the grid points and the window's ends), so the profile there is one
// cubic, taken once. Safeguarded Newton started from the secant root; ends within ~1e-12 m.
double rim_bank_crossing(const BankModel& model, const double* prof, double xc, double zc, double r,
                         double xa, double ga, double xb, double gb) {
  if (xb <= xa) return xa;
  const BankModel::Cell cell = model.profile_cell(prof, xc + 0.5 * (xa + xb));
  const double inv_dx = model.inv_dx(), c1 = cell.c[1], c2 = cell.c[2], c3 = cell.c[3];
  const double off = xc - cell.xk;  // f = (X + off) / dx
  const double r2 = r * r;
  double lo = xa, hi = xb;
  const bool lo_positive = ga > 0.0;
  double x = xa + ga * (xb - xa) / (ga - gb);
  if (!(x > xa && x < xb)) x = 0.5 * (xa + xb);  // signs equal by round-off at a tangency
  for (int it = 0; it < 30; ++it) {
    const double f = (x + off) * inv_dx;
    const double zrel = cell.c[0] + f * (c1 + f * (c2 + f * c3)) - zc;
    const double slope = (c1 + f * (2.0 * c2 + 3.0 * f * c3)) * inv_dx;
    const double g = rim_gap(x, zrel, r2);
    if (g == 0.0) return x;
    if ((g > 0.0) == lo_positive) {
      lo = x;
    } else {
      hi = x;
    }
    if (hi - lo < 1e-12) break;
    const double dg = -2.0 * (x + std::abs(zrel) * slope);
    double next = dg != 0.0 ? x - g / dg : 0.5 * (lo + hi);
    const bool newton = next > lo && next < hi;
    if (!newton) next = 0.5 * (lo + hi);
    // Converged when a Newton step is below 1e-8 m: the error after it is ~ c delta^2, c =
    // |G'' / 2 G'| ~ 1 / (2 r sin a) for bank and rim crossing at an angle a, so below 1e-12 m
    // for a > 1e-4 rad (nearer a tangency the crossing is ill-conditioned anyway and the gap,
    // hence the stress, vanishes there). One evaluation fewer than testing the next step.
    if (newton && std::abs(next - x) < 1e-8) return next;
    x = next;
  }
  return x;
}

// Whether the cell between samples (xa, za) and (xb, zb) (X and z' - zc), both clear of the
// rim, can come within r of the centre, so that a run may hide in it: the profile in the cell
// stays within its arc length of both samples, bounded by the cell width plus the rise plus half
// a cell for the cubic's overshoot (generous, and cheap: taken before any slope).
bool cell_near_rim(double xa, double za, double xb, double zb, double r) {
  const double reach = r + 1.5 * (xb - xa) + std::abs(zb - za);
  return std::min(xa * xa + za * za, xb * xb + zb * zb) < reach * reach;
}

// Between two samples X = xa < xb (one grid cell) that are both outside the rim (the bank
// below it), the bank can still rise above the rim's bottom inside the cell: a rim that has
// sunk less than the cell's sagitta, dx^2 / (8 r) (33 um for a 0.375 m rim on a 10 mm grid),
// between two grid points. Missing that contact made it appear at a finite width when the rim
// reached a grid point: on stiff soils (n = 0.2, sigma ~ z^0.2) a jump of ~150 N per wheel.
// Here the squared distance D(X) = X^2 + (z(xc + X) - zc)^2 of the cell's cubic from the centre
// is minimised; the cell hides a contact run iff D < r^2 there. Returns that minimiser
// (and z' - zc at it), or false. The caller has passed the cell through cell_near_rim.
bool hidden_contact(const BankModel& model, const double* prof, double xc, double zc, double r,
                    double xa, double xb, double& x_star, double& z_star) {
  if (!(xb > xa)) return false;
  const BankModel::Cell cell = model.profile_cell(prof, xc + 0.5 * (xa + xb));
  const double inv_dx = model.inv_dx(), c1 = cell.c[1], c2 = cell.c[2], c3 = cell.c[3];
  const double off = xc - cell.xk;
  auto eval = [&](double x, double& zr, double& dz, double& d2z) {
    const double f = (x + off) * inv_dx;
    zr = cell.c[0] + f * (c1 + f * (c2 + f * c3)) - zc;
    dz = (c1 + f * (2.0 * c2 + 3.0 * f * c3)) * inv_dx;
    d2z = (2.0 * c2 + 6.0 * f * c3) * inv_dx * inv_dx;
  };
  double zr, dz, d2z;
  eval(xa, zr, dz, d2z);
  // D''/2 = 1 + z'^2 + (z - zc) z'' > 0 unless the profile curves tighter than its distance from
  // the centre (a valley narrower than the rim, or a rut traced by a rim of this radius, where D
  // is nearly flat): there a minimum below r^2 with D' >= 0 at xa can be missed (assumed away).
  if (xa + zr * dz >= 0.0) return false;  // D' >= 0 at xa: D grows from xa
  eval(xb, zr, dz, d2z);
  if (xb + zr * dz <= 0.0) return false;  // D' <= 0 at xb: D falls to xb
  // D'/2 = X + (z - zc) z' changes sign inside: its root by safeguarded Newton.
  double lo = xa, hi = xb, x = 0.5 * (xa + xb);
  for (int it = 0; it < 40; ++it) {
    eval(x, zr, dz, d2z);
    const double d1 = x + zr * dz;
    if (d1 > 0.0)
      hi = x;
    else
      lo = x;
    const double d2 = 1.0 + dz * dz + zr * d2z;
    double next = d2 > 0.0 ? x - d1 / d2 : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - x) < 1e-14 || hi - lo < 1e-13;
    x = next;
    if (done) break;
  }
  eval(x, zr, dz, d2z);
  if (!(zr < 0.0 || x * x + zr * zr < r * r)) return false;
  x_star = x;
  z_star = zr;
  return true;
}

}  // namespace

namespace {

/// dz'/dx of the C1 profile at grid point k: its central difference (one-sided at the ends).
double grid_slope(const double* z, int k, int last, double inv_dx) {
  if (last < 1) return 0.0;
  if (k == 0) return (z[1] - z[0]) * inv_dx;
  if (k == last) return (z[last] - z[last - 1]) * inv_dx;
  return 0.5 * (z[k + 1] - z[k - 1]) * inv_dx;
}

/// The scan of contact_runs: samples in increasing X, each with zrel = z' - zc, turned into
/// runs. A sample is inside (the bank above the lower rim) iff rim_gap > 0. Between two
/// samples that are both outside, a run can hide only where the squared distance D of the
/// profile from the centre has a minimum: where d = X + zrel z' (D' / 2) goes from < 0 to > 0.
/// d is taken only there, lazily: a grid sample keeps its index until its d is asked for.
struct RunScan {
  const BankModel& model;
  const double* z;
  double xc, zc, r, r2;
  double* run_lo;
  double* run_hi;
  int max_runs;
  int last;       ///< last grid index
  double inv_dx;  ///< 1 / dx
  int runs = 0;
  bool in_run = false;
  double x_prev = 0.0, z_prev = 0.0, d_prev = 0.0;
  int k_prev = -1;  ///< grid index of the previous sample while its d is not taken (else -1)

  bool inside_of(double x, double zrel) const { return rim_gap(x, zrel, r2) > 0.0; }
  double d_grid(double x, double zrel, int k) const {
    return x + zrel * grid_slope(z, k, last, inv_dx);
  }
  double previous_d() {
    if (k_prev >= 0) {
      d_prev = d_grid(x_prev, z_prev, k_prev);
      k_prev = -1;
    }
    return d_prev;
  }

  void start(double x, double zrel, double d) {
    x_prev = x;
    z_prev = zrel;
    d_prev = d;
    k_prev = -1;
    in_run = inside_of(x, zrel);
    if (in_run) run_lo[runs] = x;
  }
  /// The next sample continues from grid point k at (x, zrel), its d not yet taken.
  void resume_at_grid(double x, double zrel, int k) {
    x_prev = x;
    z_prev = zrel;
    k_prev = k;
  }
  void add_end(double x) {
    if (runs < max_runs) {
      run_hi[runs++] = x;
    } else {
      run_hi[max_runs - 1] = x;  // merge extra runs into the last
    }
  }
  /// The next sample: grid point k (d taken when needed) or, with k < 0, a sample with d given.
  /// Small, to be inlined: the rare cases (a run end, a near miss) are out of line.
  void visit(double x, double zrel, int k, double d_given = 0.0) {
    const double g = rim_gap(x, zrel, r2);
    const bool inside = g > 0.0;
    if (inside != in_run) [[unlikely]] {
      run_end(x, g, inside);
    } else if (!inside && may_hide(x, zrel)) [[unlikely]] {
      near_miss(x, zrel, k, d_given);
      return;
    }
    x_prev = x;
    z_prev = zrel;
    d_prev = d_given;
    k_prev = k;
  }
  /// A run starts (inside) or ends between the previous sample and X = x (gap g there).
  [[gnu::noinline]] void run_end(double x, double g, bool inside) {
    const double cross =
        rim_bank_crossing(model, z, xc, zc, r, x_prev, rim_gap(x_prev, z_prev, r2), x, g);
    if (inside) {
      if (runs < max_runs) run_lo[runs] = cross;
    } else {
      add_end(cross);
    }
    in_run = inside;
  }
  /// Two samples clear of the rim, near enough to it to hide a run between them.
  [[gnu::noinline]] void near_miss(double x, double zrel, int k, double d_given) {
    const double d = k >= 0 ? d_grid(x, zrel, k) : d_given;
    if (d > 0.0 && previous_d() < 0.0) hidden_between(x, zrel);
    x_prev = x;
    z_prev = zrel;
    d_prev = d;
    k_prev = -1;
  }
  /// Whether the cell from the previous sample to (x, zrel), both clear of the rim, comes
  /// near enough to hide a run (cell_near_rim), taken first so that the samples far from the
  /// rim need no d.
  bool may_hide(double x, double zrel) const { return cell_near_rim(x_prev, z_prev, x, zrel, r); }
  /// A run hidden between the previous sample and (x, zrel), both clear of the rim.
  void hidden_between(double x, double zrel) {
    double xs, zs;
    if (!hidden_contact(model, z, xc, zc, r, x_prev, x, xs, zs)) return;
    const double gs = rim_gap(xs, zs, r2);  // > 0: the bank above the rim at xs
    const double a =
        rim_bank_crossing(model, z, xc, zc, r, x_prev, rim_gap(x_prev, z_prev, r2), xs, gs);
    const double b = rim_bank_crossing(model, z, xc, zc, r, xs, gs, x, rim_gap(x, zrel, r2));
    if (runs < max_runs) run_lo[runs] = a;
    add_end(b);
  }
  void finish(double wb) {
    if (in_run) add_end(wb);
  }

  /// The scan from the previous sample to grid point k at X = x, zrel, where the profile is a
  /// straight line (ProfileBlocks::linear): the rim meets it in closed form, every run end on
  /// the piece at once, hidden runs included. Returns false, changing nothing, where the
  /// closed form and the samples' own inside tests disagree (round-off at a tangency): the
  /// caller then visits the points one by one.
  bool straight_piece(double x, double zrel, int k) {
    if (!(x > x_prev)) return false;
    double lo, hi;  // the piece's inside set, one interval for |X| <= r
    rim_line_interval(r, x_prev, z_prev, x, zrel, lo, hi);
    const bool inside_end = inside_of(x, zrel);
    if ((lo < x_prev && x_prev < hi) != in_run || (lo < x && x < hi) != inside_end) return false;
    // Outside at the previous sample, so lo >= x_prev unless the interval ended before it.
    if (!in_run && hi > x_prev && lo < x && hi > lo) {
      if (runs < max_runs) run_lo[runs] = lo;
      in_run = true;
    }
    if (in_run && !inside_end) {  // then hi <= x
      add_end(hi);
      in_run = false;
    }
    resume_at_grid(x, zrel, k);
    return true;
  }
};

/// Whether grid points [k, k_end] of block b, at X in [xa, xb] (|X| <= r), are all on one side
/// of the rim, and the curve between them too: from the block's z' bounds and the rim's extent
/// over [xa, xb], or else from the band of the block's chord (ProfileBlocks::dev), which on a
/// straight or gently curved bank decides all but the blocks a run ends in.
bool block_one_sided(const BankModel& model, const ProfileRef& p, int b, double xa, double xb,
                     double xc, double zc, double r2) {
  const double near2 = (xa <= 0.0 && xb >= 0.0) ? 0.0 : std::min(xa * xa, xb * xb);
  const double far2 = std::max(xa * xa, xb * xb);
  const double zlo = p.block_min[b] - zc, zhi = p.block_max[b] - zc;
  const bool all_out = zlo >= 0.0 && zlo * zlo >= r2 - near2;
  const bool all_in = zhi < 0.0 || zhi * zhi < r2 - far2;
  if (all_out || all_in) return true;
  // The chord of the block, z' = z[k0] + rise (X - X_k0) / dx (as ProfileBlocks::update has it).
  constexpr int B = ProfileRef::kBlock;
  const int k0 = b * B, kl = std::min(p.size, (b + 1) * B) - 1;
  const double rise = kl > k0 ? (p.z[kl] - p.z[k0]) / (kl - k0) : 0.0;
  const double xk0 = model.x_at(k0) - xc, inv_dx = model.inv_dx(), dev = p.block_dev[b];
  const double la = p.z[k0] - zc + rise * (xa - xk0) * inv_dx;
  const double lb = p.z[k0] - zc + rise * (xb - xk0) * inv_dx;
  // All inside: the band's deep edge (largest z') is inside at both ends; for |X| <= r the
  // region inside (the half-plane above the centre with the lower half-disc) is convex.
  auto inside = [r2](double x, double zr) { return zr < 0.0 || x * x + zr * zr < r2; };
  if (inside(xa, la + dev) && inside(xb, lb + dev)) return true;
  // All outside: the band's shallow edge is below the centre and nowhere nearer to it than r.
  const double ua = la - dev, ub = lb - dev;
  if (!(ua >= 0.0 && ub >= 0.0)) return false;
  const double sx = xb - xa, sz = ub - ua, len2 = sx * sx + sz * sz;
  const double t = len2 > 0.0 ? std::clamp(-(xa * sx + ua * sz) / len2, 0.0, 1.0) : 0.0;
  const double qx = xa + t * sx, qz = ua + t * sz;
  return qx * qx + qz * qz >= r2;
}

}  // namespace

// Within |X| <= r the union of the half-line above the centre and the disc's chord is one
// interval: where the line crosses zrel = 0 inside |X| < r that point lies in both; elsewhere
// the half-line covers all of |X| <= r or none of it.
void rim_line_interval(double r, double xa, double za, double xb, double zb, double& lo,
                       double& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double beta = (zb - za) / (xb - xa);  // zrel = alpha + beta X
  const double alpha = za - beta * xa;
  // The disc's chord: (1 + beta^2) X^2 + 2 alpha beta X + alpha^2 - r^2 = 0.
  const double a = 1.0 + beta * beta, bh = alpha * beta, c = alpha * alpha - r * r;
  const double disc = bh * bh - a * c;  // = a r^2 - alpha^2
  double x1 = kInf, x2 = -kInf;         // empty chord
  if (disc > 0.0) {
    const double q = -(bh + std::copysign(std::sqrt(disc), bh));  // no cancellation; != 0
    x1 = q / a;
    x2 = c / q;  // x1 x2 = c / a
    if (x1 > x2) std::swap(x1, x2);
  }
  if (beta > 0.0) {  // above the centre for X < X0 = -alpha / beta
    const double x0 = -alpha / beta;
    lo = x0 <= -r ? x1 : -kInf;
    hi = x0 <= -r ? x2 : std::max(x2, x0);
  } else if (beta < 0.0) {  // above the centre for X > X0
    const double x0 = -alpha / beta;
    lo = x0 >= r ? x1 : std::min(x1, x0);
    hi = x0 >= r ? x2 : kInf;
  } else if (alpha < 0.0) {  // level, above the centre
    lo = -kInf;
    hi = kInf;
  } else {
    lo = x1;
    hi = x2;
  }
}

int contact_runs(const BankModel& model, const ProfileRef& p, double xc, double zc, double r,
                 double wa, double wb, double* run_lo, double* run_hi, int max_runs) {
  const double* z = p.z;
  int lo = 0, hi = -1;
  model.index_range(xc + wa, xc + wb, lo, hi);
  constexpr int B = ProfileRef::kBlock;
  if (lo >= 1 && hi + 1 < p.size) {
    // The window's cells, (lo - 1, lo) to (hi, hi + 1), all in one run of straight blocks: the
    // profile there is the line through its outer points, met by the rim in closed form (no
    // scan; the scan's straight pieces do the same from sample to sample).
    const int b_lo = (lo - 1) / B, b_hi = (hi + 1) / B;
    if (p.block_linear_end[b_lo] >= b_hi) {
      double in_lo, in_hi;
      rim_line_interval(r, model.x_at(lo - 1) - xc, z[lo - 1] - zc, model.x_at(hi + 1) - xc,
                        z[hi + 1] - zc, in_lo, in_hi);
      const double a = std::max(in_lo, wa), b = std::min(in_hi, wb);
      if (!(b > a)) return 0;
      run_lo[0] = a;
      run_hi[0] = b;
      return 1;
    }
  }
  {
    // The whole window below the rim's lowest point (a wheel clear of the ground): no run.
    // The blocks of lo - 1 and hi + 1 hold the cells of the window's ends.
    const int b_lo = std::max(0, lo - 1) / B, b_hi = std::min(model.size() - 1, hi + 1) / B;
    double z_min = p.block_min[b_lo];
    for (int b = b_lo + 1; b <= b_hi; ++b) z_min = std::min(z_min, p.block_min[b]);
    if (z_min - zc >= r) return 0;
  }
  RunScan scan{model,         z, xc, zc, r, r * r, run_lo, run_hi, max_runs, model.size() - 1,
               model.inv_dx()};
  // Samples: the left edge of the rim's span, the grid points inside it, the right edge. The
  // edges lie in cells (lo - 1, lo) and (hi, hi + 1); on a straight one the profile there is the
  // line through its points (ProfileBlocks::linear marks no block at the grid's ends).
  const int n_blocks = (p.size + B - 1) / B;
  auto edge_z = [&](double x, int k, int b, double& slope) {
    if (b >= 0 && b < n_blocks && p.block_linear[b]) {
      slope = (z[k + 1] - z[k]) * model.inv_dx();
      return z[k] + slope * (x - model.x_at(k));
    }
    return model.profile_z(z, x, &slope);
  };
  double slope_end = 0.0;
  const double z_start = edge_z(xc + wa, lo - 1, lo / B, slope_end) - zc;
  scan.start(wa, z_start, wa + z_start * slope_end);
  const double x0 = model.x0(), dx = model.dx();
  for (int k = lo; k <= hi;) {
    // A block whose points are all on one side of the rim is visited at its ends only: no run
    // can start or end inside (its bounds cover the curve between its points too).
    const int b = k / B, k_end = std::min(hi, (b + 1) * B - 1);
    if (k_end - k >= 2 && !p.block_linear[b]) {
      const double xa = x0 + dx * k - xc, xb = x0 + dx * k_end - xc;
      if (block_one_sided(model, p, b, xa, xb, xc, zc, scan.r2)) {
        scan.visit(xa, z[k] - zc, k);
        scan.resume_at_grid(xb, z[k_end] - zc, k_end);
        k = k_end + 1;
        continue;
      }
    }
    // A straight stretch of blocks (the cell before it straight too; two straight neighbours
    // share four points, so one line): in closed form from the previous sample to its last
    // point.
    if (p.block_linear[b]) {
      int b_end = b, k_str = k_end;
      while (k_str < hi && p.block_linear[b_end + 1]) k_str = std::min(hi, (++b_end + 1) * B - 1);
      if (scan.straight_piece(x0 + dx * k_str - xc, z[k_str] - zc, k_str)) {
        k = k_str + 1;
        continue;
      }
    }
    for (; k <= k_end; ++k) {  // a mixed block, point by point
      const double x = x0 + dx * k - xc, zrel = z[k] - zc;
      if (scan.in_run && scan.inside_of(x, zrel)) {  // inside a run: nothing to look at
        scan.resume_at_grid(x, zrel, k);
        continue;
      }
      scan.visit(x, zrel, k);
    }
  }
  const double z_end = edge_z(xc + wb, hi, hi / B, slope_end) - zc;
  scan.visit(wb, z_end, -1, wb + z_end * slope_end);
  scan.finish(wb);
  return scan.runs;
}

}  // namespace egress
