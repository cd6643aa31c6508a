// The search of egress-optimize: gear combinations enumerated, the continuous shift points
// searched by NLopt within each (a global method, then a local polish), every objective
// evaluation running all scenarios in parallel (OpenMP) and deterministically.
//
// Objective (docs/optimize.md, "Objective"), to be maximised:
//   J = F + epsilon S,   F = sum_i w_i [egressed_i] / sum_i w_i,   S = sum_i w_i s_i / sum_i w_i,
//   s_i = 0.5 + 0.5 (1 - t_i / T_i)   if scenario i egressed at t_i (T_i its time limit),
//   s_i = 0.5 p_i                      otherwise, p_i = progress towards the goal in [0, 1].
// Every s_i of a success exceeds every s_i of a failure, and epsilon < min_i w_i / sum w, so
// one more success always outweighs any change of S: J orders strategies by success first,
// then by time (successes) and progress (failures).
#pragma once

#include <filesystem>
#include <functional>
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
};

/// A point: a gear combination and the continuous values (kContinuousNames order).
struct Strategy {
  GearCombination gears;
  std::vector<double> values;  ///< upshift_rpm, downshift_rpm, min_time_in_gear_s
};

/// The gear combinations of the problem that hold at least one feasible point, in
/// lexicographic order (lowest, highest, start).
std::vector<GearCombination> gear_combinations(const Problem& problem);

/// The smallest evaluation budget: 1 per one-gear combination (or per combination when no
/// continuous variable is searched), 2 per searched one.
long minimum_budget(const Problem& problem);

/// "" if the strategy satisfies every constraint, else the first rule it breaks.
std::string infeasibility(const Problem& problem, const Strategy& s);

/// The driver block of a strategy, as a run file takes it (rpm, seconds), with a name.
nlohmann::ordered_json driver_block(const Problem& problem, const Strategy& s);

/// The result of one scenario under one driver.
struct ScenarioResult {
  Outcome outcome = Outcome::numerical_failure;
  double egress_time_s = 0.0;  ///< valid when egressed
  double progress = 0.0;       ///< (final x - start x) / (goal x - start x), clamped to [0, 1]
  std::string error;           ///< the run threw (counted as a failure)
};

/// The objective of one driver over all scenarios.
struct Evaluation {
  double objective = 0.0;         ///< J (finite always)
  double success_fraction = 0.0;  ///< F
  double secondary = 0.0;         ///< S
  long successes = 0;
  double mean_egress_time_s = 0.0;  ///< over the successes; NaN if none
  std::vector<ScenarioResult> scenarios;
  bool complete = true;      ///< false: a stop request skipped some scenarios (result unusable)
  double wall_time_s = 0.0;  ///< time in the parallel run loop (not part of the result)
};

/// s_i of one scenario (the header comment).
double secondary_score(const ScenarioResult& r, double time_limit_s);

/// Runs every scenario with `driver` (a driver block; threads <= 0: all cores). The result
/// does not depend on the thread count. A run that throws is a failure with its error.
Evaluation evaluate(const Problem& problem, const nlohmann::json& driver, int threads);

struct OptimizeOptions {
  int threads = 0;
  std::filesystem::path out;  ///< empty: results/<problem name>/
  bool quiet = false;
  /// --max-evaluations: replaces the file's algorithm.max_evaluations when > 0.
  long max_evaluations = 0;
  /// Testing hook: after this many objective calls, stop as SIGINT does. 0: never.
  long stop_after = 0;
};

/// How a search ended (egress-optimize maps it to the exit codes of io/errors.hpp: 0, 130).
enum class OptimizeStatus {
  complete,     ///< every gear combination searched within the budget
  interrupted,  ///< SIGINT/SIGTERM (or stop_after): the best so far was written
};

/// Evaluates the baseline, searches every gear combination, writes DIR/best.json,
/// best_driver.json, evaluations.csv, comparison.csv and manifest.json. Progress on `log`;
/// its last line names the report command. On SIGINT/SIGTERM (or stop_after) the best so far
/// is written and `interrupted` returned. Throws io::InputError (a --max-evaluations budget
/// below minimum_budget, before anything is written) and io::OutputError (the folder or a file
/// cannot be created or written).
OptimizeStatus optimize(const Problem& problem, const OptimizeOptions& options, std::ostream& log);

}  // namespace egress::opt
