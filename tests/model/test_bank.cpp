// The bank: the report's 4-point profile smoothing (BNKPRO), the parametric shape, and the
// grid (z' = water level - elevation), index ranges, soil zones and the crest.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "egress/model/params.hpp"
#include "model/bank.hpp"

namespace egress {
namespace {

// Deliberately non-uniform abscissae, so that equal spacing cannot hide a wrong basis.
const std::vector<double> kPx = {-3.0, -1.7, -0.2, 0.5, 1.9, 2.4, 4.0, 6.1};

double cubic(double x) { return 0.3 * x * x * x - 0.8 * x * x + 1.1 * x - 2.0; }

// Cubic through four points by Newton's divided differences (independent of the library's
// Lagrange form).
double newton_cubic(const double* x, const double* y, double at) {
  double c[4] = {y[0], y[1], y[2], y[3]};
  for (int j = 1; j < 4; ++j)
    for (int i = 3; i >= j; --i) c[i] = (c[i] - c[i - 1]) / (x[i] - x[i - j]);
  return c[0] + (at - x[0]) * (c[1] + (at - x[1]) * (c[2] + (at - x[2]) * c[3]));
}

// Round-off of a 4-point Lagrange evaluation: eps times the Lebesgue constant (< 10 inside the
// span of the four points) times max |p|; 1e-12 * max |p| leaves a wide margin.
double lagrange_tol(const std::vector<double>& pz) {
  double m = 0.0;
  for (double v : pz) m = std::max(m, std::abs(v));
  return 1e-12 * m;
}

TEST(ProfileSmoothing, ReproducesAnyCubicExactly) {
  std::vector<double> pz;
  for (double x : kPx) pz.push_back(cubic(x));
  const double tol = lagrange_tol(pz);
  for (double x = kPx.front(); x <= kPx.back(); x += 0.01)
    EXPECT_NEAR(smooth_profile_elevation(kPx, pz, x), cubic(x), tol) << x;
}

TEST(ProfileSmoothing, StraightLineExactly) {
  std::vector<double> pz;
  for (double x : kPx) pz.push_back(0.4 * x - 1.0);
  const double tol = lagrange_tol(pz);
  for (double x = kPx.front(); x <= kPx.back(); x += 0.01)
    EXPECT_NEAR(smooth_profile_elevation(kPx, pz, x), 0.4 * x - 1.0, tol) << x;
}

TEST(ProfileSmoothing, PassesThroughEveryPointAndUsesTheStraddlingFour) {
  std::vector<double> pz;
  for (double x : kPx) pz.push_back(std::sin(1.3 * x) + 0.1 * x);  // not a polynomial
  const int n = static_cast<int>(kPx.size());
  const double tol = lagrange_tol(pz);
  for (int k = 0; k < n; ++k)
    EXPECT_NEAR(smooth_profile_elevation(kPx, pz, kPx[k]), pz[k], tol) << k;
  // On [x_k, x_k+1]: the cubic through P_k-1..P_k+2, the first / last four at the ends.
  for (int k = 0; k + 1 < n; ++k) {
    const int first = std::clamp(k - 1, 0, n - 4);
    for (double f : {0.13, 0.5, 0.91}) {
      const double x = kPx[k] + f * (kPx[k + 1] - kPx[k]);
      EXPECT_NEAR(smooth_profile_elevation(kPx, pz, x), newton_cubic(&kPx[first], &pz[first], x),
                  tol)
          << "segment " << k;
    }
  }
  // Outside the points, x is clamped: the end values continue level.
  EXPECT_NEAR(smooth_profile_elevation(kPx, pz, kPx.front() - 5.0), pz.front(), tol);
  EXPECT_NEAR(smooth_profile_elevation(kPx, pz, kPx.back() + 5.0), pz.back(), tol);
}

ParametricBank test_shape(double crest_radius) {
  ParametricBank s;
  s.bed_depth = 2.0;
  s.slope = 0.3;
  s.bank_height = 1.5;
  s.top_length = 5.0;
  s.approach_length = 10.0;
  s.crest_radius = crest_radius;
  return s;
}

// Round-off of tan() products of O(10) m: 1e-12 m.
constexpr double kLenTol = 1e-12;

TEST(ParametricBank, BedRampTop) {
  const ParametricBank s = test_shape(0.0);
  const double t = std::tan(s.slope);
  const double x_toe = -s.bed_depth / t, x_top = s.bank_height / t;
  EXPECT_NEAR(parametric_elevation(s, 0.0), 0.0, kLenTol);  // the ramp meets the water at x = 0
  for (double x : {x_toe - 10.0, x_toe - 1.0, x_toe})
    EXPECT_NEAR(parametric_elevation(s, x), -s.bed_depth, kLenTol) << x;
  for (double x : {x_toe + 0.1, -3.0, -0.5, 0.5, 3.0, x_top - 0.1})
    EXPECT_NEAR(parametric_elevation(s, x), x * t, kLenTol) << x;
  for (double x : {x_top, x_top + 1.0, x_top + s.top_length, x_top + 100.0})
    EXPECT_NEAR(parametric_elevation(s, x), s.bank_height, kLenTol) << x;
  double x_min = 0.0, x_max = 0.0;
  parametric_extent(s, x_min, x_max);
  EXPECT_NEAR(x_min, x_toe - s.approach_length, kLenTol);
  EXPECT_NEAR(x_max, x_top + s.top_length, kLenTol);
}

TEST(ParametricBank, CrestArcIsTangentToRampAndTop) {
  const double R = 3.0;
  const ParametricBank s = test_shape(R);
  const double a = s.slope, t = std::tan(a);
  const double x_top = s.bank_height / t;  // corner of ramp and top
  // Tangent points of a fillet of radius R in a corner of angle pi - a: R tan(a/2) from the
  // corner along each line.
  const double d = R * std::tan(0.5 * a);
  const double x_ramp = x_top - d * std::cos(a), x_flat = x_top + d;
  auto f = [&](double x) { return parametric_elevation(s, x); };
  // Values at the tangent points: the ramp's and the top's (round-off of sqrt/tan, 1e-12 m).
  EXPECT_NEAR(f(x_ramp), x_ramp * t, 1e-12);
  EXPECT_NEAR(f(x_flat), s.bank_height, 1e-12);
  // Outside the arc the ramp and the top are unchanged.
  EXPECT_NEAR(f(x_ramp - 0.2), (x_ramp - 0.2) * t, kLenTol);
  EXPECT_NEAR(f(x_flat + 0.2), s.bank_height, kLenTol);
  // Inside the arc: below both lines (a fillet cuts the corner off), on a circle of radius R
  // whose centre is R below the top at x_flat.
  for (double fr : {0.1, 0.5, 0.9}) {
    const double x = x_ramp + fr * (x_flat - x_ramp);
    EXPECT_LT(f(x), std::min(x * t, s.bank_height));
    EXPECT_NEAR(std::hypot(x - x_flat, f(x) - (s.bank_height - R)), R, 1e-12);
  }
  // One-sided slopes at both tangent points agree: with a step e = 1e-6 m a one-sided
  // difference differs from the tangent slope by at most e / (2 R cos^3 a) ~ 2e-7 (the
  // curvature of the arc) plus round-off 2e-16 * 1.5 m / e ~ 3e-10; tolerance 1e-5.
  const double e = 1e-6;
  for (double xt : {x_ramp, x_flat}) {
    const double left = (f(xt) - f(xt - e)) / e, right = (f(xt + e) - f(xt)) / e;
    EXPECT_NEAR(left, right, 1e-5) << xt;
    // Value continuous: one-sided values within slope x e.
    EXPECT_NEAR(f(xt - e), f(xt + e), 2 * e * t + 1e-12) << xt;
  }
  EXPECT_NEAR((f(x_ramp) - f(x_ramp - e)) / e, t, 1e-5);
  EXPECT_NEAR((f(x_flat + e) - f(x_flat)) / e, 0.0, 1e-5);
}

Bank make_parametric_bank(double crest_radius, double water_level) {
  Bank b;
  b.parametric = true;
  b.shape = test_shape(crest_radius);
  b.water_level = water_level;
  b.zones.resize(1);
  return b;
}

TEST(BankGrid, HeightsAreWaterLevelMinusElevation) {
  const Bank b = make_parametric_bank(2.0, 0.25);
  const double dx = 0.013;  // not a divisor of the extent: the last point overshoots
  const BankModel p(b, dx);
  double x_min = 0.0, x_max = 0.0;
  parametric_extent(b.shape, x_min, x_max);
  EXPECT_DOUBLE_EQ(p.x0(), x_min);
  EXPECT_DOUBLE_EQ(p.dx(), dx);
  EXPECT_GE(p.x_at(p.size() - 1), x_max - 1e-9);  // the grid covers the extent
  EXPECT_LT(p.x_at(p.size() - 2), x_max);
  for (int k = 0; k < p.size(); ++k) {
    const double want = b.water_level - parametric_elevation(b.shape, p.x_at(k));
    // Same arithmetic as the library's; 1e-12 m allows for a different evaluation order.
    ASSERT_NEAR(p.original()[k], want, 1e-12) << k;
    ASSERT_EQ(BankState(p).current[k], p.original()[k]) << k;
  }
  // original_z passes through the grid values (round-off of the interpolation weights, 1e-12 m)
  // and is exact on the straight ramp, where any consistent interpolation (linear or a cubic
  // Hermite with difference slopes) gives the line; level outside the grid.
  for (int k = 0; k < p.size(); k += 7)
    ASSERT_NEAR(p.original_z(p.x_at(k)), p.original()[k], 1e-12) << k;
  const double t = std::tan(b.shape.slope);
  for (double x : {-4.0, -2.123, -0.5, 0.0, 1.234, 3.0})  // inside the ramp, clear of toe and crest
    EXPECT_NEAR(p.original_z(x), b.water_level - x * t, 1e-12) << x;
  EXPECT_EQ(p.original_z(x_min - 3.0), p.original().front());
  EXPECT_EQ(p.original_z(x_max + 3.0), p.original().back());
  // The stream bed is below the water (z' > 0), the top above it.
  EXPECT_NEAR(p.original().front(), b.water_level + b.shape.bed_depth, 1e-12);
  EXPECT_NEAR(p.original().back(), b.water_level - b.shape.bank_height, 1e-12);
}

TEST(BankGrid, ExplicitProfileUsesTheSmoothing) {
  Bank b;
  b.points_x = kPx;
  for (double x : kPx) b.points_elevation.push_back(std::sin(1.3 * x) + 0.1 * x);
  b.water_level = -0.4;
  b.zones.resize(1);
  const BankModel p(b, 0.05);
  EXPECT_DOUBLE_EQ(p.x0(), kPx.front());
  for (int k = 0; k < p.size(); ++k)
    ASSERT_NEAR(p.original()[k],
                b.water_level - smooth_profile_elevation(b.points_x, b.points_elevation, p.x_at(k)),
                1e-12)  // as above
        << k;
}

// profile_cell is the cubic profile_z evaluates, regrouped by powers: the two agree in value and
// slope everywhere on a curved profile, inside cells, at grid points and beyond the ends (1e-12
// m: round-off of the two evaluation orders on heights of order 1 m).
TEST(BankGrid, ProfileCellIsTheCubicOfProfileZ) {
  Bank b;
  b.points_x = kPx;
  for (double x : kPx) b.points_elevation.push_back(std::sin(1.3 * x) + 0.1 * x);
  b.zones.resize(1);
  const BankModel p(b, 0.05);
  const std::vector<double>& z = p.original();
  for (double x = p.x0() - 0.3; x < p.x_at(p.size() - 1) + 0.3; x += 0.0137) {
    double slope = 0.0;
    const double want = p.profile_z(z, x, &slope);
    const BankModel::Cell c = p.profile_cell(z.data(), x);
    const double f = (x - c.xk) / p.dx();
    ASSERT_GE(f, -1e-12) << x;  // x lies in its cell
    ASSERT_LE(f, 1.0 + 1e-12) << x;
    ASSERT_NEAR(c.c[0] + f * (c.c[1] + f * (c.c[2] + f * c.c[3])), want, 1e-12) << x;
    ASSERT_NEAR((c.c[1] + f * (2.0 * c.c[2] + 3.0 * f * c.c[3])) / p.dx(), slope, 1e-10) << x;
  }
}

TEST(BankGrid, IndexRangeHoldsExactlyThePointsInside) {
  Bank b;
  b.points_x = {0.0, 3.0, 7.0, 10.0};
  b.points_elevation = {0.0, 1.0, 2.0, 3.0};
  b.zones.resize(1);
  const BankModel p(b, 0.5);  // grid 0, 0.5, ..., 10 (exact in binary)
  ASSERT_EQ(p.size(), 21);
  const double cases[][2] = {{1.2, 3.7},   {1.0, 2.0},   {-5.0, 100.0}, {1.1, 1.2}, {-3.0, -1.0},
                             {11.0, 12.0}, {9.99, 10.0}, {0.0, 0.0},    {4.0, 3.0}};
  for (const auto& c : cases) {
    int lo = 0, hi = -1;
    p.index_range(c[0], c[1], lo, hi);
    for (int k = 0; k < p.size(); ++k) {
      const bool inside = c[0] <= p.x_at(k) && p.x_at(k) <= c[1];
      EXPECT_EQ(inside, lo <= k && k <= hi) << "[" << c[0] << ", " << c[1] << "] k " << k;
    }
    if (lo <= hi) {
      EXPECT_GE(lo, 0);
      EXPECT_LE(hi, p.size() - 1);
    }
  }
}

// The same contract on a grid whose spacing is not a binary fraction: a range whose ends are
// grid points x_at(k) must contain them. index_range computes ceil((xa - x0) / dx) and
// floor((xb - x0) / dx), which round across the integer for about a quarter of the points
// (x0 + dx k - x0) / dx != k in floating point), so [x_at(k), x_at(k)] comes back empty.
TEST(BankGrid, IndexRangeIncludesGridPointsAtItsEnds) {
  Bank b;
  b.points_x = {-3.1, 0.0, 3.0, 7.3};
  b.points_elevation = {0.0, 1.0, 2.0, 3.0};
  b.zones.resize(1);
  const BankModel p(b, 0.01);
  int missing = 0;
  for (int k = 0; k < p.size(); ++k) {
    int lo = 0, hi = -1;
    p.index_range(p.x_at(k), p.x_at(k), lo, hi);
    if (!(lo <= k && k <= hi)) ++missing;
    int lo2 = 0, hi2 = -1;
    p.index_range(p.x_at(k), p.x_at(k) + 0.5, lo2, hi2);
    if (lo2 != k) ++missing;
  }
  EXPECT_EQ(missing, 0) << "grid points x_at(k) left out of index_range(x_at(k), ...)";
}

TEST(BankGrid, ZoneAppliesBelowItsEndAndTheLastToInfinity) {
  Bank b = make_parametric_bank(0.0, 0.0);
  b.zones.resize(3);
  b.zones[0].end_x = -2.0;
  b.zones[1].end_x = 4.0;
  b.zones[2].end_x = 6.0;  // the last zone's end is ignored: it extends to +inf
  const BankModel p(b, 0.1);
  EXPECT_EQ(p.zone_at(-1e6), 0);
  EXPECT_EQ(p.zone_at(-2.0000001), 0);
  EXPECT_EQ(p.zone_at(-2.0), 1);  // a zone applies below its end_x only
  EXPECT_EQ(p.zone_at(3.999), 1);
  EXPECT_EQ(p.zone_at(4.0), 2);
  EXPECT_EQ(p.zone_at(6.0), 2);
  EXPECT_EQ(p.zone_at(1e6), 2);
  EXPECT_EQ(p.zones().size(), 3u);
}

TEST(BankGrid, CrestIsTheFirstHighestPoint) {
  // Sharp crest: the first grid point on the top, i.e. the first x >= x_top.
  {
    const Bank b = make_parametric_bank(0.0, 0.0);
    const double dx = 0.01;
    const BankModel p(b, dx);
    const double x_top = b.shape.bank_height / std::tan(b.shape.slope);
    EXPECT_GE(p.crest_x(), x_top);
    EXPECT_LT(p.crest_x(), x_top + dx);
  }
  // Rounded crest: the arc reaches the top height at its tangent point with the top.
  {
    const double R = 2.0;
    const Bank b = make_parametric_bank(R, 0.0);
    const double dx = 0.01;
    const BankModel p(b, dx);
    const double x_flat =
        b.shape.bank_height / std::tan(b.shape.slope) + R * std::tan(0.5 * b.shape.slope);
    EXPECT_GE(p.crest_x(), x_flat - 1e-6);  // sqrt(R^2 - d^2) rounds to R for d < ~1e-8 m
    EXPECT_LT(p.crest_x(), x_flat + dx);
  }
  // Explicit profile with a peak at a data point (a parabola, reproduced exactly).
  {
    Bank b;
    b.points_x = {-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0};
    for (double x : b.points_x) b.points_elevation.push_back(1.0 - x * x / 9.0);
    b.zones.resize(1);
    const BankModel p(b, 0.01);
    EXPECT_NEAR(p.crest_x(), 0.0, 1e-9);  // grid point 300 is x = 0 up to round-off
  }
}

// ProfileBlocks::linear_end after single-block updates (as rut_bank makes them) equals a full
// recompute, and marks runs of linear blocks: on a straight bank with dents cut and filled one
// block at a time, every block's run end is the same as the whole profile's fresh bounds give.
TEST(ProfileBlocks, LinearRunEndsFollowSingleBlockUpdates) {
  constexpr int B = ProfileRef::kBlock;
  std::vector<double> z(40 * B);
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = 1.0 - 0.25 * 0.01 * static_cast<double>(k);
  ProfileBlocks inc;
  inc.update(z);
  int linear = 0;
  for (unsigned char f : inc.linear) linear += f;
  ASSERT_GT(linear, 30);  // a straight bank: all but the end blocks are linear
  // Dents (one point lowered) at blocks 5, 6, 20 and 33, then 6 and 20 filled again; after each
  // change the blocks of k - 2 .. k + 2 are recomputed one at a time.
  const std::vector<std::pair<int, double>> changes = {{5 * B + 3, 0.01},   {6 * B + 1, 0.02},
                                                       {20 * B + 7, 0.005}, {33 * B, 0.01},
                                                       {6 * B + 1, -0.02},  {20 * B + 7, -0.005}};
  for (const auto& [k, dz] : changes) {
    z[k] += dz;
    for (int b = std::max(0, k - 2) / B; b <= (k + 2) / B; ++b) inc.update(z, b);
    ProfileBlocks fresh;
    fresh.update(z);
    ASSERT_EQ(inc.linear, fresh.linear) << "after the change at " << k;
    ASSERT_EQ(inc.linear_end, fresh.linear_end) << "after the change at " << k;
    for (std::size_t b = 0; b < fresh.linear.size(); ++b) {
      if (!fresh.linear[b]) {
        EXPECT_EQ(fresh.linear_end[b], -1);
        continue;
      }
      const int end = fresh.linear_end[b];
      for (int q = static_cast<int>(b); q <= end; ++q) EXPECT_TRUE(fresh.linear[q]) << b;
      EXPECT_TRUE(end + 1 == static_cast<int>(fresh.linear.size()) || !fresh.linear[end + 1]);
    }
  }
}

}  // namespace
}  // namespace egress
