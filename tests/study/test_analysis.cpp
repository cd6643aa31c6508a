// Limit search, uncertain designs, Sobol' indices, conditioned maps and the batch runner.
//
// The estimators are tested on functions with known answers (Ishigami, Bernoulli trials); the
// study kinds on tiny designs of the short runner run (tests/study/runner_data/run_short.json,
// ~20 ms a run): a limit search against the plain scan at its tolerance, thread counts, resume
// and shards; every number compared is computed by the test from the study's own rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/study/batch.hpp"
#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "study/estimators.hpp"
#include "study/maps.hpp"
#include "study/sampling.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::study;
using namespace egress::test;

const fs::path kData = fs::path(EGRESS_SOURCE_DIR) / "tests/study/analysis_data";

// ------------------------------------------------------------------ estimators

// Ishigami & Homma (1990): f = sin x1 + a sin^2 x2 + b x3^4 sin x1, x_i uniform in [-pi, pi].
// Analytic indices for a = 7, b = 0.1 (Saltelli et al. 2008, Global Sensitivity Analysis, 4.5):
// S1 = (0.3139, 0.4424, 0), ST = (0.5576, 0.4424, 0.2437).
TEST(SobolIndices, IshigamiFunctionRecoversAnalyticIndicesAtN8192) {
  const double a = 7.0, b = 0.1;
  const auto f = [&](const std::vector<double>& u) {
    std::vector<double> x(3);
    for (int i = 0; i < 3; ++i) x[i] = -M_PI + 2.0 * M_PI * u[i];
    return std::sin(x[0]) + a * std::pow(std::sin(x[1]), 2) +
           b * std::pow(x[2], 4) * std::sin(x[0]);
  };
  const long n = 8192;
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab(3);
  for (long j = 0; j < n; ++j) {
    fa.push_back(f(saltelli_point(11, 3, j, 0)));
    fb.push_back(f(saltelli_point(11, 3, j, 1)));
    for (int i = 0; i < 3; ++i) fab[i].push_back(f(saltelli_point(11, 3, j, 2 + i)));
  }
  const SobolResult r = sobol_indices(fa, fb, fab, 200, 0.95, 5);
  const double s1[] = {0.3139, 0.4424, 0.0}, st[] = {0.5576, 0.4424, 0.2437};
  // 0.02: the tolerance the issue states for N = 8192.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.indices[i].first, s1[i], 0.02) << "S1 of x" << i + 1;
    EXPECT_NEAR(r.indices[i].total, st[i], 0.02) << "ST of x" << i + 1;
    EXPECT_LE(r.indices[i].first_lo, r.indices[i].first);
    EXPECT_GE(r.indices[i].first_hi, r.indices[i].first);
    EXPECT_LE(r.indices[i].total_lo, r.indices[i].total);
    EXPECT_GE(r.indices[i].total_hi, r.indices[i].total);
  }
  // The analytic variance: a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2 = 13.8446; within 2 %, a
  // Monte Carlo error far larger than that of 2N = 16384 quasi-random points.
  EXPECT_NEAR(r.variance, 13.8446, 0.02 * 13.8446);
  // Seeded: the same inputs give the same intervals, another seed other ones.
  const SobolResult again = sobol_indices(fa, fb, fab, 200, 0.95, 5);
  const SobolResult other = sobol_indices(fa, fb, fab, 200, 0.95, 6);
  EXPECT_EQ(again.indices[0].first_lo, r.indices[0].first_lo);
  EXPECT_NE(other.indices[0].first_lo, r.indices[0].first_lo);
}

TEST(SobolIndices, RejectsMismatchedSizes) {
  EXPECT_THROW(sobol_indices({1, 2}, {1}, {}, 0, 0.95, 0), std::invalid_argument);
  EXPECT_THROW(sobol_indices({1}, {1}, {}, 0, 0.95, 0), std::invalid_argument);
}

/// Exact coverage of the Wilson interval for n Bernoulli(p) trials.
double exact_coverage(int n, double p) {
  double c = 0.0;
  for (int k = 0; k <= n; ++k) {
    const Interval w = wilson_interval(k, n);
    if (w.lower <= p && p <= w.upper) {
      c += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) +
                    k * std::log(p) + (n - k) * std::log1p(-p));
    }
  }
  return c;
}

TEST(WilsonInterval, CoversTheTrueFractionAtItsNominalRateOnSampledBernoulliTrials) {
  // 4000 experiments of n trials each, the trials u < p with u from the study's counter-based
  // hash (sampling.hpp), as an uncertain design draws its samples.
  const int experiments = 4000;
  for (const auto& [n, p] : std::vector<std::pair<int, double>>{{40, 0.3}, {100, 0.8}, {32, 0.5}}) {
    int covered = 0;
    for (int e = 0; e < experiments; ++e) {
      long k = 0;
      for (int t = 0; t < n; ++t) {
        k += unit_interval(mix64(static_cast<std::uint64_t>(e) * 1000003u + t + 17)) < p ? 1 : 0;
      }
      const Interval w = wilson_interval(k, n);
      covered += (w.lower <= p && p <= w.upper) ? 1 : 0;
    }
    const double mc = static_cast<double>(covered) / experiments;
    const double exact = exact_coverage(n, p);
    // Wilson's coverage oscillates around 95 % with n and p (Brown, Cai & DasGupta 2001,
    // Stat. Sci. 16, fig. 4: within about [0.93, 0.97] for n >= 30 away from p = 0 or 1).
    EXPECT_GT(exact, 0.93) << "n " << n << ", p " << p;
    EXPECT_LT(exact, 0.97) << "n " << n << ", p " << p;
    // The sampled coverage agrees with the exact one within 4 binomial standard errors.
    const double se = std::sqrt(exact * (1.0 - exact) / experiments);
    EXPECT_NEAR(mc, exact, 4.0 * se) << "n " << n << ", p " << p;
  }
}

TEST(WilsonInterval, EdgesAndClosedForm) {
  const Interval none = wilson_interval(0, 0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_EQ(none.upper, 1.0);
  // All successes: lower = n / (n + z^2) exactly, upper 1.
  const double z = 1.959963984540054;
  const Interval all = wilson_interval(20, 20);
  EXPECT_NEAR(all.lower, 20.0 / (20.0 + z * z), 1e-12);
  EXPECT_DOUBLE_EQ(all.upper, 1.0);
}

TEST(Distributions, InverseCdfsMatchTheirMoments) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-15);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-9);
  // Stratified samples (u = (i + 0.5) / M): the sample mean and sd of X match the parameters
  // within 0.5 % (the stratification error at M = 20000 is far below that).
  for (Distribution::Type type : {Distribution::Type::normal, Distribution::Type::lognormal}) {
    Distribution d;
    d.type = type;
    d.mean = 808960;
    d.sd = 0.3 * 808960;
    const int m = 20000;
    double s = 0.0, s2 = 0.0;
    for (int i = 0; i < m; ++i) {
      const double x = d.quantile((i + 0.5) / m);
      s += x;
      s2 += x * x;
    }
    const double mean = s / m, sd = std::sqrt(s2 / m - mean * mean);
    EXPECT_NEAR(mean, d.mean, 0.005 * d.mean) << Distribution::type_name(type);
    EXPECT_NEAR(sd, d.sd, 0.005 * d.sd) << Distribution::type_name(type);
  }
  Distribution t;
  t.type = Distribution::Type::normal;
  t.mean = 35;
  t.sd = 2;
  t.truncated = true;
  t.lower = 34;
  t.upper = 36;
  for (double u : {0.0, 0.1, 0.5, 0.9, 0.999999}) {
    EXPECT_GE(t.quantile(u), 34.0);
    EXPECT_LE(t.quantile(u), 36.0);
  }
  EXPECT_NEAR(t.quantile(0.5), 35.0, 1e-9);  // symmetric truncation keeps the median
  t.lower = 80;
  t.upper = 90;  // 22 sd above the mean: no mass left
  EXPECT_NE(t.check().find("removes all probability mass"), std::string::npos) << t.check();
}

TEST(SaltelliDesign, AbMatricesTakeOneColumnFromB) {
  for (long j : {0L, 5L, 63L}) {
    const std::vector<double> a = saltelli_point(9, 4, j, 0), b = saltelli_point(9, 4, j, 1);
    for (int i = 0; i < 4; ++i) {
      const std::vector<double> ab = saltelli_point(9, 4, j, 2 + i);
      for (int c = 0; c < 4; ++c) EXPECT_EQ(ab[c], c == i ? b[c] : a[c]);
      EXPECT_NE(a[i], b[i]);
    }
  }
}

// ------------------------------------------------------------------ maps

TEST(Maps, FacetAndWhereConditionOnTheOtherFactors) {
  // Rows: run_id, a, b, c, outcome, egress_time_s. Egressed iff c == "x".
  const std::vector<std::string> header{"run_id", "a", "b", "c", "outcome", "egress_time_s"};
  MapSpec pooled;
  pooled.column_a = "a";
  pooled.column_b = "b";
  pooled.index_a = 1;
  pooled.index_b = 2;
  MapSpec faceted = pooled;
  faceted.facet_column = "c";
  faceted.facet_index = 3;
  MapSpec where = pooled;
  where.where.push_back({"c", 3, {"y"}});
  MapSet set({pooled, faceted, where});
  long id = 0;
  for (const char* a : {"1", "2"}) {
    for (const char* b : {"p", "q"}) {
      for (const char* c : {"x", "y", "z"}) {
        const bool e = std::string(c) == "x";
        set.add({std::to_string(id++), a, b, c, e ? "egressed" : "stuck", e ? "3" : ""}, e, 3.0);
      }
    }
  }
  set.finish();
  const std::vector<const GoNoGoMap*> maps = set.maps();
  ASSERT_EQ(maps.size(), 5u);  // pooled, 3 facets, where
  EXPECT_NE(maps[0]->fraction_csv().find("0.3333333333333333"), std::string::npos);
  EXPECT_EQ(maps[1]->file_stem(), "a__b__c_x");
  EXPECT_EQ(maps[1]->fraction_csv(), "a\\b,p,q\n1,1,1\n2,1,1\n");
  EXPECT_EQ(maps[2]->fraction_csv(), "a\\b,p,q\n1,0,0\n2,0,0\n");
  EXPECT_EQ(maps[4]->fraction_csv(), "a\\b,p,q\n1,0,0\n2,0,0\n");
  // Round trip through the manifest form.
  const MapSpec back = MapSpec::from_json(faceted.to_json(), header);
  EXPECT_EQ(back.facet_index, 3);
  EXPECT_EQ(back.to_json(), faceted.to_json());
}

TEST(Maps, QuantileBinsHoldEqualShares) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  const std::vector<double> e = quantile_edges(v, 4);
  EXPECT_EQ(e, (std::vector<double>{1, 26, 51, 76, 100}));
  EXPECT_EQ(bin_label(e, 0), "[1, 26)");
  EXPECT_EQ(bin_label(e, 3), "[76, 100]");
  // A binned axis: 100 rows, 4 bins of 25 rows each.
  MapSpec s;
  s.column_a = "x";
  s.column_b = "k";
  s.index_a = 1;
  s.index_b = 2;
  s.bins_a = 4;
  GoNoGoMap m(s);
  for (int i = 1; i <= 100; ++i) m.add({std::to_string(i), std::to_string(i), "k"}, i <= 50, 1.0);
  m.finish();
  EXPECT_EQ(m.fraction_csv(),
            "x\\k,k\n\"[1, 26)\",1\n\"[26, 51)\",1\n\"[51, 76)\",0\n\"[76, 100]\",0\n");
}

// ------------------------------------------------------------------ batch runner

TEST(BatchRunner, EveryItemOnceExceptionsAsErrorsStopSkipsTheRest) {
  clear_stop_request();
  std::vector<int> seen(1000, 0);
  long errors = 0;
  long last_progress = 0;
  BatchOptions two{2, 1, [&](long finished, long count) {
                     EXPECT_EQ(finished, last_progress + 1);  // serialised, one per item
                     EXPECT_EQ(count, 1000);
                     last_progress = finished;
                   }};
  const BatchStats s = run_batch<long>(
      1000, two,
      [](long i) {
        if (i % 7 == 3) throw std::runtime_error("item " + std::to_string(i));
        return i * 2;
      },
      [&](long i, long* r, const std::string* error) {
        ++seen[i];
        if (error != nullptr) {
          EXPECT_EQ(*error, "item " + std::to_string(i));
          ++errors;
        } else {
          EXPECT_EQ(*r, 2 * i);
        }
      });
  EXPECT_EQ(s.finished, 1000);
  EXPECT_EQ(last_progress, 1000);
  EXPECT_FALSE(s.stopped);
  for (int c : seen) EXPECT_EQ(c, 1);
  EXPECT_EQ(errors, 1000 / 7 + (1000 % 7 > 3 ? 1 : 0));
  // The stop flag: once set, items not yet started are skipped.
  long done = 0;
  const BatchStats t = run_batch<int>(
      1000, BatchOptions{1, 1, nullptr}, [](long) { return 0; },
      [&](long, int*, const std::string*) {
        if (++done == 10) request_stop();
      });
  EXPECT_EQ(t.finished, 10);
  EXPECT_TRUE(t.stopped);
  clear_stop_request();
}

// ------------------------------------------------------------------ design errors

/// The problems of a design (empty if it loads).
std::string design_problems(const std::string& text, const std::string& file = "d.json") {
  const fs::path dir = fresh_test_dir("egress_analysis_");
  write_text(dir / file, text);
  try {
    (void)load_design(dir / file);
  } catch (const egress::io::InputError& e) {
    return e.what();
  }
  return "";
}

std::string base_path() {
  return nlohmann::json(
             (fs::path(EGRESS_SOURCE_DIR) / "tests/study/runner_data/run_short.json").string())
      .dump();
}

TEST(DesignErrors, NewKindsAreCheckedBeforeAnythingRuns) {
  const std::string base = R"({"name": "x", "base": )" + base_path();
  const std::string speed = R"({"name": "speed", "path": "/initial/speed_m_s", )";
  // A limit factor that is also an ordinary factor.
  std::string p = design_problems(
      base +
      R"(, "factors": [{"name": "s", "path": "/bank/parametric/slope_deg", "values": [1, 2]}],
    "design": {"type": "limit", "tolerance": 1, "factor": {"path": "/bank/parametric/slope_deg", "from": 5, "to": 40}}})");
  EXPECT_NE(p.find("/design/factor/path"), std::string::npos) << p;
  EXPECT_NE(p.find("is also ordinary factor 0"), std::string::npos) << p;
  // An invalid distribution, naming the factor.
  p = design_problems(base + R"(, "factors": [)" + speed +
                      R"("distribution": {"type": "normal", "mean": 2, "sd": -1}}],
    "design": {"type": "uncertain", "replicates": 4}})");
  EXPECT_NE(p.find("/factors/0/distribution/sd"), std::string::npos) << p;
  EXPECT_NE(p.find("factor 0 (/initial/speed_m_s)"), std::string::npos) << p;
  // A truncation that removes all mass.
  p = design_problems(
      base + R"(, "factors": [)" + speed +
      R"("distribution": {"type": "normal", "mean": 2, "sd": 0.1, "truncate": [9, 10]}}],
    "design": {"type": "uncertain", "replicates": 4}})");
  EXPECT_NE(p.find("removes all probability mass"), std::string::npos) << p;
  EXPECT_NE(p.find("factor 0"), std::string::npos) << p;
  // replicates < 1.
  p = design_problems(base + R"(, "factors": [)" + speed +
                      R"("bounds": [1, 2]}], "design": {"type": "uncertain", "replicates": 0}})");
  EXPECT_NE(p.find("/design/replicates"), std::string::npos) << p;
  // A sensitivity design with fewer than 2 factors names the one it has.
  p = design_problems(base + R"(, "factors": [)" + speed +
                      R"("bounds": [1, 2]}], "design": {"type": "sensitivity", "n": 8}})");
  EXPECT_NE(p.find("at least 2 uncertain factors (has 1: speed)"), std::string::npos) << p;
  // Levels in a sensitivity design.
  p = design_problems(
      base + R"(, "factors": [)" + speed +
      R"("values": [1, 2]}, {"path": "/bank/parametric/slope_deg", "bounds": [1, 2]}],
    "design": {"type": "sensitivity", "n": 8}})");
  EXPECT_NE(p.find("a sensitivity design's factors are uncertain"), std::string::npos) << p;
}

TEST(DesignErrors, ZipInUncertainDesignsTakesLevelFactorsOnly) {
  const std::string head = R"({"name": "x", "base": )" + base_path() + R"(, "factors": [
    {"name": "s", "path": "/bank/parametric/slope_deg", "values": [10, 20, 30]},
    {"name": "u", "path": "/driver/upshift_rpm", "values": [3000, 3400, 3800]},
    {"name": "v", "path": "/initial/speed_m_s", "bounds": [1, 2]}],
    "design": {"type": "uncertain", "replicates": 5}, "zip": )";
  const fs::path dir = fresh_test_dir("egress_analysis_zip_");
  write_text(dir / "d.json", head + R"([["s", "u"]]})");
  const Design d = load_design(dir / "d.json");
  EXPECT_EQ(run_count(d), 3 * 5);  // the zipped pair is one group of 3 combinations
  EXPECT_EQ(run_levels(d, 5)[0], 20);
  EXPECT_EQ(run_levels(d, 5)[1], 3400);
  const std::string p = design_problems(head + R"([["s", "v"]]})");
  EXPECT_NE(p.find("/zip/0/1"), std::string::npos) << p;
  EXPECT_NE(p.find("only factors with levels can be zipped"), std::string::npos) << p;
}

TEST(DesignErrors, BaseMissingCircularOverflowAndAllBadPaths) {
  std::string p = design_problems(
      R"({"name": "x", "base": "nofile.json", "factors": [{"path": "/a", "values": [1]}]})");
  EXPECT_NE(p.find("d.json: /base: value \"nofile.json\": file not found"), std::string::npos) << p;
  p = design_problems(
      R"({"name": "x", "base": "d.json", "factors": [{"path": "/a", "values": [1]}]})");
  EXPECT_NE(p.find("d.json: /base"), std::string::npos) << p;
  EXPECT_NE(p.find("circular"), std::string::npos) << p;
  p = design_problems(
      R"({"name": "x", "base": )" + base_path() +
      R"(, "factors": [{"path": "/initial/speed_m_s", "bounds": [0, 1e400]}], "design": {"type": "lhs", "n": 4}})");
  EXPECT_NE(p.find("d.json: /factors/0/bounds/1"), std::string::npos) << p;
  EXPECT_NE(p.find("out of the range of a double"), std::string::npos) << p;
  // Two bad paths of different kinds (a missing parent, a misspelt last key): both reported.
  p = design_problems(R"({"name": "x", "base": )" + base_path() +
                      R"(, "factors": [{"path": "/bank/parametrc/slope_deg", "values": [1]},
                                       {"path": "/bank/parametric/slope_dg", "values": [1]}]})");
  EXPECT_NE(p.find("/factors/0/path"), std::string::npos) << p;
  EXPECT_NE(p.find("/factors/1/path"), std::string::npos) << p;
}

// ------------------------------------------------------------------ studies

/// Study options with `threads` threads (and a stop or resume request).
StudyOptions options(int threads, long stop_after = 0, bool resume = false) {
  StudyOptions o;
  o.threads = threads;
  o.stop_after = stop_after;
  o.resume = resume;
  return o;
}

class AnalysisStudy : public ::testing::Test {
 protected:
  void SetUp() override {
    clear_stop_request();
    tmp_ = fresh_test_dir("egress_analysis_");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(tmp_);
  }
  StudyStatus run(const Design& d, const fs::path& out, StudyOptions o = {}) {
    o.out = out;
    o.quiet = true;
    std::ostringstream log;
    const StudyStatus status = run_study(d, o, log);
    log_ = log.str();
    return status;
  }
  fs::path tmp_;
  std::string log_;
};

TEST_F(AnalysisStudy, LimitSearchAgreesWithThePlainScanAtItsToleranceWithFewerRuns) {
  const Design limit = load_design(kData / "limit.json");
  const Design scan = load_design(kData / "scan.json");
  ASSERT_EQ(limit.limit.grid_points, 9);  // 2 bisections of 15 deg: 3.75 deg <= tolerance
  ASSERT_EQ(run(limit, tmp_ / "limit", options(2)), StudyStatus::complete) << log_;
  ASSERT_EQ(run(scan, tmp_ / "scan", options(2)), StudyStatus::complete) << log_;
  const auto scan_rows = read_csv(tmp_ / "scan" / "summary.csv");
  const auto limit_rows = read_csv(tmp_ / "limit" / "summary.csv");
  const auto limits = read_csv(tmp_ / "limit" / "limits.csv");
  ASSERT_EQ(limits.size(), 3u);  // header + 2 speeds
  EXPECT_LT(limit_rows.size() - 1, scan_rows.size() - 1);
  // Every limit run is the scan's run at the same speed and slope: the same outcome.
  std::map<std::pair<std::string, std::string>, std::string> scan_outcome;
  for (std::size_t r = 1; r < scan_rows.size(); ++r) {
    scan_outcome[{scan_rows[r][1], scan_rows[r][2]}] = scan_rows[r][3];
  }
  for (std::size_t r = 1; r < limit_rows.size(); ++r) {
    const auto it = scan_outcome.find({limit_rows[r][1], limit_rows[r][2]});
    ASSERT_NE(it, scan_outcome.end()) << "slope " << limit_rows[r][2] << " is not on the scan grid";
    EXPECT_EQ(it->second, limit_rows[r][3]) << "run " << limit_rows[r][0];
  }
  // The critical bracket is the scan's first egressed -> not egressed pair, when monotone.
  for (std::size_t c = 1; c < limits.size(); ++c) {
    const std::string speed = limits[c][0];
    std::vector<std::pair<double, bool>> line;
    for (std::size_t r = 1; r < scan_rows.size(); ++r) {
      if (scan_rows[r][1] == speed)
        line.emplace_back(std::stod(scan_rows[r][2]), scan_rows[r][3] == "egressed");
    }
    int transitions = 0;
    std::string lo, hi;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      if (line[i].second != line[i + 1].second) {
        ++transitions;
        if (lo.empty() && line[i].second) {
          lo = egress::study::value_text(nlohmann::json(line[i].first));
          hi = egress::study::value_text(nlohmann::json(line[i + 1].first));
        }
      }
    }
    // The bracket again under the limit factor's column name (its unit in the name).
    ASSERT_EQ(limits[0].size(), 11u);
    EXPECT_EQ(limits[0][9], "critical_slope_deg_lo");
    EXPECT_EQ(limits[0][10], "critical_slope_deg_hi");
    EXPECT_EQ(limits[c][9], limits[c][1]);
    EXPECT_EQ(limits[c][10], limits[c][2]);
    if (transitions == 1) {
      EXPECT_EQ(limits[c][1], lo) << "speed " << speed;
      EXPECT_EQ(limits[c][2], hi) << "speed " << speed;
      EXPECT_EQ(limits[c][6], "true");
    } else if (transitions == 0) {
      EXPECT_EQ(limits[c][7], "no transition in range");
    }
  }
}

TEST_F(AnalysisStudy, LimitSearchIsTheSameOnOneOrTwoThreadsResumedAndSharded) {
  const Design d = load_design(kData / "limit.json");
  ASSERT_EQ(run(d, tmp_ / "one", options(1)), StudyStatus::complete) << log_;
  ASSERT_EQ(run(d, tmp_ / "two", options(2)), StudyStatus::complete) << log_;
  const std::string summary = read_text(tmp_ / "one" / "summary.csv");
  const std::string limits = read_text(tmp_ / "one" / "limits.csv");
  EXPECT_EQ(read_text(tmp_ / "two" / "summary.csv"), summary);
  EXPECT_EQ(read_text(tmp_ / "two" / "limits.csv"), limits);
  // Interrupted after 3 runs, then resumed.
  EXPECT_EQ(run(d, tmp_ / "resumed", options(2, 3)), StudyStatus::interrupted);
  clear_stop_request();
  ASSERT_EQ(run(d, tmp_ / "resumed", options(2, 0, true)), StudyStatus::complete) << log_;
  EXPECT_EQ(read_text(tmp_ / "resumed" / "summary.csv"), summary);
  EXPECT_EQ(read_text(tmp_ / "resumed" / "limits.csv"), limits);
  const auto m = nlohmann::json::parse(read_text(tmp_ / "resumed" / "manifest.json"));
  ASSERT_EQ(m["invocations"].size(), 2u);  // both invocations kept
  EXPECT_EQ(m["invocations"][0]["runs"].get<long>() + m["invocations"][1]["runs"].get<long>(),
            static_cast<long>(count_lines(tmp_ / "one" / "summary.csv") - 1));
  // Two shards (by combination), merged.
  for (int k = 1; k <= 2; ++k) {
    StudyOptions o = options(1);
    o.shard_index = k;
    o.shard_count = 2;
    ASSERT_EQ(run(d, tmp_ / ("shard" + std::to_string(k)), o), StudyStatus::complete) << log_;
  }
  std::ostringstream log;
  ASSERT_EQ(merge_shards({tmp_ / "shard1", tmp_ / "shard2"}, tmp_ / "merged", log),
            StudyStatus::complete)
      << log.str();
  EXPECT_EQ(read_text(tmp_ / "merged" / "summary.csv"), summary);
  EXPECT_EQ(read_text(tmp_ / "merged" / "limits.csv"), limits);
  // A missing shard is refused.
  std::ostringstream log2;
  EXPECT_EQ(merge_shards({tmp_ / "shard1"}, tmp_ / "merged2", log2), StudyStatus::refused);
  EXPECT_NE(log2.str().find("shard 2/2"), std::string::npos) << log2.str();
}

// Independent draws (sampling "random"): the pooled fraction with its Wilson interval. A single
// Sobol' set (the default sampling, one scrambling): the fraction and no interval (its samples
// are not independent trials; docs/study.md).
TEST_F(AnalysisStudy, ProbabilityIsARecountOfTheSummaryWithWilsonIntervals) {
  for (const char* file : {"uncertain_random.json", "uncertain.json"}) {
    SCOPED_TRACE(file);
    const bool random = std::string(file) == "uncertain_random.json";
    const Design d = load_design(kData / file);
    ASSERT_EQ(run_count(d), 8);  // 2 slopes x 4 replicates
    // Replicate r takes the same sample in every combination (common random numbers).
    EXPECT_EQ(run_levels(d, 1)[1], run_levels(d, 5)[1]);
    EXPECT_NE(run_levels(d, 1)[1], run_levels(d, 2)[1]);
    const fs::path out = tmp_ / (random ? "pr" : "p");
    ASSERT_EQ(run(d, out, options(2)), StudyStatus::complete) << log_;
    const auto rows = read_csv(out / "summary.csv");
    const auto prob = read_csv(out / "probability.csv");
    ASSERT_EQ(prob.size(), 3u);
    const auto& h = prob[0];
    const auto col = [&](const char* name) {
      return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    };
    for (std::size_t c = 1; c < prob.size(); ++c) {
      long runs = 0, egressed = 0;
      for (std::size_t r = 1; r < rows.size(); ++r) {
        if (rows[r][1] != prob[c][0]) continue;
        ++runs;
        egressed += rows[r][3] == "egressed" ? 1 : 0;
        const double speed = std::stod(rows[r][2]);
        EXPECT_GE(speed, 1.2);  // the truncation
        EXPECT_LE(speed, 2.4);
      }
      EXPECT_EQ(prob[c][1], std::to_string(runs));
      EXPECT_EQ(prob[c][2], std::to_string(egressed));
      if (random) {
        const Interval w = wilson_interval(egressed, runs);
        EXPECT_EQ(std::stod(prob[c][4]), w.lower);
        EXPECT_EQ(std::stod(prob[c][5]), w.upper);
        EXPECT_EQ(prob[c][col("interval")], "wilson");
      } else {
        EXPECT_EQ(prob[c][4], "");
        EXPECT_EQ(prob[c][5], "");
        EXPECT_EQ(prob[c][col("interval")], "none");
      }
    }
    EXPECT_TRUE(fs::exists(out / "maps" / "speed_m_s__slope_deg.csv"));  // a binned map
  }
}

// A scenario factor (the slope) sampled from a distribution, not only soils (issue 24, point 4):
// probability.csv per level combination with its sample size and interval method, and the
// map over the slope's quantile bins holds every run once, its run counts beside it.
TEST_F(AnalysisStudy, SampledSlopeGetsProbabilitiesAndABinnedMapWithItsRunCounts) {
  const Design d = load_design(kData / "uncertain_slope.json");
  ASSERT_EQ(run_count(d), 2 * 16);
  ASSERT_EQ(run(d, tmp_ / "u", options(2)), StudyStatus::complete) << log_;
  const auto rows = read_csv(tmp_ / "u" / "summary.csv");
  const auto prob = read_csv(tmp_ / "u" / "probability.csv");
  ASSERT_EQ(prob.size(), 3u);  // header + 2 speeds
  const auto& h = prob[0];
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  for (std::size_t c = 1; c < 3; ++c) {
    EXPECT_EQ(prob[c][col("runs")], "16");
    EXPECT_EQ(prob[c][col("scramblings")], "4");
    const std::string m = prob[c][col("interval")];
    EXPECT_TRUE(m == "student_t" || m == "wilson_pooled") << m;
  }
  // The slopes drawn lie in the truncation; each speed sees the same 16 (common random numbers).
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double slope = std::stod(rows[r][2]);
    EXPECT_GE(slope, 10.0);
    EXPECT_LE(slope, 40.0);
    if (r <= 16) {
      EXPECT_EQ(rows[r][2], rows[r + 16][2]);
    }
  }
  // 4 quantile bins of 32 runs x 2 speeds: 4 runs in every cell, every run counted once.
  const auto counts = read_csv(tmp_ / "u" / "maps" / "slope_deg__speed_m_s.runs.csv");
  ASSERT_EQ(counts.size(), 5u);
  long total = 0;
  for (std::size_t i = 1; i < counts.size(); ++i) {
    ASSERT_EQ(counts[i].size(), 3u);
    for (std::size_t j = 1; j < 3; ++j) {
      EXPECT_EQ(counts[i][j], "4") << counts[i][0] << ", " << counts[0][j];
      total += std::stol(counts[i][j]);
    }
  }
  EXPECT_EQ(total, 32);
}

TEST_F(AnalysisStudy, SensitivityDesignRunsNTimesKPlusTwoAndWritesOneRowPerFactor) {
  const Design d = load_design(kData / "sensitivity.json");
  ASSERT_EQ(run_count(d), 4 * (2 + 2));
  // Run j (k + 2) + 2 + i is A_j with factor i from B_j.
  for (long j = 0; j < 4; ++j) {
    const auto a = run_levels(d, j * 4), b = run_levels(d, j * 4 + 1);
    EXPECT_EQ(run_levels(d, j * 4 + 2), (std::vector<nlohmann::json>{b[0], a[1]}));
    EXPECT_EQ(run_levels(d, j * 4 + 3), (std::vector<nlohmann::json>{a[0], b[1]}));
  }
  ASSERT_EQ(run(d, tmp_ / "s", options(2)), StudyStatus::complete) << log_;
  const auto s = read_csv(tmp_ / "s" / "sensitivity.csv");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1][0], "slope_deg");
  EXPECT_EQ(s[2][0], "speed_m_s");
  const auto m = nlohmann::json::parse(read_text(tmp_ / "s" / "manifest.json"));
  EXPECT_EQ(m["sensitivity"]["output"], "egress_time_s");
  EXPECT_EQ(m["analysis"]["time_limit_s"], 2.5);  // censored at the base run's time limit
}

// Every output kind of a sensitivity design is the estimators applied to its column of the
// summary, run by run in the design's matrix order: egressed (1 if the outcome is egressed),
// egress_time_s censored at the base run's time limit (2.5 s here), final_x_m and max_slip as
// they are. The same 16 runs for each (the output does not change the runs), the indices equal
// to the last bit (sensitivity.csv's numbers read back exactly).
TEST_F(AnalysisStudy, EachOutputKindIsTheEstimatorsOnItsSummaryColumn) {
  const nlohmann::json base = nlohmann::json::parse(read_text(kData / "sensitivity.json"));
  std::string runs;  // summary.csv of the first output, for the same-runs check
  int compared = 0;  // indices compared (a constant output has none)
  for (const char* output : {"egressed", "egress_time_s", "final_x_m", "max_slip"}) {
    nlohmann::json doc = base;
    doc["design"]["output"] = output;
    doc["base"] = (kData / "../runner_data/run_short.json").lexically_normal().generic_string();
    const fs::path file = tmp_ / (std::string(output) + ".json");
    write_text(file, doc.dump(2));
    const fs::path out = tmp_ / output;
    ASSERT_EQ(run(load_design(file), out, options(2)), StudyStatus::complete) << log_;
    const auto summary = read_csv(out / "summary.csv");
    if (runs.empty()) runs = read_text(out / "summary.csv");
    EXPECT_EQ(read_text(out / "summary.csv"), runs) << output;
    const auto& h = summary[0];
    const auto at = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    };
    const std::size_t c_outcome = at("outcome"), c_time = at("egress_time_s");
    const std::size_t c_value = at(output);
    ASSERT_LT(c_outcome, h.size());
    std::vector<double> value;
    for (std::size_t r = 1; r < summary.size(); ++r) {
      const bool egressed = summary[r][c_outcome] == "egressed";
      const std::string name = output;
      if (name == "egressed") {
        value.push_back(egressed ? 1.0 : 0.0);
      } else if (name == "egress_time_s") {
        value.push_back(egressed ? std::stod(summary[r][c_time]) : 2.5);
      } else {
        ASSERT_LT(c_value, h.size()) << output;
        value.push_back(std::stod(summary[r][c_value]));
      }
    }
    ASSERT_EQ(value.size(), 16u);
    std::vector<double> fa, fb;
    std::vector<std::vector<double>> fab(2);
    for (int j = 0; j < 4; ++j) {
      fa.push_back(value[j * 4]);
      fb.push_back(value[j * 4 + 1]);
      for (int i = 0; i < 2; ++i) fab[i].push_back(value[j * 4 + 2 + i]);
    }
    const SobolResult r = sobol_indices(fa, fb, fab, 50, 0.95, 3);
    const auto s = read_csv(out / "sensitivity.csv");
    ASSERT_EQ(s.size(), 3u) << output;
    const auto sc = [&](const char* name) {
      return static_cast<std::size_t>(std::find(s[0].begin(), s[0].end(), name) - s[0].begin());
    };
    for (std::size_t i = 0; i < 2; ++i) {
      if (std::isnan(r.indices[i].first)) {  // a constant output (no variance): no index
        EXPECT_EQ(s[i + 1][sc("S1")], "nan") << output;
        continue;
      }
      EXPECT_EQ(std::stod(s[i + 1][sc("S1")]), r.indices[i].first) << output;
      EXPECT_EQ(std::stod(s[i + 1][sc("ST")]), r.indices[i].total) << output;
      EXPECT_EQ(std::stod(s[i + 1][sc("ST_lo")]), r.indices[i].total_lo) << output;
      EXPECT_EQ(std::stod(s[i + 1][sc("S1_hi")]), r.indices[i].first_hi) << output;
      ++compared;
    }
    const auto m = nlohmann::json::parse(read_text(out / "manifest.json"));
    EXPECT_EQ(m["sensitivity"]["output"], output);
  }
  EXPECT_GE(compared, 6);  // final_x_m, max_slip and egress_time_s vary over these runs
}

}  // namespace

namespace {

// The bundled studies of the new kinds load and their first runs are valid runs (none is run
// here: they are sized for the README, not for the test suite).
TEST(BundledStudies, LimitProbabilityAndSensitivityStudiesLoad) {
  const fs::path studies = fs::path(EGRESS_SOURCE_DIR) / "studies";
  const Design limit = load_design(studies / "limit_slope.json");
  EXPECT_EQ(limit.kind, DesignKind::limit);
  EXPECT_EQ(combination_count(limit), 8);
  EXPECT_LE((limit.limit.to - limit.limit.from) / (limit.limit.grid_points - 1),
            limit.limit.tolerance);
  const Design prob = load_design(studies / "probability.json");
  EXPECT_EQ(run_count(prob), 6 * prob.replicates);
  const Design indicator = load_design(studies / "sensitivity_indicator.json");
  EXPECT_EQ(run_count(indicator),
            indicator.samples * static_cast<long>(indicator.factors.size() + 2));
  // The critical slope per Saltelli point of the 4 soil values: N (4 + 2) limit searches.
  const Design sens = load_design(studies / "sensitivity.json");
  ASSERT_TRUE(is_limit_search(sens));
  EXPECT_EQ(saltelli_factor_count(sens), 4);
  EXPECT_EQ(combination_count(sens), sens.samples * 6);
  EXPECT_EQ(run_count(sens), sens.samples * 6 * sens.limit.grid_points);
  EXPECT_LE(run_count(sens), 1000000);  // runs without --force
  for (const Design* d : {&limit, &prob, &indicator, &sens}) {
    EXPECT_NO_THROW((void)egress::io::parse_run(expand_run(*d, 0))) << d->name;
    EXPECT_NO_THROW((void)egress::io::parse_run(expand_run(*d, run_count(*d) - 1))) << d->name;
  }
}

}  // namespace
