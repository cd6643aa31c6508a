// Statistics of a study (see study/estimators.hpp).
#include "study/estimators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "egress/study/design.hpp"
#include "study/sampling.hpp"

namespace egress::study {

Interval wilson_interval(long successes, long trials, double z) {
  if (trials <= 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

namespace {

/// The continued fraction of I_x(a, b) (Abramowitz & Stegun 26.5.8), modified Lentz; converges
/// fast for x < (a + 1) / (a + b + 2).
double beta_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300, eps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 1000; ++m) {
    const double m2 = 2.0 * m;
    // Even step d_(2m), then odd step d_(2m+1).
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    for (int half = 0; half < 2; ++half) {
      d = 1.0 + num * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1.0 + num / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1.0 / d;
      const double delta = c * d;
      f *= delta;
      if (half == 1 && std::abs(delta - 1.0) < eps) return f;
      num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    }
  }
  return f;
}

/// The root in [lo, hi] of an increasing function by bisection to `tol` (absolute).
template <class F>
double increasing_root(F f, double target, double lo, double hi, double tol) {
  for (int it = 0; it < 400 && hi - lo > tol; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double incomplete_beta(double a, double b, double x) {
  if (!(x > 0.0)) return 0.0;
  if (!(x < 1.0)) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_fraction(a, b, x) / a;
  return 1.0 - front * beta_fraction(b, a, 1.0 - x) / b;  // I_x(a, b) = 1 - I_(1-x)(b, a)
}

double student_t_quantile(double p, double df) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  if (p < 0.5) return -student_t_quantile(1.0 - p, df);
  if (p == 0.5) return 0.0;
  auto cdf = [df](double t) {
    return 1.0 - 0.5 * incomplete_beta(0.5 * df, 0.5, df / (df + t * t));
  };
  double hi = 1.0;
  while (cdf(hi) < p && hi < 1e12) hi *= 2.0;
  return increasing_root(cdf, p, 0.0, hi, 1e-13 * hi);
}

Interval clopper_pearson_interval(long successes, long trials, double confidence) {
  if (trials <= 0) return {0.0, 1.0};
  const double k = static_cast<double>(successes), n = static_cast<double>(trials);
  const double alpha = 1.0 - confidence;
  Interval w;
  // The beta quantiles by bisection on I_x (increasing in x), to 1e-14.
  w.lower = successes <= 0
                ? 0.0
                : increasing_root([&](double x) { return incomplete_beta(k, n - k + 1.0, x); },
                                  0.5 * alpha, 0.0, 1.0, 1e-14);
  w.upper = successes >= trials
                ? 1.0
                : increasing_root([&](double x) { return incomplete_beta(k + 1.0, n - k, x); },
                                  1.0 - 0.5 * alpha, 0.0, 1.0, 1e-14);
  return w;
}

ReplicateEstimate replicate_interval(const std::vector<double>& estimates, double confidence,
                                     double lo, double hi) {
  ReplicateEstimate e;
  e.replicates = static_cast<long>(estimates.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (estimates.empty()) {
    e.mean = e.standard_error = e.lower = e.upper = nan;
    return e;
  }
  double sum = 0.0;
  for (double x : estimates) sum += x;
  const double r = static_cast<double>(estimates.size());
  e.mean = sum / r;
  if (estimates.size() < 2) {
    e.standard_error = e.lower = e.upper = nan;
    return e;
  }
  double ss = 0.0;
  for (double x : estimates) ss += (x - e.mean) * (x - e.mean);
  e.standard_error = std::sqrt(ss / (r - 1.0) / r);
  const double half = student_t_quantile(0.5 * (1.0 + confidence), r - 1.0) * e.standard_error;
  e.lower = std::max(lo, e.mean - half);
  e.upper = std::min(hi, e.mean + half);
  return e;
}

double normal_quantile(double p) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // P. J. Acklam's rational approximation (relative error 1.15e-9), then one Halley step.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double plow = 0.02425;
  double x = 0.0;
  if (p < plow) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double quantile_sorted(const std::vector<double>& v, double p) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// ---------------------------------------------------------------- distributions

namespace {

/// Parameters of log X for a lognormal X of mean m and standard deviation s.
void lognormal_parameters(double m, double s, double& mu, double& sigma) {
  const double v = std::log1p((s / m) * (s / m));
  sigma = std::sqrt(v);
  mu = std::log(m) - 0.5 * v;
}

}  // namespace

const char* Distribution::type_name(Type t) {
  switch (t) {
    case Type::uniform:
      return "uniform";
    case Type::normal:
      return "normal";
    case Type::lognormal:
      return "lognormal";
  }
  return "?";
}

double Distribution::kept_mass() const {
  if (type == Type::uniform || !truncated) return 1.0;
  double mu = mean, sigma = sd, lo = lower, hi = upper;
  if (type == Type::lognormal) {
    lognormal_parameters(mean, sd, mu, sigma);
    lo = lower > 0.0 ? std::log(lower) : -std::numeric_limits<double>::infinity();
    hi = upper > 0.0 ? std::log(upper) : -std::numeric_limits<double>::infinity();
  }
  return normal_cdf((hi - mu) / sigma) - normal_cdf((lo - mu) / sigma);
}

std::string Distribution::check() const {
  const auto finite = [](double x) { return std::isfinite(x); };
  if (type == Type::uniform) {
    if (!finite(lower) || !finite(upper) || !(lower < upper)) return "needs lower < upper";
    return "";
  }
  if (!finite(mean) || !finite(sd) || !(sd > 0.0)) return "needs a finite mean and sd > 0";
  if (type == Type::lognormal && !(mean > 0.0)) return "a lognormal needs mean > 0";
  if (truncated) {
    if (!(lower < upper)) return "truncation needs lower < upper";
    const double mass = kept_mass();
    if (!(mass > 1e-12))
      return "the truncation removes all probability mass (it keeps " + std::to_string(mass) + ")";
  }
  return "";
}

double Distribution::quantile(double u) const {
  if (type == Type::uniform) return std::min(upper, lower + u * (upper - lower));
  double mu = mean, sigma = sd;
  if (type == Type::lognormal) lognormal_parameters(mean, sd, mu, sigma);
  double p = u;
  if (truncated) {
    double lo = lower, hi = upper;
    if (type == Type::lognormal) {
      lo = lower > 0.0 ? std::log(lower) : -std::numeric_limits<double>::infinity();
      hi = std::log(upper);
    }
    const double flo = normal_cdf((lo - mu) / sigma), fhi = normal_cdf((hi - mu) / sigma);
    p = flo + u * (fhi - flo);
  }
  // u = 0 maps to the lower end: a sample of probability 0 is clamped inside the support.
  p = std::clamp(p, 1e-16, 1.0 - 1e-16);
  const double z = mu + sigma * normal_quantile(p);
  double x = type == Type::lognormal ? std::exp(z) : z;
  if (truncated) x = std::clamp(x, lower, upper);
  return x;
}

// ---------------------------------------------------------------- Sobol' indices

namespace {

struct Estimate {
  std::vector<double> first, total;
};

/// The estimators over the base samples `pick` (indices into the vectors).
Estimate estimate(const std::vector<double>& fa, const std::vector<double>& fb,
                  const std::vector<std::vector<double>>& fab, const std::vector<long>& pick) {
  const double n = static_cast<double>(pick.size());
  double mean = 0.0;
  for (long j : pick) mean += fa[j] + fb[j];
  mean /= 2.0 * n;
  double var = 0.0;
  for (long j : pick) var += (fa[j] - mean) * (fa[j] - mean) + (fb[j] - mean) * (fb[j] - mean);
  var /= 2.0 * n - 1.0;
  Estimate e;
  for (const std::vector<double>& f : fab) {
    double s1 = 0.0, st = 0.0;
    for (long j : pick) {
      // f(B) centred on the mean of the 2N values: the same expectation (the mean of
      // f(AB_i) - f(A) is zero), but no variance term of size mean^2 / N: an output whose mean
      // is large against its spread (a critical slope of 25 +- 3 deg) needs it (docs/study.md).
      s1 += (fb[j] - mean) * (f[j] - fa[j]);
      st += (fa[j] - f[j]) * (fa[j] - f[j]);
    }
    const bool flat = !(var > 0.0);
    e.first.push_back(flat ? 0.0 : s1 / n / var);
    e.total.push_back(flat ? 0.0 : st / n / (2.0 * var));
  }
  return e;
}

}  // namespace

SobolResult sobol_indices(const std::vector<double>& f_a, const std::vector<double>& f_b,
                          const std::vector<std::vector<double>>& f_ab, int resamples,
                          double confidence, std::uint64_t seed) {
  const std::size_t n = f_a.size();
  if (n < 2 || f_b.size() != n)
    throw std::invalid_argument("sobol_indices: need N >= 2 A and B values");
  for (const auto& f : f_ab) {
    if (f.size() != n) throw std::invalid_argument("sobol_indices: an AB matrix has another N");
  }
  std::vector<long> all(n);
  for (std::size_t j = 0; j < n; ++j) all[j] = static_cast<long>(j);
  const Estimate point = estimate(f_a, f_b, f_ab, all);
  SobolResult r;
  r.samples = static_cast<long>(n);
  {
    double mean = 0.0, var = 0.0;
    for (std::size_t j = 0; j < n; ++j) mean += f_a[j] + f_b[j];
    mean /= 2.0 * static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j) {
      var += (f_a[j] - mean) * (f_a[j] - mean) + (f_b[j] - mean) * (f_b[j] - mean);
    }
    r.variance = var / (2.0 * static_cast<double>(n) - 1.0);
  }
  const std::size_t k = f_ab.size();
  std::vector<std::vector<double>> first(k), total(k);
  std::vector<long> pick(n);
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(b) * n + t + 1));
      // Multiply-high maps the hash to [0, n) without a modulo's bias.
      pick[t] = static_cast<long>((static_cast<unsigned __int128>(h) * n) >> 64);
    }
    const Estimate e = estimate(f_a, f_b, f_ab, pick);
    for (std::size_t i = 0; i < k; ++i) {
      first[i].push_back(e.first[i]);
      total[i].push_back(e.total[i]);
    }
  }
  const double tail = 0.5 * (1.0 - confidence);
  for (std::size_t i = 0; i < k; ++i) {
    SobolIndex x;
    x.first = x.first_lo = x.first_hi = point.first[i];
    x.total = x.total_lo = x.total_hi = point.total[i];
    if (resamples > 0) {
      std::sort(first[i].begin(), first[i].end());
      std::sort(total[i].begin(), total[i].end());
      x.first_lo = quantile_sorted(first[i], tail);
      x.first_hi = quantile_sorted(first[i], 1.0 - tail);
      x.total_lo = quantile_sorted(total[i], tail);
      x.total_hi = quantile_sorted(total[i], 1.0 - tail);
    }
    r.indices.push_back(x);
  }
  return r;
}

std::vector<double> saltelli_point(std::uint64_t seed, int k, long j, int m) {
  const auto index = static_cast<std::uint64_t>(j) + (seed == 0 ? 1 : 0);
  std::vector<double> u(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    const bool from_b = m == 1 || m == 2 + i;
    u[static_cast<std::size_t>(i)] = sobol_coordinate(seed, from_b ? k + i : i, index);
  }
  return u;
}

Resolution resolution(const std::vector<SobolIndex>& x) {
  Resolution r;
  const std::size_t k = x.size();
  std::vector<std::size_t> order(k);
  for (std::size_t i = 0; i < k; ++i) order[i] = i;
  // By ST, largest first; ties (and NaN) by factor order, so that the ranking is deterministic.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return x[a].total > x[b].total || (std::isnan(x[b].total) && !std::isnan(x[a].total));
  });
  const auto disjoint = [&](std::size_t a, std::size_t b) {
    return x[a].total_lo > x[b].total_hi || x[b].total_lo > x[a].total_hi;
  };
  r.rank.assign(k, 0);
  r.rank_resolved.assign(k, false);
  r.first_excludes_zero.assign(k, false);
  r.total_excludes_zero.assign(k, false);
  for (std::size_t q = 0; q < k; ++q) {
    const std::size_t i = order[q];
    r.rank[i] = static_cast<int>(q) + 1;
    const bool below = q + 1 >= k || disjoint(i, order[q + 1]);
    const bool above = q == 0 || disjoint(i, order[q - 1]);
    r.rank_resolved[i] = below && above && !std::isnan(x[i].total);
    r.first_excludes_zero[i] = x[i].first_lo > 0.0 || x[i].first_hi < 0.0;
    r.total_excludes_zero[i] = x[i].total_lo > 0.0 || x[i].total_hi < 0.0;
  }
  r.ranking_resolved = k > 0;
  for (std::size_t i = 0; i < k; ++i) r.ranking_resolved = r.ranking_resolved && r.rank_resolved[i];
  r.top_resolved = k > 0 && !std::isnan(x[order[0]].total);
  for (std::size_t q = 1; q < k; ++q)
    r.top_resolved = r.top_resolved && disjoint(order[0], order[q]);
  return r;
}

}  // namespace egress::study
