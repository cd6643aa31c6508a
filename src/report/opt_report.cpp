// The report of an optimisation (egress-optimize's folder): objective against evaluation with
// the best so far, baseline against best scenario by scenario, the best driver, the manifest.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common.hpp"
#include "egress/report/report.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

std::string best_table(const json& best) {
  std::vector<std::pair<std::string, std::string>> rows;
  rows.emplace_back("best objective J", fmt(best.value("objective", 0.0), 6));
  rows.emplace_back("successes", value_text(best.value("successes", json())) + " of " +
                                     value_text(best.value("scenarios", json())));
  if (best.contains("baseline")) {
    rows.emplace_back("baseline objective J", fmt(best["baseline"].value("objective", 0.0), 6));
    rows.emplace_back("baseline successes",
                      value_text(best["baseline"].value("successes", json())));
  }
  rows.emplace_back("gained successes", value_text(best.value("gained_successes", json())));
  rows.emplace_back("found by", value_text(best.value("source", json())) + ", evaluation " +
                                    value_text(best.value("eval_id", json())));
  if (best.contains("driver")) {
    for (const auto& [k, v] : best["driver"].items()) {
      if (k != "description") rows.emplace_back("best driver " + k, value_text(v));
    }
  }
  return "<h2 id=\"summary\">Best strategy</h2>\n" + kv_table(rows);
}

std::string objective_section(const fs::path& dir, const fs::path& figs,
                              std::vector<std::string>& notes) {
  const Table e = read_table(dir / "evaluations.csv");
  if (e.torn) notes.push_back("evaluations.csv: the last row was being written and is left out");
  const int ci = e.col("eval_id"), cs = e.col("status"), co = e.col("objective"),
            cp = e.col("phase");
  std::vector<double> xs, ys, bx, by, lx, ly;
  double base = std::numeric_limits<double>::quiet_NaN(), run_best = -1e300;
  long infeasible = 0;
  for (std::size_t r = 0; r < e.rows.size(); ++r) {
    const double id = e.num(r, ci), obj = e.num(r, co);
    if (e.cell(r, cp) == "baseline") {
      base = obj;
    }
    if (e.cell(r, cs) == "infeasible") {
      ++infeasible;
      continue;
    }
    if (!std::isfinite(obj)) continue;
    (e.cell(r, cp) == "local" ? lx : xs).push_back(id);
    (e.cell(r, cp) == "local" ? ly : ys).push_back(obj);
    run_best = std::max(run_best, obj);
    bx.push_back(id);
    by.push_back(run_best);
  }
  std::vector<double> all = ys;
  all.insert(all.end(), ly.begin(), ly.end());
  const auto yr = padded(range_of(all), 0.08);
  const auto xr = padded(range_of(bx), 0.02);
  const FigureFiles f = render(
      figs, "objective",
      "Objective J against evaluation: global phase (blue), local polish (orange), best so "
      "far (black), baseline (dashed). " +
          std::to_string(infeasible) + " infeasible points were never simulated and are not shown.",
      1000, 380, [&] {
        panel(0.1, 0.76, 0.15, 0.92, xr.first, xr.second, yr.first, yr.second, "evaluation",
              "objective J [-]", "");
        const auto points = [](const std::vector<double>& x, const std::vector<double>& y, int c) {
          if (x.empty()) return;
          std::vector<PLFLT> px(x.begin(), x.end()), py(y.begin(), y.end());
          plcol0(c);
          use_font(Font::marker);
          plpoin(static_cast<PLINT>(px.size()), px.data(), py.data(), 4);  // circles
          plcol0(kBlack);
        };
        points(xs, ys, kBlue);
        points(lx, ly, kOrange);
        line(bx, by, kBlack, 1.6);
        if (std::isfinite(base)) line({xr.first, xr.second}, {base, base}, kVermillion, 1.2, 2);
        legend(0, "best so far", kBlack, 1);
        legend(1, "baseline", kVermillion, 2);
      });
  return "<h2 id=\"objective\">Search</h2>\n" + figure_html(f, "fig-objective");
}

std::string scenarios_section(const fs::path& dir, const fs::path& figs) {
  const Table c = read_table(dir / "comparison.csv");
  const int bo = c.col("baseline_outcome"), bt = c.col("baseline_egress_time_s"),
            so = c.col("best_outcome"), st = c.col("best_egress_time_s"), id = c.col("scenario_id");
  const std::size_t n = c.rows.size();
  std::vector<double> times;
  for (std::size_t r = 0; r < n; ++r) {
    times.push_back(c.num(r, bt));
    times.push_back(c.num(r, st));
  }
  auto tr = range_of(times);
  const double tmax = std::isfinite(tr.second) ? tr.second * 1.15 : 1.0;
  const FigureFiles f =
      render(figs, "scenarios",
             "Baseline (orange) against best (blue), scenario by scenario: bar height = egress "
             "time; a cross at the top = "
             "did not egress.",
             1000, 380, [&] {
               panel(0.1, 0.76, 0.18, 0.92, -0.5, static_cast<double>(n) - 0.5, 0, tmax,
                     "scenario (category)", "egress time [s]", "", false);
               for (std::size_t r = 0; r < n; ++r) {
                 const double x = static_cast<double>(r);
                 const auto bar = [&](double off, int oc, int tc, int colour) {
                   if (c.cell(r, oc) == "egressed" && std::isfinite(c.num(r, tc))) {
                     const double h = c.num(r, tc);
                     fill_area({x + off - 0.17, x + off + 0.17, x + off + 0.17, x + off - 0.17},
                               {0, 0, h, h}, colour);
                   } else {
                     text(x + off, tmax * 0.93, "x", 0.5, colour, Font::annotation);
                   }
                 };
                 bar(-0.19, bo, bt, kOrange);
                 bar(0.19, so, st, kBlue);
               }
               std::vector<std::string> ids;
               for (std::size_t r = 0; r < n; ++r) ids.push_back(c.cell(r, id));
               category_axis_labels(ids, false);
               legend(0, "baseline", kOrange, 1);
               legend(1, "best", kBlue, 1);
             });
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : c.rows) rows.push_back(r);
  return "<h2 id=\"scenarios\">Scenarios: baseline against best</h2>\n" +
         figure_html(f, "fig-scenarios") + table_html(c.header, rows);
}

}  // namespace

std::string optimisation_report(const fs::path& dir, const fs::path& figs,
                                std::vector<std::string>& notes) {
  std::string body;
  json best, manifest;
  if (fs::exists(dir / "best.json")) {
    best = read_json(dir / "best.json");
    if (!best.value("complete", true))
      notes.push_back("the search was interrupted: best.json is the best so far");
  } else {
    notes.push_back("best.json is missing: the search is running or was killed");
  }
  if (fs::exists(dir / "manifest.json"))
    manifest = read_json(dir / "manifest.json");
  else
    notes.push_back("manifest.json is missing (no provenance table)");

  if (best.is_object()) body += best_table(best);
  if (fs::exists(dir / "evaluations.csv")) {
    body += objective_section(dir, figs, notes);
  } else {
    notes.push_back("evaluations.csv is missing");
  }
  if (fs::exists(dir / "comparison.csv")) {
    body += scenarios_section(dir, figs);
  } else {
    notes.push_back("comparison.csv is missing");
  }
  if (manifest.is_object()) body += provenance_section(manifest);
  if (body.empty())
    throw std::runtime_error(
        "no optimisation outputs (best.json, evaluations.csv, comparison.csv)");
  const std::string sub =
      best.is_object()
          ? value_text(best.value("successes", json())) + " of " +
                value_text(best.value("scenarios", json())) +
                " scenarios egress with the best strategy (baseline " +
                value_text(best.contains("baseline") ? best["baseline"].value("successes", json())
                                                     : json()) +
                ")"
          : dir.generic_string();
  return page("Optimisation report: " + folder_name(dir), sub, notes, body);
}

}  // namespace egress::report
