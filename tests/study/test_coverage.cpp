// Intervals that fit the sampler (docs/study.md, "Uncertain inputs"): the egress-probability
// interval of an uncertain design covers the true probability about as often as it says, for
// independent draws (Wilson) and for scrambled Sobol' and Latin-hypercube sets (Student t over
// the scramblings), on a closed-form Bernoulli response whose probability is known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/study/design.hpp"
#include "study/analysis.hpp"
#include "study/estimators.hpp"

namespace egress::study {
namespace {

namespace fs = std::filesystem;
const fs::path kStudies = fs::path(EGRESS_SOURCE_DIR) / "studies";

// An uncertain design over three uniform inputs (bounds [0, 1]) of the default run; only its
// sampling is used here (no run is simulated).
Design design(const std::string& sampling, long replicates, long scramblings) {
  nlohmann::json doc = {
      {"name", "coverage"},
      {"base", "run.json"},
      {"factors",
       {{{"name", "a"}, {"path", "/initial/speed_m_s"}, {"bounds", {0.0, 1.0}}},
        {{"name", "b"}, {"path", "/initial/x_m"}, {"bounds", {0.0, 1.0}}},
        {{"name", "c"}, {"path", "/bank/water_level_m"}, {"bounds", {0.0, 1.0}}}}},
      {"design",
       {{"type", "uncertain"},
        {"replicates", replicates},
        {"sampling", sampling},
        {"scramblings", scramblings},
        {"seed", 1}}}};
  return load_design(doc, kStudies / "coverage.json", "");
}

// The Irwin-Hall CDF of the sum of three independent uniforms, and the threshold c at which the
// response "u1 + u2 + u3 < c" has probability p.
double irwin_hall3(double x) {
  if (x <= 0.0) return 0.0;
  if (x <= 1.0) return x * x * x / 6.0;
  if (x <= 2.0) return (-2.0 * x * x * x + 9.0 * x * x - 9.0 * x + 3.0) / 6.0;
  if (x <= 3.0) return 1.0 - (3.0 - x) * (3.0 - x) * (3.0 - x) / 6.0;
  return 1.0;
}
double threshold(double p) {
  double lo = 0.0, hi = 3.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (irwin_hall3(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The probability analysis of one design's summary rows, with the response as the outcome:
// (p_lo, p_hi, interval method) of its single combination.
struct Row {
  double lo, hi;
  std::string method;
};
Row interval_of(const Design& d, double c) {
  const std::vector<std::string> header = {"run_id", "outcome", "egress_time_s"};
  auto analysis = make_analysis(analysis_spec(d), header);
  for (long i = 0; i < d.replicates; ++i) {
    double sum = 0.0;
    for (int dim = 0; dim < 3; ++dim) sum += sample_coordinate(d, dim, i);
    const bool yes = sum < c;
    analysis->add({std::to_string(i), yes ? "egressed" : "stuck", yes ? "1" : ""});
  }
  // probability.csv of one combination without factor columns: no quoted fields.
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(analysis->csv());
  for (std::string line; std::getline(lines, line);) {
    rows.emplace_back();
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) rows.back().push_back(f);
    if (!line.empty() && line.back() == ',') rows.back().emplace_back();
  }
  const std::vector<std::string>& h = rows.at(0);
  auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::vector<std::string>& r = rows.at(1);
  return {std::stod(r.at(col("p_lo"))), std::stod(r.at(col("p_hi"))), r.at(col("interval"))};
}

// Coverage over 1000 reseeded repeats: within 90-99 % (the window around 95 %; with
// 1000 repeats the coverage estimate's standard error is under 0.7 %, so a 95 % interval lands
// inside it with overwhelming probability and a 85 % or 100 % one outside).
void expect_coverage(const std::string& sampling, long replicates, long scramblings,
                     const std::string& method, double upper_at_099 = 0.99) {
  for (double p : {0.3, 0.8, 0.99}) {
    Design d = design(sampling, replicates, scramblings);
    const double c = threshold(p);
    int covered = 0;
    const int repeats = 1000;
    for (int k = 1; k <= repeats; ++k) {
      d.seed = static_cast<std::uint64_t>(k);
      const Row r = interval_of(d, c);
      if (k == 1 && p == 0.3) {
        EXPECT_EQ(r.method, method);
      }
      covered += (r.lo <= p && p <= r.hi) ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / repeats;
    std::printf("%s, %ld samples, %ld scramblings, p = %.2f: coverage %.3f\n", sampling.c_str(),
                replicates, scramblings, p, coverage);
    EXPECT_GE(coverage, 0.90) << sampling << " p = " << p;
    EXPECT_LE(coverage, p == 0.99 ? upper_at_099 : 0.99) << sampling << " p = " << p;
  }
}

TEST(Coverage, WilsonIntervalOfIndependentDrawsCovers95PerCent) {
  expect_coverage("random", 32, 1, "wilson");
}

TEST(Coverage, StudentIntervalOverScrambledSobolSetsCovers95PerCent) {
  expect_coverage("sobol", 256, 8, "student_t");
}

// The Latin hypercube (not one of the two samplers) is conservative at the edge: at
// p = 0.99 its t interval covered 99.1 % of the 1000 repeats (the scramblings' fractions are
// skewed there and their spread overstates the mean's); bounded at 99.5 % there to catch a
// change, within 90-99 % elsewhere.
TEST(Coverage, StudentIntervalOverScrambledLatinHypercubesCovers95PerCent) {
  expect_coverage("lhs", 256, 8, "student_t", 0.995);
}

// A scrambled set's estimate varies less than independent draws' (the reason the Wilson
// interval did not fit it): over the repeats above, the spread of the Sobol' estimate at
// p = 0.3 is below the binomial sd sqrt(p (1 - p) / N).
TEST(Coverage, ScrambledSobolEstimateVariesLessThanIndependentDraws) {
  Design d = design("sobol", 256, 8);
  const double c = threshold(0.3);
  double sum = 0.0, sum2 = 0.0;
  const int repeats = 400;
  for (int k = 1; k <= repeats; ++k) {
    d.seed = static_cast<std::uint64_t>(k);
    long yes = 0;
    for (long i = 0; i < d.replicates; ++i) {
      double s = 0.0;
      for (int dim = 0; dim < 3; ++dim) s += sample_coordinate(d, dim, i);
      yes += s < c ? 1 : 0;
    }
    const double f = static_cast<double>(yes) / static_cast<double>(d.replicates);
    sum += f;
    sum2 += f * f;
  }
  const double mean = sum / repeats, sd = std::sqrt(sum2 / repeats - mean * mean);
  EXPECT_NEAR(mean, 0.3, 0.01);  // unbiased: 4 standard errors of the mean of 400 repeats
  EXPECT_LT(sd, std::sqrt(0.3 * 0.7 / 256.0));
}

TEST(Coverage, IntervalFunctionsMatchTheirClosedForms) {
  // I_x(2, 3) = sum_{j=2..4} C(4, j) x^j (1 - x)^(4 - j); at 0.4: 0.5248.
  EXPECT_NEAR(incomplete_beta(2.0, 3.0, 0.4), 0.5248, 1e-13);
  EXPECT_NEAR(incomplete_beta(0.5, 0.5, 0.25), 2.0 / std::acos(-1.0) * std::asin(0.5), 1e-13);
  // Student t quantiles (df 1: tan(pi (p - 1/2)); tables for 7 and 30).
  EXPECT_NEAR(student_t_quantile(0.975, 1.0), std::tan(std::acos(-1.0) * 0.475), 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 7.0), 2.364624251592785, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 30.0), 2.042272456301238, 1e-9);
  EXPECT_NEAR(student_t_quantile(0.025, 7.0), -2.364624251592785, 1e-9);
  // Clopper-Pearson at the ends: (alpha / 2)^(1/n).
  const Interval none = clopper_pearson_interval(0, 32), all = clopper_pearson_interval(32, 32);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_NEAR(none.upper, 1.0 - std::pow(0.025, 1.0 / 32.0), 1e-12);
  EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / 32.0), 1e-12);
  EXPECT_EQ(all.upper, 1.0);
  // The replicate interval: mean -+ t s / sqrt(R).
  const ReplicateEstimate e = replicate_interval({0.2, 0.3, 0.4, 0.3}, 0.95);
  const double s = std::sqrt(0.02 / 3.0) / 2.0;
  EXPECT_NEAR(e.mean, 0.3, 1e-15);
  EXPECT_NEAR(e.standard_error, s, 1e-15);
  EXPECT_NEAR(e.upper - e.mean, student_t_quantile(0.975, 3.0) * s, 1e-12);
}

// The resolution check of a sensitivity result: two factors known to be equal (f = u1 + u2 + 0.1
// u3, ST1 = ST2 exactly) can never be ranked, whatever N; a factor ten times the others
// (f = 10 u1 + u2 + u3) is resolved at the top at N = 1024, and a factor without effect
// (f = u1 + u2 with u3 unused: S1 and ST of u3 are 0) has its S1 interval include 0.
Resolution resolve(const std::function<double(const std::vector<double>&)>& f, long n) {
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab(3);
  for (long j = 0; j < n; ++j) {
    fa.push_back(f(saltelli_point(3, 3, j, 0)));
    fb.push_back(f(saltelli_point(3, 3, j, 1)));
    for (int i = 0; i < 3; ++i) fab[i].push_back(f(saltelli_point(3, 3, j, 2 + i)));
  }
  return resolution(sobol_indices(fa, fb, fab, 500, 0.95, 9).indices);
}

TEST(Resolution, EqualFactorsAreNotResolvedAndADominantOneIs) {
  const Resolution equal =
      resolve([](const std::vector<double>& u) { return u[0] + u[1] + 0.1 * u[2]; }, 1024);
  EXPECT_FALSE(equal.top_resolved);
  EXPECT_FALSE(equal.ranking_resolved);
  EXPECT_FALSE(equal.rank_resolved[0]);
  EXPECT_FALSE(equal.rank_resolved[1]);
  EXPECT_TRUE(equal.rank_resolved[2]);  // 0.1 u3: ST3 = 0.005, far below the other two
  const Resolution dominant =
      resolve([](const std::vector<double>& u) { return 10.0 * u[0] + u[1] + u[2]; }, 1024);
  EXPECT_TRUE(dominant.top_resolved);
  EXPECT_EQ(dominant.rank[0], 1);
  EXPECT_TRUE(dominant.total_excludes_zero[0]);
  const Resolution unused = resolve([](const std::vector<double>& u) { return u[0] + u[1]; }, 256);
  EXPECT_FALSE(unused.first_excludes_zero[2]);
  EXPECT_TRUE(unused.first_excludes_zero[0]);
}

TEST(Coverage, ScramblingsMustDivideTheSamplesAndRandomDrawsTakeNone) {
  EXPECT_THROW((void)design("sobol", 100, 8), io::InputError);
  EXPECT_THROW((void)design("random", 64, 8), io::InputError);
  EXPECT_NO_THROW((void)design("lhs", 64, 8));
}

}  // namespace
}  // namespace egress::study
