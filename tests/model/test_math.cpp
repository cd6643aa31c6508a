// The core's own elementary functions against the C library: exp_nonpositive (the shear's exp,
// inline so that the quadrature loop vectorises) and sincos_small (the quadrature nodes' and the
// rut path's small angles).
#include <gtest/gtest.h>

#include <cmath>

#include "model/exp_nonpositive.hpp"
#include "model/small_angle.hpp"

namespace egress {
namespace {

// Distance in units in the last place of `want`.
double ulps(double got, double want) {
  const double ulp = std::nextafter(want, INFINITY) - want;
  return std::abs(got - want) / ulp;
}

// Within 2 ulp of std::exp (itself within 1 ulp of exp) at 2e6 points over [-708, 0], densest
// near 0 where the shear's argument lives, and at the reduction's seams (multiples of ln 2 / 2,
// where n changes). 2 ulp: the Horner sum and the reduction each round a few times; a wrong
// coefficient, reduction constant or exponent assembly is off by far more.
TEST(CoreMath, ExpNonpositiveIsWithinTwoUlpOfStdExp) {
  double worst = 0.0;
  for (int i = 0; i <= 1000000; ++i) {
    const double x = -708.0 * i / 1000000.0;
    worst = std::max(worst, ulps(exp_nonpositive(x), std::exp(x)));
    const double y = -std::pow(10.0, -12.0 + 14.0 * i / 1000000.0);  // -1e-12 .. -100
    worst = std::max(worst, ulps(exp_nonpositive(y), std::exp(y)));
  }
  for (int k = 1; k <= 2000; ++k) {
    const double seam = -0.5 * std::log(2.0) * k;
    for (double x : {std::nextafter(seam, 0.0), seam, std::nextafter(seam, -1.0)})
      worst = std::max(worst, ulps(exp_nonpositive(x), std::exp(x)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(exp_nonpositive(0.0), 1.0);
  EXPECT_EQ(exp_nonpositive(-0.0), 1.0);
  // Below -708 the argument is taken as -708: tiny, positive, never a denormal or a NaN.
  EXPECT_EQ(exp_nonpositive(-1000.0), exp_nonpositive(-708.0));
  EXPECT_GT(exp_nonpositive(-1e300), 0.0);
  EXPECT_LT(exp_nonpositive(-1e300), 1e-300);
}

// sincos_small against std::sin and std::cos over |x| <= pi/2: within 1e-15 absolute for
// |x| <= pi/4 (the quarter-circle patches and the pitch changes it is used for: round-off only,
// the truncation there is below 1e-19) and within the truncation up to pi/2, the first term the
// sine's series leaves out, (pi/2)^19 / 19! = 4.37e-14, plus round-off.
TEST(CoreMath, SincosSmallMatchesTheLibraryOverItsRange) {
  double worst_quarter = 0.0, worst_half = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    const double x = 0.5 * M_PI * i / 100000.0;
    double s, c;
    sincos_small(x, s, c);
    const double e = std::max(std::abs(s - std::sin(x)), std::abs(c - std::cos(x)));
    double& worst = std::abs(x) <= 0.25 * M_PI ? worst_quarter : worst_half;
    worst = std::max(worst, e);
  }
  EXPECT_LE(worst_quarter, 1e-15);
  EXPECT_LE(worst_half, 4.37e-14 + 1e-15);
}

// sincos_tiny against std::sin and std::cos over |x| <= kTinyAngle: its truncation (5.4e-18) is
// below one ulp of the results, so both are within two ulps of the library's: 2 ulp(0.05) =
// 1.4e-17 for the sine, 2 ulp(1) = 2.2e-16 for the cosine.
TEST(CoreMath, SincosTinyMatchesTheLibraryOverItsRange) {
  double worst_s = 0.0, worst_c = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    const double x = kTinyAngle * i / 100000.0;
    double s, c;
    sincos_tiny(x, s, c);
    worst_s = std::max(worst_s, std::abs(s - std::sin(x)));
    worst_c = std::max(worst_c, std::abs(c - std::cos(x)));
  }
  EXPECT_LE(worst_s, 1.4e-17);
  EXPECT_LE(worst_c, 2.3e-16);
}

}  // namespace
}  // namespace egress
