// Internal to the optimiser library: the outputs of a search. evaluations.csv is written row by
// row while the search runs (flushed per row, so an interrupted search leaves every finished
// call); best.json, best_driver.json, comparison.csv and manifest.json are written at the end
// (atomically), and the closing lines of the log. docs/optimize.md describes every file.
#pragma once

#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/opt/search.hpp"

namespace egress::opt::detail {

/// One row of evaluations.csv.
struct EvalRecord {
  long id = 0;
  std::string phase;   ///< baseline, single, global, local
  std::string status;  ///< simulated, cached, infeasible, interrupted
  GearCombination gears;
  std::vector<double> values;
  double objective = 0.0;  ///< the value NLopt saw (a penalty below 0 when infeasible)
  const Evaluation* eval = nullptr;
  std::string rule;  ///< broken constraint
};

/// DIR/evaluations.csv: the header when opened, then one row per objective call.
class EvaluationsCsv {
 public:
  /// Creates (truncates) the file and writes the header; io::OutputError if it cannot.
  explicit EvaluationsCsv(std::filesystem::path file);
  /// One row, flushed; `best` is the best evaluation so far (its objective is a column).
  void write(const EvalRecord& rec, const Evaluation* best);
  /// Closes the file; io::OutputError if a write failed.
  void close();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

/// What a finished (or interrupted) search leaves for its outputs.
struct SearchSummary {
  const Evaluation* baseline = nullptr;  ///< null: interrupted during the baseline
  const Evaluation* best = nullptr;      ///< the best so far (the baseline if nothing beat it)
  nlohmann::ordered_json best_block;     ///< its driver block
  long best_id = -1;                     ///< its eval_id (0: the baseline)
  /// Per gear combination: gears, evaluations (its share), global and local NLopt results.
  nlohmann::ordered_json combinations = nlohmann::ordered_json::array();
  long calls = 0, simulated = 0, cached = 0, infeasible = 0, scenario_runs = 0;
  double time_in_runs_s = 0.0;
  int threads = 1;
  long budget = 0;
  std::string start_time_utc;
  double wall_time_s = 0.0;
  bool complete = true;
};

/// Creates `dir` (io::OutputError if it cannot) and removes best.json, best_driver.json,
/// comparison.csv and manifest.json of an earlier search there (they must not sit next to
/// this one's evaluations.csv).
void prepare_folder(const std::filesystem::path& dir);

/// Writes DIR/best.json and best_driver.json (when there is a best), comparison.csv and
/// manifest.json; io::OutputError if one cannot be written.
void write_outputs(const std::filesystem::path& dir, const Problem& p, const SearchSummary& s);

/// The closing lines of the log: the best against the baseline, the call counts and rates,
/// where the results are and the report command.
void log_summary(std::ostream& log, const std::filesystem::path& dir, const Problem& p,
                 const SearchSummary& s);

}  // namespace egress::opt::detail
