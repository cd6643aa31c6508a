#include "model/rut.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/soil_wheel.hpp"

namespace egress {

namespace {

// The rim of the sample at (xc, zc) into the envelope over grid points [k, k_end]. The rim (depth
// zc + sqrt(r^2 - x^2)) is below the bank iff the bank point is above the centre or inside the
// circle. Branch-free, so that the loop vectorises.
inline void sweep_points(const BankModel& model, BankState& state, double r2, double xc, double zc,
                         int k, int k_end) {
  double* env = state.envelope.data();
  const double* cur = state.current.data();
  const double x0 = model.x0(), dx = model.dx();  // locals: the stores to env alias no member
  for (int j = k; j <= k_end; ++j) {
    const double x = (x0 + dx * j) - xc, t = r2 - x * x;  // x_at(j) - xc
    const double above = cur[j] - zc;  // current bank below the centre by this much
    const bool in_soil = (above < 0.0) | (above * above < t);
    const double rim = zc + std::sqrt(std::max(0.0, t));
    env[j] = in_soil & (rim > env[j]) ? rim : env[j];
  }
}

}  // namespace

void sweep_rim(const BankModel& model, BankState& state, double r, double xc, double zc, double wa,
               double wb) {
  int lo = 0, hi = -1;
  model.index_range(xc + std::max(-r, wa), xc + std::min(r, wb), lo, hi);
  const double r2 = r * r;
  constexpr int B = ProfileRef::kBlock;
  // A short window (most of a step's inner path samples: a few points each) is swept at once:
  // there the block tests below cost more than the points they could pass over.
  if (hi - lo < 2 * B) {
    sweep_points(model, state, r2, xc, zc, lo, hi);
    return;
  }
  for (int k = lo; k <= hi;) {
    const int b = k / B, k_end = std::min(hi, (b + 1) * B - 1);
    // The points of a block clear below the rim are passed over (the block's bound holds for
    // any part of it).
    const double xa = model.x_at(k) - xc, xb = model.x_at(k_end) - xc;
    const double near2 = (xa <= 0.0 && xb >= 0.0) ? 0.0 : std::min(xa * xa, xb * xb);
    const double zlo = state.current_blocks.min[b] - zc;
    if (!(zlo >= 0.0 && zlo * zlo >= r2 - near2)) sweep_points(model, state, r2, xc, zc, k, k_end);
    k = k_end + 1;
  }
}

void sweep_path(const BankModel& model, BankState& state, double r, const double* xs,
                const double* zs, int m, double wa, double wb) {
  const double x1 = xs[m - 1], z1 = zs[m - 1], r2 = r * r;
  constexpr int B = ProfileRef::kBlock;
  for (int j = 0; j + 1 < m; ++j) {
    // Only where the end's rim, swept last, is not as deep (intermediate_window; margin a grid
    // spacing for round-off).
    double lo, hi;
    intermediate_window(r, xs[j], zs[j], x1, z1, wa, wb, model.dx(), lo, hi);
    int k_lo = 0, k_hi = -1;
    model.index_range(xs[j] + std::max(-r, lo), xs[j] + std::min(r, hi), k_lo, k_hi);
    if (k_hi - k_lo < 2 * B) {
      sweep_points(model, state, r2, xs[j], zs[j], k_lo, k_hi);
    } else {
      sweep_rim(model, state, r, xs[j], zs[j], lo, hi);
    }
  }
  sweep_rim(model, state, r, x1, z1, wa, wb);
}

void cutting_window(double r, double psi, double grid_spacing, double& wa, double& wb) {
  loading_window(loading_arc(psi), r, wa, wb);
  const double guard = 2.5 * grid_spacing;
  wa -= guard;
  wb += guard;
}

void intermediate_window(double r, double xc, double zc, double x1, double z1, double wa, double wb,
                         double margin, double& lo, double& hi) {
  const double d = x1 - xc, excess = std::max(0.0, zc - z1);  // z' down: the sample deeper
  lo = wa;
  hi = wb;
  if (d > 0.0) {
    hi = std::min(wb, std::max(0.5 * d + r * excess / d, wa + d) + margin);
  } else if (d < 0.0) {
    lo = std::max(wa, std::min(0.5 * d - r * excess / -d, wb + d) - margin);
  }
}

int path_samples(double dx, double dz, double grid_spacing) {
  const double spacing = 0.25 * grid_spacing;
  const double m = std::ceil(std::max(std::abs(dx), std::abs(dz)) / spacing);
  return static_cast<int>(std::clamp(m, 1.0, 256.0));
}

bool rut_bank(const BankModel& model, BankState& state, double r, double xc, double psi,
              double recovery) {
  const ContactArc arc = loading_arc(psi);
  int lo = 0, hi = -1;
  model.index_range(xc - r, xc + r, lo, hi);
  // On the lower half of the rim x = xc + r sin(beta) is monotone: the arc, widened by the guard,
  // is an x interval.
  const double guard = 2.5 * model.dx();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double keep_lo = arc ? xc + r * arc->sin_lo - guard : kInf;  // no arc: nothing kept
  const double keep_hi = arc ? xc + r * arc->sin_hi + guard : -kInf;
  std::vector<double>& cur = state.current;
  const std::vector<double>& org = model.original();
  const std::vector<double>& env = state.envelope;
  bool changed = false;
  int changed_lo = hi + 1, changed_hi = lo - 1;
  for (int k = lo; k <= hi; ++k) {
    if (!(env[k] > cur[k])) continue;  // bank already at or below every rim that passed
    const double xk = model.x_at(k);
    if (xk >= keep_lo && xk <= keep_hi)
      continue;  // soil under load, or next to it: rutting it would move the force
    const double target = env[k] - recovery * (env[k] - org[k]);
    if (target > cur[k]) {
      cur[k] = target;
      changed = true;
      changed_lo = std::min(changed_lo, k);
      changed_hi = std::max(changed_hi, k);
      state.rut_lo = std::min(state.rut_lo, xk);
      state.rut_hi = std::max(state.rut_hi, xk);
    }
  }
  // A changed point moves the curvature bound of its neighbours' blocks and the straightness
  // of the blocks two points away (ProfileBlocks::update).
  const int last_block = (static_cast<int>(cur.size()) - 1) / ProfileRef::kBlock;
  for (int b = std::max(0, changed_lo - 2) / ProfileRef::kBlock;
       changed && b <= std::min(last_block, (changed_hi + 2) / ProfileRef::kBlock); ++b)
    state.current_blocks.update(cur, b);
  return changed;
}

}  // namespace egress
