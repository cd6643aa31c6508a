#include "model/soil_wheel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "model/exp_nonpositive.hpp"
#include "model/small_angle.hpp"

namespace egress {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;

}  // namespace

GaussRule::GaussRule(int points) : nodes(points), weights(points) {
  if (points < 1 || points > kMaxPoints)
    throw std::invalid_argument("Gauss rule needs 1 to 64 points");
  // Newton iteration on the Legendre polynomial from Chebyshev initial guesses, for the
  // nodes x > 0 (and x = 0 for odd counts); the rest mirrored, so that the rule is exactly
  // symmetric (integrate_patch takes the sines of the node angles for one half only).
  for (int i = 0; i < (points + 1) / 2; ++i) {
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
    if (2 * i + 1 == points) x = 0.0;  // the middle node of an odd rule
    nodes[i] = x;
    weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
    nodes[points - 1 - i] = -x;
    weights[points - 1 - i] = weights[i];
  }
}

double loading_direction(double vx, double vz, double hx, double hz, double phase_speed,
                         double held, double* sin_psi) {
  if (std::isnan(held)) {  // at rest: the whole rim
    if (sin_psi) *sin_psi = held;
    return held;
  }
  const double v2 = vx * vx + vz * vz;
  const double heave_speed = kHeavePhaseBand * phase_speed;
  const double x = v2 / (heave_speed * heave_speed);
  if (x >= 1.0) {
    if (sin_psi) *sin_psi = vz / std::sqrt(v2);
    return std::atan2(vz, vx);
  }
  // Below the heave speed v_h = kHeavePhaseBand v0 the axle's heave rate h enters with the weight
  // w = 1 - (1 - x)^2, x = |v|^2 / v_h^2: the direction of v - (1 - w) h. Each unit of heave rate
  // turns the direction by w / |v|, so the soil acts on the unsprung mass as a damper of about
  // F' w / |v| (F' the force's change per radian of direction, about 2 F): bounded by
  // 1.09 F' / v_h (at x = 2/3), where at full weight it grows as F' / |v| (which held slow rolling
  // at the explicit stability limit, docs/model.md). w and its slope are continuous at v_h, so the
  // direction stays C1 in the velocity there; w ~ 2 x at rest.
  const double keep = (1.0 - x) * (1.0 - x);  // 1 - w
  double dz = vz - keep * hz, dx = vx - keep * hx;
  // Below the phase speed v0 the held direction enters too: (v - (1 - w) h) / v0 + f d_held with
  // f = 1 - |v|^2 / v0^2, continuous in v (the velocity's direction at |v| = v0, the held one at
  // rest, v = h = 0; a wheel centre at rest on a heaving suspension, v = 0, h != 0, turns it by
  // -h / v0) and smooth where v passes through zero (a weight 1 - |v| / v0 has a cone there: the
  // force's derivative jumped every time a rocking wheel reversed, and the steps fell to 0.3 ms).
  const double s2 = v2 / (phase_speed * phase_speed);
  if (s2 < 1.0) {
    const double f = 1.0 - s2;
    dz = dz / phase_speed + f * std::sin(held);
    dx = dx / phase_speed + f * std::cos(held);
  }
  if (sin_psi) {
    const double len = std::sqrt(dx * dx + dz * dz);
    *sin_psi = len > 0.0 ? dz / len : 0.0;  // atan2(0, 0) = 0
  }
  return std::atan2(dz, dx);
}

ContactArc loading_arc(double psi) { return loading_arc(psi, std::sin(psi)); }

ContactArc loading_arc(double psi, double sin_psi) {
  if (std::isnan(psi)) return Arc{-kHalfPi, kHalfPi, -1.0, 1.0};
  // Rim angle whose outward normal n(beta) = (sin beta, cos beta) points along psi; the arc
  // is the half circle around it, cut to the lower half of the rim. Its ends beta_v -+ pi/2
  // (+ 2 pi k) have the sines -sin(psi) and sin(psi); a cut end, -+1.
  // With beta_v taken into (-pi, pi], the half circle around it meets the lower half of the rim
  // in one piece (its shifts by 2 pi do not reach it), empty only for psi = -pi/2 (moving
  // straight up).
  double beta_v = kHalfPi - psi;  // in [-pi/2, 3 pi/2] for psi = atan2(...) in [-pi, pi]
  if (beta_v > kPi || beta_v <= -kPi) {
    beta_v = std::remainder(beta_v, 2.0 * kPi);  // [-pi, pi]
    if (beta_v <= -kPi) beta_v += 2.0 * kPi;
  }
  const double sp = sin_psi;
  const double lo_v = beta_v - kHalfPi, hi_v = beta_v + kHalfPi;
  const double lo = std::max(lo_v, -kHalfPi), hi = std::min(hi_v, kHalfPi);
  if (!(hi > lo)) return std::nullopt;
  return Arc{lo, hi, lo_v > -kHalfPi ? -sp : -1.0, hi_v < kHalfPi ? sp : 1.0};
}

double standing_weight(double speed, double blend_speed) {
  const double x = speed * speed / (blend_speed * blend_speed);
  return x < 1.0 ? (1.0 - x) * (1.0 - x) : 0.0;
}

ContactArc standing_arc(const ContactArc& loading, double weight) {
  if (!(weight > 0.0)) return loading;
  // The loading arc is one piece (loading_arc); empty only for a wheel moving straight up,
  // taken as the point at the rim's bottom.
  const double lo0 = loading ? loading->lo : 0.0;
  const double hi0 = loading ? loading->hi : 0.0;
  Arc set;
  set.lo = lo0 + weight * (-kHalfPi - lo0);
  set.hi = hi0 + weight * (kHalfPi - hi0);
  set.sin_lo = std::sin(set.lo);
  set.sin_hi = std::sin(set.hi);
  return set;
}

void loading_window(const ContactArc& arc, double r, double& wa, double& wb) {
  wa = r;
  wb = -r;
  if (arc) {
    wa = std::min(wa, r * arc->sin_lo);
    wb = std::max(wb, r * arc->sin_hi);
  }
}

double WheelSoil::ground_slope() const { return std::atan2(ground_nx, ground_nz); }

double regularised_slip(double v_rim, double u_g, double floor) {
  if (v_rim >= u_g) return (v_rim - u_g) / std::max(v_rim, floor);  // driving (eq. 7)
  return (v_rim - u_g) / std::max(u_g, floor);                      // skidding
}

namespace {

constexpr int kMaxRuns = 8;

/// A wheel's contact runs (contact_runs): on the original profile over the whole lower rim, and
/// on the current one inside the loading arc's x range (X relative to the centre).
struct WheelRuns {
  int n_org = 0, n_cur = 0;
  double org_lo[kMaxRuns], org_hi[kMaxRuns];
  double cur_lo[kMaxRuns], cur_hi[kMaxRuns];
};

WheelRuns wheel_runs(const BankModel& bank, const BankState& state, double xc, double zc, double r,
                     const ContactArc& arc) {
  WheelRuns w;
  // Where the bank under the wheel is untouched, the current runs are the original runs.
  // (margin: the C1 profile between two grid points reads the two points on either side)
  const double margin = 2.0 * bank.dx();
  w.n_org = contact_runs(bank, bank.original_ref(), xc, zc, r, -r, r, w.org_lo, w.org_hi, kMaxRuns);
  // The current runs are used clipped to the loading arc only: its x range [wa, wb] is all
  // that is needed of them (behind a rolling wheel the current bank is its own rut, tangent to
  // the rim, whose scan was the costliest part of the search and whose runs the arc clips away).
  double wa, wb;
  loading_window(arc, r, wa, wb);
  if (!(xc + wb + margin < state.rut_lo || xc + wa - margin > state.rut_hi)) {
    w.n_cur =
        contact_runs(bank, state.current_ref(), xc, zc, r, wa, wb, w.cur_lo, w.cur_hi, kMaxRuns);
    return w;
  }
  // The bank in [wa, wb] is untouched (a leading wheel ahead of its own rut, or no rut): the
  // original runs clipped to it, the same runs a scan of the current profile finds there (ends
  // to the crossings' 1e-12 m).
  for (int m = 0; m < w.n_org; ++m) {
    const double lo = std::max(w.org_lo[m], wa), hi = std::min(w.org_hi[m], wb);
    if (hi > lo) {
      w.cur_lo[w.n_cur] = lo;
      w.cur_hi[w.n_cur++] = hi;
    }
  }
  return w;
}

double to_beta(double x, double r) { return std::asin(std::clamp(x / r, -1.0, 1.0)); }

/// An original run: the ground chord (theta_G, eq. 4, fig. 8) and its part inside the loading
/// arc (for the pre-compaction shape, fig. 6).
struct Chord {
  double lo, hi;          // beta interval of the original run
  double arc_lo, arc_hi;  // hull of its parts inside the loading arc (arc_hi < arc_lo: none)
  double px, pz;          // the chord's entry point
  double ngx, ngz;  // sin and cos of the chord slope theta_G: the ground normal, into the soil
};

Chord make_chord(const BankModel& bank, double xc, double zc, double r, const ContactArc& arc,
                 double x_lo, double x_hi) {
  Chord ch;
  ch.lo = to_beta(x_lo, r);
  ch.hi = to_beta(x_hi, r);
  ch.arc_lo = 1.0;  // none (arc_hi < arc_lo) until a part is found
  ch.arc_hi = -1.0;
  if (arc) {
    const double lo = std::max(ch.lo, arc->lo), hi = std::min(ch.hi, arc->hi);
    if (hi > lo) {
      ch.arc_lo = lo;
      ch.arc_hi = hi;
    }
  }
  // The run ends on the rim: sin(beta) = X / r, cos(beta) >= 0 on the lower half.
  const double s_lo = std::clamp(x_lo / r, -1.0, 1.0);
  const double s_hi = std::clamp(x_hi / r, -1.0, 1.0);
  const double p2x = xc + r * s_lo, p2z = zc + r * std::sqrt(1.0 - s_lo * s_lo);
  ch.px = xc + r * s_hi;
  ch.pz = zc + r * std::sqrt(1.0 - s_hi * s_hi);
  double cx = ch.px - p2x, cz = ch.pz - p2z;  // theta_G = atan2(-cz, cx) (eq. 4)
  if (!(cx > 1e-9 * r)) {  // a run of zero length: the slope of the original profile there
    const double h = bank.dx(), xm = 0.5 * (ch.px + p2x);
    cx = 2.0 * h;
    cz = bank.original_z(xm + h) - bank.original_z(xm - h);
  }
  const double len = std::sqrt(cx * cx + cz * cz);
  ch.ngx = -cz / len;
  ch.ngz = cx / len;
  return ch;
}

/// One contact patch in the rolling direction's mirror frame (dir = -1: x' -> -x', beta ->
/// -beta): patch [p_lo, p_hi], stress shape [s_lo, s_hi] with sinkage z_m at its middle.
struct Patch {
  double dir, p_lo, p_hi, s_lo, s_hi, z_m, slip;
  double sin_m, cos_m;  // of the stress shape's middle in the mirror frame, dir beta_m
  double cos_g, sin_g;  // cosine and sine of dir theta_G
  double sin_entry;     // sin(p_hi - dir theta_G), for eq. 6
};

/// The integrals of eqs. 8-12 over a patch (in its mirror frame), before the factors b r (and
/// b r^2): sums of weight x (stress components) and of weight x shear.
struct PatchForces {
  double fx = 0.0, fz = 0.0, moment = 0.0;
};

/// PatchForces of a patch, split at soil-zone boundaries (MODEL-NOTES 2.7: each part with its
/// own soil, so the forces stay continuous as a boundary passes).
PatchForces integrate_patch(const BankModel& bank, double xc, double r, double bw, const Patch& pt,
                            double shear_on, const GaussRule& rule) {
  const auto& zones = bank.zones();
  const double dir = pt.dir, p_lo = pt.p_lo, p_hi = pt.p_hi, s_lo = pt.s_lo, s_hi = pt.s_hi;
  const double entry = p_hi;  // points enter the patch at its leading end (eq. 6: gamma_1)
  const double shape_w = s_hi - s_lo;
  const double shape_k = shape_w > 0.0 ? 4.0 / (shape_w * shape_w) : 0.0;  // eq. 2
  const double cos_g = pt.cos_g, sin_g = pt.sin_g, slip = pt.slip;
  const double sin_entry = pt.sin_entry;
  double cuts[16];
  int n_cuts = 0;
  cuts[n_cuts++] = p_lo;
  for (std::size_t i = 0; i + 1 < zones.size() && n_cuts < 15; ++i) {
    const double xr = (zones[i].end_x - xc) / r;
    if (xr > -1.0 && xr < 1.0) {
      const double b = dir * std::asin(xr);
      if (b > p_lo && b < p_hi) cuts[n_cuts++] = b;
    }
  }
  for (int i = 2; i < n_cuts; ++i)  // insertion sort of the few interior cuts
    for (int q = i; q > 1 && cuts[q - 1] > cuts[q]; --q) std::swap(cuts[q - 1], cuts[q]);
  cuts[n_cuts++] = p_hi;

  const int npts = static_cast<int>(rule.nodes.size());
  PatchForces f;
  for (int part = 0; part + 1 < n_cuts; ++part) {
    const double lo = cuts[part], hi = cuts[part + 1];
    const double half = 0.5 * (hi - lo), mid = 0.5 * (lo + hi);
    // A part that is the whole stress shape (one soil, an untouched bank) has its middle's sine
    // and cosine from make_patch.
    const bool shape_middle = mid == 0.5 * (s_lo + s_hi);
    const double sm = shape_middle ? pt.sin_m : std::sin(mid);
    const double cm = shape_middle ? pt.cos_m : std::cos(mid);
    const ZoneSoil& zs = bank.zone_soil(bank.zone_at(xc + dir * r * sm));
    const Soil& soil = zs.soil;
    const double sigma_max = (soil.kc / bw + soil.kphi) * std::pow(pt.z_m, soil.n);  // eq. 3
    const double shape_c = sigma_max * shape_k;
    const double tan_phi = zs.tan_phi;
    const double inv_k = zs.inv_shear_k;
    // sin and cos of the nodes' offsets half * x_q from mid: the rule is symmetric
    // (x_(n-1-q) = -x_q), so one half of them gives the other.
    double sd[GaussRule::kMaxPoints], cd[GaussRule::kMaxPoints];
    for (int q = 0; q < (npts + 1) / 2; ++q) {
      sincos_small(half * rule.nodes[q], sd[q], cd[q]);
      sd[npts - 1 - q] = -sd[q];
      cd[npts - 1 - q] = cd[q];
    }
    // The nodes' terms in a loop without branches or sums (it vectorises), then summed in node
    // order. At rest (static equilibrium) nothing has moved: no shear displacement, no shear
    // (shear_on 0); a standing wheel starting to move shears in part.
    double tx[GaussRule::kMaxPoints], tz[GaussRule::kMaxPoints], tm[GaussRule::kMaxPoints];
    for (int q = 0; q < npts; ++q) {
      const double beta = mid + half * rule.nodes[q];
      const double w = half * rule.weights[q];
      const double sb = sm * cd[q] + cm * sd[q], cb = cm * cd[q] - sm * sd[q];      // of beta
      const double sigma = std::max(0.0, shape_c * (beta - s_lo) * (s_hi - beta));  // eq. 1
      const double limit = soil.cohesion + sigma * tan_phi;  // Mohr-Coulomb (eq. 5, j -> inf)
      const double sin_rel = sb * cos_g - cb * sin_g;        // sin(beta - theta_G)
      const double j = r * ((entry - beta) - (1.0 - slip) * (sin_entry - sin_rel));  // eq. 6
      const double tau = shear_on * limit *
                         std::copysign(1.0 - exp_nonpositive(-std::abs(j) * inv_k), j);  // eq. 5
      // Normal stress pushes the rim inward (-n), shear drives it along t = (cos, -sin).
      tx[q] = w * (-sigma * sb + tau * cb);  // eqs. 8, 10
      tz[q] = w * (-sigma * cb - tau * sb);  // eqs. 9, 11
      tm[q] = w * tau;                       // eq. 12
    }
    for (int q = 0; q < npts; ++q) {
      f.fx += tx[q];
      f.fz += tz[q];
      f.moment += tm[q];
    }
  }
  return f;
}

/// The patch [p_lo0, p_hi0] of a current run inside the loading arc, on the original run
/// `ch` holding it: stress shape from the patch exit to the original entry inside the arc
/// (fig. 6), sinkage at its middle normal to the chord (eq. 4), rolling direction and slip.
/// A patch's ends on the rim (beta) with their sines.
struct PatchEnds {
  double lo, hi, sin_lo, sin_hi;
};

Patch make_patch(const Chord& ch, const PatchEnds& ends, const RimMotion& rim, double r,
                 const SoilWheelSettings& settings) {
  const double p_lo0 = ends.lo, p_hi0 = ends.hi, sin_lo0 = ends.sin_lo, sin_hi0 = ends.sin_hi;
  const double xc = rim.x, zc = rim.z, vx = rim.vx, vz = rim.vz, q_w = rim.spin;
  // Stress shape: from the patch exit to the original entry inside the arc (fig. 6).
  double sh_lo = p_lo0, sh_hi = p_hi0;
  if (ch.arc_hi > ch.arc_lo) {
    sh_lo = std::min(sh_lo, ch.arc_lo);
    sh_hi = std::max(sh_hi, ch.arc_hi);
  }
  const double ngx = ch.ngx, ngz = ch.ngz;  // ground normal, into soil
  const double tgx = ngz, tgz = -ngx;       // ground tangent, forward
  // Sinkage at the middle of the stress shape, normal to the chord (eq. 4).
  const double beta_m = 0.5 * (sh_lo + sh_hi);
  Patch pt;
  const double sin_m = std::sin(beta_m), cos_m = std::cos(beta_m);
  pt.z_m = std::max(0.0, (xc + r * sin_m - ch.px) * ngx + (zc + r * cos_m - ch.pz) * ngz);
  // Rolling direction: reverse rolling is the mirror image (x' -> -x', beta -> -beta).
  const double u_g = vx * tgx + vz * tgz;
  const double dir = (q_w > 0.0 || (q_w == 0.0 && u_g >= 0.0)) ? 1.0 : -1.0;
  pt.dir = dir;
  // Slip saturates at +-1 (full spin, full skid): MODEL-NOTES 2.4 regularisation.
  pt.slip =
      std::clamp(regularised_slip(dir * r * q_w, dir * u_g, settings.slip_speed_floor), -1.0, 1.0);
  pt.s_lo = dir > 0 ? sh_lo : -sh_hi;
  pt.s_hi = dir > 0 ? sh_hi : -sh_lo;
  pt.p_lo = dir > 0 ? p_lo0 : -p_hi0;
  pt.p_hi = dir > 0 ? p_hi0 : -p_lo0;
  pt.sin_m = dir * sin_m;  // sin is odd: sin(-beta_m) = -sin(beta_m) exactly
  pt.cos_m = cos_m;
  pt.cos_g = ngz;  // cos, sin of dir theta_G
  pt.sin_g = dir * ngx;
  // sin(entry - dir theta_G) from the entry's sine (given: the patch ends are run ends or arc
  // ends, whose sines are known) and its cosine, >= 0 on the lower half of the rim.
  const double sin_e = dir > 0 ? sin_hi0 : -sin_lo0;
  const double cos_e = std::sqrt(std::max(0.0, 1.0 - sin_e * sin_e));
  pt.sin_entry = sin_e * pt.cos_g - cos_e * pt.sin_g;
  return pt;
}

}  // namespace

WheelSoil soil_wheel(const BankModel& bank, const BankState& state, const Wheel& wheel,
                     const RimMotion& rim, const GaussRule& rule,
                     const SoilWheelSettings& settings) {
  return soil_wheel(bank, state, wheel, rim, loading_arc(rim.direction), rule, settings);
}

WheelSoil soil_wheel(const BankModel& bank, const BankState& state, const Wheel& wheel,
                     const RimMotion& rim, const ContactArc& arc, const GaussRule& rule,
                     const SoilWheelSettings& settings, double shear_weight) {
  WheelSoil out;
  const double r = wheel.radius, xc = rim.x, zc = rim.z;
  if (!arc) return out;  // moving straight up: no rim point loads the soil
  const Arc& a = *arc;
  const WheelRuns runs = wheel_runs(bank, state, xc, zc, r, arc);
  const int n_org = runs.n_org, n_cur = runs.n_cur;
  const double *org_lo = runs.org_lo, *org_hi = runs.org_hi;
  const double *cur_lo = runs.cur_lo, *cur_hi = runs.cur_hi;
  if (n_cur == 0 || n_org == 0) return out;
  const double shear_on = std::isnan(rim.direction) ? 0.0 : shear_weight;
  Chord chords[kMaxRuns];
  for (int m = 0; m < n_org; ++m)
    chords[m] = make_chord(bank, xc, zc, r, arc, org_lo[m], org_hi[m]);

  // Each current run inside the loading arc is a contact patch [beta_2, beta_1] (eqs. 8-12).
  // The report takes one patch from the first to the last interference point; with ruts and
  // toes that envelope jumps whenever a second contact appears (the rim re-touching its rut,
  // the front wheel reaching the ramp) and the force jumps with it. Patches integrated one by
  // one carry zero force when they are born with zero width: the force stays continuous.
  const double bw = wheel.width;
  double fx_sum = 0.0, fz_sum = 0.0, moment_sum = 0.0, best_normal = -1.0;
  double best_ngx = 0.0, best_ngz = 1.0;  // ground normal of the patch the outputs describe
  // beta of a current run end: an original run's where they coincide (an untouched bank).
  auto run_beta = [&](double x) {
    for (int m = 0; m < n_org; ++m) {
      if (x == org_lo[m]) return chords[m].lo;
      if (x == org_hi[m]) return chords[m].hi;
    }
    return to_beta(x, r);
  };
  for (int k = 0; k < n_cur; ++k) {
    const double c_lo = run_beta(cur_lo[k]), c_hi = run_beta(cur_hi[k]);
    {
      const double p_lo0 = std::max(c_lo, a.lo), p_hi0 = std::min(c_hi, a.hi);
      if (!(p_hi0 > p_lo0)) continue;
      const double sin_lo0 = c_lo >= a.lo ? std::clamp(cur_lo[k] / r, -1.0, 1.0) : a.sin_lo;
      const double sin_hi0 = c_hi <= a.hi ? std::clamp(cur_hi[k] / r, -1.0, 1.0) : a.sin_hi;
      // The original run holding this patch (the current bank lies below the original).
      const double mid0 = 0.5 * (p_lo0 + p_hi0);
      int m = 0;
      for (int q = 0; q < n_org; ++q) {
        const double dist = std::max(chords[q].lo - mid0, mid0 - chords[q].hi);
        const double best = std::max(chords[m].lo - mid0, mid0 - chords[m].hi);
        if (dist < best) m = q;
      }
      const Chord& ch = chords[m];
      const Patch pt = make_patch(ch, {p_lo0, p_hi0, sin_lo0, sin_hi0}, rim, r, settings);
      const double ngx = ch.ngx, ngz = ch.ngz;  // ground normal, into soil
      const double dir = pt.dir;
      const PatchForces pf = integrate_patch(bank, xc, r, bw, pt, shear_on, rule);
      const double fx = pf.fx * (dir * bw * r), fz = pf.fz * (bw * r);
      fx_sum += fx;
      fz_sum += fz;
      moment_sum += dir * bw * r * r * pf.moment;
      // Outputs describe the patch carrying the largest normal force.
      const double normal = -(fx * ngx + fz * ngz);
      if (normal > best_normal) {
        best_normal = normal;
        out.slip = dir * pt.slip;
        best_ngx = ngx;
        best_ngz = ngz;
        out.sinkage = std::max(0.0, (xc - ch.px) * ngx + (zc - ch.pz) * ngz + r);
        out.beta_exit = p_lo0;
        out.beta_entry = p_hi0;
      }
      out.contact = true;
    }
  }
  if (!out.contact) return out;
  out.fx = fx_sum;
  out.fz = fz_sum;
  out.shear_moment = moment_sum;
  out.ground_nx = best_ngx;
  out.ground_nz = best_ngz;
  out.normal_force = -(out.fx * best_ngx + out.fz * best_ngz);
  out.thrust = out.fx * best_ngz - out.fz * best_ngx;
  return out;
}

}  // namespace egress
