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

/// Clopper-Pearson ("exact") interval of a proportion (Clopper & Pearson 1934): the beta quantiles
/// B(alpha/2; k, n - k + 1) and B(1 - alpha/2; k + 1, n - k), alpha = 1 - confidence; its coverage
/// is at least `confidence` at every p (conservative). {0, 1} for no trials.
Interval clopper_pearson_interval(long successes, long trials, double confidence = 0.95);

/// The regularised incomplete beta function I_x(a, b) (a, b > 0, x in [0, 1]), by the continued
/// fraction of Abramowitz & Stegun 26.5.8 evaluated with the modified Lentz method, to ~1e-14.
double incomplete_beta(double a, double b, double x);

/// Quantile of Student's t distribution with `df` > 0 degrees of freedom, p in (0, 1): the root
/// of its CDF (1 - I_(df / (df + t^2))(df / 2, 1 / 2) / 2 for t > 0) by bisection to 1e-13.
double student_t_quantile(double p, double df);

/// An estimate from R independent replicates of a randomised estimator (randomised quasi-Monte
/// Carlo, Owen 1997; L'Ecuyer & Lemieux 2002): the mean of the replicate estimates, its standard
/// error s / sqrt(R) (s the replicates' sample standard deviation) and the Student t interval
/// mean -+ t_(R-1, (1 + confidence) / 2) s / sqrt(R), cut to [lo, hi]. R < 2: no interval (NaN
/// bounds and standard error).
struct ReplicateEstimate {
  double mean = 0.0, standard_error = 0.0, lower = 0.0, upper = 0.0;
  long replicates = 0;
};
ReplicateEstimate replicate_interval(const std::vector<double>& estimates, double confidence,
                                     double lo = 0.0, double hi = 1.0);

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

/// Whether a sensitivity result answers its question (docs/study.md, "Resolution"): per factor,
/// whether its S1 and ST intervals exclude 0, its rank by ST (1: largest) and whether that rank is
/// resolved (its ST interval overlaps neither neighbour's in the ranking); `top_resolved`: the
/// largest ST's interval is disjoint from every other's; `ranking_resolved`: every rank is.
struct Resolution {
  std::vector<bool> first_excludes_zero, total_excludes_zero, rank_resolved;
  std::vector<int> rank;
  bool top_resolved = false, ranking_resolved = false;
};
Resolution resolution(const std::vector<SobolIndex>& indices);

/// The unit-cube coordinates of row j of matrix m of a Saltelli design over k factors
/// (m = 0: A, m = 1: B, m = 2 + i: A with coordinate i from B): A and B are the first and the
/// last k coordinates of point j of a 2k-dimensional Sobol' sequence (scrambled by `seed`;
/// seed 0 unscrambled with the corner skipped, as a sobol design). 2k <= kSobolDimensions.
std::vector<double> saltelli_point(std::uint64_t seed, int k, long j, int m);

}  // namespace egress::study
