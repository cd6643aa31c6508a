// Running a design: runs in parallel (OpenMP, dynamic schedule), rows in run_id order,
// journal for resume, manifest, go/no-go maps, shards and merge.
//
// Output folder DIR (docs/study.md, "Running"):
//   summary.csv     one row per run in run_id order: run_id, the factor columns, the fields of
//                   egress-sim's summary (kResultColumns), error. No timings: byte-identical
//                   whatever the thread count, the order of completion, resumes and shards.
//   timings.csv     run_id, wall_time_s.
//   journal.csv     finished runs as they complete (study/journal.hpp); --resume reads it.
//   manifest.json   version, commit, hashes, threads, shard, times, counts by outcome.
//   maps/           go/no-go maps (study/maps.hpp) of the design's map pairs.
//   runs/<run_id>/  per-run outputs of egress-sim (--histories).
// An interrupted study writes summary.partial.csv (and timings.partial.csv) instead.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/study/design.hpp"

namespace egress::study {

/// Per-run outputs: none, all runs, or the runs that did not egress ("failed": every outcome
/// but egressed; runs that threw have no result and no outputs).
enum class Histories { none, failed, all };

struct StudyOptions {
  int threads = 0;            ///< 0: all cores (omp_get_max_threads(), OMP_NUM_THREADS)
  std::filesystem::path out;  ///< empty: results/<design name>/ (a shard:
                              ///< results/<design name>/shard_K_of_N/)
  bool resume = false;
  bool force = false;  ///< allow more than max_runs
  bool quiet = false;
  Histories histories = Histories::none;
  int shard_index = 1, shard_count = 1;  ///< --shard K/N (1-based K)
  long max_runs = 1000000;               ///< limit on the design's number of runs without force
  /// The program's command line (argv), recorded in manifest.json ("command_line").
  std::vector<std::string> command_line;
  /// The report program as the last line of the log names it ("Report: PROGRAM DIR/"): the
  /// programs pass egress-report's path as they were invoked (./build/egress-report).
  std::string report_program = "egress-report";
  /// Testing hook: after this many runs finished in this session, stop as SIGINT does
  /// (runs not yet started are skipped, exit 130). 0: never.
  long stop_after = 0;
};

/// How a study or a merge ended. egress-study maps it to the exit codes of the one table
/// (egress/io/errors.hpp, docs/formats.md "Exit codes"): complete 0, refused 2, interrupted 130,
/// failed 1. Whatever the status, its message is already on the log.
enum class StudyStatus {
  complete,     ///< every run of the shard done and the outputs written
  refused,      ///< invalid design, runs, options or shards, or a refused resume: nothing ran
  interrupted,  ///< SIGINT/SIGTERM (or stop_after): partial outputs; --resume continues
  failed,       ///< an output (journal, summary, manifest, per-run outputs) was not written
};

/// Columns after the factor columns, before "error": egress-sim's summary names, in order.
extern const std::vector<std::string> kResultColumns;

/// The summary.csv header: run_id, the factors' column names, kResultColumns, error.
std::vector<std::string> summary_header(const Design& design);

/// (A cell's text: study::value_text, study/support.hpp.)

/// Parses "K/N" (1 <= K <= N); false if malformed.
bool parse_shard(const std::string& text, int& index, int& count);

/// Validates every expanded run (all invalid ones reported with their run ids), runs the
/// study and writes DIR/summary.csv, timings.csv, manifest.json, maps/*.csv, journal.csv.
/// Progress and messages go to `log`; its last line names the output folder. Installs
/// SIGINT/SIGTERM handlers for its duration (a signal stops scheduling: `interrupted`).
StudyStatus run_study(const Design& design, const StudyOptions& options, std::ostream& log);

/// Merges complete shard output folders into `out` (summary.csv byte-identical to the
/// unsharded run, timings.csv, manifest.json, maps). Refuses (`refused`) shards of different
/// designs, incomplete shards, or shards that do not cover every run id exactly once.
/// `report_program`: as StudyOptions::report_program.
StudyStatus merge_shards(const std::vector<std::filesystem::path>& shards,
                         const std::filesystem::path& out, std::ostream& log,
                         const std::string& report_program = "egress-report");

}  // namespace egress::study
