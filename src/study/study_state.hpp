// Internal to the study library: the state of one egress-study invocation, shared by the study
// loop (runner.cpp, study_run.cpp); which runs it runs is its schedule's (run_schedule.hpp).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "rows.hpp"
#include "run_schedule.hpp"
#include "study/journal.hpp"
#include "study/progress.hpp"

namespace egress::study::detail {

/// One finished run: the summary.csv fields and the wall time.
struct Row {
  std::vector<std::string> fields;
  double wall_time_s = 0.0;
  std::string history_error;  ///< per-run outputs could not be written (the row stands)
};

/// Expands, validates and simulates one run: its summary.csv fields. Throws what the run
/// throws (the batch runner turns it into error_row).
Row execute_run(const Design& design, long run_id, Histories histories, const fs::path& dir);
/// The row of a run that threw: outcome numerical_failure, empty results, the message.
Row error_row(const Design& design, long run_id, const std::string& message);

/// The design's map pairs as column specs (positions in a summary row; quantile bins on the
/// axes of continuous sampled factors).
std::vector<MapSpec> map_specs(const Design& design);

class StudyState {
 public:
  StudyState(const Design& d, const StudyOptions& o, std::ostream& l);
  const Design& design;
  const StudyOptions& options;
  std::ostream& log;  ///< errors, refusals, interruptions: always
  /// Everything else (what runs, results, maps, the next step): `log`, or nothing with --quiet.
  std::ostream& info;

  StudyStatus run();

 private:
  bool validate(const std::vector<long>& ids);
  void run_ids(const std::vector<long>& ids);
  /// The shard, the run count and the output folder; the status of a refusal (logged), or
  /// nothing to go on.
  std::optional<StudyStatus> prepare();
  /// Opens the journal, continued (--resume) or new; the status of a refusal or failure
  /// (logged), or nothing to go on.
  std::optional<StudyStatus> open_journal();
  /// Continues the journal at journal_path; false, logged, where it is refused.
  bool resume_from(const fs::path& journal_path);
  void record(const std::vector<std::string>& fields);
  void rows_from_journal(RowSink& sink);
  std::vector<std::string> write_outputs(bool complete, std::vector<std::string>& analysis_files,
                                         nlohmann::ordered_json& figures);
  void write_manifest(bool complete, const std::vector<std::string>& map_files,
                      const std::vector<std::string>& analysis_files,
                      const nlohmann::ordered_json& figures);
  StudyStatus finish(bool complete, const std::vector<std::string>& map_files);

  std::chrono::steady_clock::time_point t0_;
  std::string start_time_;
  int shard_index = 1, shard_count = 1;
  long total = 0;
  int threads = 1;
  fs::path dir, journal_path;
  JournalKey key;
  std::vector<std::string> header, columns;
  std::size_t outcome_column = 0;
  std::unique_ptr<RunSchedule> schedule;  ///< which runs, their order, when complete
  long resumed = 0, session_done = 0, history_failures = 0;
  OutcomeCounts counts{}, row_counts{};
  std::unique_ptr<JournalWriter> journal;
  std::unique_ptr<Progress> progress;
  std::string journal_error;
  nlohmann::ordered_json previous_invocations = nlohmann::ordered_json::array();
  long row_total = 0;
};

}  // namespace egress::study::detail
