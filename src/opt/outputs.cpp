// The outputs of egress-optimize (see outputs.hpp): evaluations.csv row by row, then
// best.json, best_driver.json, comparison.csv, manifest.json and the closing log lines.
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
#include "io/number.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"

namespace egress::opt::detail {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

const std::vector<std::string> kEvalHeader = {"eval_id",
                                              "phase",
                                              "status",
                                              "lowest_gear",
                                              "highest_gear",
                                              "start_gear",
                                              "upshift_rpm",
                                              "downshift_rpm",
                                              "min_time_in_gear_s",
                                              "objective",
                                              "success_fraction",
                                              "successes",
                                              "mean_egress_time_s",
                                              "best_objective",
                                              "constraint"};

ordered_json evaluation_json(const Evaluation& e, std::size_t n) {
  ordered_json j;
  j["objective"] = e.objective;
  j["success_fraction"] = e.success_fraction;
  j["successes"] = e.successes;
  j["scenarios"] = n;
  j["secondary"] = e.secondary;
  j["mean_egress_time_s"] =
      std::isfinite(e.mean_egress_time_s) ? ordered_json(e.mean_egress_time_s) : ordered_json();
  return j;
}

/// comparison.csv: per scenario, the baseline's and the best's outcome, time and progress.
std::string comparison_csv(const Problem& p, const Evaluation* base, const Evaluation* best) {
  std::vector<std::string> header = {"scenario_id"};
  for (const study::Factor& f : p.scenario_design.factors) header.push_back(f.column);
  for (const char* c : {"weight", "baseline_outcome", "baseline_egress_time_s", "baseline_progress",
                        "best_outcome", "best_egress_time_s", "best_progress", "change"}) {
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
    std::string change;
    if (base != nullptr && best != nullptr) {
      const bool a = base->scenarios[i].outcome == Outcome::egressed;
      const bool b = best->scenarios[i].outcome == Outcome::egressed;
      change = a == b ? (a ? "both egress" : "both fail") : (b ? "gained" : "lost");
    }
    f.push_back(change);
    text += study::csv_line(f);
  }
  return text;
}

/// best.json: the best driver, where it came from, its result and the baseline's.
ordered_json best_json(const Problem& p, const SearchSummary& s) {
  ordered_json b;
  b["driver"] = s.best_block;
  b["source"] = s.best_id == 0 ? "baseline (no strategy searched beat it)" : "search";
  b["eval_id"] = s.best_id;
  const ordered_json summary = evaluation_json(*s.best, p.scenarios.size());
  for (const auto& [k, v] : summary.items()) b[k] = v;
  b["baseline"] = evaluation_json(*s.baseline, p.scenarios.size());
  b["baseline"]["driver"] = ordered_json(p.baseline);
  b["gained_successes"] = s.best->successes - s.baseline->successes;
  b["complete"] = s.complete;
  return b;
}

/// manifest.json: inputs and their hashes, the algorithm, the counts, times and rates.
ordered_json manifest_json(const Problem& p, const SearchSummary& s) {
  const double wall = s.wall_time_s;
  ordered_json m;
  m["tool"] = "egress-optimize";
  m["version"] = kVersion;
  m["git_commit"] = kGitCommit;
  m["driver_file"] = p.file.lexically_normal().generic_string();
  m["driver_file_hash"] = p.file_hash;
  m["scenario_design_hash"] = p.scenario_design.design_hash;
  m["scenario_expanded_hash"] = study::expanded_hash(p.scenario_design);
  m["scenarios"] = p.scenarios.size();
  m["baseline"] = p.baseline_label;
  m["algorithm"] = {{"global", p.algorithm.global},
                    {"local", p.algorithm.local},
                    {"max_evaluations", s.budget},
                    {"global_fraction", p.algorithm.global_fraction},
                    {"xtol_rel", p.algorithm.xtol_rel},
                    {"seed", p.algorithm.seed},
                    {"secondary_weight", p.objective.secondary_weight}};
  m["nlopt_version"] = std::to_string(nlopt::version_major()) + "." +
                       std::to_string(nlopt::version_minor()) + "." +
                       std::to_string(nlopt::version_bugfix());
  m["gear_combinations"] = s.combinations;
  m["evaluations"] = {{"calls", s.calls},
                      {"simulated", s.simulated},
                      {"cached", s.cached},
                      {"infeasible", s.infeasible},
                      {"baseline", 1}};
  m["scenario_runs"] = s.scenario_runs;
  m["threads"] = s.threads;
  m["start_time_utc"] = s.start_time_utc;
  m["end_time_utc"] = study::utc_now();
  m["complete"] = s.complete;
  m["wall_time_s"] = wall;
  m["time_in_runs_s"] = s.time_in_runs_s;
  m["optimiser_overhead_fraction"] = wall > 0 ? (wall - s.time_in_runs_s) / wall : 0.0;
  m["evaluations_per_s"] = wall > 0 ? static_cast<double>(s.simulated + 1) / wall : 0.0;
  m["scenario_runs_per_s"] = wall > 0 ? static_cast<double>(s.scenario_runs) / wall : 0.0;
  if (s.best != nullptr) m["best"] = evaluation_json(*s.best, p.scenarios.size());
  if (s.baseline != nullptr)
    m["baseline_result"] = evaluation_json(*s.baseline, p.scenarios.size());
  return m;
}

}  // namespace

EvaluationsCsv::EvaluationsCsv(fs::path file)
    : file_(std::move(file)), out_(file_, std::ios::binary | std::ios::trunc) {
  if (!out_) {
    throw io::OutputError(file_.string(),
                          std::string("cannot create the file: ") + std::strerror(errno));
  }
  out_ << study::csv_line(kEvalHeader);
}

void EvaluationsCsv::write(const EvalRecord& rec, const Evaluation* best) {
  std::vector<std::string> f;
  f.push_back(std::to_string(rec.id));
  f.push_back(rec.phase);
  f.push_back(rec.status);
  f.push_back(std::to_string(rec.gears.lowest_gear));
  f.push_back(std::to_string(rec.gears.highest_gear));
  f.push_back(std::to_string(rec.gears.start_gear));
  for (double v : rec.values) f.push_back(io::format_double(v));
  const bool has = rec.status != "interrupted";
  f.push_back(has ? io::format_double(rec.objective) : "");
  if (rec.eval != nullptr) {
    f.push_back(io::format_double(rec.eval->success_fraction));
    f.push_back(std::to_string(rec.eval->successes));
    f.push_back(std::isfinite(rec.eval->mean_egress_time_s)
                    ? io::format_double(rec.eval->mean_egress_time_s)
                    : "");
  } else {
    f.insert(f.end(), {"", "", ""});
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

void prepare_folder(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw io::OutputError(dir.string(), "cannot create the folder: " + ec.message());
  for (const char* f : {"best.json", "best_driver.json", "comparison.csv", "manifest.json"}) {
    fs::remove(dir / f, ec);
  }
}

void write_outputs(const fs::path& dir, const Problem& p, const SearchSummary& s) {
  if (s.best != nullptr) {
    study::write_atomically(dir / "best.json", best_json(p, s).dump(2) + "\n");
    study::write_atomically(dir / "best_driver.json", s.best_block.dump(2) + "\n");
  }
  study::write_atomically(dir / "comparison.csv", comparison_csv(p, s.baseline, s.best));
  study::write_atomically(dir / "manifest.json", manifest_json(p, s).dump(2) + "\n");
}

void log_summary(std::ostream& log, const fs::path& dir, const Problem& p, const SearchSummary& s) {
  if (s.best != nullptr && s.baseline != nullptr) {
    log << "best: " << s.best_block.value("name", "") << "\n  J "
        << io::format_double(s.best->objective) << ", " << s.best->successes << "/"
        << p.scenarios.size() << " egress (baseline " << s.baseline->successes << "/"
        << p.scenarios.size() << ", J " << io::format_double(s.baseline->objective) << ")\n";
  }
  const double wall = s.wall_time_s;
  char perf[200];
  std::snprintf(
      perf, sizeof perf,
      "%ld calls (%ld simulated, %ld cached, %ld infeasible), %ld runs in %.1f s: %.2f eval/s, "
      "%.1f runs/s, optimiser overhead %.2f %%\n",
      s.calls, s.simulated, s.cached, s.infeasible, s.scenario_runs, wall,
      static_cast<double>(s.simulated + 1) / std::max(wall, 1e-9),
      static_cast<double>(s.scenario_runs) / std::max(wall, 1e-9),
      100.0 * (wall - s.time_in_runs_s) / std::max(wall, 1e-9));
  log << perf;
  if (!s.complete) log << "egress-optimize: interrupted; best so far written\n";
  log << "Results: " << dir.generic_string() << "/ (best.json, best_driver.json, evaluations.csv, "
      << "comparison.csv, manifest.json)\n";
  log << "Report: egress-report " << dir.generic_string() << "/\n";
}

}  // namespace egress::opt::detail
