// Running a design and merging shards (see egress/study/runner.hpp).
//
// Determinism: a row is a function of its run only (expand_run, parse_run, simulate, format);
// threads share nothing mutable but the journal, the done flags (one per run, each written by
// one thread) and the counters, all under one critical section. summary.csv is always written
// from the journal, reordered to run_id order, so that an uninterrupted, a resumed and a
// sharded-then-merged study write the same bytes.
#include "egress/study/runner.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "egress/io/errors.hpp"
#include "egress/io/load.hpp"
#include "egress/io/number.hpp"
#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/csv.hpp"
#include "egress/study/journal.hpp"
#include "egress/study/maps.hpp"
#include "egress/study/progress.hpp"
#include "egress/study/support.hpp"
#include "egress/version.hpp"

namespace egress::study {

const std::vector<std::string> kResultColumns = {
    "outcome",        "reason",        "egress_time_s",       "end_time_s",
    "final_x_m",      "max_pitch_deg", "min_pitch_deg",       "max_slip",
    "max_sinkage_m",  "max_engine_rpm", "gear_changes",       "steps",
    "rejected_steps", "derivative_evaluations", "goal_x_m",   "first_contact_time_s"};

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// Values and rows.

/// Wall time text: microseconds are plenty, and keep timings.csv readable.
std::string wall_text(double seconds) {
  return io::format_double(std::round(seconds * 1e6) / 1e6);
}

const char* kind_name(DesignKind k) {
  switch (k) {
    case DesignKind::full_factorial: return "full_factorial";
    case DesignKind::list: return "list";
    case DesignKind::lhs: return "lhs";
    case DesignKind::sobol: return "sobol";
  }
  return "?";
}

const char* histories_name(Histories h) {
  switch (h) {
    case Histories::none: return "none";
    case Histories::failed: return "failed";
    case Histories::all: return "all";
  }
  return "?";
}

bool parse_long(const std::string& s, long& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_number(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// The run ids of shard K/N: K-1, K-1+N, K-1+2N, ... below total.
struct Slice {
  long total = 0, first = 0, stride = 1, size = 0;
  Slice(long total_runs, int index, int count)
      : total(total_runs), first(index - 1), stride(count),
        size(total_runs > first ? (total_runs - first + count - 1) / count : 0) {}
  long id(long i) const { return first + i * stride; }
  /// Position of run_id in the slice, or -1.
  long position(long run_id) const {
    if (run_id < first || run_id >= total || (run_id - first) % stride != 0) return -1;
    return (run_id - first) / stride;
  }
};

/// One finished run: the summary.csv fields and the wall time.
struct Row {
  std::vector<std::string> fields;
  double wall_time_s = 0.0;
  std::string history_error;  ///< per-run outputs could not be written (the row stands)
};

Row execute_run(const Design& design, long run_id, Histories histories, const fs::path& dir) {
  const Clock::time_point t0 = Clock::now();
  Row row;
  row.fields.reserve(2 + design.factors.size() + kResultColumns.size());
  row.fields.push_back(std::to_string(run_id));
  try {
    for (const json& v : run_levels(design, run_id)) row.fields.push_back(value_text(v));
  } catch (const std::exception&) {
    row.fields.resize(1);
  }
  row.fields.resize(1 + design.factors.size());
  const std::size_t base = row.fields.size();
  try {
    const io::ResolvedRun resolved = expand_run(design, run_id);
    const RunInputs inputs = io::parse_run(resolved);
    // History and bank only when they are written; the summary does not depend on them.
    const bool keep = histories != Histories::none;
    const RunResult result = simulate(inputs, SimulateOptions{keep, keep});
    const ordered_json summary = io::summary_json(result, inputs);
    for (const std::string& key : kResultColumns) row.fields.push_back(value_text(summary.at(key)));
    row.fields.emplace_back();  // error
    if (histories == Histories::all || (histories == Histories::failed && !result.egressed)) {
      try {
        io::write_run_outputs(dir / "runs" / std::to_string(run_id), result, inputs, resolved.doc);
      } catch (const std::exception& e) {
        row.history_error = e.what();
      }
    }
  } catch (const std::exception& e) {
    row.fields.resize(base);
    row.fields.push_back(to_string(Outcome::numerical_failure));
    row.fields.resize(base + kResultColumns.size());
    row.fields.push_back(e.what());
  } catch (...) {
    row.fields.resize(base);
    row.fields.push_back(to_string(Outcome::numerical_failure));
    row.fields.resize(base + kResultColumns.size());
    row.fields.emplace_back("unknown exception");
  }
  row.wall_time_s = seconds_since(t0);
  return row;
}

// ---------------------------------------------------------------------------------------------
// Output files.

/// A file written through path.tmp and renamed on commit (removed if never committed).
class AtomicFile {
 public:
  explicit AtomicFile(fs::path path) : path_(std::move(path)), tmp_(path_.string() + ".tmp") {
    out_.open(tmp_, std::ios::binary);
    if (!out_) throw std::runtime_error("cannot open " + tmp_.string() + " for writing");
  }
  ~AtomicFile() {
    if (!committed_) {
      out_.close();
      std::error_code ec;
      fs::remove(tmp_, ec);
    }
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(const std::string& text) { out_ << text; }
  void commit() {
    out_.close();
    if (!out_) throw std::runtime_error("cannot write " + tmp_.string());
    fs::rename(tmp_, path_);
    committed_ = true;
  }

 private:
  fs::path path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

/// Takes rows in run_id order: writes summary(.partial).csv and timings(.partial).csv, counts
/// outcomes and fills the go/no-go maps.
class RowSink {
 public:
  RowSink(const fs::path& dir, const std::vector<std::string>& header,
          const std::vector<MapSpec>& maps, bool complete)
      : summary_(dir / (complete ? "summary.csv" : "summary.partial.csv")),
        timings_(dir / (complete ? "timings.csv" : "timings.partial.csv")),
        width_(header.size()) {
    const auto column = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    outcome_ = column("outcome");
    egress_time_ = column("egress_time_s");
    if (outcome_ >= width_ || egress_time_ >= width_) {
      throw std::runtime_error("summary header lacks outcome or egress_time_s");
    }
    for (const MapSpec& m : maps) maps_.emplace_back(m);
    text_.clear();
    append_record(text_, header);
    summary_.write(text_);
    timings_.write("run_id,wall_time_s\n");
  }

  void add(const std::vector<std::string>& fields, const std::string& wall_time) {
    if (fields.size() != width_) throw std::runtime_error("row of the wrong width");
    text_.clear();
    append_record(text_, fields);
    summary_.write(text_);
    text_.clear();
    append_record(text_, {fields[0], wall_time});
    timings_.write(text_);
    const std::string& outcome = fields[outcome_];
    const int k = outcome_index(outcome);
    if (k >= 0) ++counts_[static_cast<std::size_t>(k)];
    ++rows_;
    double t = 0.0;
    const bool egressed = outcome == "egressed" && parse_number(fields[egress_time_], t);
    for (GoNoGoMap& m : maps_) m.add(fields, egressed, t);
  }

  void commit() {
    summary_.commit();
    timings_.commit();
  }

  const OutcomeCounts& counts() const { return counts_; }
  long rows() const { return rows_; }
  const std::vector<GoNoGoMap>& maps() const { return maps_; }

 private:
  AtomicFile summary_, timings_;
  std::size_t width_, outcome_ = 0, egress_time_ = 0;
  std::string text_;
  OutcomeCounts counts_{};
  long rows_ = 0;
  std::vector<GoNoGoMap> maps_;
};

/// Writes maps/<stem>.csv and maps/<stem>.median_egress_time_s.csv per map and logs the tables;
/// returns the file names (relative to dir).
std::vector<std::string> write_maps(const fs::path& dir, const std::vector<GoNoGoMap>& maps,
                                    std::ostream& log) {
  std::vector<std::string> files;
  if (maps.empty()) return files;
  fs::create_directories(dir / "maps");
  for (const GoNoGoMap& m : maps) {
    const std::string f1 = "maps/" + m.file_stem() + ".csv";
    const std::string f2 = "maps/" + m.file_stem() + ".median_egress_time_s.csv";
    write_atomically(dir / f1, m.fraction_csv());
    write_atomically(dir / f2, m.median_time_csv());
    files.push_back(f1);
    files.push_back(f2);
    log << "\n" << m.text_table();
  }
  log << "\n";
  return files;
}

ordered_json counts_json(const OutcomeCounts& counts) {
  ordered_json j = ordered_json::object();
  for (int i = 0; i < kOutcomeCount; ++i) {
    j[outcome_names()[static_cast<std::size_t>(i)]] = counts[static_cast<std::size_t>(i)];
  }
  return j;
}

void remove_quietly(const fs::path& p) {
  std::error_code ec;
  fs::remove(p, ec);
}

std::string dir_text(const fs::path& dir) {
  std::string s = dir.generic_string();
  if (s.empty() || s.back() != '/') s += '/';
  return s;
}

/// Map pairs of the design as column specs (positions in a summary row).
std::vector<MapSpec> map_specs(const Design& design) {
  std::vector<MapSpec> specs;
  for (const auto& [a, b] : design.maps) {
    MapSpec s;
    s.column_a = design.factors.at(static_cast<std::size_t>(a)).column;
    s.column_b = design.factors.at(static_cast<std::size_t>(b)).column;
    s.index_a = 1 + a;
    s.index_b = 1 + b;
    specs.push_back(s);
  }
  return specs;
}

/// Expands and validates every run of the slice (in parallel); logs every invalid run with its
/// id, one line per problem, in run id order. True if all are valid.
bool validate_runs(const Design& design, const Slice& slice, int threads, std::ostream& log) {
  std::vector<std::pair<long, std::string>> invalid;
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
  for (long i = 0; i < slice.size; ++i) {
    const long id = slice.id(i);
    std::string message;
    try {
      (void)io::parse_run(expand_run(design, id));
    } catch (const std::exception& e) {
      message = e.what();
    }
    if (!message.empty()) {
#pragma omp critical(egress_study_validate)
      invalid.emplace_back(id, std::move(message));
    }
  }
  if (invalid.empty()) return true;
  std::sort(invalid.begin(), invalid.end());
  log << "egress-study: " << invalid.size() << " of " << slice.size
      << " runs are invalid (nothing was run):\n";
  for (const auto& [id, message] : invalid) {
    std::size_t from = 0;
    while (from < message.size()) {
      const std::size_t to = message.find('\n', from);
      log << "  run " << id << ": "
          << message.substr(from, to == std::string::npos ? std::string::npos : to - from) << "\n";
      if (to == std::string::npos) break;
      from = to + 1;
    }
  }
  return false;
}

/// Feeds the journal's records to the sink in run id order (each run once; the journal is in
/// completion order, nearly sorted, so only the few out-of-order records are held). Records of
/// runs missing from the journal (an interrupted study) are skipped.
void rows_from_journal(const fs::path& journal, const Slice& slice, RowSink& sink) {
  JournalReader reader(journal);
  std::map<long, std::vector<std::string>> pending;  // out-of-order records, by position
  long next = 0;                                     // position of the next row to write
  const auto emit = [&](std::vector<std::string>& f) {
    const std::string wall = f.back();
    f.pop_back();
    sink.add(f, wall);
  };
  std::vector<std::string> f;
  while (reader.next(f)) {
    long id = -1;
    const long pos = parse_long(f[0], id) ? slice.position(id) : -1;
    if (pos < 0) throw std::runtime_error("journal run id '" + f[0] + "' not in this shard");
    if (pos < next || pending.count(pos) > 0) continue;  // a run journalled twice
    pending.emplace(pos, std::move(f));
    f = {};
    while (!pending.empty() && pending.begin()->first == next) {
      emit(pending.begin()->second);
      pending.erase(pending.begin());
      ++next;
    }
  }
  for (auto& [pos, fields] : pending) emit(fields);  // after a gap (interrupted): in order
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::vector<std::string> summary_header(const Design& design) {
  std::vector<std::string> h{"run_id"};
  for (const Factor& f : design.factors) h.push_back(f.column.empty() ? f.pointer : f.column);
  h.insert(h.end(), kResultColumns.begin(), kResultColumns.end());
  h.emplace_back("error");
  return h;
}


bool parse_shard(const std::string& text, int& index, int& count) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  long k = 0, n = 0;
  if (!parse_long(text.substr(0, slash), k) || !parse_long(text.substr(slash + 1), n)) return false;
  if (n < 1 || k < 1 || k > n || n > 1000000) return false;
  index = static_cast<int>(k);
  count = static_cast<int>(n);
  return true;
}

int run_study(const Design& design, const StudyOptions& options, std::ostream& log) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = utc_now();
  StopSignalGuard signals;

  const int K = options.shard_index, N = options.shard_count;
  if (N < 1 || K < 1 || K > N) {
    log << "egress-study: invalid shard " << K << "/" << N << ": need 1 <= K <= N\n";
    return kExitInvalid;
  }
  const long total = run_count(design);
  const Slice slice(total, K, N);
  log << "egress-study: design '" << design.name << "' (" << design.file.generic_string()
      << "): " << total << " runs (" << kind_name(design.kind) << ")";
  if (N > 1) log << "; shard " << K << "/" << N << ": " << slice.size << " runs";
  log << "\n";
  if (total > options.max_runs && !options.force) {
    log << "egress-study: refusing " << total << " runs, more than the limit of "
        << options.max_runs << "; add --force to run them\n";
    return kExitInvalid;
  }
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const fs::path dir =
      !options.out.empty() ? options.out
      : N == 1 ? fs::path("results") / design.name
               : fs::path("results") / design.name /
                     ("shard_" + std::to_string(K) + "_of_" + std::to_string(N));

  // 1. Validate every run of the shard before running any.
  if (!validate_runs(design, slice, threads, log)) return kExitInvalid;
  if (stop_requested()) {
    log << "egress-study: interrupted before the first run\n";
    return kExitInterrupted;
  }

  const JournalKey key{design.design_hash, expanded_hash(design), K, N};
  const std::vector<std::string> header = summary_header(design);
  std::vector<std::string> columns = header;
  columns.emplace_back("wall_time_s");
  const std::size_t outcome_column = 1 + design.factors.size();

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    log << "egress-study: cannot create " << dir.string() << ": " << ec.message() << "\n";
    return kExitInternal;
  }
  const fs::path journal_path = dir / "journal.csv";

  // 2. The journal: continue it (--resume) or start a new one.
  std::vector<char> done(static_cast<std::size_t>(slice.size), 0);
  long resumed = 0;
  OutcomeCounts counts{};
  std::unique_ptr<JournalWriter> journal;
  try {
    if (options.resume && fs::exists(journal_path)) {
      std::uint64_t keep = 0;
      {
        JournalReader reader(journal_path);
        const std::string expected = journal_key_line(key);
        if (reader.key_line() != expected) {
          log << "egress-study: refusing to resume from " << journal_path.string()
              << ": it belongs to another study or shard\n";
          for (const char* name : {"design_hash", "expanded_hash", "shard"}) {
            const std::string was = key_value(reader.key_line(), name);
            const std::string now = key_value(expected, name);
            if (was != now) log << "  " << name << ": journal " << was << ", now " << now << "\n";
          }
          return kExitInvalid;
        }
        if (reader.columns() != columns) {
          log << "egress-study: refusing to resume from " << journal_path.string()
              << ": its columns differ from this design's\n";
          return kExitInvalid;
        }
        std::vector<std::string> f;
        while (reader.next(f)) {
          long id = -1;
          const long pos = parse_long(f[0], id) ? slice.position(id) : -1;
          if (pos < 0) {
            log << "egress-study: refusing to resume: " << journal_path.string()
                << " has run id '" << f[0] << "', not one of this shard\n";
            return kExitInvalid;
          }
          if (done[static_cast<std::size_t>(pos)]) continue;
          done[static_cast<std::size_t>(pos)] = 1;
          ++resumed;
          const int k = outcome_index(f[outcome_column]);
          if (k >= 0) ++counts[static_cast<std::size_t>(k)];
        }
        if (reader.torn()) log << "egress-study: dropping a torn last record of the journal\n";
        keep = reader.complete_end();
      }
      journal = std::make_unique<JournalWriter>(journal_path, keep);
      log << "egress-study: resuming: " << resumed << " of " << slice.size
          << " runs already done\n";
    } else {
      if (options.resume) {
        log << "egress-study: no journal in " << dir_text(dir) << ": starting from the first run\n";
      } else if (fs::exists(journal_path)) {
        log << "egress-study: starting over in " << dir_text(dir)
            << " (the previous journal is replaced; --resume continues it)\n";
      }
      for (const char* stale : {"summary.csv", "summary.partial.csv", "timings.csv",
                                "timings.partial.csv", "manifest.json"}) {
        remove_quietly(dir / stale);
      }
      journal = std::make_unique<JournalWriter>(journal_path, key, columns);
    }
  } catch (const std::exception& e) {
    log << "egress-study: " << e.what() << "\n";
    return options.resume ? kExitInvalid : kExitInternal;
  }

  // 3. Run the remaining runs of the shard.
  log << "egress-study: running " << (slice.size - resumed) << " runs on " << threads
      << (threads == 1 ? " thread" : " threads") << "; outputs in " << dir_text(dir) << "\n";
  const Progress::Mode mode = options.quiet ? Progress::Mode::quiet
                              : (&log == &std::cerr && isatty(2) == 1) ? Progress::Mode::live
                                                                       : Progress::Mode::periodic;
  Progress progress(log, mode, slice.size, resumed);
  long session_done = 0;
  std::string journal_error;
  long history_failures = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < slice.size; ++i) {
    if (stop_requested() || done[static_cast<std::size_t>(i)]) continue;
    Row row = execute_run(design, slice.id(i), options.histories, dir);
    row.fields.push_back(wall_text(row.wall_time_s));
#pragma omp critical(egress_study_journal)
    {
      try {
        journal->write(row.fields);
        done[static_cast<std::size_t>(i)] = 1;
        const int k = outcome_index(row.fields[outcome_column]);
        if (k >= 0) ++counts[static_cast<std::size_t>(k)];
        progress.update(counts);
        ++session_done;
        if (options.stop_after > 0 && session_done >= options.stop_after) request_stop();
      } catch (const std::exception& e) {
        if (journal_error.empty()) journal_error = e.what();
        request_stop();
      }
      if (!row.history_error.empty()) {
        if (history_failures++ == 0) {
          log << "\negress-study: run " << row.fields[0] << ": " << row.history_error << "\n";
        }
      }
    }
  }
  journal.reset();
  progress.finish(counts);
  const long done_count = resumed + session_done;
  const bool complete = done_count == slice.size;

  // 4. summary.csv (or summary.partial.csv) from the journal, in run_id order.
  const bool maps_possible = design.kind == DesignKind::full_factorial || design.kind == DesignKind::list;
  std::vector<MapSpec> specs = map_specs(design);
  const bool write_map_files = complete && maps_possible && N == 1;
  OutcomeCounts row_counts{};
  std::vector<std::string> map_files;
  try {
    RowSink sink(dir, header, write_map_files ? specs : std::vector<MapSpec>{}, complete);
    rows_from_journal(journal_path, slice, sink);
    sink.commit();
    row_counts = sink.counts();
    if (complete) {
      remove_quietly(dir / "summary.partial.csv");
      remove_quietly(dir / "timings.partial.csv");
    } else {
      remove_quietly(dir / "summary.csv");
      remove_quietly(dir / "timings.csv");
    }
    if (write_map_files) {
      map_files = write_maps(dir, sink.maps(), log);
    } else if (complete && !specs.empty()) {
      log << "egress-study: go/no-go maps "
          << (maps_possible ? "are written by egress-study merge for a sharded study"
                            : "are skipped: an lhs/sobol design has no levels to pivot on")
          << "\n";
    }
  } catch (const std::exception& e) {
    log << "egress-study: " << e.what() << "\n";
    return kExitInternal;
  }

  // 5. manifest.json.
  ordered_json m;
  m["tool"] = "egress-study";
  m["version"] = kVersion;
  m["git_commit"] = kGitCommit;
  m["design_name"] = design.name;
  m["design_file"] = design.file.generic_string();
  m["design_kind"] = kind_name(design.kind);
  m["design_hash"] = key.design_hash;
  m["expanded_hash"] = key.expanded_hash;
  if (design.kind == DesignKind::lhs || design.kind == DesignKind::sobol) m["seed"] = design.seed;
  m["design_runs"] = total;
  m["shard"] = {{"index", K}, {"count", N}};
  m["threads"] = threads;
  m["histories"] = histories_name(options.histories);
  m["start_time_utc"] = start_time;
  m["end_time_utc"] = utc_now();
  m["wall_time_s"] = std::round(seconds_since(t0) * 1e3) / 1e3;
  m["runs_total"] = slice.size;
  m["runs_done"] = done_count;
  m["runs_resumed"] = resumed;
  m["complete"] = complete;
  m["counts_by_outcome"] = counts_json(row_counts);
  m["factor_columns"] = ordered_json::array();
  for (std::size_t i = 0; i < design.factors.size(); ++i) m["factor_columns"].push_back(header[1 + i]);
  m["maps"] = ordered_json::array();
  if (maps_possible) {
    for (const MapSpec& s : specs) m["maps"].push_back({{"a", s.column_a}, {"b", s.column_b}});
  }
  m["map_files"] = map_files;
  if (history_failures > 0) m["history_write_failures"] = history_failures;
  try {
    write_atomically(dir / "manifest.json", m.dump(2) + "\n");
  } catch (const std::exception& e) {
    log << "egress-study: " << e.what() << "\n";
    return kExitInternal;
  }

  if (!journal_error.empty()) {
    log << "egress-study: the journal could not be written: " << journal_error << "\n";
    return kExitInternal;
  }
  if (!complete) {
    log << "egress-study: interrupted: " << done_count << " of " << slice.size
        << " runs done (kept in " << journal_path.generic_string()
        << "); continue with --resume\n";
    log << "egress-study: partial results in " << dir_text(dir) << "summary.partial.csv\n";
    return kExitInterrupted;
  }
  if (history_failures > 0) {
    log << "egress-study: per-run outputs of " << history_failures << " runs could not be written\n";
  }
  log << "egress-study: " << done_count << " runs: " << format_counts(row_counts) << "\n";
  log << "Results: " << dir_text(dir) << " (summary.csv, manifest.json"
      << (map_files.empty() ? "" : ", maps/") << ")\n";
  log << "Report: egress-report " << dir_text(dir) << "\n";
  return history_failures > 0 ? kExitInternal : kExitOk;
}

// -----------------------------------------------------------------------------------------------

namespace {

/// One shard's summary.csv and timings.csv, read in lockstep.
struct ShardStream {
  fs::path dir;
  std::ifstream summary_in, timings_in;
  std::unique_ptr<CsvReader> summary, timings;
  std::vector<std::string> row, timing;
  long id = -1;
  bool has = false;

  void advance() {
    has = summary->next(row);
    if (!has) {
      if (summary->torn()) throw std::runtime_error(dir.string() + "/summary.csv: torn last record");
      return;
    }
    if (!parse_long(row.at(0), id)) {
      throw std::runtime_error(dir.string() + "/summary.csv: run id '" + row[0] + "' is not an integer");
    }
    if (!timings->next(timing) || timing.size() != 2 || timing[0] != row[0]) {
      throw std::runtime_error(dir.string() + "/timings.csv does not match summary.csv at run " + row[0]);
    }
  }
};

ordered_json read_manifest(const fs::path& dir) {
  const fs::path p = dir / "manifest.json";
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot open (not a study output folder?)");
  try {
    return ordered_json::parse(in);
  } catch (const std::exception& e) {
    throw std::runtime_error(p.string() + ": " + e.what());
  }
}

}  // namespace

int merge_shards(const std::vector<fs::path>& shards, const fs::path& out, std::ostream& log) {
  const Clock::time_point t0 = Clock::now();
  const std::string start_time = utc_now();
  if (shards.empty()) {
    log << "egress-study merge: no shard folders given\n";
    return kExitInvalid;
  }
  try {
    std::vector<ordered_json> manifests;
    for (const fs::path& d : shards) manifests.push_back(read_manifest(d));
    const ordered_json& first = manifests.front();
    for (std::size_t i = 0; i < shards.size(); ++i) {
      const ordered_json& m = manifests[i];
      for (const char* k : {"design_hash", "expanded_hash", "design_runs"}) {
        if (m.value(k, ordered_json()) != first.value(k, ordered_json())) {
          log << "egress-study merge: " << shards[i].string() << " comes from another design than "
              << shards[0].string() << " (" << k << " " << m.value(k, ordered_json()).dump()
              << " vs " << first.value(k, ordered_json()).dump() << ")\n";
          return kExitInvalid;
        }
      }
      if (!m.value("complete", false)) {
        log << "egress-study merge: " << shards[i].string()
            << " is an incomplete shard: finish it with --resume first\n";
        return kExitInvalid;
      }
    }
    const long total = first.at("design_runs").get<long>();

    std::vector<std::unique_ptr<ShardStream>> streams;
    std::vector<std::string> header;
    for (const fs::path& d : shards) {
      auto s = std::make_unique<ShardStream>();
      s->dir = d;
      s->summary_in.open(d / "summary.csv", std::ios::binary);
      s->timings_in.open(d / "timings.csv", std::ios::binary);
      if (!s->summary_in || !s->timings_in) {
        log << "egress-study merge: " << d.string() << " has no summary.csv and timings.csv\n";
        return kExitInvalid;
      }
      s->summary = std::make_unique<CsvReader>(s->summary_in);
      s->timings = std::make_unique<CsvReader>(s->timings_in);
      std::vector<std::string> h, th;
      if (!s->summary->next(h) || !s->timings->next(th)) {
        log << "egress-study merge: " << d.string() << ": empty summary.csv or timings.csv\n";
        return kExitInvalid;
      }
      if (header.empty()) header = h;
      if (h != header) {
        log << "egress-study merge: " << d.string() << "/summary.csv has other columns than "
            << shards[0].string() << "/summary.csv\n";
        return kExitInvalid;
      }
      s->advance();
      streams.push_back(std::move(s));
    }

    std::vector<MapSpec> specs;
    for (const auto& mj : first.value("maps", ordered_json::array())) {
      MapSpec s;
      s.column_a = mj.at("a").get<std::string>();
      s.column_b = mj.at("b").get<std::string>();
      s.index_a = static_cast<int>(std::find(header.begin(), header.end(), s.column_a) - header.begin());
      s.index_b = static_cast<int>(std::find(header.begin(), header.end(), s.column_b) - header.begin());
      if (s.index_a >= static_cast<int>(header.size()) || s.index_b >= static_cast<int>(header.size())) {
        throw std::runtime_error("map columns " + s.column_a + ", " + s.column_b + " not in summary.csv");
      }
      specs.push_back(s);
    }

    fs::create_directories(out);
    std::vector<std::string> map_files;
    OutcomeCounts counts{};
    {
      RowSink sink(out, header, specs, true);
      long expected = 0;
      for (;;) {
        ShardStream* best = nullptr;
        for (auto& s : streams) {
          if (s->has && (best == nullptr || s->id < best->id)) best = s.get();
        }
        if (best == nullptr) break;
        if (best->id != expected) {
          log << "egress-study merge: run " << (best->id < expected ? best->id : expected)
              << (best->id < expected ? " appears more than once" : " is missing")
              << " in the shards given\n";
          return kExitInvalid;
        }
        sink.add(best->row, best->timing[1]);
        ++expected;
        best->advance();
      }
      if (expected != total) {
        log << "egress-study merge: run " << expected << " is missing in the shards given ("
            << expected << " of " << total << " runs)\n";
        return kExitInvalid;
      }
      sink.commit();
      counts = sink.counts();
      map_files = write_maps(out, sink.maps(), log);
    }

    ordered_json m;
    m["tool"] = "egress-study merge";
    m["version"] = kVersion;
    m["git_commit"] = kGitCommit;
    for (const char* k : {"design_name", "design_file", "design_kind", "design_hash",
                          "expanded_hash", "seed", "design_runs"}) {
      if (first.contains(k)) m[k] = first[k];
    }
    m["start_time_utc"] = start_time;
    m["end_time_utc"] = utc_now();
    m["wall_time_s"] = std::round(seconds_since(t0) * 1e3) / 1e3;
    m["runs_total"] = total;
    m["runs_done"] = total;
    m["complete"] = true;
    m["counts_by_outcome"] = counts_json(counts);
    m["factor_columns"] = first.value("factor_columns", ordered_json::array());
    m["maps"] = first.value("maps", ordered_json::array());
    m["map_files"] = map_files;
    m["shards"] = ordered_json::array();
    for (std::size_t i = 0; i < shards.size(); ++i) {
      const ordered_json& s = manifests[i];
      ordered_json e;
      e["dir"] = shards[i].generic_string();
      for (const char* k : {"shard", "threads", "start_time_utc", "end_time_utc", "wall_time_s",
                            "git_commit"}) {
        if (s.contains(k)) e[k] = s[k];
      }
      m["shards"].push_back(e);
    }
    write_atomically(out / "manifest.json", m.dump(2) + "\n");
    log << "egress-study merge: " << shards.size() << " shards, " << total
        << " runs: " << format_counts(counts) << "\n";
    log << "Results: " << dir_text(out) << " (summary.csv, manifest.json"
        << (map_files.empty() ? "" : ", maps/") << ")\n";
    log << "Report: egress-report " << dir_text(out) << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    log << "egress-study merge: " << e.what() << "\n";
    return kExitInvalid;
  }
}

}  // namespace egress::study
