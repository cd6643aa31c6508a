#include "model/bank.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace egress {

double smooth_profile_elevation(const std::vector<double>& px, const std::vector<double>& pz,
                                double x) {
  const int n = static_cast<int>(px.size());
  if (n < 4) throw std::invalid_argument("bank profile needs at least 4 points");
  x = std::clamp(x, px.front(), px.back());
  // Segment k with px[k] <= x <= px[k+1].
  int k = static_cast<int>(std::upper_bound(px.begin(), px.end(), x) - px.begin()) - 1;
  k = std::clamp(k, 0, n - 2);
  // Four straddling points P_{k-1}..P_{k+2}, shifted inward at the ends (report, BNKPRO).
  const int first = std::clamp(k - 1, 0, n - 4);
  double value = 0.0;
  for (int a = first; a < first + 4; ++a) {  // Lagrange form of the cubic
    double basis = 1.0;
    for (int b = first; b < first + 4; ++b)
      if (b != a) basis *= (x - px[b]) / (px[a] - px[b]);
    value += basis * pz[a];
  }
  return value;
}

void parametric_extent(const ParametricBank& s, double& x_min, double& x_max) {
  const double t = std::tan(s.slope);
  x_min = -s.bed_depth / t - s.approach_length;
  x_max = s.bank_height / t + s.top_length;
}

namespace {

// A parametric bank's break points, computed once: the grid evaluates the shape at every point.
struct ParametricProfile {
  explicit ParametricProfile(const ParametricBank& s)
      : shape(s), t(std::tan(s.slope)), x_toe(-s.bed_depth / t), x_top(s.bank_height / t) {
    if (s.crest_radius > 0.0) {
      // Circular fillet tangent to the ramp and the top: tangent length R tan(slope/2).
      const double tangent = s.crest_radius * std::tan(0.5 * s.slope);
      xc = x_top + tangent;
      x_start = xc - s.crest_radius * std::sin(s.slope);
    }
  }
  double operator()(double x) const {
    const ParametricBank& s = shape;
    if (s.crest_radius > 0.0 && x >= x_start && x <= xc) {
      const double dxc = x - xc;
      return s.bank_height - s.crest_radius +
             std::sqrt(std::max(0.0, s.crest_radius * s.crest_radius - dxc * dxc));
    }
    if (x <= x_toe) return -s.bed_depth;
    if (x >= x_top) return s.bank_height;
    return x * t;
  }
  const ParametricBank& shape;
  double t, x_toe, x_top, xc = 0.0, x_start = 0.0;
};

}  // namespace

double parametric_elevation(const ParametricBank& s, double x) { return ParametricProfile(s)(x); }

BankModel::BankModel(const Bank& bank, double grid_spacing)
    : dx_(grid_spacing), inv_dx_(1.0 / grid_spacing), zones_(bank.zones) {
  if (!(grid_spacing > 0.0)) throw std::invalid_argument("bank grid spacing must be > 0");
  if (zones_.empty()) throw std::invalid_argument("bank needs at least one soil zone");
  double x_min = 0.0, x_max = 0.0;
  if (bank.parametric) {
    parametric_extent(bank.shape, x_min, x_max);
  } else {
    if (bank.points_x.size() < 4 || bank.points_x.size() != bank.points_elevation.size())
      throw std::invalid_argument("bank profile needs at least 4 (x, elevation) points");
    x_min = bank.points_x.front();
    x_max = bank.points_x.back();
  }
  const int n = static_cast<int>(std::ceil((x_max - x_min) / dx_ - 1e-9)) + 1;
  x0_ = x_min;
  original_.resize(n);
  const ParametricProfile parametric(bank.shape);
  for (int k = 0; k < n; ++k) {
    const double x = x_at(k);
    const double elevation =
        bank.parametric ? parametric(x)
                        : smooth_profile_elevation(bank.points_x, bank.points_elevation, x);
    original_[k] = bank.water_level - elevation;  // z' down from the water surface
  }
  blocks_.update(original_);
  const auto it = std::min_element(original_.begin(), original_.end());
  crest_x_ = x_at(static_cast<int>(it - original_.begin()));
  int toe = 0;  // the last deepest point up to the crest (ties: the flat bed's far end)
  for (int k = 1; k <= static_cast<int>(it - original_.begin()); ++k)
    if (original_[k] >= original_[toe]) toe = k;
  toe_x_ = x_at(toe);
  for (const SoilZone& z : zones_) {
    ZoneSoil d;
    d.soil = z.soil;
    d.tan_phi = std::tan(z.soil.friction_angle);
    d.inv_shear_k = 1.0 / z.soil.shear_modulus_k;
    zone_soil_.push_back(d);
  }
}

BankState::BankState(const BankModel& model)
    : current(model.original()),
      current_blocks(model.original_blocks()),  // the current profile starts as the original
      envelope(model.original().size(), -std::numeric_limits<double>::infinity()) {}

void ProfileBlocks::update(const std::vector<double>& z, int block) {
  constexpr int B = ProfileRef::kBlock;
  const int n = static_cast<int>(z.size());
  const int blocks = (n + B - 1) / B;
  if (static_cast<int>(min.size()) != blocks) {
    min.assign(blocks, 0.0);
    max.assign(blocks, 0.0);
    dev.assign(blocks, 0.0);
    linear.assign(blocks, 0);
    linear_end.assign(blocks, -1);
    block = -1;
  }
  const int first = block < 0 ? 0 : block, last = block < 0 ? blocks - 1 : block;
  for (int b = first; b <= last; ++b) {
    const int k0 = b * B, k1 = std::min(n, (b + 1) * B);  // points [k0, k1)
    const double z0 = z[k0], rise = k1 - 1 > k0 ? (z[k1 - 1] - z0) / (k1 - 1 - k0) : 0.0;
    double lo = z0, hi = z0, d2 = 0.0, off = 0.0;
    for (int k = k0; k < k1; ++k) {
      lo = std::min(lo, z[k]);
      hi = std::max(hi, z[k]);
      off = std::max(off, std::abs(z[k] - (z0 + rise * (k - k0))));
    }
    // The C1 cubic between grid points departs from its chord by at most
    // max(|z[k+1] - 2 z[k] + z[k-1]|) / 8 over the cell's two nodes (profile_z's central-
    // difference slopes; one-sided at the grid ends, where the departure is 0): the block's
    // range covers the curve, not only its grid points, so a block test that passes over
    // the block also passes over a bulge of the curve between two of its points.
    auto second = [&](int k) { return std::abs(z[k + 1] - 2.0 * z[k] + z[k - 1]); };
    for (int k = std::max(k0, 1); k < std::min(k1, n - 1); ++k) d2 = std::max(d2, second(k));
    min[b] = lo - 0.125 * d2;
    max[b] = hi + 0.125 * d2;
    // The points lie within `off` of the block's chord, the polyline through them too, and the
    // cubic within d2 / 8 of the polyline.
    dev[b] = off + 0.125 * d2;
    // Straight: points k0 - 2 .. k1 + 1 (k1 exclusive here) on the line through z[k0 - 2] and
    // z[k1 + 1]. Points whose second differences are all at most s lie within L^2 s / 8 of the
    // chord over L intervals: where that is within half the tolerance (a plane bank's round-off)
    // they are on the line without the test point by point.
    const int ka = k0 - 2, kb = k1 + 1;
    bool straight = ka >= 0 && kb < n;
    if (straight) {
      const double window_d2 = std::max({d2, second(k0 - 1), second(k1)});
      const double span = kb - ka;
      if (!(0.125 * span * span * window_d2 <= 0.5 * kLinearTol)) {
        const double za = z[ka], step = (z[kb] - za) / (kb - ka);
        for (int k = ka + 1; straight && k < kb; ++k)
          straight = std::abs(z[k] - (za + step * (k - ka))) <= kLinearTol;
      }
    }
    linear[b] = straight ? 1 : 0;
  }
  if (block < 0) {
    for (int b = blocks - 1; b >= 0; --b)
      linear_end[b] = !linear[b] ? -1 : (b + 1 < blocks && linear[b + 1] ? linear_end[b + 1] : b);
    return;
  }
  // One block changed: the runs it joins or splits. Its right neighbours keep their end; a linear
  // block extends to theirs, and the run on its left ends at it, or before it.
  int end = -1;
  if (linear[block]) end = block + 1 < blocks && linear[block + 1] ? linear_end[block + 1] : block;
  linear_end[block] = end;
  const int left_end = linear[block] ? end : block - 1;
  for (int b = block - 1; b >= 0 && linear[b]; --b) linear_end[b] = left_end;
}

double BankModel::profile_z(const double* z, double x, double* slope) const {
  const double s = (x - x0_) * inv_dx_;
  const int last = size() - 1;
  if (s <= 0.0 || s >= last) {  // level beyond the ends
    if (slope) *slope = 0.0;
    return s <= 0.0 ? z[0] : z[last];
  }
  const int k = std::min(static_cast<int>(s), last - 1);
  const double f = s - k;
  // Central-difference node slopes (one-sided at the ends), per grid spacing.
  const double m0 = k > 0 ? 0.5 * (z[k + 1] - z[k - 1]) : z[k + 1] - z[k];
  const double m1 = k + 1 < last ? 0.5 * (z[k + 2] - z[k]) : z[k + 1] - z[k];
  const double f2 = f * f, f3 = f2 * f;
  if (slope) {
    *slope = ((6 * f2 - 6 * f) * z[k] + (3 * f2 - 4 * f + 1) * m0 + (-6 * f2 + 6 * f) * z[k + 1] +
              (3 * f2 - 2 * f) * m1) *
             inv_dx_;
  }
  return (2 * f3 - 3 * f2 + 1) * z[k] + (f3 - 2 * f2 + f) * m0 + (-2 * f3 + 3 * f2) * z[k + 1] +
         (f3 - f2) * m1;
}

BankModel::Cell BankModel::profile_cell(const double* z, double x) const {
  const double s = (x - x0_) * inv_dx_;
  const int last = size() - 1;
  if (s <= 0.0 || s >= last) return {x, {s <= 0.0 ? z[0] : z[last], 0.0, 0.0, 0.0}};
  const int k = std::min(static_cast<int>(s), last - 1);
  const double m0 = k > 0 ? 0.5 * (z[k + 1] - z[k - 1]) : z[k + 1] - z[k];
  const double m1 = k + 1 < last ? 0.5 * (z[k + 2] - z[k]) : z[k + 1] - z[k];
  // The Hermite basis of profile_z regrouped by powers of f.
  return {x_at(k),
          {z[k], m0, 3.0 * (z[k + 1] - z[k]) - 2.0 * m0 - m1, 2.0 * (z[k] - z[k + 1]) + m0 + m1}};
}

int BankModel::zone_at(double x) const {
  const int n = static_cast<int>(zones_.size());
  for (int i = 0; i < n - 1; ++i)
    if (x < zones_[i].end_x) return i;
  return n - 1;
}

}  // namespace egress
