// The outputs of egress-optimize (see outputs.hpp): evaluations.csv and journal.csv row by row,
// then best.json, best_driver.json, comparison.csv, manifest.json and the closing log lines.
#include "outputs.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlopt.hpp>
#include <ostream>

#include "egress/io/errors.hpp"
#include "egress/version.hpp"
#include "io/atomic_file.hpp"
#include "io/number.hpp"
#include "space.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace egress::opt::detail {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

/// A number as format_double wrote it (shortest round trip: strtod gives back the same double).
double parse_number(const std::string& text) {
  std::size_t used = 0;
  const double v = std::stod(text, &used);
  if (used != text.size()) throw std::invalid_argument(text);
  return v;
}

std::string number_or_empty(double v) { return std::isfinite(v) ? io::format_double(v) : ""; }
ordered_json number_or_null(double v) {
  return std::isfinite(v) ? ordered_json(v) : ordered_json();
}

/// The journal's first line: this mark, a space and the driver file's hash.
constexpr const char* kJournalMark = "# egress-optimize journal v1";
const std::vector<std::string> kJournalHeader = {"eval_seq",
                                                 "key",
                                                 "scenario",
                                                 "outcome",
                                                 "egress_time_s",
                                                 "progress",
                                                 "min_climb_speed_m_s",
                                                 "gear_changes",
                                                 "min_gear",
                                                 "max_gear",
                                                 "error"};

ordered_json estimate_json(const Estimate& e) {
  return {{"successes", e.successes},
          {"scenarios", e.scenarios},
          {"p", e.p},
          {"lo", e.lo},
          {"hi", e.hi},
          {"population", e.population}};
}

ordered_json evaluation_json(const Evaluation& e, std::size_t n) {
  ordered_json j;
  j["objective"] = e.objective;
  j["success_fraction"] = e.success_fraction;
  j["successes"] = e.successes;
  j["scenarios"] = n;
  j["secondary"] = e.secondary;
  j["mean_egress_time_s"] = number_or_null(e.mean_egress_time_s);
  j["margin_m_s"] = number_or_null(e.margin_m_s);
  j["mean_gear_changes"] = e.mean_gear_changes;
  return j;
}

/// comparison.csv: per training scenario, the baseline's and the best's outcome, time, progress.
std::string comparison_csv(const Problem& p, const Evaluation* base, const Evaluation* best) {
  std::vector<std::string> header = {"scenario_id"};
  for (const study::Factor& f : p.scenario_design.factors) header.push_back(f.column);
  for (const char* c :
       {"weight", "baseline_outcome", "baseline_egress_time_s", "baseline_progress", "best_outcome",
        "best_egress_time_s", "best_progress", "best_min_climb_speed_m_s", "change"}) {
    header.emplace_back(c);
  }
  std::string text = study::csv_line(header);
  const auto cells = [](const Evaluation* e, std::size_t i, std::vector<std::string>& f) {
    if (e == nullptr) {
      f.insert(f.end(), {"", "", ""});
      return;
    }
    const ScenarioResult& r = e->scenarios[i];
    f.push_back(r.error.empty() ? to_string(r.outcome) : "error: " + r.error);
    f.push_back(r.outcome == Outcome::egressed ? io::format_double(r.egress_time_s) : "");
    f.push_back(io::format_double(r.progress));
  };
  for (std::size_t i = 0; i < p.scenarios.size(); ++i) {
    const Scenario& s = p.scenarios[i];
    std::vector<std::string> f = {std::to_string(s.id)};
    for (const json& v : s.levels) f.push_back(study::value_text(v));
    f.push_back(io::format_double(s.weight));
    cells(base, i, f);
    cells(best, i, f);
    f.push_back(best != nullptr && best->scenarios[i].egressed()
                    ? io::format_double(best->scenarios[i].min_climb_speed_m_s)
                    : "");
    std::string change;
    if (base != nullptr && best != nullptr) {
      const bool a = base->scenarios[i].egressed();
      const bool b = best->scenarios[i].egressed();
      change = a == b ? (a ? "both egress" : "both fail") : (b ? "gained" : "lost");
    }
    f.push_back(change);
    text += study::csv_line(f);
  }
  return text;
}

/// The training and validation estimates of one driver (validation = training when the
/// scenario set is the population).
void estimates_into(ordered_json& j, const Problem& p, const Evaluation& train,
                    const Evaluation* valid) {
  const bool population = !p.validation.enabled;
  const Estimate t = estimate(p.scenarios, train, population);
  j["training"] = estimate_json(t);
  if (valid != nullptr) {
    j["validation"] = estimate_json(estimate(p.validation_scenarios, *valid, false));
  } else if (population) {
    j["validation"] = estimate_json(t);
  } else {
    j["validation"] = nullptr;
  }
}

/// best.json: the recommendation, where it came from, its estimates, ties, probes, baseline.
ordered_json best_json(const Problem& p, const SearchSummary& s) {
  ordered_json b;
  b["driver"] = s.best_block;
  b["source"] = s.best_id == 0 ? "baseline (no strategy searched beat it)" : "search";
  b["eval_id"] = s.best_id;
  const ordered_json summary = evaluation_json(*s.best, p.scenarios.size());
  for (const auto& [k, v] : summary.items()) b[k] = v;
  estimates_into(b, p, *s.best, s.best_validation);
  b["scenario_set"] = p.validation.enabled ? "sample (uncertain factors): training and validation "
                                             "samples drawn with different seeds"
                                           : "population (no uncertain factor): the scenarios are "
                                             "every case, the estimate has no sampling error";
  b["tied_count"] = s.tied_count;
  b["simplest"] = s.simplest;
  b["no_effect"] = s.no_effect;
  b["probed"] = s.probed;
  b["not_probed"] = s.not_probed;
  b["baseline"] = evaluation_json(*s.baseline, p.scenarios.size());
  estimates_into(b["baseline"], p, *s.baseline, s.baseline_validation);
  b["baseline"]["driver"] = ordered_json(p.baseline);
  b["gained_successes"] = s.best->successes - s.baseline->successes;
  ordered_json validated = ordered_json::array();
  for (const Validated& v : s.validated) {
    ordered_json c;
    c["eval_id"] = v.eval_id;
    c["driver"] = v.block;
    estimates_into(c, p, *v.training, v.validation);
    c["margin_m_s"] = number_or_null(v.validation != nullptr ? v.validation->margin_m_s : NAN);
    validated.push_back(c);
  }
  b["validated"] = validated;
  b["complete"] = s.complete;
  return b;
}

ordered_json combinations_json(const SearchSummary& s) {
  ordered_json a = ordered_json::array();
  for (const ComboReport& c : s.combinations) {
    ordered_json j;
    j["gears"] = gears_text(c.gears);
    j["budget_share"] = c.share;
    j["evaluations"] = c.simulated;
    j["global"] = c.global.text();
    j["local"] = c.local.text();
    if (c.best != nullptr) {
      j["best_eval_id"] = c.best_id;
      j["best_successes"] = c.best->successes;
      j["best_success_fraction"] = c.best->success_fraction;
      j["best_margin_m_s"] = number_or_null(c.best->margin_m_s);
      j["best_driver"] = c.best_block;
    }
    a.push_back(j);
  }
  return a;
}

/// manifest.json: inputs and their hashes, the algorithm, the counts, times and rates.
ordered_json manifest_json(const Problem& p, const SearchSummary& s) {
  const double wall = s.wall_time_s;
  ordered_json m;
  m["tool"] = "egress-optimize";
  m["version"] = kVersion;
  m["git_commit"] = kGitCommit;
  m["command_line"] = s.command_line;
  m["driver_file"] = p.file.lexically_normal().generic_string();
  m["driver_file_hash"] = p.file_hash;
  m["scenario_design_hash"] = p.scenario_design.design_hash;
  m["scenario_expanded_hash"] = study::expanded_hash(p.scenario_design);
  m["scenarios"] = p.scenarios.size();
  m["validation_scenarios"] = p.validation_scenarios.size();
  if (p.validation.enabled) {
    m["validation"] = {{"replicates", p.validation.replicates},
                       {"seed", p.validation.seed},
                       {"candidates", p.validation.candidates}};
  }
  m["baseline"] = p.baseline_label;
  m["algorithm"] = {{"global", s.scan ? "scan" : to_string(p.algorithm.global)},
                    {"local", to_string(s.scan ? LocalMethod::none : p.algorithm.local)},
                    {"max_evaluations", s.budget},
                    {"global_fraction", p.algorithm.global_fraction},
                    {"xtol_rel", p.algorithm.xtol_rel},
                    {"seed", p.algorithm.seed},
                    {"secondary_weight", p.ranking.secondary_weight}};
  m["ranking"] = {{"tie_tolerance", p.ranking.tie_tolerance},
                  {"margin_tolerance_m_s", p.ranking.margin_tolerance_m_s},
                  {"time_tolerance_s", p.ranking.time_tolerance_s}};
  m["nlopt_version"] = std::to_string(nlopt::version_major()) + "." +
                       std::to_string(nlopt::version_minor()) + "." +
                       std::to_string(nlopt::version_bugfix());
  m["gear_combinations"] = combinations_json(s);
  m["evaluations"] = {{"calls", s.calls},
                      {"simulated", s.simulated},
                      {"search_simulated", s.search_simulated},
                      {"validation_simulated", s.validation_simulated},
                      {"probe_simulated", s.probe_simulated},
                      {"cached", s.cached},
                      {"collapsed_ranges", s.collapsed},
                      {"infeasible", s.infeasible},
                      {"replayed_from_journal", s.replayed},
                      {"validation", s.validation_evaluations},
                      {"probes", s.probe_evaluations}};
  m["warnings"] = s.warnings;
  m["scenario_runs"] = s.scenario_runs;
  m["threads"] = s.threads;
  m["start_time_utc"] = s.start_time_utc;
  m["end_time_utc"] = study::utc_now();
  m["complete"] = s.complete;
  m["wall_time_s"] = wall;
  m["time_in_runs_s"] = s.time_in_runs_s;
  m["optimiser_overhead_fraction"] = wall > 0 ? (wall - s.time_in_runs_s) / wall : 0.0;
  m["evaluations_per_s"] = wall > 0 ? static_cast<double>(s.simulated) / wall : 0.0;
  m["scenario_runs_per_s"] = wall > 0 ? static_cast<double>(s.scenario_runs) / wall : 0.0;
  return m;
}

std::vector<std::string> eval_header(const Problem& p) {
  std::vector<std::string> h = {"eval_id",     "phase",        "status",     "sample",
                                "lowest_gear", "highest_gear", "start_gear", "hold_gear"};
  for (const std::string& c : value_columns(p)) h.push_back(c);
  for (const char* c :
       {"objective", "success_fraction", "successes", "scenarios", "p_lo", "p_hi", "margin_m_s",
        "mean_egress_time_s", "mean_gear_changes", "max_gear", "best_objective", "constraint"})
    h.emplace_back(c);
  return h;
}

}  // namespace

EvaluationsCsv::EvaluationsCsv(fs::path file, const Problem& p)
    : file_(std::move(file)), p_(p), out_(file_, std::ios::binary | std::ios::trunc) {
  if (!out_) {
    throw io::OutputError(file_.string(),
                          std::string("cannot create the file: ") + std::strerror(errno));
  }
  out_ << study::csv_line(eval_header(p));
}

void EvaluationsCsv::write(const EvalRecord& rec, const Evaluation* best) {
  const GearCombination& g = rec.strategy.gears;
  std::vector<std::string> f = {std::to_string(rec.id),        to_string(rec.phase),
                                to_string(rec.status),         to_string(rec.sample),
                                std::to_string(g.lowest_gear), std::to_string(g.highest_gear),
                                std::to_string(g.start_gear),  std::to_string(g.hold_gear)};
  for (const std::string& c : value_cells(p_, rec.strategy)) f.push_back(c);
  const bool has = rec.status != EvalStatus::interrupted;
  f.push_back(has ? io::format_double(rec.objective) : "");
  if (rec.eval != nullptr) {
    const std::vector<Scenario>& set =
        rec.sample == Sample::validation ? p_.validation_scenarios : p_.scenarios;
    const Estimate e = estimate(set, *rec.eval, !p_.validation.enabled);
    f.push_back(io::format_double(rec.eval->success_fraction));
    f.push_back(std::to_string(rec.eval->successes));
    f.push_back(std::to_string(set.size()));
    f.push_back(io::format_double(e.lo));
    f.push_back(io::format_double(e.hi));
    f.push_back(number_or_empty(rec.eval->margin_m_s));
    f.push_back(number_or_empty(rec.eval->mean_egress_time_s));
    f.push_back(io::format_double(rec.eval->mean_gear_changes));
    f.push_back(std::to_string(rec.eval->max_gear));
  } else {
    f.insert(f.end(), {"", "", "", "", "", "", "", "", ""});
  }
  f.push_back(best != nullptr ? io::format_double(best->objective) : "");
  f.push_back(rec.rule);
  out_ << study::csv_line(f);
  out_.flush();
}

void EvaluationsCsv::close() {
  out_.close();
  if (!out_) throw io::OutputError(file_.string(), "write failed (disk full?)");
}

// ---- journal

Journal::Journal(fs::path file, bool resume, const std::string& identity)
    : file_(std::move(file)), first_line_(std::string(kJournalMark) + " " + identity) {
  if (resume && fs::exists(file_)) {
    std::ifstream in(file_, std::ios::binary);
    std::string line;
    std::getline(in, line);
    if (line != first_line_) {
      const bool ours = line.rfind(kJournalMark, 0) == 0;
      throw io::InputError(
          {{file_.generic_string(), "", "line 1",
            ours ? "--resume: the journal is of another search (another driver-search file, "
                   "budget or --scan): run without --resume, or with another --out"
                 : "--resume: not an egress-optimize journal"}});
    }
    study::CsvReader reader(in);
    std::vector<std::string> f;
    bool header = true;
    std::map<long, Entry> read;
    while (reader.next(f)) {
      if (header) {
        if (f != kJournalHeader) {
          throw io::InputError({{file_.generic_string(), "", "line 1",
                                 "not an egress-optimize journal (its header differs)"}});
        }
        header = false;
        continue;
      }
      if (f.size() != kJournalHeader.size()) break;  // torn: stop at the last whole row
      try {
        const long seq = std::stol(f[0]);
        Entry& e = read[seq];
        e.key = f[1];
        ScenarioResult r;
        r.outcome = Outcome::numerical_failure;
        for (int o = 0; o <= static_cast<int>(Outcome::numerical_failure); ++o)
          if (f[3] == to_string(static_cast<Outcome>(o))) r.outcome = static_cast<Outcome>(o);
        r.egress_time_s = f[4].empty() ? 0.0 : parse_number(f[4]);
        r.progress = parse_number(f[5]);
        r.min_climb_speed_m_s = parse_number(f[6]);
        r.gear_changes = std::stoi(f[7]);
        r.min_gear = std::stoi(f[8]);
        r.max_gear = std::stoi(f[9]);
        r.error = f[10];
        e.rows.push_back(std::move(r));
      } catch (const std::exception&) {
        break;
      }
    }
    entries_ = std::move(read);
  }
}

void Journal::open() {
  out_.open(file_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw io::OutputError(file_.string(),
                          std::string("cannot create the file: ") + std::strerror(errno));
  }
  out_ << first_line_ << "\n" << study::csv_line(kJournalHeader);
  // The file starts anew: lookup writes each evaluation back as the search replays it, so a
  // resumed journal holds the same rows in the same order as an uninterrupted one (an
  // evaluation torn by the interruption has too few rows: it is run again).
  out_.flush();
}

bool Journal::lookup(long seq, const std::string& key, std::size_t n, Evaluation& out) {
  const auto it = entries_.find(seq);
  if (it == entries_.end() || it->second.rows.size() != n) return false;
  if (it->second.key != study::fnv1a_hex(key)) {
    throw io::InputError({{file_.generic_string(), "", "evaluation " + std::to_string(seq),
                           "--resume: the journal records another evaluation here (another "
                           "driver-search file or version); run without --resume"}});
  }
  out.scenarios = it->second.rows;
  append(seq, key, out);
  return true;
}

void Journal::append(long seq, const std::string& key, const Evaluation& e) {
  const std::string k = study::fnv1a_hex(key);
  std::string text;
  for (std::size_t i = 0; i < e.scenarios.size(); ++i) {
    const ScenarioResult& r = e.scenarios[i];
    study::append_record(text,
                         {std::to_string(seq), k, std::to_string(i), to_string(r.outcome),
                          r.outcome == Outcome::egressed ? io::format_double(r.egress_time_s) : "",
                          io::format_double(r.progress), io::format_double(r.min_climb_speed_m_s),
                          std::to_string(r.gear_changes), std::to_string(r.min_gear),
                          std::to_string(r.max_gear), r.error});
  }
  out_ << text;
  out_.flush();
  if (!out_) throw io::OutputError(file_.string(), "write failed (disk full?)");
}

void Journal::close() {
  out_.close();
  if (!out_) throw io::OutputError(file_.string(), "write failed (disk full?)");
}

// ---- the rest

void prepare_folder(const fs::path& dir, bool resume) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::OutputError(dir.string(), "cannot create the folder: " + ec.message());
  for (const char* f : {"best.json", "best_driver.json", "comparison.csv", "manifest.json"}) {
    fs::remove(dir / f, ec);
  }
  if (!resume) fs::remove(dir / "journal.csv", ec);
}

void write_outputs(const fs::path& dir, const Problem& p, const SearchSummary& s) {
  if (s.best != nullptr && s.baseline != nullptr) {
    io::write_atomically(dir / "best.json", best_json(p, s).dump(2) + "\n");
    io::write_atomically(dir / "best_driver.json", s.best_block.dump(2) + "\n");
  }
  io::write_atomically(dir / "comparison.csv", comparison_csv(p, s.baseline, s.best));
  io::write_atomically(dir / "manifest.json", manifest_json(p, s).dump(2) + "\n");
}

void log_summary(std::ostream& log, std::ostream& info, const fs::path& dir, const Problem& p,
                 const SearchSummary& s) {
  const auto interval = [](const Estimate& e) {
    char buf[120];
    if (e.population) {
      std::snprintf(buf, sizeof buf, "%ld/%ld (population)", e.successes, e.scenarios);
    } else {
      std::snprintf(buf, sizeof buf, "%ld/%ld, p %.3f [%.3f, %.3f]", e.successes, e.scenarios, e.p,
                    e.lo, e.hi);
    }
    return std::string(buf);
  };
  for (const std::string& w : s.warnings) log << "warning: " << w << "\n";
  if (s.best != nullptr && s.baseline != nullptr) {
    const bool pop = !p.validation.enabled;
    info << "best: " << s.best_block.value("name", "") << "\n  training "
         << interval(estimate(p.scenarios, *s.best, pop));
    if (s.best_validation != nullptr)
      info << "; validation "
           << interval(estimate(p.validation_scenarios, *s.best_validation, false));
    info << "\n  baseline: training " << interval(estimate(p.scenarios, *s.baseline, pop));
    if (s.baseline_validation != nullptr)
      info << "; validation "
           << interval(estimate(p.validation_scenarios, *s.baseline_validation, false));
    info << "\n  " << s.tied_count << " evaluated points tie with it on training";
    if (!s.simplest.is_null()) info << "; simplest: " << s.simplest.value("name", "");
    info << "\n";
    if (!s.no_effect.empty()) {
      info << "  no effect around it:";
      for (const std::string& n : s.no_effect) info << " " << n;
      info << "\n";
    }
  }
  const double wall = s.wall_time_s;
  char perf[260];
  std::snprintf(perf, sizeof perf,
                "%ld calls (%ld simulated, %ld cached of which %ld range replays, %ld infeasible, "
                "%ld from the journal), %ld runs in %.1f s: %.1f runs/s, optimiser overhead "
                "%.2f %%\n",
                s.calls, s.simulated, s.cached, s.collapsed, s.infeasible, s.replayed,
                s.scenario_runs, wall, static_cast<double>(s.scenario_runs) / std::max(wall, 1e-9),
                100.0 * (wall - s.time_in_runs_s) / std::max(wall, 1e-9));
  info << perf;
  if (!s.complete)
    log << "egress-optimize: interrupted; best so far written (resume with --resume)\n";
  info << "Results: " << dir.generic_string() << "/ (best.json, best_driver.json, evaluations.csv, "
       << "journal.csv, comparison.csv, manifest.json)\n";
  info << study::report_line(s.report_program, dir) << "\n";
}

}  // namespace egress::opt::detail
