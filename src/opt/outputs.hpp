// Internal to the optimiser library: the outputs of a search. evaluations.csv and journal.csv
// are written row by row while the search runs (flushed per row, so an interrupted search
// leaves every finished call and every finished evaluation's runs); best.json,
// best_driver.json, comparison.csv and manifest.json are written at the end (atomically), and
// the closing lines of the log. docs/optimize.md describes every file.
#pragma once

#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/opt/search.hpp"
#include "names.hpp"

namespace egress::opt::detail {

/// One row of evaluations.csv.
struct EvalRecord {
  long id = 0;
  Phase phase = Phase::baseline;
  EvalStatus status = EvalStatus::interrupted;  ///< every call sets it
  Sample sample = Sample::training;
  Strategy strategy;
  double objective = 0.0;  ///< the value NLopt saw (a penalty below 0 when infeasible)
  const Evaluation* eval = nullptr;
  std::string rule;  ///< broken constraint
};

/// DIR/evaluations.csv: the header when opened, then one row per objective call.
class EvaluationsCsv {
 public:
  /// Creates (truncates) the file and writes the header; io::OutputError if it cannot.
  EvaluationsCsv(std::filesystem::path file, const Problem& p);
  /// One row, flushed; `best` is the best training evaluation so far (its objective a column).
  void write(const EvalRecord& rec, const Evaluation* best);
  /// Closes the file; io::OutputError if a write failed.
  void close();

 private:
  std::filesystem::path file_;
  const Problem& p_;
  std::ofstream out_;
};

/// DIR/journal.csv: one row per scenario run of every simulated evaluation, in evaluation
/// order, so that --resume answers them without running them again.
class Journal {
 public:
  /// Reads the evaluations of an existing journal (resume) without touching the file:
  /// io::InputError if it is no journal or the journal of another problem (its first line
  /// carries `identity`, the driver file's hash), before anything is written.
  Journal(std::filesystem::path file, bool resume, const std::string& identity);
  /// Starts the file anew (lookup writes back what is replayed, then append adds);
  /// io::OutputError if it cannot be written.
  void open();
  /// The recorded evaluation number `seq`, if it is recorded with this key and scenario count.
  /// A recorded evaluation with another key is a journal of another search (io::InputError).
  /// A found evaluation is written back to the journal (the resumed file grows as the first).
  bool lookup(long seq, const std::string& key, std::size_t n, Evaluation& out);
  /// Appends evaluation `seq` (flushed).
  void append(long seq, const std::string& key, const Evaluation& e);
  void close();
  long recorded() const { return static_cast<long>(entries_.size()); }

 private:
  struct Entry {
    std::string key;
    std::vector<ScenarioResult> rows;
  };
  std::filesystem::path file_;
  std::string first_line_;
  std::map<long, Entry> entries_;
  std::ofstream out_;
};

/// A candidate's validation, for the outputs.
struct Validated {
  long eval_id = 0;
  Strategy strategy;
  nlohmann::ordered_json block;
  const Evaluation* training = nullptr;
  const Evaluation* validation = nullptr;
};

/// Per gear combination: its share, NLopt's results, and its best training evaluation.
struct ComboReport {
  GearCombination gears;
  long share = 0;             ///< its budget
  long simulated = 0;         ///< the simulated evaluations it used
  PhaseResult global, local;  ///< how its global and local phases ended
  const Evaluation* best = nullptr;
  long best_id = -1;
  nlohmann::ordered_json best_block;
};

/// What a finished (or interrupted) search leaves for its outputs.
struct SearchSummary {
  const Evaluation* baseline = nullptr;             ///< null: interrupted during the baseline
  const Evaluation* baseline_validation = nullptr;  ///< the baseline on the validation sample
  const Evaluation* best = nullptr;                 ///< the recommendation's training evaluation
  const Evaluation* best_validation = nullptr;      ///< and validation (null: not validated)
  nlohmann::ordered_json best_block;                ///< its driver block
  Strategy best_strategy;
  long best_id = -1;                   ///< its eval_id (0: the baseline)
  std::vector<Validated> validated;    ///< the candidates validated, by training rank
  long tied_count = 0;                 ///< simulated points tied with the best on training
  nlohmann::ordered_json simplest;     ///< the simplest tied strategy's driver block
  std::vector<std::string> no_effect;  ///< variables whose every probe changed no outcome
  std::vector<std::string> probed;     ///< variables probed (or unused by the combination)
  /// Searched variables without an informative probe (every other value infeasible or outside
  /// the space), or all of them when the recommendation is the baseline.
  std::vector<std::string> not_probed;
  std::vector<ComboReport> combinations;
  std::vector<std::string> warnings;
  long calls = 0, simulated = 0, cached = 0, collapsed = 0, infeasible = 0, replayed = 0;
  long validation_evaluations = 0, probe_evaluations = 0, scenario_runs = 0;
  /// Simulated (or replayed) evaluations by purpose: the search (the budget), the validation
  /// (the baseline's included), the probes.
  long search_simulated = 0, validation_simulated = 0, probe_simulated = 0;
  double time_in_runs_s = 0.0;
  int threads = 1;
  long budget = 0;
  bool scan = false;
  std::string start_time_utc;
  std::vector<std::string> command_line;  ///< OptimizeOptions::command_line
  std::string report_program;             ///< OptimizeOptions::report_program
  double wall_time_s = 0.0;
  bool complete = true;
};

/// Creates `dir` (io::OutputError if it cannot) and removes best.json, best_driver.json,
/// comparison.csv and manifest.json of an earlier search there (they must not sit next to
/// this one's evaluations.csv); without `resume` also its journal.csv.
void prepare_folder(const std::filesystem::path& dir, bool resume);

/// Writes DIR/best.json and best_driver.json (when there is a best), comparison.csv and
/// manifest.json; io::OutputError if one cannot be written.
void write_outputs(const std::filesystem::path& dir, const Problem& p, const SearchSummary& s);

/// The closing lines of the log: the best against the baseline, the call counts and rates,
/// where the results are and the report command. Warnings and the interruption on `log`, the
/// rest on `info` (a null stream with --quiet).
void log_summary(std::ostream& log, std::ostream& info, const std::filesystem::path& dir,
                 const Problem& p, const SearchSummary& s);

}  // namespace egress::opt::detail
