// Soil-wheel integrals: quadrature convergence (MODEL-NOTES 2.6), soil zones across a patch
// (2.7), shear sign and the loading arc.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "bank_fixture.hpp"
#include "model/bank.hpp"
#include "model/soil_wheel.hpp"

namespace egress {
namespace {

using test::BankFixture;

Soil loam() {  // sandy loam LLL 15 % (Wong), SI
  return Soil{"loam", 0.7, 5270.0, 1515040.0, 1720.0, 29.0 * M_PI / 180.0, 0.025};
}
Soil clay() {  // clayey soil Thailand 38 % (Wong), SI
  return Soil{"clay", 0.5, 13190.0, 692150.0, 4140.0, 13.0 * M_PI / 180.0, 0.025};
}

// The level bank z' = 1 from x = -5 to 5, all loam (the description; BankFixture builds it).
Bank level_loam() {
  Bank b;
  b.points_x = {-5.0, -2.0, 2.0, 5.0};
  b.points_elevation = {-1.0, -1.0, -1.0, -1.0};
  b.zones = {SoilZone{1e300, loam()}};
  return b;
}

// Flat bank at z' = 1 from x = -5 to 5; one zone or two split at `boundary`.
BankFixture flat(double boundary, double dx = 0.005) {
  Bank b = level_loam();
  if (std::isfinite(boundary)) b.zones = {SoilZone{boundary, loam()}, SoilZone{1e300, clay()}};
  return BankFixture(b, dx);
}

Wheel tyre() {
  Wheel w;
  w.radius = 0.375;
  w.width = 0.178;
  return w;
}

// A driven wheel 4 cm into the soil, rolling forward at 1 m/s with 30 % slip.
WheelSoil driven(const BankFixture& bank, double xc, int points) {
  const Wheel w = tyre();
  const double zc = 1.0 - w.radius + 0.04;
  const double q = 1.0 / (0.7 * w.radius);
  return soil_wheel(bank.model, bank.state, w, {.x = xc, .z = zc, .vx = 1.0, .spin = q},
                    GaussRule(points), SoilWheelSettings{});
}

TEST(SoilWheel, QuadratureConvergesAsPointsAreAdded) {
  const BankFixture bank = flat(NAN);
  const WheelSoil ref = driven(bank, 0.0, 64);
  ASSERT_TRUE(ref.contact);
  double previous = 1e300;
  for (int n : {2, 4, 8, 16}) {
    const WheelSoil s = driven(bank, 0.0, n);
    const double err = std::abs(s.fx - ref.fx) + std::abs(s.fz - ref.fz) +
                       std::abs(s.shear_moment - ref.shear_moment) / tyre().radius;
    EXPECT_LT(err, previous) << n;  // monotone convergence of Gauss-Legendre on smooth integrands
    previous = err;
  }
  // The default rule (Numerics::soil_quadrature_points): within 1e-6 of the 64-point value,
  // relative to the vertical force (Gauss on an analytic integrand converges geometrically; 1e-6 is
  // far below any input's accuracy).
  const WheelSoil d = driven(bank, 0.0, Numerics{}.soil_quadrature_points);
  EXPECT_NEAR(d.fz, ref.fz, 1e-6 * std::abs(ref.fz));
  EXPECT_NEAR(d.fx, ref.fx, 1e-6 * std::abs(ref.fz));
  EXPECT_NEAR(d.shear_moment, ref.shear_moment, 1e-6 * std::abs(ref.fz) * tyre().radius);
}

// A rim that touches a bank between two grid points is in contact at once: the force grows
// from zero as it sinks, also while it is shallower than the cell's sagitta dx^2 / (8 r)
// (33 um here) and no grid point is inside it yet. A stiff soil with n = 0.2 (the WES clays),
// whose force ~ sinkage^0.7 rises steepest at first touch: before, the contact appeared when the
// rim reached a grid point, with a jump of ~45 % of the force at 100 um (and a static
// equilibrium on those clays was not found). Sinkage 1 um .. 100 um in 1 um steps, the wheel at
// rest (whole rim) and mid-cell; no step may move the force by more than 5 % of its rise (the
// smooth curve's largest step after the first is ~3 %).
TEST(SoilWheel, ContactBetweenGridPointsStartsAtZeroForce) {
  Bank b;
  b.points_x = {-5.0, -2.0, 2.0, 5.0};
  b.points_elevation = {-1.0, -1.0, -1.0, -1.0};
  b.zones = {SoilZone{
      1e300, Soil{"stiff clay", 0.2, 16430.0, 1724690.0, 68950.0, 20.0 * M_PI / 180.0, 0.006}}};
  const BankFixture bank(b, 0.01);
  const Wheel w = tyre();
  const double xc = 0.005;  // mid-cell: grid points at -5 + 0.01 k
  auto force = [&](double sinkage) {
    return soil_wheel(bank.model, bank.state, w,
                      {.x = xc, .z = 1.0 - w.radius + sinkage, .direction = kRestDirection},
                      GaussRule(8), SoilWheelSettings{});
  };
  const WheelSoil first = force(1e-6);
  ASSERT_TRUE(first.contact);  // 1 um deep: no grid point inside, in contact all the same
  double prev = -first.fz, max_step = 0.0;
  const double top = -force(100e-6).fz;
  for (int k = 2; k <= 100; ++k) {
    const WheelSoil s = force(k * 1e-6);
    ASSERT_TRUE(s.contact) << k;
    EXPECT_GT(-s.fz, prev) << k;  // the support grows with the sinkage
    max_step = std::max(max_step, -s.fz - prev);
    prev = -s.fz;
  }
  EXPECT_LT(max_step, 0.05 * top);
  EXPECT_FALSE(force(-1e-6).contact);  // above the bank: no contact
}

// The contact runs of a rim (centre xc, zc; radius r) by a dense scan of the curve, samples h
// apart over [-r, r]: where the curve is above the lower rim.
std::vector<std::pair<double, double>> dense_runs(const BankModel& model, const ProfileRef& p,
                                                  double xc, double zc, double r, double h) {
  std::vector<std::pair<double, double>> dense;
  bool in = false;
  for (double X = -r; X <= r; X += h) {
    const double zrel = model.profile_z(p.z, xc + X, nullptr) - zc;
    const bool inside = zrel < std::sqrt(std::max(0.0, r * r - X * X));
    if (inside && !in) dense.push_back({X, X});
    if (inside) dense.back().second = X;
    in = inside;
  }
  return dense;
}

// contact_runs finds what the curve holds, wherever the grid and its 8-point blocks fall: on a
// level current profile with a 45 deg drop after grid point k0 (a rut's lip, whose cubic bulges
// up to 0.74 mm above the level in the cell before it), rims sunk 0.05-0.5 mm below the bulge's
// top anywhere over the cell, the lip at each position inside a block. The runs agree with a
// dense scan of the curve (0.02 mm samples): same count, ends within two samples. Before the
// block ranges bounded the cubic, a run inside a skipped block was lost (0 runs for a 7 mm
// contact) unless the lip sat at a block seam.
TEST(SoilWheel, ContactRunsMatchADenseScanOfTheCurve) {
  const Bank b = level_loam();
  const double dx = 0.01, r = tyre().radius;
  for (int j = 0; j < 8; ++j) {
    BankFixture bank(b, dx);
    const int k0 = 496 + j;  // grid x = -5 + 0.01 k: the lip near x = 0
    for (int k = k0 + 1; k < bank.model.size(); ++k)
      bank.state.current[k] = 1.0 + (k - k0) * dx;  // z' down: the bank falls away at 45 deg
    bank.state.current_blocks.update(bank.state.current);
    const ProfileRef p = bank.state.current_ref();
    // The bulge: the curve's highest point (least z') in the cell [k0 - 1, k0].
    double top = 1e300, x_top = 0.0;
    for (int i = 0; i <= 1000; ++i) {
      const double x = bank.model.x_at(k0 - 1) + dx * i / 1000.0;
      const double z = bank.model.profile_z(p.z, x, nullptr);
      if (z < top) top = z, x_top = x;
    }
    ASSERT_LT(top, 1.0 - 5e-4);  // the cubic rises above the level by more than 0.5 mm
    for (const double sink : {5e-5, 2e-4, 5e-4})
      for (const double off : {-0.004, 0.0, 0.003}) {
        const double xc = x_top + off, zc = top - r + sink;
        double lo[8], hi[8];
        const int n = contact_runs(bank.model, p, xc, zc, r, -r, r, lo, hi, 8);
        constexpr double h = 2e-5;
        const auto dense = dense_runs(bank.model, p, xc, zc, r, h);
        ASSERT_EQ(n, static_cast<int>(dense.size()))
            << "k0 " << k0 << " sink " << sink << " off " << off;
        for (int i = 0; i < n; ++i) {
          EXPECT_NEAR(lo[i], dense[i].first, 2 * h) << k0 << " " << sink << " " << off;
          EXPECT_NEAR(hi[i], dense[i].second, 2 * h) << k0 << " " << sink << " " << off;
        }
      }
  }
}

// The same on a ramp and on washboard (where the blocks are passed over by the band of their
// chord, ProfileBlocks::dev, as much as by their bounds): a bed with a 20 deg ramp from x = 0,
// with and without 4 mm ripples of 0.3 m wavelength, rims at 41 positions over 0.3 m either side
// of the toe, from 1 mm clear of the bank to 30 mm into it. Same count as the dense scan (0.02 mm
// samples) and ends within two samples; the scan finds contact in most of the cases (checked, so
// that the test cannot pass on clear rims alone).
TEST(SoilWheel, ContactRunsMatchADenseScanOnRampsAndWashboard) {
  const Bank b = level_loam();
  const double dx = 0.01, r = tyre().radius, slope = std::tan(20.0 * M_PI / 180.0);
  int with_contact = 0, cases = 0;
  for (const double ripple : {0.0, 0.004}) {
    BankFixture bank(b, dx);
    for (int k = 0; k < bank.model.size(); ++k) {
      const double x = bank.model.x_at(k);
      bank.state.current[k] =
          1.0 - slope * std::max(0.0, x) + ripple * std::sin(2.0 * M_PI * x / 0.3);
    }
    bank.state.current_blocks.update(bank.state.current);
    const ProfileRef p = bank.state.current_ref();
    for (int i = 0; i <= 40; ++i) {
      const double xc = -0.3 + 0.6 * i / 40.0;
      // The rim's lowest reach over the bank under it, for sinkages relative to it.
      double top = 1e300;
      for (double X = -r; X <= r; X += 1e-3) {
        const double z = bank.model.profile_z(p.z, xc + X, nullptr);
        top = std::min(top, z - std::sqrt(r * r - X * X));
      }
      for (const double sink : {-1e-3, 1e-4, 3e-3, 0.01, 0.03}) {
        const double zc = top + sink;
        double lo[8], hi[8];
        const int n = contact_runs(bank.model, p, xc, zc, r, -r, r, lo, hi, 8);
        constexpr double h = 2e-5;
        const auto dense = dense_runs(bank.model, p, xc, zc, r, h);
        ++cases;
        with_contact += n > 0;
        ASSERT_EQ(n, static_cast<int>(dense.size()))
            << "ripple " << ripple << " xc " << xc << " sink " << sink;
        for (int m = 0; m < n; ++m) {
          EXPECT_NEAR(lo[m], dense[m].first, 2 * h) << ripple << " " << xc << " " << sink;
          EXPECT_NEAR(hi[m], dense[m].second, 2 * h) << ripple << " " << xc << " " << sink;
        }
      }
    }
  }
  EXPECT_GT(with_contact, cases / 2);
}

// rim_line_interval against the inside test itself at 4001 points over |X| <= r, for lines
// of slopes -3..3 (and level) at heights from above the centre to below the rim: the sampled
// inside set is one interval and its ends agree with (lo, hi) to a sample spacing.
TEST(SoilWheel, RimLineIntervalIsTheInsideSetOfTheLine) {
  const double r = 0.4, h = 2.0 * r / 4000;
  int nonempty = 0, partial = 0;
  for (const double beta : {-3.0, -1.0, -0.36, -0.05, 0.0, 0.05, 0.36, 1.0, 3.0})
    for (double alpha = -1.5; alpha <= 1.5; alpha += 0.0375) {
      double lo, hi;
      rim_line_interval(r, -0.1, alpha - 0.1 * beta, 0.2, alpha + 0.2 * beta, lo, hi);
      double first = NAN, last = NAN;
      int pieces = 0;
      bool prev = false;
      for (int i = 0; i <= 4000; ++i) {
        const double X = -r + h * i, zrel = alpha + beta * X;
        const bool inside = zrel < 0.0 || X * X + zrel * zrel < r * r;
        if (inside && !prev) ++pieces, first = X;
        if (inside) last = X;
        prev = inside;
      }
      ASSERT_LE(pieces, 1) << beta << " " << alpha;
      if (pieces == 0) {
        EXPECT_TRUE(!(hi > lo) || hi < -r + h || lo > r - h) << beta << " " << alpha;
        continue;
      }
      ++nonempty;
      partial += first > -r + h || last < r - h;
      EXPECT_NEAR(std::max(lo, -r), first, h) << beta << " " << alpha;
      EXPECT_NEAR(std::min(hi, r), last, h) << beta << " " << alpha;
    }
  EXPECT_GT(nonempty, 100);
  EXPECT_GT(partial, 50);  // ends inside |X| < r, not only all-or-nothing lines
}

// On straight blocks (ProfileBlocks::linear) the scan meets the rim in closed form, and a window
// inside one straight run is one closed form without a scan; with the flags cleared the same
// profile is scanned point by point (crossings by Newton on each cell's cubic, which is the same
// line). Both give the same runs: same count, ends within 1e-9 m (the Newton crossings stop within
// ~1e-12 m; 1e-9 leaves room for the ill-conditioning of a crossing at a shallow angle, ~ sqrt(2 r
// eps)). Cases: the 20 deg ramp with its toe (a curved cell between straight stretches), a level
// bed, rims from 1 mm clear to 30 mm deep and one sunk 1e-7 m (its run hides between two grid
// points), windows of the whole lower rim and of part of it (a loading arc), at 61 positions over a
// few grid cells.
TEST(SoilWheel, StraightBlocksInClosedFormMatchThePointByPointScan) {
  const Bank b = level_loam();
  const double dx = 0.01, r = tyre().radius, slope = std::tan(20.0 * M_PI / 180.0);
  int straight_blocks = 0, with_contact = 0, cases = 0;
  for (const double ramp : {slope, 0.0}) {
    BankFixture bank(b, dx);
    for (int k = 0; k < bank.model.size(); ++k)
      bank.state.current[k] = 1.0 - ramp * std::max(0.0, bank.model.x_at(k));
    bank.state.current_blocks.update(bank.state.current);
    ProfileBlocks scalar = bank.state.current_blocks;
    for (unsigned char f : scalar.linear) straight_blocks += f;
    std::fill(scalar.linear.begin(), scalar.linear.end(), 0);
    std::fill(scalar.linear_end.begin(), scalar.linear_end.end(), -1);
    const ProfileRef fast = bank.state.current_ref();
    const ProfileRef slow(bank.state.current, scalar);
    for (int i = 0; i <= 60; ++i) {
      const double xc = -0.45 + 0.9 * i / 60.0 + 1e-4 * i;  // off the grid's phase
      double top = 1e300;
      for (double X = -r; X <= r; X += 1e-3) {
        const double z = bank.model.profile_z(fast.z, xc + X, nullptr);
        top = std::min(top, z - std::sqrt(r * r - X * X));
      }
      for (const double sink : {-1e-3, 1e-7, 1e-4, 3e-3, 0.01, 0.03})
        for (const double wa : {-r, -0.2 * r}) {
          const double zc = top + sink;
          double lo_f[8], hi_f[8], lo_s[8], hi_s[8];
          const int n_f = contact_runs(bank.model, fast, xc, zc, r, wa, r, lo_f, hi_f, 8);
          const int n_s = contact_runs(bank.model, slow, xc, zc, r, wa, r, lo_s, hi_s, 8);
          ++cases;
          with_contact += n_f > 0;
          ASSERT_EQ(n_f, n_s) << "ramp " << ramp << " xc " << xc << " sink " << sink;
          for (int m = 0; m < n_f; ++m) {
            EXPECT_NEAR(lo_f[m], lo_s[m], 1e-9) << ramp << " " << xc << " " << sink << " " << wa;
            EXPECT_NEAR(hi_f[m], hi_s[m], 1e-9) << ramp << " " << xc << " " << sink << " " << wa;
          }
        }
    }
  }
  EXPECT_GT(straight_blocks, 100);  // the closed form is taken, not only the scan
  EXPECT_GT(with_contact, cases / 2);
}

TEST(SoilWheel, ZoneBoundaryAcrossThePatchKeepsForcesContinuous) {
  // Move the wheel across a loam -> clay boundary at x = 0 in 1 mm steps: far from it the
  // forces are those of the pure soils; across it they change without jumps.
  const BankFixture two = flat(0.0), all_loam = flat(NAN);
  const WheelSoil left = driven(two, -1.0, 12), pure = driven(all_loam, -1.0, 12);
  EXPECT_DOUBLE_EQ(left.fz, pure.fz);
  double max_step = 0.0, range = 0.0, first = 0.0;
  WheelSoil prev = driven(two, -0.5, 12);
  first = prev.fx;
  for (int k = 1; k <= 1000; ++k) {
    const WheelSoil s = driven(two, -0.5 + 0.001 * k, 12);
    max_step = std::max(max_step, std::abs(s.fx - prev.fx));
    range = std::max(range, std::abs(s.fx - first));
    prev = s;
  }
  ASSERT_GT(range, 100.0);  // the soils differ: the thrust changes by > 100 N across
  // Continuous: no 1 mm step moves the force by more than 2 % of the whole change (a jump
  // would move it by a large part of the change in one step, as choosing the soil per
  // quadrature point would whenever the boundary crossed a point).
  EXPECT_LT(max_step, 0.02 * range);
}

TEST(SoilWheel, ShearResistsADrivenWheelAndThrustsForward) {
  const WheelSoil s = driven(flat(NAN), 0.0, 12);
  EXPECT_GT(s.slip, 0.0);
  EXPECT_GT(s.shear_moment, 0.0);  // opposes forward spin (eq. 47)
  EXPECT_LT(s.fz, 0.0);            // soil pushes the wheel up (z' down)
  EXPECT_GT(s.normal_force, 0.0);
}

// The arc carries the sines of its ends (its x extent / r, for the contact and rut windows)
// without a sine per end: they must be those of its ends, to round-off (a few ulps of sin(psi)),
// for directions all round the circle, at rest, and where a piece is cut at +-pi/2.
TEST(SoilWheel, LoadingArcSinesAreThoseOfItsEnds) {
  for (int i = -64; i <= 64; ++i) {
    const double psi = M_PI * i / 64.0;
    const ContactArc arc = loading_arc(psi);  // (none for psi = -pi/2: moving straight up)
    if (!arc) continue;
    EXPECT_NEAR(arc->sin_lo, std::sin(arc->lo), 1e-15) << psi;
    EXPECT_NEAR(arc->sin_hi, std::sin(arc->hi), 1e-15) << psi;
  }
  const ContactArc rest = loading_arc(kRestDirection);
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->sin_lo, -1.0);
  EXPECT_EQ(rest->sin_hi, 1.0);
}

// loading_direction's sine (from the direction's vector, no library sine) is the sine of the
// direction it returns, above the heave speed (1.5 v0), between it and the phase speed v0, and in
// the blend below v0, to round-off (1e-15); at rest both are NaN.
TEST(SoilWheel, LoadingDirectionSineIsThatOfTheDirection) {
  int cases = 0;
  for (const double speed : {0.0, 0.01, 0.1, 0.19, 0.2, 0.25, 0.5, 3.0})
    for (int i = 0; i < 24; ++i)
      for (const double held : {0.0, 1.0, -2.5}) {
        const double a = 2.0 * M_PI * i / 24.0 + 0.1;
        double sp = NAN;
        const double psi = loading_direction(speed * std::cos(a), speed * std::sin(a), 0.03, -0.02,
                                             0.2, held, &sp);
        EXPECT_NEAR(sp, std::sin(psi), 1e-15) << speed << " " << a << " " << held;
        ++cases;
      }
  double sp = 0.0;
  EXPECT_TRUE(std::isnan(loading_direction(1.0, 0.0, 0.0, 0.0, 0.2, kRestDirection, &sp)));
  EXPECT_TRUE(std::isnan(sp));
  EXPECT_EQ(cases, 8 * 24 * 3);
}

// The loading arc against its definition, sampled: the rim points of the lower half whose outward
// normal n(beta) = (sin beta, cos beta) has n . d > 0 for d = (cos psi, sin psi), for psi over
// three turns (directions from atan2 lie in [-pi, pi]; a held direction is one of them). The
// arc's ends agree with the sampled set to a sample spacing (1e-4 rad).
TEST(SoilWheel, LoadingArcIsWhereTheNormalFacesTheMotion) {
  constexpr double h = 1e-4;
  for (int i = -300; i <= 300; ++i) {
    const double psi = 3.0 * M_PI * i / 300.0 + 1e-3;
    const ContactArc arc = loading_arc(psi);
    double first = NAN, last = NAN;
    int pieces = 0;
    bool prev = false;
    for (double b = -0.5 * M_PI; b <= 0.5 * M_PI; b += h) {
      const bool in = std::sin(b) * std::cos(psi) + std::cos(b) * std::sin(psi) > 0.0;
      if (in && !prev) ++pieces, first = b;
      if (in) last = b;
      prev = in;
    }
    ASSERT_LE(pieces, 1) << psi;  // the lower half of the rim meets a half circle once
    ASSERT_EQ(arc.has_value(), pieces == 1) << psi;
    if (arc) {
      EXPECT_NEAR(arc->lo, first, 1.01 * h) << psi;
      EXPECT_NEAR(arc->hi, last, 1.01 * h) << psi;
    }
  }
}

TEST(SoilWheel, LoadingArcIsTheHalfFacingTheMotion) {
  const ContactArc fwd = loading_arc(0.0);  // moving along +x'
  ASSERT_TRUE(fwd);
  EXPECT_NEAR(fwd->lo, 0.0, 1e-15);
  EXPECT_NEAR(fwd->hi, M_PI / 2, 1e-15);
  const ContactArc back = loading_arc(M_PI);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->lo, -M_PI / 2, 1e-15);
  EXPECT_NEAR(back->hi, 0.0, 1e-15);
  const ContactArc climb = loading_arc(-0.3);  // climbing at 0.3 rad: exit at beta = 0.3
  ASSERT_TRUE(climb);
  EXPECT_NEAR(climb->lo, 0.3, 1e-15);
  const ContactArc rest = loading_arc(kRestDirection);
  ASSERT_TRUE(rest);
  EXPECT_NEAR(rest->lo, -M_PI / 2, 1e-15);
  EXPECT_NEAR(rest->hi, M_PI / 2, 1e-15);
  EXPECT_FALSE(loading_arc(-M_PI / 2));  // moving straight up: no rim point moves into the soil
  // Below the phase speed the direction blends continuously into the held one.
  EXPECT_DOUBLE_EQ(loading_direction(0.0, 0.0, 0.0, 0.0, 0.2, 0.7), 0.7);
  EXPECT_NEAR(loading_direction(0.2, 0.0, 0.0, 0.0, 0.2, 1.0), 0.0, 1e-15);
  EXPECT_NEAR(loading_direction(0.2 * (1 - 1e-9), 0.0, 0.0, 0.0, 0.2, 1.0), 0.0, 1e-8);
  // At and above the heave speed v_h = 1.5 v0 the heave rate is part of the velocity like any
  // other.
  EXPECT_DOUBLE_EQ(loading_direction(0.3, 0.1, 0.0, 0.1, 0.2, 1.0), std::atan2(0.1, 0.3));
  // ... and just below it the direction is still the velocity's, heave rate included
  // (continuous at |v| = v_h: 1 - w = (1 - x)^2 = 4e-18 there).
  const double vh = kHeavePhaseBand * 0.2;
  const double vx = vh * (1 - 1e-9) * std::cos(0.3), vz = vh * (1 - 1e-9) * std::sin(0.3);
  EXPECT_NEAR(loading_direction(vx, vz, 0.0, vz, 0.2, 1.0), 0.3, 1e-12);
  // Across v0 the direction is continuous: just below it the held direction has the weight
  // f = 2e-9, and the heave rate its weight w = 1 - (1 - v0^2 / v_h^2)^2 on either side.
  const double ux = 0.2 * std::cos(0.3), uz = 0.2 * std::sin(0.3);
  const double at_v0 = loading_direction(ux, uz, 0.0, uz, 0.2, 1.0);
  EXPECT_NEAR(loading_direction(ux * (1 - 1e-9), uz * (1 - 1e-9), 0.0, uz, 0.2, 1.0), at_v0, 1e-8);
  const double x = 0.2 * 0.2 / (vh * vh), keep = (1 - x) * (1 - x);
  EXPECT_NEAR(at_v0, std::atan2(uz - keep * uz, ux), 1e-15);
}

// Below the heave speed v_h = 1.5 v0 the suspension's heave rate phases in with the weight
// w = 1 - (1 - |v|^2 / v_h^2)^2: near rest it barely turns the loading direction (its gain falls
// as |v|^2, so the soil is no stiff damper on the unsprung heave of a stalling wheel), while the
// body's own velocity turns it as before; the gain w / |v| stays below 1.09 / v_h, where at full
// weight it grows as 1 / |v|.
TEST(SoilWheel, HeaveRatePhasesInBelowTheHeaveSpeed) {
  const double v0 = 0.2, vh = kHeavePhaseBand * v0, held = 0.0, e = 1e-6;
  // A wheel centre at rest on a heaving suspension (v = 0, h != 0): the direction of
  // -h / v0 + d_held, here h = 0.1 m/s down against d_held = 0 (forward).
  EXPECT_NEAR(loading_direction(0.0, 0.0, 0.0, 0.1, v0, 0.0), std::atan2(-0.1 / v0, 1.0), 1e-15);
  double max_gain = 0.0;
  for (int k = 0; k < 30; ++k) {
    const double u = vh * k / 30.0;
    // d psi / d vz for a vertical velocity that is heave rate, and one that is not.
    const double d_heave = (loading_direction(u, e, 0.0, e, v0, held) -
                            loading_direction(u, 0.0, 0.0, 0.0, v0, held)) /
                           e;
    const double d_body = (loading_direction(u, e, 0.0, 0.0, v0, held) -
                           loading_direction(u, 0.0, 0.0, 0.0, v0, held)) /
                          e;
    const double x = u * u / (vh * vh), w = 1.0 - (1.0 - x) * (1.0 - x);
    // Forward differences with e = 1e-6 m/s: truncation ~ e |psi''| ~ 1e-6 / v0^2 relative to
    // |d_body| ~ 5 rad s/m, far below 1e-4 of it; 1e-6 absolute covers d_heave = 0 at u = 0.
    EXPECT_NEAR(d_heave, w * d_body, 1e-4 * std::abs(d_body) + 1e-6) << u;
    // The body's velocity: gain 1 / (u + f v0) ~ 1 / v0 below v0, 1 / u above.
    if (u < v0) {
      EXPECT_GT(d_body, 0.7 / v0) << u;
    } else {
      EXPECT_NEAR(d_body, 1.0 / u, 1e-4 / u) << u;
    }
    max_gain = std::max(max_gain, d_heave);
  }
  // The heave rate's gain peaks at (2 x - x^2) / sqrt(x) / v_h = 1.0887 / v_h at x = 2/3; on 30
  // points of [0, v_h) the largest sample lies within 1 % of it (the peak is flat: 0.4 % for
  // u 5 % off it).
  EXPECT_LT(max_gain, 1.0887 / vh * (1 + 1e-4));
  EXPECT_GT(max_gain, 0.99 * 1.0887 / vh);
}

}  // namespace
}  // namespace egress
