// Running a design (see egress/study/runner.hpp; docs/study.md, "Running").
//
// Determinism: a row is a function of its run only (expand_run, parse_run, simulate, format);
// runs go through the one batch runner (batch.hpp), whose serialised `done` is the only place
// that touches the journal, the done flags and the counters. summary.csv is always written
// from the journal, reordered to run_id order, so that an uninterrupted, a resumed and a
// sharded-then-merged study write the same bytes. A limit search (limit_schedule.cpp) runs in
// rounds through the same path; its next round is a function of the outcomes so far only.
#include "egress/study/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <ostream>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/batch.hpp"
#include "egress/version.hpp"
#include "rows.hpp"
#include "study/journal.hpp"
#include "study/support.hpp"
#include "study_state.hpp"

namespace egress::study {

const std::vector<std::string> kResultColumns = {"outcome",
                                                 "reason",
                                                 "egress_time_s",
                                                 "end_time_s",
                                                 "final_x_m",
                                                 "max_pitch_deg",
                                                 "min_pitch_deg",
                                                 "max_slip",
                                                 "max_sinkage_m",
                                                 "max_engine_rpm",
                                                 "gear_changes",
                                                 "steps",
                                                 "rejected_steps",
                                                 "derivative_evaluations",
                                                 "goal_x_m",
                                                 "first_contact_time_s",
                                                 "min_gear",
                                                 "max_gear",
                                                 "min_climb_speed_m_s"};

namespace detail {

using nlohmann::json;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

/// The factor columns of a run (empty if its levels cannot be computed).
std::vector<std::string> level_fields(const Design& design, long run_id) {
  std::vector<std::string> fields{std::to_string(run_id)};
  try {
    for (const json& v : run_levels(design, run_id)) fields.push_back(value_text(v));
  } catch (const std::exception&) {
    fields.resize(1);
  }
  fields.resize(1 + design.factors.size());
  return fields;
}

}  // namespace

Row execute_run(const Design& design, long run_id, Histories histories, const fs::path& dir) {
  const Clock::time_point t0 = Clock::now();
  Row row;
  row.fields = level_fields(design, run_id);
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
  row.wall_time_s = seconds_since(t0);
  return row;
}

Row error_row(const Design& design, long run_id, const std::string& message) {
  Row row;
  row.fields = level_fields(design, run_id);
  const std::size_t base = row.fields.size();
  row.fields.push_back(to_string(Outcome::numerical_failure));
  row.fields.resize(base + kResultColumns.size());
  row.fields.push_back(message);
  return row;
}

bool StudyState::validate(const std::vector<long>& ids) {
  std::vector<std::pair<long, std::string>> invalid;
  run_batch<bool>(
      static_cast<long>(ids.size()), BatchOptions{threads, 64, nullptr},
      [&](long i) {
        (void)io::parse_run(expand_run(design, ids[static_cast<std::size_t>(i)]));
        return true;
      },
      [&](long i, bool*, const std::string* error) {
        if (error != nullptr) invalid.emplace_back(ids[static_cast<std::size_t>(i)], *error);
      });
  if (invalid.empty()) return true;
  std::sort(invalid.begin(), invalid.end());
  log << "egress-study: " << invalid.size() << " of " << ids.size()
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

void StudyState::record(const std::vector<std::string>& fields) {
  long id = -1;
  parse_long(fields[0], id);
  const std::string& outcome = fields[outcome_column];
  const int k = outcome_index(outcome);
  if (k >= 0) ++counts[static_cast<std::size_t>(k)];
  schedule->record(id, outcome);
}

void StudyState::run_ids(const std::vector<long>& ids) {
  BatchOptions batch{threads, 1, [this](long, long) { progress->update(counts); }};
  run_batch<Row>(
      static_cast<long>(ids.size()), batch,
      [&](long i) {
        return execute_run(design, ids[static_cast<std::size_t>(i)], options.histories, dir);
      },
      [&](long i, Row* result, const std::string* error) {
        const long id = ids[static_cast<std::size_t>(i)];
        Row row = result != nullptr ? std::move(*result) : error_row(design, id, *error);
        row.fields.push_back(wall_text(row.wall_time_s));
        try {
          journal->write(row.fields);
          row.fields.pop_back();
          record(row.fields);
          ++session_done;
          if (options.stop_after > 0 && session_done >= options.stop_after) request_stop();
        } catch (const std::exception& e) {
          if (journal_error.empty()) journal_error = e.what();
          request_stop();
        }
        if (!row.history_error.empty() && history_failures++ == 0) {
          log << "\negress-study: run " << row.fields[0] << ": " << row.history_error << "\n";
        }
      });
}

}  // namespace detail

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
  if (!detail::parse_long(text.substr(0, slash), k) ||
      !detail::parse_long(text.substr(slash + 1), n)) {
    return false;
  }
  if (n < 1 || k < 1 || k > n || n > 1000000) return false;
  index = static_cast<int>(k);
  count = static_cast<int>(n);
  return true;
}

StudyStatus run_study(const Design& design, const StudyOptions& options, std::ostream& log) {
  StopSignalGuard signals;
  detail::StudyState s(design, options, log);
  return s.run();
}

}  // namespace egress::study
