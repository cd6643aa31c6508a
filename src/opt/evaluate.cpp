// The evaluation of one candidate driver by egress-optimize: every scenario run with it through
// study::run_batch (in parallel, deterministically), then the success fraction, the NLopt
// objective and the ranking aggregates summed in scenario order (egress/opt/search.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "egress/opt/search.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/batch.hpp"
#include "io/readers.hpp"
#include "io/validate.hpp"
#include "study/support.hpp"

namespace egress::opt {

namespace {

using nlohmann::json;

/// One scenario under a driver. It may throw: the batch runner turns the exception into the
/// scenario's error (see evaluate).
ScenarioResult run_scenario(const Scenario& s, const Driver& driver,
                            const std::optional<double>& approach_speed) {
  ScenarioResult r;
  RunInputs in = s.inputs;
  in.driver = driver;
  if (approach_speed) in.initial.speed = *approach_speed;  // as io::read_run does
  const RunResult res = simulate(in, SimulateOptions{false, false});
  r.outcome = res.outcome;
  r.egress_time_s = res.egress_time;
  const double span = res.goal_x - in.initial.x;
  const double p = span > 0.0 ? (res.final_x - in.initial.x) / span : 0.0;
  r.progress = std::isfinite(p) ? std::clamp(p, 0.0, 1.0) : 0.0;
  r.min_climb_speed_m_s = std::isfinite(res.min_climb_speed) ? res.min_climb_speed : 0.0;
  r.gear_changes = res.gear_changes;
  r.min_gear = res.min_gear;
  r.max_gear = res.max_gear;
  return r;
}

/// Runs every scenario with `driver` into e.scenarios; done[i] = 1 for each scenario that ran
/// (a stop request skips the rest).
void run_scenarios(const Problem& p, const std::vector<Scenario>& set, const json& driver,
                   int threads, Evaluation& e, std::vector<char>& done) {
  // One driver for every scenario: load_problem checked that its gears exist on every vehicle
  // (the fewest gears is the tightest limit).
  io::Problems problems;
  std::optional<double> approach_speed;
  const Driver d = io::read_driver(driver, "/driver", problems,
                                   static_cast<std::size_t>(p.max_gears), &approach_speed);
  if (!problems.empty()) {  // never for a feasible strategy; a failure of every scenario
    for (ScenarioResult& r : e.scenarios) {
      r.error =
          "driver: " + problems.items().front().pointer + ": " + problems.items().front().rule;
    }
    std::fill(done.begin(), done.end(), 1);
    return;
  }
  study::run_batch<ScenarioResult>(
      static_cast<long>(set.size()), study::BatchOptions{study::batch_threads(threads), 1, nullptr},
      [&](long i) { return run_scenario(set[static_cast<std::size_t>(i)], d, approach_speed); },
      [&](long i, ScenarioResult* r, const std::string* error) {
        const auto k = static_cast<std::size_t>(i);
        if (r != nullptr) {
          e.scenarios[k] = std::move(*r);
        } else {
          e.scenarios[k] = ScenarioResult{};
          e.scenarios[k].error = *error;
        }
        done[k] = 1;
      });
  for (std::size_t i = 0; i < set.size(); ++i)
    if (!done[i]) e.complete = false;
}

/// Wilson score interval at 95 % for k successes of n.
void wilson(double k, double n, double& lo, double& hi) {
  if (!(n > 0.0)) {
    lo = 0.0;
    hi = 1.0;
    return;
  }
  constexpr double z = 1.959963984540054;  // the 97.5 % normal quantile
  const double p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  lo = std::max(0.0, centre - half);
  hi = std::min(1.0, centre + half);
}

}  // namespace

double secondary_score(const ScenarioResult& r, double time_limit_s) {
  if (!r.egressed()) return 0.0;  // a failure's final position never decides
  const double t = time_limit_s > 0.0 ? std::clamp(r.egress_time_s / time_limit_s, 0.0, 1.0) : 1.0;
  return 0.5 + 0.5 * (1.0 - t);
}

void summarise(const Problem& p, const std::vector<Scenario>& set, Evaluation& e) {
  double wsum = 0.0, f = 0.0, s = 0.0, tsum = 0.0, msum = 0.0, gsum = 0.0;
  e.successes = 0;
  e.min_gear = std::numeric_limits<int>::max();
  e.max_gear = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    const double w = set[i].weight;
    const ScenarioResult& r = e.scenarios[i];
    wsum += w;
    gsum += r.gear_changes;
    if (r.error.empty()) {
      e.min_gear = std::min(e.min_gear, r.min_gear);
      e.max_gear = std::max(e.max_gear, r.max_gear);
    }
    if (r.egressed()) {
      f += w;
      ++e.successes;
      tsum += r.egress_time_s;
      msum += r.min_climb_speed_m_s;
    }
    s += w * secondary_score(r, set[i].inputs.numerics.time_limit);
  }
  if (e.max_gear == 0) e.min_gear = 0;
  e.success_fraction = wsum > 0.0 ? f / wsum : 0.0;
  e.secondary = wsum > 0.0 ? s / wsum : 0.0;
  e.objective = e.success_fraction + p.ranking.secondary_weight * e.secondary;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double k = static_cast<double>(e.successes);
  e.mean_egress_time_s = e.successes > 0 ? tsum / k : nan;
  e.margin_m_s = e.successes > 0 ? msum / k : nan;
  e.mean_gear_changes = set.empty() ? 0.0 : gsum / static_cast<double>(set.size());
}

Estimate estimate(const std::vector<Scenario>& set, const Evaluation& e, bool population) {
  Estimate est;
  est.successes = e.successes;
  est.scenarios = static_cast<long>(set.size());
  est.p = e.success_fraction;
  est.population = population;
  if (population) {
    est.lo = est.hi = est.p;
    return est;
  }
  // Effective sample size (Kish) for unequal weights; n itself for equal ones.
  double w1 = 0.0, w2 = 0.0;
  for (const Scenario& s : set) {
    w1 += s.weight;
    w2 += s.weight * s.weight;
  }
  const double n = w2 > 0.0 ? w1 * w1 / w2 : 0.0;
  wilson(est.p * n, n, est.lo, est.hi);
  return est;
}

bool ranks_above(const Ranking& r, const Evaluation& a, const Evaluation& b) {
  const double df = a.success_fraction - b.success_fraction;
  if (std::abs(df) > r.tie_tolerance) return df > 0.0;
  const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  const double dm = finite(a.margin_m_s) - finite(b.margin_m_s);
  if (std::abs(dm) > r.margin_tolerance_m_s) return dm > 0.0;
  if (a.successes > 0 && b.successes > 0) {
    const double dt = a.mean_egress_time_s - b.mean_egress_time_s;
    if (std::abs(dt) > r.time_tolerance_s) return dt < 0.0;
  }
  return a.mean_gear_changes < b.mean_gear_changes - 1e-12;
}

std::size_t best_of(const Ranking& r, const std::vector<const Evaluation*>& c) {
  if (c.empty()) return 0;
  const auto finite = [](double v) { return std::isfinite(v) ? v : 0.0; };
  std::vector<std::size_t> keep(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) keep[i] = i;
  // Each criterion keeps the candidates within its tolerance of the best of those still kept:
  // relative to one reference, so the choice does not depend on the candidates' order.
  const auto narrow = [&](auto value, double tolerance) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i : keep) best = std::max(best, value(*c[i]));
    std::vector<std::size_t> next;
    for (std::size_t i : keep)
      if (value(*c[i]) >= best - tolerance) next.push_back(i);
    keep = std::move(next);
  };
  narrow([](const Evaluation& e) { return e.success_fraction; }, r.tie_tolerance);
  narrow([&](const Evaluation& e) { return finite(e.margin_m_s); }, r.margin_tolerance_m_s);
  narrow(
      [](const Evaluation& e) {
        return e.successes > 0 ? -e.mean_egress_time_s : -std::numeric_limits<double>::infinity();
      },
      r.time_tolerance_s);
  // Means of integer counts over the same scenarios: equal ones agree to round-off (1e-12).
  narrow([](const Evaluation& e) { return -e.mean_gear_changes; }, 1e-12);
  return keep.front();  // the earliest of the last ties
}

Evaluation evaluate(const Problem& p, const std::vector<Scenario>& set, const json& driver,
                    int threads) {
  Evaluation e;
  e.scenarios.resize(set.size());
  std::vector<char> done(set.size(), 0);
  const std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  run_scenarios(p, set, driver, threads, e, done);
  e.wall_time_s = study::seconds_since(t0);
  summarise(p, set, e);
  return e;
}

Evaluation evaluate(const Problem& p, const json& driver, int threads) {
  return evaluate(p, p.scenarios, driver, threads);
}

}  // namespace egress::opt
