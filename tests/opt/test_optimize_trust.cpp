// egress-optimize, the answer a user acts on: the Wilson interval against published values,
// ranges that differ only in gears no run engaged answered from the cache (and the cached answer
// equal to a fresh run), resume byte for byte after interruptions at several points, the
// no-effect probes, ties across budgets, the validation sample, and a scaled-down
// studies/driver_robust.json against an exhaustive scan. Bad input for every new key.
//
// Scenarios are the default run (studies/run.json); every test writes into its own folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"
#include "io/number.hpp"
#include "opt_support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;       // tests/support/test_support.hpp
using namespace egress::opt;        // the optimiser
using namespace egress::opt::test;  // opt_support.hpp
using nlohmann::json;

/// The uncertain soil of studies/driver_robust.json (Michigan sandy loam, the ASSUMED spreads
/// of studies/probability.json) at these slopes, `replicates` soils per slope.
json uncertain_scenarios(const std::vector<double>& slopes, long replicates) {
  const std::string soil = "/bank/soil_zones/0/soil/";
  return {
      {"base", (kStudies / "run.json").string()},
      {"factors",
       {{{"name", "slope_deg"}, {"path", "/bank/parametric/slope_deg"}, {"values", slopes}},
        {{"name", "kphi"},
         {"path", soil + "kphi_N_per_m_n2"},
         {"distribution", {{"type", "lognormal"}, {"mean", 808960}, {"cv", 0.3}}}},
        {{"name", "phi"},
         {"path", soil + "friction_angle_deg"},
         {"distribution", {{"type", "normal"}, {"mean", 35}, {"sd", 2}, {"truncate", {28, 42}}}}}}},
      {"design",
       {{"type", "uncertain"},
        {"replicates", replicates},
        {"sampling", "sobol"},
        {"seed", 20261225}}}};
}

/// The scaled-down robust problem: gears 1-1 or 1-2 from the lowest, approach speed and
/// throttle searched, shift points fixed; 8 training and 24 validation soils per slope.
json robust_file(long budget) {
  return {{"name", "robust_small"},
          {"scenarios", uncertain_scenarios({28, 31}, 8)},
          {"baseline", (kStudies / "drivers/hysteresis.json").string()},
          {"variables",
           {{"lowest_gear", 1},
            {"highest_gear", {{"min", 1}, {"max", 2}}},
            {"start_gear", "lowest"},
            {"upshift_rpm", 3800},
            {"downshift_rpm", 1600},
            {"min_time_in_gear_s", 0.5},
            {"approach_speed_m_s", {{"min", 0.5}, {"max", 2.5}}},
            {"throttle", {{"min", 0.5}, {"max", 1.0}}}}},
          {"validation", {{"replicates", 24}, {"seed", 7}}},
          {"algorithm", {{"max_evaluations", budget}}}};
}

std::vector<std::string> names(const json& a) {
  std::vector<std::string> v;
  for (const json& x : a) v.push_back(x.get<std::string>());
  std::sort(v.begin(), v.end());
  return v;
}

// ---------------------------------------------------------------------------------------------

// Wilson's 95 % interval against values published to 4 decimals (Newcombe 1998, Table I:
// 81/263 -> [0.2553, 0.3662]; Agresti and Coull's 0/10 -> [0, 0.2775]); 1e-4 is that rounding.
// Equal weights of any size give the interval of the count; unequal weights shrink the sample
// to Kish's effective size (sum w)^2 / sum w^2.
TEST(Estimate, WilsonIntervalMatchesPublishedValues) {
  const auto set_of = [](std::size_t n, double w) {
    std::vector<Scenario> s(n);
    for (Scenario& x : s) x.weight = w;
    return s;
  };
  const auto eval_of = [](long k, long n) {
    Evaluation e;
    e.successes = k;
    e.success_fraction = static_cast<double>(k) / static_cast<double>(n);
    return e;
  };
  Estimate a = estimate(set_of(263, 1.0), eval_of(81, 263), false);
  EXPECT_NEAR(a.lo, 0.2553, 1e-4);
  EXPECT_NEAR(a.hi, 0.3662, 1e-4);
  Estimate b = estimate(set_of(10, 1.0), eval_of(0, 10), false);
  EXPECT_EQ(b.lo, 0.0);
  EXPECT_NEAR(b.hi, 0.2775, 1e-4);
  const Estimate c = estimate(set_of(263, 3.5), eval_of(81, 263), false);
  EXPECT_DOUBLE_EQ(c.lo, a.lo);
  EXPECT_DOUBLE_EQ(c.hi, a.hi);
  // Weights 1 and 3 on 20 scenarios each: n_eff = 80^2 / 200 = 32, the interval of 16/32.
  std::vector<Scenario> w = set_of(40, 1.0);
  for (std::size_t i = 20; i < 40; ++i) w[i].weight = 3.0;
  Evaluation half;
  half.success_fraction = 0.5;
  const Estimate d = estimate(w, half, false);
  // The same arithmetic on 32 and on (sum w)^2 / sum w^2 = 32.000...: round-off only (1e-12).
  const Estimate ref = estimate(set_of(32, 1.0), eval_of(16, 32), false);
  EXPECT_NEAR(d.lo, ref.lo, 1e-12);
  EXPECT_NEAR(d.hi, ref.hi, 1e-12);
  // The population: no sampling error.
  const Estimate e = estimate(set_of(10, 1.0), eval_of(7, 10), true);
  EXPECT_EQ(e.lo, 0.7);
  EXPECT_EQ(e.hi, 0.7);
}

// The ranking's selection is a cascade relative to the set, so it does not depend on the order
// of the candidates although the pairwise comparison, with tolerances, is not transitive: equal
// F, margins 1.00 / 1.04 / 1.08 m/s (each within 0.05 of its neighbour), egress times 4 / 5 / 6 s.
// ranks_above gives x > y > z > x; best_of keeps the margins within 0.05 of 1.08 (y, z) and of
// those the fastest, y, in every order.
TEST(Ranking, BestOfIsIndependentOfTheOrder) {
  Ranking r;
  r.tie_tolerance = 1e-9;
  r.margin_tolerance_m_s = 0.05;
  r.time_tolerance_s = 0.05;
  const auto make = [](double margin, double time) {
    Evaluation e;
    e.success_fraction = 0.5;
    e.successes = 1;
    e.margin_m_s = margin;
    e.mean_egress_time_s = time;
    return e;
  };
  const Evaluation x = make(1.00, 4.0), y = make(1.04, 5.0), z = make(1.08, 6.0);
  EXPECT_TRUE(ranks_above(r, x, y));
  EXPECT_TRUE(ranks_above(r, y, z));
  EXPECT_TRUE(ranks_above(r, z, x));  // the cycle best_of must not depend on
  std::vector<const Evaluation*> c = {&x, &y, &z};
  std::sort(c.begin(), c.end());
  do {
    EXPECT_EQ(c[best_of(r, c)], &y);
  } while (std::next_permutation(c.begin(), c.end()));
  // A higher F wins whatever the rest; among equal F without successes, the earliest.
  Evaluation w = make(0.1, 30.0);
  w.success_fraction = 0.75;
  EXPECT_EQ(best_of(r, {&x, &w, &y}), 1u);
  Evaluation f1, f2;
  EXPECT_EQ(best_of(r, {&f1, &f2}), 0u);
}

// Gear ranges that differ only in gears no run of the candidate engaged are answered from the
// cache: a search over highest gear 2-4 on a bank climbed in low gears counts such replays, and
// every answered row equals a fresh evaluation of its driver (outcomes and J bit for bit).
TEST_F(OptimizeTest, RangeReplaysAreCountedAndEqualFreshRuns) {
  json doc = search_file({30}, 24);
  doc["variables"]["highest_gear"] = {{"min", 2}, {"max", 4}};
  doc["variables"]["upshift_rpm"] = {{"min", 4300}, {"max", 5000}};
  const Problem p = load_problem(write_file(doc));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const json m = json::parse(read_text(dir_ / "out/manifest.json"));
  const long collapsed = m["evaluations"]["collapsed_ranges"].get<long>();
  EXPECT_GT(collapsed, 0) << "no range replay: the test says nothing";
  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  const auto& h = rows[0];
  long checked = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    if (f[column(h, "status")] != "cached" || f[column(h, "sample")] != "training") continue;
    Strategy s =
        strategy(std::stod(f[column(h, "upshift_rpm")]), std::stod(f[column(h, "downshift_rpm")]));
    s.gears.highest_gear = std::stoi(f[column(h, "highest_gear")]);
    s.upshift_rpm.resize(static_cast<std::size_t>(s.gears.highest_gear), s.upshift_rpm[0]);
    s.downshift_rpm.resize(static_cast<std::size_t>(s.gears.highest_gear), s.downshift_rpm[0]);
    const Evaluation fresh = evaluate(p, block(p, s), 2);
    EXPECT_EQ(egress::io::format_double(fresh.objective), f[column(h, "objective")]) << r;
    EXPECT_EQ(std::to_string(fresh.successes), f[column(h, "successes")]) << r;
    ++checked;
  }
  EXPECT_GE(checked, collapsed);
}

// Interrupted after 1, 5 and 11 simulated evaluations (and once more after resuming), then
// resumed: every output but the manifest (wall times) is byte-identical to an uninterrupted
// search's.
TEST_F(OptimizeTest, ResumeAfterInterruptionsGivesTheSameBytes) {
  const Problem p = load_problem(write_file(search_file({28, 30}, 16)));
  ASSERT_EQ(run(p, dir_ / "whole"), OptimizeStatus::complete) << log_;
  const auto same = [&](const fs::path& d) {
    for (const char* f :
         {"best.json", "best_driver.json", "evaluations.csv", "journal.csv", "comparison.csv"}) {
      const std::string a = read_text(dir_ / "whole" / f);
      EXPECT_FALSE(a.empty()) << f;
      EXPECT_EQ(a, read_text(d / f)) << d << " " << f;
    }
  };
  for (long stop : {1L, 5L, 11L}) {
    const fs::path d = dir_ / ("stop" + std::to_string(stop));
    ASSERT_EQ(run(p, d, 2, stop), OptimizeStatus::interrupted) << log_;
    if (stop == 5) {  // interrupted again after 3 more
      ASSERT_EQ(run(p, d, 2, 3, true), OptimizeStatus::interrupted) << log_;
    }
    ASSERT_EQ(run(p, d, 2, 0, true), OptimizeStatus::complete) << log_;
    const json m = json::parse(read_text(d / "manifest.json"));
    EXPECT_GE(m["evaluations"]["replayed_from_journal"].get<long>(), std::min(stop, 8L));
    same(d);
  }
  // A journal of another problem is refused before anything is written: another file, another
  // budget, or the same file whose referenced inputs changed (here the baseline driver file).
  json other = search_file({28, 30}, 16);
  other["variables"]["upshift_rpm"] = {{"min", 3100}, {"max", 5000}};
  const Problem q = load_problem(write_file(other, "other.json"));
  EXPECT_THROW(run(q, dir_ / "stop1", 2, 0, true), egress::io::InputError);
  same(dir_ / "stop1");
  OptimizeOptions o;
  o.out = dir_ / "stop1";
  o.quiet = true;
  o.resume = true;
  o.max_evaluations = 17;
  std::ostringstream log;
  EXPECT_THROW(optimize(p, o, log), egress::io::InputError);
  same(dir_ / "stop1");
  json driver = json::parse(read_text(kStudies / "drivers/hysteresis.json"));
  const fs::path copy = dir_ / "baseline.json";
  std::ofstream(copy) << driver.dump(2);
  json mine = search_file({28, 30}, 16);
  mine["baseline"] = copy.string();
  const Problem a = load_problem(write_file(mine, "mine.json"));
  ASSERT_EQ(run(a, dir_ / "mine", 2, 4), OptimizeStatus::interrupted) << log_;
  driver["upshift_rpm"] = 3900;
  std::ofstream(copy) << driver.dump(2);
  const Problem b = load_problem(dir_ / "mine.json");
  EXPECT_EQ(a.file_hash, b.file_hash);
  EXPECT_NE(a.inputs_hash, b.inputs_hash);
  EXPECT_THROW(run(b, dir_ / "mine", 2, 0, true), egress::io::InputError);
}

// On banks every driver climbs (10 and 14 deg), no variable changes an outcome: all are
// reported as without effect. On 28 and 30 deg, where the search gains a bank over the
// baseline, the shift points are not all without effect.
TEST_F(OptimizeTest, NoEffectVariablesAreFoundAndOnlyThose) {
  json easy = search_file({10, 14}, 8);
  easy["variables"]["min_time_in_gear_s"] = {{"min", 0}, {"max", 1}};
  const Problem p = load_problem(write_file(easy));
  ASSERT_EQ(run(p, dir_ / "easy"), OptimizeStatus::complete) << log_;
  const json a = json::parse(read_text(dir_ / "easy/best.json"));
  EXPECT_EQ(names(a["no_effect"]),
            (std::vector<std::string>{"downshift_rpm", "min_time_in_gear_s", "upshift_rpm"}));
  EXPECT_EQ(names(a["probed"]), names(a["no_effect"]));

  const Problem q = load_problem(write_file(search_file({28, 30}, 20), "hard.json"));
  ASSERT_EQ(run(q, dir_ / "hard"), OptimizeStatus::complete) << log_;
  const json b = json::parse(read_text(dir_ / "hard/best.json"));
  EXPECT_EQ(b["successes"].get<long>(), 2);
  EXPECT_LT(b["no_effect"].size(), b["probed"].size()) << b.dump();
  // The tied set holds the recommendation itself.
  EXPECT_GE(b["tied_count"].get<long>(), 1);
}

// The validation sample: an uncertain scenario set gets training and validation estimates
// with intervals (validation on its own, larger sample), the recommendation is the best
// validated candidate, and two budgets give recommendations whose validation estimates lie in
// each other's intervals.
TEST_F(OptimizeTest, ValidationEstimatesAgreeAcrossBudgets) {
  const Problem p = load_problem(write_file(robust_file(16)));
  EXPECT_TRUE(p.validation.enabled);
  EXPECT_EQ(p.scenarios.size(), 16u);
  EXPECT_EQ(p.validation_scenarios.size(), 48u);
  ASSERT_EQ(run(p, dir_ / "b16"), OptimizeStatus::complete) << log_;
  const Problem q = load_problem(write_file(robust_file(40), "b40.json"));
  ASSERT_EQ(run(q, dir_ / "b40"), OptimizeStatus::complete) << log_;
  const json a = json::parse(read_text(dir_ / "b16/best.json"));
  const json b = json::parse(read_text(dir_ / "b40/best.json"));
  for (const json* j : {&a, &b}) {
    const json& t = (*j)["training"];
    const json& v = (*j)["validation"];
    EXPECT_FALSE(t["population"].get<bool>());
    EXPECT_EQ(t["scenarios"].get<long>(), 16);
    EXPECT_EQ(v["scenarios"].get<long>(), 48);
    EXPECT_LE(v["lo"].get<double>(), v["p"].get<double>());
    EXPECT_LE(v["p"].get<double>(), v["hi"].get<double>());
    EXPECT_GT(v["hi"].get<double>() - v["lo"].get<double>(), 0.0);
    // The recommendation is the best validated candidate: none validated ranks above it.
    double best_p = 0.0;
    for (const json& c : (*j)["validated"])
      best_p = std::max(best_p, c["validation"]["p"].get<double>());
    EXPECT_EQ(v["p"].get<double>(), best_p);
  }
  const double pa = a["validation"]["p"], pb = b["validation"]["p"];
  EXPECT_GE(pa, b["validation"]["lo"].get<double>());
  EXPECT_LE(pa, b["validation"]["hi"].get<double>());
  EXPECT_GE(pb, a["validation"]["lo"].get<double>());
  EXPECT_LE(pb, a["validation"]["hi"].get<double>());
  EXPECT_EQ(names(a["no_effect"]), names(b["no_effect"]));
}

// The scaled-down studies/driver_robust.json: the optimiser at its budget reaches the best
// validation probability of an exhaustive 5 x 5 scan of every gear combination within its own
// validation interval (the scan's best may be above the search's by sampling error only).
TEST_F(OptimizeTest, SearchReachesTheExhaustiveScanOnTheRobustProblem) {
  const Problem p = load_problem(write_file(robust_file(30)));
  ASSERT_EQ(run(p, dir_ / "search"), OptimizeStatus::complete) << log_;
  OptimizeOptions o;
  o.out = dir_ / "scan";
  o.quiet = true;
  o.scan_levels = 5;
  std::ostringstream log;
  ASSERT_EQ(optimize(p, o, log), OptimizeStatus::complete) << log.str();
  const json s = json::parse(read_text(dir_ / "search/best.json"));
  const json g = json::parse(read_text(dir_ / "scan/best.json"));
  EXPECT_GE(s["validation"]["hi"].get<double>(), g["validation"]["p"].get<double>())
      << "search " << s["validation"].dump() << " scan " << g["validation"].dump();
  // The scan is exhaustive: 1 + 25 points of gears 1-1 and 1-2 (the baseline aside).
  const auto rows = read_csv(dir_ / "scan/evaluations.csv");
  long scanned = 0;
  for (std::size_t r = 1; r < rows.size(); ++r)
    scanned += rows[r][column(rows[0], "phase")] == "scan";
  EXPECT_EQ(scanned, 50);
}

// Per-gear shift points: one upshift and one downshift coordinate per gear that uses it
// (gear 4's upshift and gear 1's downshift never act in 1-4), written back as arrays; every
// simulated point keeps each gear's downshift below its upshift and above hunting after each
// upshift, and the best driver is a valid run driver that reproduces its training outcomes.
TEST_F(OptimizeTest, PerGearShiftPointsAreSearchedAndFeasible) {
  json doc = search_file({28, 30}, 16);
  doc["variables"]["per_gear_shift_points"] = true;
  const Problem p = load_problem(write_file(doc));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  const auto& h = rows[0];
  for (const char* c : {"upshift_rpm_1", "upshift_rpm_2", "upshift_rpm_3", "downshift_rpm_2",
                        "downshift_rpm_3", "downshift_rpm_4"}) {
    EXPECT_NE(std::find(h.begin(), h.end(), c), h.end()) << c;
  }
  const json d = json::parse(read_text(dir_ / "out/best_driver.json"));
  ASSERT_TRUE(d["upshift_rpm"].is_array()) << d.dump();
  ASSERT_EQ(d["upshift_rpm"].size(), 4u);
  ASSERT_EQ(d["downshift_rpm"].size(), 4u);
  for (std::size_t g = 0; g < 4; ++g)
    EXPECT_LT(d["downshift_rpm"][g].get<double>(), d["upshift_rpm"][g].get<double>()) << g;
  long simulated = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    if (f[column(h, "status")] != "simulated" || f[column(h, "phase")] == "baseline") continue;
    ++simulated;
    Strategy s = strategy(0, 0);
    for (int g = 1; g <= 4; ++g) {
      const std::string u = f[column(h, "upshift_rpm_" + std::to_string(g))];
      const std::string dn = f[column(h, "downshift_rpm_" + std::to_string(g))];
      s.upshift_rpm[static_cast<std::size_t>(g - 1)] = u.empty() ? 0.0 : std::stod(u);
      s.downshift_rpm[static_cast<std::size_t>(g - 1)] = dn.empty() ? 0.0 : std::stod(dn);
    }
    EXPECT_EQ(infeasibility(p, s), "") << "row " << r;
  }
  EXPECT_GT(simulated, 8);
  const json best = json::parse(read_text(dir_ / "out/best.json"));
  EXPECT_EQ(block(p, strategy_of(p, d))["upshift_rpm"], d["upshift_rpm"]);
  const Evaluation again = evaluate(p, d, 2);
  EXPECT_EQ(again.successes, best["successes"].get<long>());
}

// The slip limiter's target as a variable: every simulated point carries it in its range,
// the best driver names it as a driver file does, and that driver reproduces its count.
TEST_F(OptimizeTest, SlipLimitTargetIsSearchable) {
  // Shift points fixed where the 30 deg bank is climbed without a limiter (a search of this
  // file finds 2/2 there, the baseline 1/2): the best is a searched point, not the baseline.
  json doc = search_file({28, 30}, 10);
  doc["variables"]["upshift_rpm"] = 4667;
  doc["variables"]["downshift_rpm"] = 1600;
  doc["variables"]["slip_limit_target"] = {{"min", 0.4}, {"max", 1.0}};
  const Problem p = load_problem(write_file(doc));
  ASSERT_EQ(run(p, dir_ / "out"), OptimizeStatus::complete) << log_;
  const auto rows = read_csv(dir_ / "out/evaluations.csv");
  const std::size_t c = column(rows[0], "slip_limit_target");
  long seen = 0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r][column(rows[0], "phase")] == "baseline") {
      EXPECT_EQ(rows[r][c], "");  // the baseline has no slip limiter
      continue;
    }
    const double v = std::stod(rows[r][c]);
    EXPECT_GE(v, 0.4);
    EXPECT_LE(v, 1.0);
    ++seen;
  }
  EXPECT_GT(seen, 5);
  const json d = json::parse(read_text(dir_ / "out/best_driver.json"));
  ASSERT_TRUE(d.contains("slip_limit")) << d.dump();
  const json best = json::parse(read_text(dir_ / "out/best.json"));
  EXPECT_GT(best["successes"].get<long>(), best["baseline"]["successes"].get<long>());
  EXPECT_EQ(evaluate(p, d, 2).successes, best["successes"].get<long>());
}

// A population method given fewer evaluations per combination than its initial population
// (CRS2: 10 (n + 1) = 30 for the two shift points) is warned about in the manifest; DIRECT,
// which has no population, is not.
TEST_F(OptimizeTest, SmallPopulationBudgetsAreWarnedAbout) {
  json doc = search_file({28}, 12);
  doc["algorithm"]["global"] = "GN_CRS2_LM";
  const Problem p = load_problem(write_file(doc));
  ASSERT_EQ(run(p, dir_ / "crs"), OptimizeStatus::complete) << log_;
  const json w = json::parse(read_text(dir_ / "crs/manifest.json"))["warnings"];
  ASSERT_EQ(w.size(), 1u) << w.dump();
  EXPECT_NE(w[0].get<std::string>().find("fewer than its initial population (30)"),
            std::string::npos)
      << w.dump();
  const Problem q = load_problem(write_file(search_file({28}, 12), "direct.json"));
  ASSERT_EQ(run(q, dir_ / "direct"), OptimizeStatus::complete) << log_;
  EXPECT_TRUE(json::parse(read_text(dir_ / "direct/manifest.json"))["warnings"].empty());
}

// Bad input for the new variable keys and blocks: file, JSON path, value, rule, all at once.
TEST_F(OptimizeTest, NewKeysValidateWithClearErrors) {
  const auto problems_of = [&](const json& doc) {
    try {
      (void)load_problem(write_file(doc));
    } catch (const egress::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  json a = search_file({28}, 10);
  a["variables"]["hold_gear_on_bank"] = {{"gear", 7}, {"from_toe_m", {{"min", 5}, {"max", 2}}}};
  a["variables"]["throttle"] = {{"min", 0.5}, {"max", 1.5}};
  a["variables"]["approach_speed_m_s"] = -1;
  a["variables"]["per_gear_shift_points"] = "yes";
  const std::string e = problems_of(a);
  for (const char* at :
       {"/variables/hold_gear_on_bank/gear: value 7", "/variables/hold_gear_on_bank/from_toe_m",
        "contradictory bounds", "/variables/throttle/max: value 1.5",
        "/variables/approach_speed_m_s: value -1", "/variables/per_gear_shift_points"}) {
    EXPECT_NE(e.find(at), std::string::npos) << at << "\n" << e;
  }
  json b = search_file({28}, 10);
  b["variables"]["hold_gear_on_bank"] = {{"gaer", 1}};
  EXPECT_NE(problems_of(b).find("/variables/hold_gear_on_bank/gaer"), std::string::npos)
      << problems_of(b);
  // A validation block needs uncertain factors; its seed must differ from the training one.
  json c = search_file({28}, 10);
  c["validation"] = {{"replicates", 8}};
  EXPECT_NE(problems_of(c).find("/validation: "), std::string::npos) << problems_of(c);
  EXPECT_NE(problems_of(c).find("uncertain"), std::string::npos) << problems_of(c);
  json d = robust_file(20);
  d["validation"]["seed"] = 20261225;
  EXPECT_NE(problems_of(d).find("/validation/seed: value 20261225: must differ"), std::string::npos)
      << problems_of(d);
  json f = robust_file(20);
  f["validation"]["candiates"] = 3;
  EXPECT_NE(problems_of(f).find("/validation/candiates"), std::string::npos) << problems_of(f);
  json w = robust_file(20);
  w["weights"] = std::vector<double>(16, 1.0);
  EXPECT_NE(problems_of(w).find("/weights"), std::string::npos) << problems_of(w);
  EXPECT_NE(problems_of(w).find("not allowed with uncertain scenario factors"), std::string::npos);
  json g = search_file({28}, 10);
  g["ranking"] = {{"margin_tolerance_m_s", -1}};
  EXPECT_NE(problems_of(g).find("/ranking/margin_tolerance_m_s: value -1"), std::string::npos)
      << problems_of(g);
}

}  // namespace
