// The search of egress-optimize: gear combinations enumerated, the continuous variables
// searched by NLopt within each (a global method, then a local polish), every evaluation
// running all training scenarios in parallel (OpenMP) and deterministically; the best
// candidates re-estimated on an independent validation sample.
//
// What is maximised (docs/optimize.md, "Objective and ranking"): the egress probability
//   F = sum_i w_i [egressed_i] / sum_i w_i    over the training sample.
// NLopt sees J = F + epsilon S with S = sum_i w_i s_i / sum_i w_i,
//   s_i = 0.5 + 0.5 (1 - t_i / T_i) if scenario i egressed at t_i (T_i its time limit), else 0,
// so that a failure's final position never decides. Candidates are ranked by F, then (ties
// within stated tolerances) by the robustness margin (the mean over the successes of the lowest
// surge speed on the bank), a shorter mean egress time, fewer gear changes.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/opt/problem.hpp"
#include "egress/sim/result.hpp"

namespace egress::opt {

/// A gear combination: the integer variables of one NLopt search.
struct GearCombination {
  int lowest_gear = 1, highest_gear = 1, start_gear = 1;
  int hold_gear = 0;  ///< hold_gear_on_bank.gear; 0: no position rule
};

/// A point of the search space in the driver's units.
struct Strategy {
  GearCombination gears;
  /// Per gear 1..highest (index g - 1); without per-gear points every entry is equal.
  std::vector<double> upshift_rpm, downshift_rpm;
  double min_time_in_gear_s = 0.0;
  double hold_from_toe_m = 0.0;      ///< used when gears.hold_gear > 0
  double approach_speed_m_s = -1.0;  ///< < 0: the scenarios' own initial speed
  double throttle = 1.0;
  double slip_target = -1.0;  ///< slip_limit.target; < 0: no slip limiter
};

/// The gear combinations of the problem that hold at least one feasible point, in
/// lexicographic order (lowest, highest, start, hold).
std::vector<GearCombination> gear_combinations(const Problem& problem);

/// The smallest evaluation budget: 1 per combination with nothing to search, 2 per other one.
long minimum_budget(const Problem& problem);

/// "" if the strategy satisfies every constraint, else the first rule it breaks.
std::string infeasibility(const Problem& problem, const Strategy& s);

/// The driver block of a strategy, as a run file takes it (rpm, seconds), with a name.
nlohmann::ordered_json driver_block(const Problem& problem, const Strategy& s);

/// The strategy of a driver block (e.g. the baseline), as far as the space describes it.
Strategy strategy_of(const Problem& problem, const nlohmann::json& driver);

/// The result of one scenario under one driver.
struct ScenarioResult {
  Outcome outcome = Outcome::numerical_failure;
  double egress_time_s = 0.0;  ///< valid when egressed
  double progress = 0.0;       ///< (final x - start x) / (goal x - start x), clamped to [0, 1]
  double min_climb_speed_m_s = 0.0;  ///< lowest surge speed from the first bank contact
  int gear_changes = 0;
  int min_gear = 0, max_gear = 0;  ///< gears engaged
  std::string error;               ///< the run threw (counted as a failure)
  bool egressed() const { return outcome == Outcome::egressed && error.empty(); }
};

/// A success probability with its 95 % interval.
struct Estimate {
  long successes = 0, scenarios = 0;
  double p = 0.0, lo = 0.0, hi = 0.0;
  bool population = false;  ///< the scenario set is the population: no sampling error
};

/// The objective of one driver over a scenario set.
struct Evaluation {
  double objective = 0.0;         ///< J (finite always)
  double success_fraction = 0.0;  ///< F
  double secondary = 0.0;         ///< S
  long successes = 0;
  double mean_egress_time_s = 0.0;  ///< over the successes; NaN if none
  double margin_m_s = 0.0;          ///< mean lowest climb speed over the successes; NaN if none
  double mean_gear_changes = 0.0;   ///< over every scenario
  int min_gear = 0, max_gear = 0;   ///< gears engaged over every scenario
  std::vector<ScenarioResult> scenarios;
  bool complete = true;      ///< false: a stop request skipped some scenarios (result unusable)
  double wall_time_s = 0.0;  ///< time in the parallel run loop (not part of the result)
};

/// s_i of one scenario (the header comment).
double secondary_score(const ScenarioResult& r, double time_limit_s);

/// Runs every scenario of `set` with `driver` (a driver block; threads <= 0: all cores). The
/// result does not depend on the thread count. A run that throws is a failure with its error.
Evaluation evaluate(const Problem& problem, const std::vector<Scenario>& set,
                    const nlohmann::json& driver, int threads);
/// The same over the training scenarios.
Evaluation evaluate(const Problem& problem, const nlohmann::json& driver, int threads);

/// F, S, J and the aggregates of e.scenarios over `set` (e.g. after reading them back).
void summarise(const Problem& problem, const std::vector<Scenario>& set, Evaluation& e);

/// The success probability of `e` over `set` with its Wilson 95 % interval (effective sample
/// size for unequal weights); `population`: no sampling error, lo = hi = p.
Estimate estimate(const std::vector<Scenario>& set, const Evaluation& e, bool population);

/// a ranks strictly above b (the header comment; ties within the tolerances are not above).
/// Tolerances make this relation intransitive (margins 1.00, 1.04, 1.08 within 0.05 of their
/// neighbours): selection uses best_of, never a scan with this comparison.
bool ranks_above(const Ranking& r, const Evaluation& a, const Evaluation& b);

/// The index of the best of `candidates` by the ranking, as a cascade relative to the set: keep
/// those whose F is within tie_tolerance of the highest, of those the margins within
/// margin_tolerance_m_s of the largest, then the mean egress times within time_tolerance_s of
/// the shortest (successes only), then the fewest gear changes; the earliest of what is left.
/// Independent of the candidates' order but for that last rule. 0 for an empty set.
std::size_t best_of(const Ranking& r, const std::vector<const Evaluation*>& candidates);

struct OptimizeOptions {
  int threads = 0;
  std::filesystem::path out;  ///< empty: results/<problem name>/
  bool quiet = false;
  /// --max-evaluations: replaces the file's algorithm.max_evaluations when > 0.
  long max_evaluations = 0;
  /// --resume: answer the evaluations recorded in DIR/journal.csv instead of running them.
  bool resume = false;
  /// --scan K: evaluate a grid of K levels per searched continuous variable in every gear
  /// combination instead of the NLopt search (an exhaustive check at reduced resolution).
  int scan_levels = 0;
  /// The program's command line (argv), recorded in manifest.json ("command_line").
  std::vector<std::string> command_line;
  /// The report program the last line of the log names (as StudyOptions::report_program).
  std::string report_program = "egress-report";
  /// Testing hook: after this many simulated evaluations, stop as SIGINT does. 0: never.
  long stop_after = 0;
};

/// How a search ended (egress-optimize maps it to the exit codes of io/errors.hpp: 0, 130).
enum class OptimizeStatus {
  complete,     ///< every gear combination searched within the budget
  interrupted,  ///< SIGINT/SIGTERM (or stop_after): the best so far was written
};

/// Evaluates the baseline, searches every gear combination, validates the best candidates,
/// probes the variables around the recommendation, writes DIR/best.json, best_driver.json,
/// evaluations.csv, journal.csv, comparison.csv and manifest.json. Progress on `log`; its last
/// line names the report command. On SIGINT/SIGTERM (or stop_after) the best so far is written
/// and `interrupted` returned. Throws io::InputError (a --max-evaluations budget below
/// minimum_budget, a --resume journal of another problem, before anything is written) and
/// io::OutputError (the folder or a file cannot be created or written).
OptimizeStatus optimize(const Problem& problem, const OptimizeOptions& options, std::ostream& log);

}  // namespace egress::opt
