// The report of a study (egress-study's folder): the summary rows (summary.csv, or what an
// interrupted or running study has finished), then the sections of the figure families: go/no-go
// maps (study_maps.cpp), outcomes and egress times (study_outcomes.cpp), limit, probability and
// sensitivity analyses and binned maps (analysis_*.cpp, study_binned_maps.cpp), provenance.
#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

/// summary.csv, else summary.partial.csv (interrupted), else journal.csv (running or killed;
/// sorted by run id), with a note for each of the latter.
Table read_summary(const fs::path& dir, std::vector<std::string>& notes) {
  Table t;
  if (fs::exists(dir / "summary.csv")) {
    t = read_table(dir / "summary.csv");
  } else if (fs::exists(dir / "summary.partial.csv")) {
    t = read_table(dir / "summary.partial.csv");
    notes.push_back("the study was interrupted: summary.partial.csv holds the " +
                    std::to_string(t.rows.size()) +
                    " finished runs (continue with egress-study DESIGN --resume)");
  } else if (fs::exists(dir / "journal.csv")) {
    // A plain CSV file; one of the former layout starts with its key line ("# egress-study ...").
    std::ifstream first_line(dir / "journal.csv");
    std::string line;
    std::getline(first_line, line);
    t = read_table(dir / "journal.csv", line.rfind("# ", 0) == 0 ? 1 : 0);
    notes.push_back("the study is still running or was killed: journal.csv holds " +
                    std::to_string(t.rows.size()) + " finished runs, in completion order");
    // Journal rows are in completion order: sort by run id for the level order.
    const int id = t.col("run_id");
    if (id < 0) throw std::runtime_error("journal.csv has no run_id column");
    std::stable_sort(t.rows.begin(), t.rows.end(), [&](const auto& a, const auto& b) {
      const auto key = [&](const std::vector<std::string>& r) {
        return static_cast<std::size_t>(id) < r.size()
                   ? std::atol(r[static_cast<std::size_t>(id)].c_str())
                   : -1L;
      };
      return key(a) < key(b);
    });
  } else {
    throw std::runtime_error("no summary.csv, summary.partial.csv or journal.csv");
  }
  if (t.torn) notes.push_back("the last row was being written and is left out");
  return t;
}

StudyRows study_rows(const fs::path& dir, const json& manifest, std::vector<std::string>& notes) {
  StudyRows s;
  s.t = read_summary(dir, notes);
  const Table& t = s.t;
  s.c_out = t.col("outcome");
  s.c_time = t.col("egress_time_s");
  s.c_id = t.col("run_id");
  if (s.c_out < 0 || s.c_id < 0)
    throw std::runtime_error("summary has no run_id or outcome column");
  for (int c = s.c_id + 1; c < s.c_out; ++c)
    s.factors.push_back(t.header[static_cast<std::size_t>(c)]);
  if (manifest.contains("runs_total") &&
      manifest.value("runs_total", 0L) != static_cast<long>(t.rows.size())) {
    notes.push_back(std::to_string(t.rows.size()) + " of " + value_text(manifest["runs_total"]) +
                    " runs are in the summary");
  }
  return s;
}

/// A factor's levels, bounds, distribution or limit range in words.
std::string factor_values(const json& f) {
  const auto num = [](const json& v) { return value_text(v); };
  if (f.contains("limit")) {
    const json& l = f["limit"];
    return "limit search from " + num(l["from"]) + " to " + num(l["to"]) + ", tolerance " +
           num(l["tolerance"]);
  }
  if (f.contains("distribution")) {
    const json& d = f["distribution"];
    std::string s = d.value("type", std::string("?"));
    if (d.contains("bounds"))
      return s + " on [" + num(d["bounds"][0]) + ", " + num(d["bounds"][1]) + "]";
    s += ", mean " + num(d["mean"]) + ", sd " + num(d["sd"]);
    if (d.contains("truncate"))
      s += ", truncated to [" + num(d["truncate"][0]) + ", " + num(d["truncate"][1]) + "]";
    return s;
  }
  if (f.contains("bounds"))
    return "uniform on [" + num(f["bounds"][0]) + ", " + num(f["bounds"][1]) + "]";
  std::string s;
  for (const json& v : f.value("levels", json::array()))
    s += (s.empty() ? "" : ", ") + (v.is_string() ? v.get<std::string>() : v.dump());
  const long n = f.value("level_count", 0L);
  if (n > static_cast<long>(f.value("levels", json::array()).size()))
    s += ", ... (" + std::to_string(n) + " levels)";
  return s;
}

/// What was studied (manifest.json's "design"): the design's kind, runs, vehicle, driver, seed
/// and sampling, then each factor with its levels, bounds, distribution or limit range.
std::string design_section(const json& manifest) {
  if (!manifest.is_object() || !manifest.contains("design")) return "";
  const json& d = manifest["design"];
  std::vector<std::pair<std::string, std::string>> kv;
  const auto add = [&](const char* label, const char* key) {
    if (d.contains(key) && !(d[key].is_string() && d[key].get<std::string>().empty()))
      kv.emplace_back(label, value_text(d[key]));
  };
  add("design", "kind");
  // The runs made (a limit search's run count is what it ran, not its run id space).
  if (manifest.contains("runs_total")) {
    kv.emplace_back("runs", value_text(manifest["runs_total"]));
  } else {
    add("runs", "runs");
  }
  add("vehicle", "vehicle");
  add("driver", "driver");
  add("samples per combination", "samples_per_combination");
  add("sampling", "sampling");
  add("scramblings", "scramblings");
  add("base samples N", "n");
  add("output analysed", "output");
  add("seed", "seed");
  std::vector<std::vector<std::string>> rows;
  for (const json& f : d.value("factors", json::array()))
    rows.push_back(
        {f.value("name", std::string()), f.value("path", std::string()), factor_values(f)});
  return "<h2 id=\"design\">What was studied</h2>\n" + kv_table(kv) +
         table_html({"factor", "path", "levels, range or distribution"}, rows);
}

}  // namespace

std::string study_report(const fs::path& dir, const fs::path& figs,
                         std::vector<std::string>& notes) {
  json manifest;
  if (fs::exists(dir / "manifest.json")) {
    manifest = read_json(dir / "manifest.json");
  } else {
    notes.push_back("manifest.json is missing: the study has not finished (no provenance table)");
  }
  const StudyRows s = study_rows(dir, manifest, notes);
  const std::vector<long> counts = outcome_counts(s);
  const std::string maps_html = go_no_go_maps(s, manifest, figs, notes);
  // Outcomes by level and the egress-time histogram mean something over levels that were chosen
  // (a factorial, a list, an uncertain design's combinations), not over a limit search's
  // bisection points or a sensitivity design's Saltelli matrices: there only the counts.
  const bool chosen_levels =
      !fs::exists(dir / "limits.csv") && !fs::exists(dir / "sensitivity.csv");
  const std::string outcomes_html = chosen_levels ? outcomes_by_level(s, counts, figs) : "";
  const std::string times_html = chosen_levels ? egress_times(s, figs) : "";

  // The answer first: for a limit search, an uncertain or a sensitivity design its analysis
  // (limit curves, probability map, index bars), for the other designs the go/no-go maps; then
  // the maps, the outcome counts, the egress times and the provenance.
  const std::string analysis_html = analysis_sections(dir, figs, notes);
  std::string body;
  const bool analysis_first = fs::exists(dir / "limits.csv") ||
                              fs::exists(dir / "probability.csv") ||
                              fs::exists(dir / "sensitivity.csv");
  body += design_section(manifest);
  if (analysis_first) body += analysis_html;
  if (!maps_html.empty()) body += "<h2 id=\"maps\">Go/no-go maps</h2>\n" + maps_html;
  body += "<h2 id=\"outcomes\">Outcomes</h2>\n" + outcome_table(counts);
  if (chosen_levels) {
    body += outcomes_html;
    if (!times_html.empty()) body += "<h2 id=\"egress-times\">Egress times</h2>\n" + times_html;
  } else {
    body +=
        "<p>Outcome counts only: the runs of a limit search (its scan and bisection points) "
        "or of a sensitivity design (its sample matrices) are not levels one reads outcomes "
        "or egress times over.</p>\n";
  }
  if (!analysis_first) body += analysis_html;
  if (manifest.is_object()) body += provenance_section(manifest);
  const std::string name =
      manifest.is_object() ? manifest.value("design_name", folder_name(dir)) : folder_name(dir);
  const long eg = counts[0];
  const std::size_t n = s.t.rows.size();
  return page("Study report: " + name,
              std::to_string(n) + " runs: " + std::to_string(eg) + " egressed (" +
                  fmt(n == 0 ? 0.0 : 100.0 * static_cast<double>(eg) / static_cast<double>(n), 3) +
                  " %)",
              notes, body);
}

}  // namespace egress::report
