// A sensitivity design whose output is the critical value of a limit search (docs/study.md,
// "Designs"): the Saltelli points are the limit search's combinations. Checked against an
// ordinary limit design run over the same points (given as zipped levels), against the
// estimators applied by the test to the critical values of limits.csv, on one and two threads,
// resumed and sharded; and its design errors. The runs are those of the short runner run
// (tests/study/runner_data/run_short.json, ~20 ms a run): 8 points x ~5 runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "study/estimators.hpp"
#include "study/sampling.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::study;
using namespace egress::test;

const fs::path kData = fs::path(EGRESS_SOURCE_DIR) / "tests/study/analysis_data";

class CriticalValue : public ::testing::Test {
 protected:
  void SetUp() override {
    clear_stop_request();
    tmp_ = fresh_test_dir("egress_critical_");
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(tmp_);
  }
  StudyStatus run(const Design& d, const fs::path& out, int threads, long stop_after = 0,
                  bool resume = false, int shard = 1, int shards = 1) {
    StudyOptions o;
    o.threads = threads;
    o.stop_after = stop_after;
    o.resume = resume;
    o.shard_index = shard;
    o.shard_count = shards;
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

std::size_t col(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

TEST_F(CriticalValue, RunIdsArePointTimesGridPlusIndexAndTheValuesThoseOfThePoint) {
  const Design d = load_design(kData / "sensitivity_limit.json");
  ASSERT_TRUE(is_limit_search(d));
  ASSERT_EQ(saltelli_factor_count(d), 2);
  ASSERT_EQ(d.limit.grid_points, 9);  // scan 10, 25, 40 deg, 2 bisections: 3.75 deg
  EXPECT_EQ(combination_count(d), 2 * (2 + 2));
  EXPECT_EQ(run_count(d), 8 * 9);
  for (long c = 0; c < 8; ++c) {
    const std::vector<double> u = saltelli_point(d.seed, 2, c / 4, static_cast<int>(c % 4));
    for (long q = 0; q < 9; ++q) {
      const std::vector<nlohmann::json> v = run_levels(d, c * 9 + q);
      ASSERT_EQ(v.size(), 3u);
      EXPECT_EQ(v[0].get<double>(), d.factors[0].distribution.quantile(u[0]));
      EXPECT_EQ(v[1].get<double>(), d.factors[1].distribution.quantile(u[1]));
      EXPECT_EQ(v[2].get<double>(), 10.0 + 30.0 * static_cast<double>(q) / 8.0);
    }
  }
}

// The nested search's brackets are those of an ordinary limit design over the same 8 points
// (a zip group of their values), and the indices are the estimators' on the critical values
// limits.csv lists: the midpoint of the bracket, or the censoring value.
TEST_F(CriticalValue, EqualsALimitDesignOverTheSameSoilSamplesAndFeedsTheEstimators) {
  const Design d = load_design(kData / "sensitivity_limit.json");
  ASSERT_EQ(run(d, tmp_ / "nested", 2), StudyStatus::complete) << log_;
  nlohmann::json phi = nlohmann::json::array(), coh = nlohmann::json::array();
  for (long c = 0; c < 8; ++c) {
    const std::vector<nlohmann::json> v = run_levels(d, c * 9);
    phi.push_back(v[0]);
    coh.push_back(v[1]);
  }
  const nlohmann::json plain = {
      {"name", "plain_limit"},
      {"base", (fs::path(EGRESS_SOURCE_DIR) / "tests/study/runner_data/run_short.json").string()},
      {"factors",
       {{{"name", "friction_angle_deg"},
         {"path", "/bank/soil_zones/0/soil/friction_angle_deg"},
         {"values", phi}},
        {{"name", "cohesion_Pa"},
         {"path", "/bank/soil_zones/0/soil/cohesion_Pa"},
         {"values", coh}}}},
      {"zip",
       nlohmann::json::array({nlohmann::json::array({"friction_angle_deg", "cohesion_Pa"})})},
      {"design",
       {{"type", "limit"},
        {"factor",
         {{"name", "slope_deg"}, {"path", "/bank/parametric/slope_deg"}, {"from", 10}, {"to", 40}}},
        {"scan_count", 3},
        {"tolerance", 3.75}}}};
  write_text(tmp_ / "plain.json", plain.dump(2));
  ASSERT_EQ(run(load_design(tmp_ / "plain.json"), tmp_ / "plain", 2), StudyStatus::complete)
      << log_;
  const auto nested = read_csv(tmp_ / "nested" / "limits.csv");
  const auto ordinary = read_csv(tmp_ / "plain" / "limits.csv");
  ASSERT_EQ(nested.size(), 9u);  // header + 8 points
  ASSERT_EQ(ordinary.size(), 9u);
  // Nested: point, base_sample, matrix, then the ordinary layout, then critical_slope_deg and
  // censored.
  ASSERT_EQ(nested[0].size(), ordinary[0].size() + 5);
  for (std::size_t c = 1; c < 9; ++c) {
    EXPECT_EQ(nested[c][0], std::to_string(c - 1));
    EXPECT_EQ(nested[c][1], std::to_string((c - 1) / 4));
    for (std::size_t i = 0; i < ordinary[0].size(); ++i)
      EXPECT_EQ(nested[c][3 + i], ordinary[c][i]) << "point " << c - 1 << ", " << ordinary[0][i];
  }
  EXPECT_EQ(nested[1][2], "A");
  EXPECT_EQ(nested[2][2], "B");
  EXPECT_EQ(nested[3][2], "AB_friction_angle_deg");
  EXPECT_EQ(nested[4][2], "AB_cohesion_Pa");
  // The limit runs are ordinary runs: the nested summary holds exactly the plain one's runs, with
  // the same outcomes (its run ids are the same: point x 9 + grid index).
  const auto sn = read_csv(tmp_ / "nested" / "summary.csv");
  const auto sp = read_csv(tmp_ / "plain" / "summary.csv");
  ASSERT_EQ(sn.size(), sp.size());
  for (std::size_t r = 0; r < sn.size(); ++r) EXPECT_EQ(sn[r], sp[r]) << "row " << r;
  // The critical values: the bracket's midpoint; without a transition, censored (10 deg if it
  // fails already at 10, 40 deg if it egresses at 40). Seed 7 gives one point of each kind.
  const auto& h = nested[0];
  const std::size_t lo = col(h, "critical_lo"), hi = col(h, "critical_hi"),
                    olo = col(h, "outcome_lo"), crit = col(h, "critical_slope_deg"),
                    cens = col(h, "censored");
  std::vector<double> value(8);
  int censored_from = 0, censored_to = 0;
  for (std::size_t c = 1; c < 9; ++c) {
    const auto& row = nested[c];
    if (row[lo].empty()) {
      const bool fails_at_start = row[olo] != "egressed";
      EXPECT_EQ(row[cens], fails_at_start ? "from" : "to");
      EXPECT_EQ(std::stod(row[crit]), fails_at_start ? 10.0 : 40.0);
      (fails_at_start ? censored_from : censored_to)++;
    } else {
      EXPECT_EQ(row[cens], "no");
      EXPECT_EQ(std::stod(row[crit]), 0.5 * (std::stod(row[lo]) + std::stod(row[hi])));
    }
    value[c - 1] = std::stod(row[crit]);
  }
  EXPECT_EQ(censored_from, 1);
  EXPECT_EQ(censored_to, 1);
  const auto m = nlohmann::json::parse(read_text(tmp_ / "nested" / "manifest.json"));
  EXPECT_EQ(m["sensitivity"]["critical_value"]["censored_at_from"], 1);
  EXPECT_EQ(m["sensitivity"]["critical_value"]["censored_at_to"], 1);
  EXPECT_EQ(m["sensitivity"]["critical_value"]["points"], 8);
  EXPECT_EQ(m["sensitivity"]["output"], "limit");
  // The indices are the estimators' on these values (bootstrap 20, confidence 0.95, seed 7 as
  // the design says): equal to the last bit (sensitivity.csv's numbers read back exactly).
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab(2);
  for (int j = 0; j < 2; ++j) {
    fa.push_back(value[j * 4]);
    fb.push_back(value[j * 4 + 1]);
    for (int i = 0; i < 2; ++i) fab[i].push_back(value[j * 4 + 2 + i]);
  }
  const SobolResult r = sobol_indices(fa, fb, fab, 20, 0.95, 7);
  const auto s = read_csv(tmp_ / "nested" / "sensitivity.csv");
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(std::stod(s[i + 1][col(s[0], "S1")]), r.indices[i].first);
    EXPECT_EQ(std::stod(s[i + 1][col(s[0], "ST")]), r.indices[i].total);
    EXPECT_EQ(std::stod(s[i + 1][col(s[0], "ST_lo")]), r.indices[i].total_lo);
  }
}

TEST_F(CriticalValue, SameBitsOnOneOrTwoThreadsResumedAndSharded) {
  const Design d = load_design(kData / "sensitivity_limit.json");
  ASSERT_EQ(run(d, tmp_ / "one", 1), StudyStatus::complete) << log_;
  ASSERT_EQ(run(d, tmp_ / "two", 2), StudyStatus::complete) << log_;
  for (const char* f : {"summary.csv", "limits.csv", "sensitivity.csv"}) {
    EXPECT_EQ(read_text(tmp_ / "two" / f), read_text(tmp_ / "one" / f)) << f;
  }
  // Interrupted after 7 runs (inside the scan round), then resumed: the same rows.
  EXPECT_EQ(run(d, tmp_ / "resumed", 2, 7), StudyStatus::interrupted);
  clear_stop_request();
  const long journalled = count_lines(tmp_ / "resumed" / "journal.csv") - 1;  // the header
  EXPECT_GE(journalled, 7);
  ASSERT_EQ(run(d, tmp_ / "resumed", 2, 0, true), StudyStatus::complete) << log_;
  for (const char* f : {"summary.csv", "limits.csv", "sensitivity.csv"}) {
    EXPECT_EQ(read_text(tmp_ / "resumed" / f), read_text(tmp_ / "one" / f)) << f;
  }
  const auto m = nlohmann::json::parse(read_text(tmp_ / "resumed" / "manifest.json"));
  EXPECT_EQ(m["runs_resumed"].get<long>(), journalled);
  // Two shards (by Saltelli point), merged.
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(run(d, tmp_ / ("shard" + std::to_string(k)), 1, 0, false, k, 2),
              StudyStatus::complete)
        << log_;
  }
  std::ostringstream log;
  ASSERT_EQ(merge_shards({tmp_ / "shard1", tmp_ / "shard2"}, tmp_ / "merged", log),
            StudyStatus::complete)
      << log.str();
  for (const char* f : {"summary.csv", "limits.csv", "sensitivity.csv"}) {
    EXPECT_EQ(read_text(tmp_ / "merged" / f), read_text(tmp_ / "one" / f)) << f;
  }
  std::ostringstream log2;
  EXPECT_EQ(merge_shards({tmp_ / "shard2"}, tmp_ / "merged2", log2), StudyStatus::refused);
  EXPECT_NE(log2.str().find("shard 1/2"), std::string::npos) << log2.str();
}

/// The problems of a design (empty if it loads).
std::string problems_of(const std::string& output, const std::string& factors = "") {
  const fs::path dir = fresh_test_dir("egress_critical_errors_");
  const std::string base =
      nlohmann::json(
          (fs::path(EGRESS_SOURCE_DIR) / "tests/study/runner_data/run_short.json").string())
          .dump();
  const std::string f =
      factors.empty()
          ? R"({"name": "phi", "path": "/bank/soil_zones/0/soil/friction_angle_deg", "bounds": [30, 40]},
             {"name": "c", "path": "/bank/soil_zones/0/soil/cohesion_Pa", "bounds": [1000, 9000]})"
          : factors;
  write_text(dir / "d.json", R"({"name": "x", "base": )" + base + R"(, "factors": [)" + f +
                                 R"(], "design": {"type": "sensitivity", "n": 4, "output": )" +
                                 output + "}}");
  try {
    (void)load_design(dir / "d.json");
  } catch (const egress::io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CriticalValueErrors, EveryProblemOfTheOutputNamedWithItsPathBeforeAnythingRuns) {
  const std::string slope =
      R"("factor": {"path": "/bank/parametric/slope_deg", "from": 10, "to": 40})";
  // A sound spec loads.
  EXPECT_EQ(problems_of(R"({"limit": {)" + slope + R"(, "tolerance": 1}})"), "");
  // A misspelt key, an unknown outcome and a reversed range: all at once.
  std::string p = problems_of(
      R"({"limit": {"factor": {"path": "/bank/parametric/slope_deg", "from": 40, "to": 10},
          "tolerance": 1, "sucess": ["egressed"], "direction": "up"}})");
  EXPECT_NE(p.find("d.json: /design/output/limit/sucess"), std::string::npos) << p;
  EXPECT_NE(p.find("did you mean \"success\""), std::string::npos) << p;
  EXPECT_NE(p.find("/design/output/limit/factor/to: value 10"), std::string::npos) << p;
  EXPECT_NE(p.find("/design/output/limit/direction: value \"up\""), std::string::npos) << p;
  p = problems_of(R"({"limit": {)" + slope + R"(, "tolerance": 1, "success": ["egresed"]}})");
  EXPECT_NE(p.find("/design/output/limit/success/0: value \"egresed\": is not an outcome"),
            std::string::npos)
      << p;
  // An unknown key of the output object, and no "limit".
  p = problems_of(R"({"limt": {}})");
  EXPECT_NE(p.find("/design/output/limt"), std::string::npos) << p;
  EXPECT_NE(p.find("/design/output/limit: required key missing"), std::string::npos) << p;
  // The tolerance is required; the limit factor's path must exist.
  p = problems_of(
      R"({"limit": {"factor": {"path": "/bank/parametric/slop_deg", "from": 10, "to": 40}}})");
  EXPECT_NE(p.find("/design/output/limit/tolerance: required key missing"), std::string::npos) << p;
  EXPECT_NE(p.find("/design/output/limit/factor/path"), std::string::npos) << p;
  // The limit factor cannot also be a Saltelli factor.
  p = problems_of(
      R"({"limit": {"factor": {"path": "/bank/soil_zones/0/soil/cohesion_Pa", "from": 10, "to": 40}, "tolerance": 1}})");
  EXPECT_NE(p.find("is also ordinary factor 1"), std::string::npos) << p;
  // Neither a string nor an object; an unknown string.
  p = problems_of("7");
  EXPECT_NE(p.find("/design/output: value 7: must be one of"), std::string::npos) << p;
  p = problems_of(R"("final_x")");
  EXPECT_NE(p.find("did you mean \"final_x_m\""), std::string::npos) << p;
  // The limit factor is not a Saltelli dimension: one factor besides it is too few.
  p = problems_of(
      R"({"limit": {)" + slope + R"(, "tolerance": 1}})",
      R"({"name": "phi", "path": "/bank/soil_zones/0/soil/friction_angle_deg", "bounds": [30, 40]})");
  EXPECT_NE(p.find("at least 2 uncertain factors (has 1: phi)"), std::string::npos) << p;
}

// The first-order estimator centres f(B) on the sample mean: an output whose mean is far from 0
// against its spread (a critical slope of 28 +- 4 deg) keeps the accuracy of a centred one.
// f = 1000 + u1 + 0.5 u2: S1 = ST = (0.8, 0.2) exactly (Var = 1.25 / 12). Measured at N = 256:
// S1 0.7974, 0.1996, ST 0.7982, 0.1996 (errors below 0.003: QMC on a linear function); the
// uncentred form would add 18.9 and -15.0. The tolerance 0.05 is wide of the first and far
// below the second.
TEST(SobolIndices, FirstOrderEstimateDoesNotDependOnTheOutputsMean) {
  const auto f = [](const std::vector<double>& u) { return 1000.0 + u[0] + 0.5 * u[1]; };
  std::vector<double> fa, fb;
  std::vector<std::vector<double>> fab(2);
  for (long j = 0; j < 256; ++j) {
    fa.push_back(f(saltelli_point(3, 2, j, 0)));
    fb.push_back(f(saltelli_point(3, 2, j, 1)));
    for (int i = 0; i < 2; ++i) fab[i].push_back(f(saltelli_point(3, 2, j, 2 + i)));
  }
  const SobolResult r = sobol_indices(fa, fb, fab, 0, 0.95, 1);
  // What the uncentred form (Saltelli 2010, table 2 (b), f(B) as it is) would add: the mean
  // times the mean of f(AB_i) - f(A), over V.
  for (int i = 0; i < 2; ++i) {
    double d = 0.0, mean = 0.0;
    for (long j = 0; j < 256; ++j) {
      d += fab[i][j] - fa[j];
      mean += fa[j] + fb[j];
    }
    mean /= 512.0;
    const double shift = mean * d / 256.0 / r.variance;
    EXPECT_GT(std::fabs(shift), 1.0) << "factor " << i;  // measured: 18.9 and -15.0
  }
  EXPECT_NEAR(r.indices[0].first, 0.8, 0.05);
  EXPECT_NEAR(r.indices[1].first, 0.2, 0.05);
  EXPECT_NEAR(r.indices[0].total, 0.8, 0.05);
  EXPECT_NEAR(r.indices[1].total, 0.2, 0.05);
}

}  // namespace
