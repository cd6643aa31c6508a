// exp(x) for x <= 0 without a library call and without branches, so that a loop over the
// quadrature nodes (the Janosi shear, eq. 5: 1 - exp(-|j| / K)) vectorises.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>

namespace egress {

// x = n ln 2 + f, |f| <= ln 2 / 2, n = round(x / ln 2) by the 1.5 * 2^52 shift (round to
// nearest, the default mode); ln 2 in two parts (fdlibm's ln2_hi, whose 32 low bits are zero so
// that n ln2_hi is exact, and ln2_lo); exp(f) by its Taylor series to degree 13 in Horner form
// (truncation below 5e-18 relative for |f| <= 0.347); 2^n assembled in the exponent bits.
// Arguments below -708 are taken as -708 (exp(-708) ~ 3e-308; the shear uses 1 - exp, where
// anything below 1e-16 is already 0). Within 2 ulp of std::exp on [-708, 0] (tested).
inline double exp_nonpositive(double x) {
  constexpr double kLog2e = 1.4426950408889634074;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  constexpr double kShift = 6755399441055744.0;  // 1.5 * 2^52
  x = std::max(x, -708.0);
  const double kd = x * kLog2e + kShift;  // n in the low mantissa bits
  const double n = kd - kShift;
  const double f = (x - n * kLn2Hi) - n * kLn2Lo;
  constexpr double c2 = 1.0 / 2, c3 = 1.0 / 6, c4 = 1.0 / 24, c5 = 1.0 / 120, c6 = 1.0 / 720,
                   c7 = 1.0 / 5040, c8 = 1.0 / 40320, c9 = 1.0 / 362880, c10 = 1.0 / 3628800,
                   c11 = 1.0 / 39916800, c12 = 1.0 / 479001600, c13 = 1.0 / 6227020800;
  const double p =
      1.0 +
      f * (1.0 +
           f * (c2 +
                f * (c3 +
                     f * (c4 +
                          f * (c5 +
                               f * (c6 +
                                    f * (c7 +
                                         f * (c8 +
                                              f * (c9 +
                                                   f * (c10 +
                                                        f * (c11 + f * (c12 + f * c13))))))))))));
  // 2^n, n in [-1022, 0]: the biased exponent n + 1023 in bits 52-62.
  const std::int64_t ni = static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(kd) -
                                                    std::bit_cast<std::uint64_t>(kShift));
  const double scale = std::bit_cast<double>(static_cast<std::uint64_t>(ni + 1023) << 52);
  return p * scale;
}

}  // namespace egress
