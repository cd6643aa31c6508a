// The evaluation of one candidate driver by egress-optimize: every scenario run with it through
// study::run_batch (in parallel, deterministically), then the objective J = F + epsilon S summed
// in scenario order (egress/opt/search.hpp).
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
  return r;
}

/// Runs every scenario with `driver` into e.scenarios; done[i] = 1 for each scenario that ran
/// (a stop request skips the rest).
void run_scenarios(const Problem& p, const json& driver, int threads, Evaluation& e,
                   std::vector<char>& done) {
  // One driver for every scenario: load_problem checked that its gears exist on every vehicle
  // (the fewest gears is the tightest limit).
  std::size_t gears = std::numeric_limits<std::size_t>::max();
  for (const std::vector<double>& r : p.overall_ratios) gears = std::min(gears, r.size());
  io::Problems problems;
  std::optional<double> approach_speed;
  const Driver d = io::read_driver(driver, "/driver", problems, gears, &approach_speed);
  if (!problems.empty()) {  // never for a feasible strategy; a failure of every scenario
    for (ScenarioResult& r : e.scenarios) {
      r.error =
          "driver: " + problems.items().front().pointer + ": " + problems.items().front().rule;
    }
    std::fill(done.begin(), done.end(), 1);
    return;
  }
  study::run_batch<ScenarioResult>(
      static_cast<long>(p.scenarios.size()),
      study::BatchOptions{study::batch_threads(threads), 1, nullptr},
      [&](long i) {
        return run_scenario(p.scenarios[static_cast<std::size_t>(i)], d, approach_speed);
      },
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
}

/// F, S, J, the successes and their mean egress time, summed in scenario order.
void summarise(const Problem& p, const std::vector<char>& done, Evaluation& e) {
  double wsum = 0.0, f = 0.0, s = 0.0, tsum = 0.0;
  for (std::size_t i = 0; i < p.scenarios.size(); ++i) {
    if (!done[i]) e.complete = false;
    const double w = p.scenarios[i].weight;
    const ScenarioResult& r = e.scenarios[i];
    const bool ok = r.outcome == Outcome::egressed && r.error.empty();
    wsum += w;
    if (ok) {
      f += w;
      ++e.successes;
      tsum += r.egress_time_s;
    }
    s += w * secondary_score(r, p.scenarios[i].inputs.numerics.time_limit);
  }
  e.success_fraction = wsum > 0.0 ? f / wsum : 0.0;
  e.secondary = wsum > 0.0 ? s / wsum : 0.0;
  e.objective = e.success_fraction + p.objective.secondary_weight * e.secondary;
  e.mean_egress_time_s = e.successes > 0 ? tsum / static_cast<double>(e.successes)
                                         : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double secondary_score(const ScenarioResult& r, double time_limit_s) {
  if (r.outcome == Outcome::egressed && r.error.empty()) {
    const double t =
        time_limit_s > 0.0 ? std::clamp(r.egress_time_s / time_limit_s, 0.0, 1.0) : 1.0;
    return 0.5 + 0.5 * (1.0 - t);
  }
  return 0.5 * std::clamp(r.progress, 0.0, 1.0);
}

Evaluation evaluate(const Problem& p, const json& driver, int threads) {
  Evaluation e;
  e.scenarios.resize(p.scenarios.size());
  std::vector<char> done(p.scenarios.size(), 0);
  const std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  run_scenarios(p, driver, threads, e, done);
  e.wall_time_s = study::seconds_since(t0);
  summarise(p, done, e);
  return e;
}

}  // namespace egress::opt
