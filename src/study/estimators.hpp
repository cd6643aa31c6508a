// Statistics of a study, apart from the simulator so that they can be tested on any function:
// the Wilson score interval of a binomial proportion, sample quantiles, the inverse CDFs of the
// distributions of uncertain factors, and Sobol' sensitivity indices from a Saltelli design
// with bootstrap confidence intervals. References in docs/study.md. (study::Distribution, the
// distribution of an uncertain factor, is declared with the design in egress/study/design.hpp;
// its quantiles are defined in estimators.cpp.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace egress::study {

/// Wilson score interval (Wilson 1927) of a proportion: `successes` of `trials`, at the
/// two-sided level with normal quantile z (1.959963984540054 for 95 %). {0, 1} for no trials.
struct Interval {
  double lower = 0.0, upper = 1.0;
};
Interval wilson_interval(long successes, long trials, double z = 1.959963984540054);

/// The standard normal quantile function (Acklam's rational approximation, relative error
/// 1.15e-9, refined by one Halley step to close to double precision). p outside (0, 1): -inf
/// / +inf.
double normal_quantile(double p);
/// The standard normal CDF (erfc).
double normal_cdf(double x);

/// Sample quantile of sorted values, linear interpolation between order statistics (Hyndman &
/// Fan 1996, type 7: that of R and NumPy's default). NaN for no values.
double quantile_sorted(const std::vector<double>& sorted, double p);

/// First-order and total Sobol' indices with bootstrap intervals.
struct SobolIndex {
  double first = 0.0, first_lo = 0.0, first_hi = 0.0;
  double total = 0.0, total_lo = 0.0, total_hi = 0.0;
};
struct SobolResult {
  std::vector<SobolIndex> indices;  ///< one per factor
  double variance = 0.0;            ///< of f over the A and B samples
  long samples = 0;                 ///< N (base samples used)
};

/// Sobol' indices from a Saltelli design: f_a[j] = f(A_j), f_b[j] = f(B_j), f_ab[i][j] =
/// f(A_j with coordinate i from B_j), j in [0, N). First order (Saltelli et al. 2010, table 2
/// (b)): S_i = mean_j(f_B (f_ABi - f_A)) / V; total (Jansen 1999): S_Ti = mean_j((f_A -
/// f_ABi)^2) / (2 V); V the variance of the 2N values of f_A and f_B. Confidence intervals:
/// percentile bootstrap over the base samples j, `resamples` resamples (0: none, the intervals
/// are the estimate), at `confidence`, drawn by a counter-based generator keyed by `seed` (the
/// same inputs give the same bits). std::invalid_argument if sizes differ or N < 2.
SobolResult sobol_indices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                          const std::vector<std::vector<double>>& f_ab, int resamples,
                          double confidence, std::uint64_t seed);

/// The unit-cube coordinates of row j of matrix m of a Saltelli design over k factors
/// (m = 0: A, m = 1: B, m = 2 + i: A with coordinate i from B): A and B are the first and the
/// last k coordinates of point j of a 2k-dimensional Sobol' sequence (scrambled by `seed`;
/// seed 0 unscrambled with the corner skipped, as a sobol design). 2k <= kSobolDimensions.
std::vector<double> saltelli_point(std::uint64_t seed, int k, long j, int m);

}  // namespace egress::study
