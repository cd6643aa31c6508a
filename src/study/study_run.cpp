// The steps of one egress-study invocation (study_state.hpp): checks, validation, the journal
// (new or resumed), the runs, summary.csv and the other outputs from the journal, the manifest.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "egress/io/errors.hpp"
#include "egress/study/batch.hpp"
#include "egress/version.hpp"
#include "io/atomic_file.hpp"
#include "study/support.hpp"
#include "study_state.hpp"

namespace egress::study::detail {

using nlohmann::ordered_json;

namespace {

const char* histories_name(Histories h) {
  switch (h) {
    case Histories::none:
      return "none";
    case Histories::failed:
      return "failed";
    case Histories::all:
      return "all";
  }
  return "?";
}

/// Whether a design of this kind draws its runs from a seed (the manifest records it).
bool draws_samples(DesignKind kind) {
  return kind != DesignKind::full_factorial && kind != DesignKind::list &&
         kind != DesignKind::limit;
}

/// Counts the entries of a folder (0 if it cannot be read).
long entries_in(const fs::path& dir) {
  std::error_code ec;
  long n = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) ++n;
  return n;
}

/// Starting a study (not --resume) in a folder that holds an earlier study's outputs (its
/// manifest.json or journal.csv): removes what that study or its report wrote and this one
/// may not write again (maps/, runs/, report.html, figures/ and the result files), so that no
/// stale map, figure or report sits beside the new results. Returns what was removed, as text.
std::vector<std::string> remove_previous_outputs(const fs::path& dir) {
  std::vector<std::string> removed;
  std::error_code ec;
  // Folders and the report only where an earlier study's marks are; the result files always.
  const bool earlier = fs::exists(dir / "manifest.json", ec) || fs::exists(dir / "journal.csv", ec);
  for (const char* folder : {"maps", "runs", "figures"}) {
    if (!earlier) break;
    const fs::path p = dir / folder;
    if (!fs::is_directory(p, ec)) continue;
    const long n = entries_in(p);
    fs::remove_all(p, ec);
    if (ec) throw std::runtime_error("cannot remove " + p.string() + ": " + ec.message());
    removed.push_back(std::string(folder) + "/ (" + std::to_string(n) +
                      (n == 1 ? " entry)" : " entries)"));
  }
  for (const char* file :
       {"report.html", "summary.csv", "summary.partial.csv", "timings.csv", "timings.partial.csv",
        "manifest.json", "limits.csv", "probability.csv", "sensitivity.csv"}) {
    if (!earlier && std::string(file) == "report.html") continue;
    if (fs::exists(dir / file, ec)) {
      fs::remove(dir / file, ec);
      if (ec)
        throw std::runtime_error("cannot remove " + (dir / file).string() + ": " + ec.message());
      removed.emplace_back(file);
    }
  }
  return removed;
}

}  // namespace

std::vector<MapSpec> map_specs(const Design& design) {
  std::vector<MapSpec> specs;
  for (std::size_t m = 0; m < design.maps.size(); ++m) {
    const auto [a, b] = design.maps[m];
    const MapOptions o = m < design.map_options.size() ? design.map_options[m] : MapOptions{};
    const auto factor = [&](int j) -> const Factor& {
      return design.factors.at(static_cast<std::size_t>(j));
    };
    MapSpec s;
    s.column_a = factor(a).column;
    s.column_b = factor(b).column;
    s.index_a = 1 + a;
    s.index_b = 1 + b;
    const int bins = o.bins > 0 ? o.bins : 4;
    if (factor(a).continuous) s.bins_a = bins;
    if (factor(b).continuous) s.bins_b = bins;
    if (o.facet >= 0) {
      s.facet_column = factor(o.facet).column;
      s.facet_index = 1 + o.facet;
    }
    for (const auto& [j, levels] : o.where) s.where.push_back({factor(j).column, 1 + j, levels});
    specs.push_back(s);
  }
  return specs;
}

StudyState::StudyState(const Design& d, const StudyOptions& o, std::ostream& l)
    : design(d),
      options(o),
      log(l),
      info(o.quiet ? null_stream() : l),
      t0_(std::chrono::steady_clock::now()),
      start_time_(utc_now()) {}

std::optional<StudyStatus> StudyState::prepare() {
  shard_index = options.shard_index;
  shard_count = options.shard_count;
  const int K = shard_index, N = shard_count;
  if (N < 1 || K < 1 || K > N) {
    log << "egress-study: invalid shard " << K << "/" << N << ": need 1 <= K <= N\n";
    return StudyStatus::refused;
  }
  total = run_count(design);
  schedule = make_schedule(design, total, K, N);
  info << "egress-study: design '" << design.name << "' (" << design.file.generic_string() << "): ";
  schedule->describe(info);
  info << "\n";
  if (total > options.max_runs && !options.force) {
    log << "egress-study: refusing " << total << " runs, more than the limit of "
        << options.max_runs << "; add --force to run them\n";
    return StudyStatus::refused;
  }
  threads = batch_threads(options.threads);
  dir = !options.out.empty() ? options.out
        : N == 1             ? fs::path("results") / design.name
                             : fs::path("results") / design.name /
                       ("shard_" + std::to_string(K) + "_of_" + std::to_string(N));
  key = JournalKey{design.design_hash, expanded_hash(design), K, N};
  header = summary_header(design);
  columns = header;
  columns.emplace_back("wall_time_s");
  outcome_column = 1 + design.factors.size();
  return std::nullopt;
}

bool StudyState::resume_from(const fs::path& path) {
  std::uint64_t keep = 0;
  {
    JournalReader reader(path);
    const std::string expected = journal_key_line(key);
    if (reader.key_line().empty()) {
      log << "egress-study: refusing to resume from " << path.string() << ": "
          << journal_key_path(path).string()
          << ", which says which study the journal belongs to, is missing\n";
      return false;
    }
    if (reader.key_line() != expected) {
      log << "egress-study: refusing to resume from " << path.string()
          << ": it belongs to another study or shard\n";
      for (const char* name : {"design_hash", "expanded_hash", "shard"}) {
        const std::string was = key_value(reader.key_line(), name);
        const std::string now = key_value(expected, name);
        if (was != now) log << "  " << name << ": journal " << was << ", now " << now << "\n";
      }
      return false;
    }
    if (reader.columns() != columns) {
      log << "egress-study: refusing to resume from " << path.string()
          << ": its columns differ from this design's\n";
      return false;
    }
    std::vector<std::string> f;
    while (reader.next(f)) {
      long id = -1;
      if (!parse_long(f[0], id) || schedule->position(id) < 0) {
        log << "egress-study: refusing to resume: " << path.string() << " has run id '" << f[0]
            << "', not one of this shard\n";
        return false;
      }
      if (schedule->is_done(id)) continue;
      f.pop_back();  // wall time
      record(f);
      ++resumed;
    }
    if (reader.torn()) log << "egress-study: dropping a torn last record of the journal\n";
    keep = reader.complete_end();
  }
  journal = std::make_unique<JournalWriter>(path, keep);
  info << "egress-study: resuming: " << resumed << " runs already done\n";
  // The previous invocations' record, for the manifest.
  std::ifstream in(dir / "manifest.json", std::ios::binary);
  if (in) {
    try {
      const ordered_json m = ordered_json::parse(in);
      if (m.contains("invocations")) previous_invocations = m["invocations"];
    } catch (const std::exception&) {
      log << "egress-study: the previous manifest.json is unreadable; its invocations are lost\n";
    }
  }
  return true;
}

std::optional<StudyStatus> StudyState::open_journal() {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::OutputError(dir.string(), "cannot create the folder: " + ec.message());
  journal_path = dir / "journal.csv";
  try {
    if (options.resume && fs::exists(journal_path)) {
      if (!resume_from(journal_path)) return StudyStatus::refused;
      return std::nullopt;
    }
    if (options.resume) {
      info << "egress-study: no journal in " << dir_text(dir) << ": starting from the first run\n";
    } else if (fs::exists(journal_path)) {
      info << "egress-study: starting over in " << dir_text(dir)
           << " (the previous journal is replaced; --resume continues it)\n";
    }
    if (const std::vector<std::string> removed = remove_previous_outputs(dir); !removed.empty()) {
      info << "egress-study: removed the outputs of the earlier study in " << dir_text(dir) << ":";
      for (std::size_t i = 0; i < removed.size(); ++i) info << (i == 0 ? " " : ", ") << removed[i];
      info << "\n";
    }
    journal = std::make_unique<JournalWriter>(journal_path, key, columns);
  } catch (const io::OutputError&) {
    throw;  // the folder cannot be written: main's exit 3
  } catch (const std::exception& e) {
    log << "egress-study: " << e.what() << "\n";
    return options.resume ? StudyStatus::refused : StudyStatus::failed;
  }
  return std::nullopt;
}

void StudyState::rows_from_journal(RowSink& sink) {
  JournalReader reader(journal_path);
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
    const long pos = parse_long(f[0], id) ? schedule->position(id) : -1;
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
  for (auto& [pos, fields] : pending) emit(fields);  // after a gap: in order
}

std::vector<std::string> StudyState::write_outputs(bool complete,
                                                   std::vector<std::string>& analysis_files,
                                                   ordered_json& figures) {
  std::vector<MapSpec> specs = map_specs(design);
  const bool final_outputs = complete && shard_count == 1;
  std::vector<std::unique_ptr<Analysis>> analyses;
  if (final_outputs) {
    analyses = make_analyses(analysis_spec(design), header);
  }
  std::vector<std::string> map_files;
  RowSink sink(dir, header, final_outputs ? specs : std::vector<MapSpec>{}, complete,
               std::move(analyses));
  rows_from_journal(sink);
  sink.commit();
  row_counts = sink.counts();
  row_total = sink.rows();
  if (complete) {
    remove_quietly(dir / "summary.partial.csv");
    remove_quietly(dir / "timings.partial.csv");
  } else {
    remove_quietly(dir / "summary.csv");
    remove_quietly(dir / "timings.csv");
  }
  if (final_outputs) {
    map_files = write_maps(dir, sink.maps(), info);
    analysis_files = write_analyses(dir, sink.analyses(), figures, info);
  } else if (complete && (!specs.empty() || !analysis_spec(design).is_null())) {
    info << "egress-study: go/no-go maps are written by egress-study merge for a sharded study\n";
  }
  return map_files;
}

void StudyState::write_manifest(bool complete, const std::vector<std::string>& map_files,
                                const std::vector<std::string>& analysis_files,
                                const ordered_json& figures) {
  ordered_json m;
  m["tool"] = "egress-study";
  m["version"] = kVersion;
  m["git_commit"] = kGitCommit;
  m["command_line"] = options.command_line;
  m["design_name"] = design.name;
  m["design_file"] = design.file.generic_string();
  m["design_kind"] = kind_name(design.kind);
  m["design_hash"] = key.design_hash;
  m["expanded_hash"] = key.expanded_hash;
  if (draws_samples(design.kind)) m["seed"] = design.seed;
  m["design_runs"] = total;
  m["design"] = design_summary(design);  // what was studied, for the report's design table
  m["shard"] = {{"index", shard_index}, {"count", shard_count}};
  m["threads"] = threads;
  m["histories"] = histories_name(options.histories);
  m["start_time_utc"] = start_time_;
  m["end_time_utc"] = utc_now();
  m["wall_time_s"] = std::round(seconds_since(t0_) * 1e3) / 1e3;
  m["runs_total"] = schedule->runs_total(row_total);
  m["runs_done"] = resumed + session_done;
  m["runs_resumed"] = resumed;
  m["complete"] = complete;
  m["counts_by_outcome"] = counts_json(row_counts);
  m["factor_columns"] = ordered_json::array();
  for (std::size_t i = 0; i < design.factors.size(); ++i)
    m["factor_columns"].push_back(header[1 + i]);
  m["maps"] = ordered_json::array();
  for (const MapSpec& s : map_specs(design)) m["maps"].push_back(s.to_json());
  m["map_files"] = map_files;
  if (const ordered_json a = analysis_spec(design); !a.is_null()) m["analysis"] = a;
  if (!analysis_files.empty()) m["analysis_files"] = analysis_files;
  for (const auto& [k, v] : figures.items()) m[k] = v;
  if (history_failures > 0) m["history_write_failures"] = history_failures;
  ordered_json inv = previous_invocations;
  inv.push_back({{"start_time_utc", start_time_},
                 {"end_time_utc", m["end_time_utc"]},
                 {"wall_time_s", m["wall_time_s"]},
                 {"runs", session_done},
                 {"threads", threads},
                 {"command_line", options.command_line}});
  m["invocations"] = inv;
  double cost = 0.0;
  for (const auto& i : inv) cost += i.value("wall_time_s", 0.0);
  m["wall_time_s_all_invocations"] = std::round(cost * 1e3) / 1e3;
  io::write_atomically(dir / "manifest.json", m.dump(2) + "\n");
}

StudyStatus StudyState::run() {
  if (const std::optional<StudyStatus> end = prepare()) return *end;
  // 1. Validate every run of the shard before running any (a limit search: its scan).
  if (!validate(schedule->validation_ids())) return StudyStatus::refused;
  if (stop_requested()) {
    log << "egress-study: interrupted before the first run\n";
    return StudyStatus::interrupted;
  }
  // 2. The journal: continue it (--resume) or start a new one.
  if (const std::optional<StudyStatus> end = open_journal()) return *end;
  // 3. Run the remaining runs of the shard.
  const Progress::Mode mode = options.quiet                            ? Progress::Mode::quiet
                              : (&log == &std::cerr && isatty(2) == 1) ? Progress::Mode::live
                                                                       : Progress::Mode::periodic;
  info << "egress-study: " << schedule->plan_text() << " on " << threads
       << (threads == 1 ? " thread" : " threads") << "; outputs in " << dir_text(dir) << "\n";
  // The total is the schedule's to set: a limit search learns it round by round.
  progress = std::make_unique<Progress>(log, mode, resumed, resumed);
  const bool complete =
      schedule->run([this](const std::vector<long>& ids) { run_ids(ids); }, *progress);
  journal.reset();
  progress->finish(counts);
  // 4. summary.csv (or summary.partial.csv), maps and analyses from the journal.
  std::vector<std::string> map_files, analysis_files;
  ordered_json figures = ordered_json::object();
  try {
    map_files = write_outputs(complete, analysis_files, figures);
    write_manifest(complete, map_files, analysis_files, figures);
  } catch (const io::OutputError&) {
    throw;  // an output file cannot be written: main's exit 3
  } catch (const std::exception& e) {
    log << "egress-study: " << e.what() << "\n";
    return StudyStatus::failed;
  }
  return finish(complete, map_files);
}

StudyStatus StudyState::finish(bool complete, const std::vector<std::string>& map_files) {
  if (!journal_error.empty())  // the journal cannot be written: main's exit 3
    throw io::OutputError(journal_path.string(),
                          "the journal could not be written: " + journal_error);
  if (!complete) {
    log << "egress-study: interrupted: " << schedule->done_text() << " (kept in "
        << journal_path.generic_string() << "); continue with --resume\n";
    log << "egress-study: partial results in " << dir_text(dir) << "summary.partial.csv\n";
    return StudyStatus::interrupted;
  }
  if (history_failures > 0) {
    log << "egress-study: per-run outputs of " << history_failures
        << " runs could not be written\n";
  }
  info << "egress-study: " << row_total << " runs: " << format_counts(row_counts) << "\n";
  info << "Results: " << dir_text(dir) << " (summary.csv, manifest.json"
       << (map_files.empty() ? "" : ", maps/") << ")\n";
  info << report_line(options.report_program, dir) << "\n";
  return history_failures > 0 ? StudyStatus::failed : StudyStatus::complete;
}

}  // namespace egress::study::detail
