// sin and cos of small angles without a library call, for angles near one whose sine and cosine
// are known (the quadrature nodes about a patch's middle, the pitch along a step's path).
#pragma once

namespace egress {

// sin and cos of |x| <= pi/2 by their Taylor series to degree 17 and 18 in Horner form with the
// coefficients rounded once at compile time (truncation below 4.4e-14 at pi/2, the first term left
// out of the sine, (pi/2)^19 / 19!; below 1e-17 for |x| <= pi/4, the quarter-circle patches that
// are the rule, and below 1e-30 for the pitch change over a step): the quadrature nodes' angles are
// mid + half * node, whose sines and cosines follow from those of mid (one library call per patch
// part) and of half * node.
inline void sincos_small(double x, double& s, double& c) {
  constexpr double s1 = -1.0 / 6, s2 = 1.0 / 120, s3 = -1.0 / 5040, s4 = 1.0 / 362880,
                   s5 = -1.0 / 39916800, s6 = 1.0 / 6227020800, s7 = -1.0 / 1307674368000,
                   s8 = 1.0 / 355687428096000;
  constexpr double c1 = -1.0 / 2, c2 = 1.0 / 24, c3 = -1.0 / 720, c4 = 1.0 / 40320,
                   c5 = -1.0 / 3628800, c6 = 1.0 / 479001600, c7 = -1.0 / 87178291200,
                   c8 = 1.0 / 20922789888000, c9 = -1.0 / 6402373705728000;
  const double x2 = x * x;
  s = x *
      (1 +
       x2 * (s1 + x2 * (s2 + x2 * (s3 + x2 * (s4 + x2 * (s5 + x2 * (s6 + x2 * (s7 + x2 * s8))))))));
  c = 1 +
      x2 * (c1 +
            x2 * (c2 +
                  x2 * (c3 + x2 * (c4 + x2 * (c5 + x2 * (c6 + x2 * (c7 + x2 * (c8 + x2 * c9))))))));
}

/// The largest |x| sincos_tiny serves.
inline constexpr double kTinyAngle = 0.05;

// sin and cos of |x| <= kTinyAngle by their Taylor series to degree 7 and 8 (truncation below
// 0.05^9 / 9! = 5.4e-18 and 0.05^10 / 10! = 2.7e-20, under the round-off of the results): the
// pitch's change along one step's path, which the rut sampling takes at every sample.
inline void sincos_tiny(double x, double& s, double& c) {
  const double x2 = x * x;
  s = x * (1 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040))));
  c = 1 + x2 * (-1.0 / 2 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320))));
}

}  // namespace egress
