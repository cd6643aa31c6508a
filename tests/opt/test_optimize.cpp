// egress-optimize, in-process: the optimiser against a brute-force grid and the baseline,
// determinism across thread counts, constraints (infeasible points never simulated),
// contradictory bounds, the objective's two terms at the extremes, interruption, and the
// outputs' contracts (best_driver.json drops into a run and reproduces comparison.csv).
//
// Scenarios are the default run (studies/run.json) on short banks; each run takes 20-40 ms.
// Every test writes into its own temporary folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"
#include "egress/sim/simulate.hpp"
#include "io/number.hpp"
#include "opt_support.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp
using namespace egress::opt;
using namespace egress::opt::test;  // opt_support.hpp
using nlohmann::json;

// ---------------------------------------------------------------------------------------------

// The optimiser's best is at least as good as every point of a 5 x 5 grid over the same box
// (the grid's infeasible points skipped), and never worse than the baseline. Scenarios: 28 and
// 30 deg, where the baseline climbs only the first.
TEST_F(OptimizeTest, BestBeatsBruteForceGridAndBaseline) {
  const Problem p = load_problem(write_file(search_file({28, 30}, 30)));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const json best = json::parse(read_text(dir_ / "out/best.json"));

  double grid_best = -1.0;
  long grid_successes = -1;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Strategy s = strategy(3000 + 500 * i, 1000 + 300 * j);
      if (!infeasibility(p, s).empty()) continue;
      const Evaluation e = evaluate(p, block(p, s), 2);
      ASSERT_TRUE(e.complete);
      if (e.objective > grid_best) {
        grid_best = e.objective;
        grid_successes = e.successes;
      }
    }
  }
  ASSERT_GT(grid_best, 0.0);
  EXPECT_GE(best["successes"].get<long>(), grid_successes);
  EXPECT_GE(best["successes"].get<long>(), best["baseline"]["successes"].get<long>());
  // Strategy matters here: the search climbs the 30 deg bank the baseline does not.
  EXPECT_EQ(best["baseline"]["successes"].get<long>(), 1);
  EXPECT_EQ(best["successes"].get<long>(), 2);
  EXPECT_EQ(best["gained_successes"].get<long>(), 1);
}

// Same file: the same best.json and evaluations.csv bytes with 1 and 2 threads.
TEST_F(OptimizeTest, SameBytesWithOneAndTwoThreads) {
  const Problem p = load_problem(write_file(search_file({28, 30}, 12)));
  ASSERT_EQ(run(p, dir_ / "j1", 1), OptimizeStatus::complete) << log_;
  ASSERT_EQ(run(p, dir_ / "j2", 2), OptimizeStatus::complete) << log_;
  for (const char* f : {"best.json", "best_driver.json", "evaluations.csv", "comparison.csv"}) {
    const std::string a = read_text(dir_ / "j1" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, read_text(dir_ / "j2" / f)) << f;
  }
}

// Infeasible points are never simulated, and the parametrisation keeps the search feasible:
// the downshift is searched as a fraction of the span the gap and no-hunting rules leave it, so
// the constraint recomputed here from the M151's gear ratios holds for every simulated row;
// only upshift points too low to leave any span (below 900 + 300 rpm, or where 900 + 50 rpm is
// above the upshift times the smallest ratio step) are infeasible, and those carry no results.
// The scenario runs counted in the manifest are exactly simulated x scenarios.
TEST_F(OptimizeTest, InfeasiblePointsAreNeverSimulated) {
  json doc = search_file({28}, 40);
  // A box of which a large corner breaks the no-hunting rule (downshift above ~0.536 x upshift)
  // and whose lowest upshift points leave no downshift span at all.
  doc["variables"]["upshift_rpm"] = {{"min", 800}, {"max", 4500}};
  doc["variables"]["downshift_rpm"] = {{"min", 900}, {"max", 2400}};
  doc["constraints"] = {
      {"min_shift_gap_rpm", 300}, {"no_hunting", true}, {"hunting_margin_rpm", 50}};
  const Problem p = load_problem(write_file(doc));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;

  const json vehicle = json::parse(read_text(kStudies / "vehicles/m151.json"));
  const std::vector<double> g = vehicle["drivetrain"]["gear_ratios"].get<std::vector<double>>();
  double step = 1.0;  // smallest ratio step G_{i+1} / G_i (the final drive cancels)
  for (std::size_t i = 0; i + 1 < g.size(); ++i) step = std::min(step, g[i + 1] / g[i]);

  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  ASSERT_GT(rows.size(), 2u);
  const auto& h = rows[0];
  long simulated = 0, infeasible = 0, spans = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    const std::string status = f[column(h, "status")];
    if (f[column(h, "phase")] == "baseline") {
      ++simulated;
      continue;
    }
    const double up = std::stod(f[column(h, "upshift_rpm")]);
    const double down = std::stod(f[column(h, "downshift_rpm")]);
    // 1e-9 rpm: the span's end is computed as up x step - 50 and may round by an ulp.
    const bool ok = down + 300 <= up + 1e-9 && down + 50 <= up * step + 1e-9;
    if (status == "simulated") {
      ++simulated;
      EXPECT_TRUE(ok) << "simulated an infeasible point: row " << r;
      EXPECT_FALSE(f[column(h, "successes")].empty());
      spans += down > 900.0;
    } else if (status == "infeasible") {
      ++infeasible;
      EXPECT_FALSE(ok) << "row " << r << " called infeasible";
      EXPECT_LT(up, (900.0 + 50.0) / step) << "row " << r << ": a span was left";
      EXPECT_TRUE(f[column(h, "successes")].empty());
      EXPECT_LT(std::stod(f[column(h, "objective")]), 0.0);  // below every feasible J >= 0
      EXPECT_FALSE(f[column(h, "constraint")].empty());
    }
  }
  EXPECT_GT(infeasible, 0);
  EXPECT_GT(spans, 0);  // the fraction moved the downshift off its lower end
  const json m = json::parse(read_text(dir_ / "out/manifest.json"));
  EXPECT_EQ(m["evaluations"]["simulated"].get<long>(), simulated);
  EXPECT_EQ(m["evaluations"]["infeasible"].get<long>(), infeasible);
  EXPECT_EQ(m["scenario_runs"].get<long>(), simulated * static_cast<long>(p.scenarios.size()));
}

// Several gear combinations: one with nothing to search is evaluated once, the others share the
// rest of the budget; the simulated evaluations stay within the budget (cached calls cost
// none), every searched combination gets at least 2, and each local phase starts from its own
// combination's best global point.
TEST_F(OptimizeTest, GearCombinationsShareTheBudget) {
  json doc = search_file({28}, 14);
  doc["variables"]["lowest_gear"] = {{"min", 1}, {"max", 2}};
  doc["variables"]["highest_gear"] = {{"min", 1}, {"max", 3}};
  doc["variables"]["start_gear"] = "lowest";
  const Problem p = load_problem(write_file(doc));
  const auto combos = gear_combinations(p);
  ASSERT_EQ(combos.size(), 5u);  // 1-1, 1-2, 1-3, 2-2, 2-3
  EXPECT_EQ(minimum_budget(p), 2 * 1 + 3 * 2);
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  const auto& h = rows[0];
  std::map<std::string, long> simulated;
  std::map<std::string, std::pair<double, std::vector<std::string>>> best_global;
  std::map<std::string, std::vector<std::string>> first_local;
  long total = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    const std::string phase = f[column(h, "phase")];
    if (phase != "single" && phase != "global" && phase != "local") continue;
    const std::string g = f[column(h, "lowest_gear")] + "-" + f[column(h, "highest_gear")];
    const bool sim = f[column(h, "status")] == "simulated";
    simulated[g] += sim;
    total += sim;
    const std::vector<std::string> x = {f[column(h, "upshift_rpm")], f[column(h, "downshift_rpm")]};
    if (phase == "global" && f[column(h, "status")] != "infeasible") {
      const double obj = std::stod(f[column(h, "objective")]);
      if (!best_global.count(g) || obj > best_global[g].first) best_global[g] = {obj, x};
    }
    if (phase == "local" && !first_local.count(g)) first_local[g] = x;
  }
  EXPECT_LE(total, 14);
  EXPECT_EQ(simulated["1-1"], 1);
  EXPECT_EQ(simulated["2-2"], 1);
  for (const char* g : {"1-2", "1-3", "2-3"}) {
    EXPECT_GE(simulated[g], 2) << g;
    ASSERT_TRUE(first_local.count(g) && best_global.count(g)) << g;
    EXPECT_EQ(first_local[g], best_global[g].second) << g;
  }
}

// A --max-evaluations budget below the minimum (1 per one-gear combination, 2 per searched one)
// is an input error naming the option, thrown before anything is written.
TEST_F(OptimizeTest, BudgetBelowTheMinimumIsAnInputError) {
  json doc = search_file({28}, 14);
  doc["variables"]["lowest_gear"] = {{"min", 1}, {"max", 2}};
  doc["variables"]["highest_gear"] = {{"min", 1}, {"max", 3}};
  const Problem p = load_problem(write_file(doc));
  OptimizeOptions o;
  o.out = dir_ / "out";
  o.quiet = true;
  o.max_evaluations = minimum_budget(p) - 1;
  std::ostringstream log;
  try {
    optimize(p, o, log);
    ADD_FAILURE() << "no InputError for a budget of " << o.max_evaluations;
  } catch (const egress::io::InputError& e) {
    ASSERT_EQ(e.problems().size(), 1u);
    EXPECT_EQ(e.problems()[0].file, "--max-evaluations");
    EXPECT_EQ(e.problems()[0].value, std::to_string(minimum_budget(p) - 1));
    EXPECT_NE(e.problems()[0].rule.find("must be >= " + std::to_string(minimum_budget(p))),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// Contradictory bounds and an empty feasible set: InputError naming the JSON path.
TEST_F(OptimizeTest, ContradictoryBoundsNameTheJsonPath) {
  const auto problems_of = [&](const json& doc) {
    try {
      (void)load_problem(write_file(doc));
    } catch (const egress::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  json a = search_file({28}, 10);
  a["variables"]["upshift_rpm"] = {{"min", 4000}, {"max", 3000}};
  EXPECT_NE(problems_of(a).find(
                "/variables/upshift_rpm: value {\"max\":3000,\"min\":4000}: contradictory bounds"),
            std::string::npos)
      << problems_of(a);
  json b = search_file({28}, 10);
  b["variables"]["downshift_rpm"] = {{"min", 5000}, {"max", 6000}};
  EXPECT_NE(problems_of(b).find("/variables/downshift_rpm"), std::string::npos) << problems_of(b);
  json c = search_file({28}, 10);
  c["variables"]["lowest_gear"] = {{"min", 3}, {"max", 4}};
  c["variables"]["highest_gear"] = {{"min", 1}, {"max", 2}};
  EXPECT_NE(problems_of(c).find("/variables/highest_gear"), std::string::npos) << problems_of(c);
  json d = search_file({28}, 10);
  d["variables"]["highest_gear"] = 7;
  EXPECT_NE(problems_of(d).find("/variables/highest_gear: value 7"), std::string::npos)
      << problems_of(d);
  // Each range alone is fine, but no point keeps 1000 rpm above the downshift after an upshift.
  json e = search_file({28}, 10);
  e["constraints"]["hunting_margin_rpm"] = 3000;
  EXPECT_NE(problems_of(e).find("/constraints"), std::string::npos) << problems_of(e);
  json g = search_file({28}, 10);
  g["scenarios"]["factors"].push_back(
      {{"name", "up"}, {"path", "/driver/upshift_rpm"}, {"values", {3000, 3500}}});
  EXPECT_NE(problems_of(g).find("may not vary the driver"), std::string::npos) << problems_of(g);
  json b2 = search_file({28}, 1);
  EXPECT_NE(problems_of(b2).find("/algorithm/max_evaluations: value 1: must be >= 2"),
            std::string::npos)
      << problems_of(b2);
  json f = search_file({28}, 10);
  f["variables"]["upshfit_rpm"] = 3000;
  EXPECT_NE(problems_of(f).find(
                "/variables/upshfit_rpm: value 3000: unknown key; did you mean \"upshift_rpm\"?"),
            std::string::npos)
      << problems_of(f);
}

// Every scenario egresses: success 1.0 for the best and the baseline.
TEST_F(OptimizeTest, AllScenariosEgress) {
  const Problem p = load_problem(write_file(search_file({10, 14}, 6)));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const json best = json::parse(read_text(dir_ / "out/best.json"));
  EXPECT_EQ(best["success_fraction"].get<double>(), 1.0);
  EXPECT_EQ(best["baseline"]["success_fraction"].get<double>(), 1.0);
  // Then J = 1 + epsilon S with S in [0.5, 1] (every s_i of a success is in [0.5, 1]).
  const double eps = p.ranking.secondary_weight;
  EXPECT_GE(best["objective"].get<double>(), 1.0 + 0.5 * eps);
  EXPECT_LE(best["objective"].get<double>(), 1.0 + eps);
  // Without uncertain factors the scenarios are the population: both estimates are exact.
  EXPECT_TRUE(best["training"]["population"].get<bool>());
  EXPECT_EQ(best["validation"]["lo"].get<double>(), 1.0);
  EXPECT_EQ(best["validation"]["hi"].get<double>(), 1.0);
}

// No scenario egresses (36 and 38 deg: stuck part-way up): where a failure stops never decides.
// J is 0 for strategies whose failures stop at different places, and none ranks above another
// on that account.
TEST_F(OptimizeTest, FailuresPositionNeverDecides) {
  const Problem p = load_problem(write_file(search_file({36, 38}, 6)));
  std::vector<Evaluation> evals;
  std::vector<double> progress;
  for (const Strategy& s : {strategy(3200, 1200), strategy(4800, 1500), strategy(4000, 1900)}) {
    Evaluation e = evaluate(p, block(p, s), 2);
    ASSERT_TRUE(e.complete);
    EXPECT_EQ(e.success_fraction, 0.0);
    EXPECT_EQ(e.objective, 0.0);
    double sum = 0.0;
    for (const ScenarioResult& r : e.scenarios) {
      EXPECT_NE(r.outcome, egress::Outcome::egressed);
      sum += r.progress;
    }
    progress.push_back(sum);
    e.mean_gear_changes = 0.0;  // the last criterion, gear changes, set equal here
    evals.push_back(std::move(e));
  }
  // The strategies differ in progress, or the check below would say nothing.
  EXPECT_NE(*std::min_element(progress.begin(), progress.end()),
            *std::max_element(progress.begin(), progress.end()));
  for (const Evaluation& a : evals)
    for (const Evaluation& b : evals) EXPECT_FALSE(ranks_above(p.ranking, a, b));
}

// The secondary score: any success above any failure, faster higher, every failure 0.
TEST(SecondaryScore, SuccessesAboveFailuresAndMonotone) {
  ScenarioResult ok;
  ok.outcome = egress::Outcome::egressed;
  ScenarioResult fail;
  fail.outcome = egress::Outcome::stuck;
  ok.egress_time_s = 59.9;
  fail.progress = 1.0;
  EXPECT_GT(secondary_score(ok, 60.0), secondary_score(fail, 60.0));
  ScenarioResult fast = ok;
  fast.egress_time_s = 5.0;
  EXPECT_GT(secondary_score(fast, 60.0), secondary_score(ok, 60.0));
  ScenarioResult less = fail;
  less.progress = 0.4;
  EXPECT_EQ(secondary_score(fail, 60.0), 0.0);
  EXPECT_EQ(secondary_score(less, 60.0), 0.0);
}

// An interrupted search (as SIGINT) writes the best so far and returns 130.
TEST_F(OptimizeTest, InterruptedWritesBestSoFar) {
  const Problem p = load_problem(write_file(search_file({28}, 40)));
  ASSERT_EQ(run(p, dir_ / "out", 2, 4), OptimizeStatus::interrupted) << log_;
  const json best = json::parse(read_text(dir_ / "out/best.json"));
  EXPECT_FALSE(best["complete"].get<bool>());
  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  long simulated = 0;
  for (std::size_t r = 1; r < rows.size(); ++r)
    simulated += rows[r][column(rows[0], "status")] == "simulated";
  EXPECT_LE(simulated, 4);  // the baseline and at most 3 more
  EXPECT_TRUE(fs::exists(dir_ / "out/manifest.json"));
}

// best_driver.json drops into a run file: the scenario run with it gives the outcome and egress
// time that comparison.csv reports for the best.
TEST_F(OptimizeTest, BestDriverReproducesComparison) {
  const Problem p = load_problem(write_file(search_file({28, 30}, 10)));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const auto rows = read_csv(dir_ / "out/comparison.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const std::string slope = rows[r][column(h, "slope_deg")];
    const egress::RunInputs in = egress::io::load_run(
        kStudies / "run.json", {"/bank/parametric/slope_deg=" + slope,
                                "/driver=" + (dir_ / "out/best_driver.json").string()});
    const egress::RunResult res = egress::simulate(in);
    EXPECT_EQ(egress::to_string(res.outcome), rows[r][column(h, "best_outcome")]) << slope;
    if (res.egressed) {
      EXPECT_EQ(egress::io::format_double(res.egress_time),
                rows[r][column(h, "best_egress_time_s")]);
    }
  }
}

}  // namespace
