// The search of an optimisation report: the best of every gear combination (the manifest's
// gear_combinations, or recounted from evaluations.csv) as a table and a bar figure, and the
// objective against evaluation (evaluations.csv, every column read by its name).
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// One gear combination's best, whichever file it came from.
struct Combo {
  std::string gears;
  std::string evaluations, global, local, best_eval;
  double successes = kNaN, fraction = kNaN, margin = kNaN;
  std::string driver;  ///< the best driver in words ("" if unknown)
};

double num_or_nan(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : kNaN;
}

std::string count_text(double v) {
  return std::isfinite(v) ? std::to_string(static_cast<long>(std::llround(v))) : "-";
}

std::vector<Combo> from_manifest(const json& manifest) {
  std::vector<Combo> out;
  const json& a = manifest.contains("gear_combinations") ? manifest["gear_combinations"]
                                                         : manifest.value("combinations", json());
  if (!a.is_array()) return out;
  for (const json& c : a) {
    if (!c.is_object() || !c.contains("gears")) return {};  // another (older) layout
    Combo k;
    k.gears = value_text(c["gears"]);
    k.evaluations = value_text(c.value("evaluations", json()));
    k.global = value_text(c.value("global", json()));
    k.local = value_text(c.value("local", json()));
    k.best_eval = value_text(c.value("best_eval_id", json()));
    k.successes = num_or_nan(c, "best_successes");
    k.fraction = num_or_nan(c, "best_success_fraction");
    k.margin = num_or_nan(c, "best_margin_m_s");
    k.driver = driver_words(c.value("best_driver", json()));
    out.push_back(k);
  }
  return out;
}

/// The combinations recounted from evaluations.csv (training rows of the search phases): the
/// highest success fraction of each, then the highest margin.
std::vector<Combo> from_evaluations(const Table& e) {
  const int cl = e.col("lowest_gear"), ch = e.col("highest_gear"), cs = e.col("start_gear"),
            cg = e.col("hold_gear"), cp = e.col("phase"), cst = e.col("status"),
            csa = e.col("sample"), cf = e.col("success_fraction"), cn = e.col("successes"),
            cm = e.col("margin_m_s"), ci = e.col("eval_id");
  std::vector<Combo> out;
  if (cl < 0 || ch < 0 || cf < 0) return out;
  std::map<std::string, std::size_t> index;
  std::map<std::string, long> evals;
  for (std::size_t r = 0; r < e.rows.size(); ++r) {
    const std::string& phase = e.cell(r, cp);
    if (phase != "single" && phase != "global" && phase != "local") continue;
    if (csa >= 0 && e.cell(r, csa) != "training") continue;
    std::string g =
        e.cell(r, cl) + "-" + e.cell(r, ch) + " start " + (cs >= 0 ? e.cell(r, cs) : e.cell(r, cl));
    if (cg >= 0 && e.num(r, cg) > 0) g += " hold " + e.cell(r, cg);
    if (index.emplace(g, out.size()).second) {
      Combo k;
      k.gears = g;
      k.global = k.local = "-";
      out.push_back(k);
    }
    Combo& k = out[index[g]];
    if (e.cell(r, cst) == "simulated") ++evals[g];
    const double f = e.num(r, cf), m = e.num(r, cm);
    if (!std::isfinite(f)) continue;
    const bool better = !std::isfinite(k.fraction) || f > k.fraction ||
                        (f == k.fraction && std::isfinite(m) && !(m <= k.margin));
    if (better) {
      k.fraction = f;
      k.successes = e.num(r, cn);
      k.margin = m;
      k.best_eval = e.cell(r, ci);
    }
  }
  for (Combo& k : out) k.evaluations = std::to_string(evals[k.gears]);
  return out;
}

/// Horizontal bars: the best success fraction of every combination, the baseline's as a line.
FigureFiles combinations_figure(const std::vector<Combo>& cs, double baseline,
                                const fs::path& figs) {
  const std::size_t n = cs.size();
  constexpr double kRow = 26.0, kW = 1000.0;
  const double h = kRow * static_cast<double>(n) + 110.0;
  std::vector<std::string> rows;  // bottom to top: the first combination at the top
  for (std::size_t i = n; i-- > 0;) rows.push_back(cs[i].gears);
  const MapMargin mm = map_margin(rows, kW, 0.14);
  return render(
      figs, "combinations",
      "The best success fraction found in every gear combination (lowest-highest gear, start "
      "gear), over the training scenarios; the number at the bar's end: its successes; dashed: "
      "the baseline's success fraction.",
      kW, h, [&] {
        category_bar_frame(mm, 1.12, rows, "best success fraction [-]", "gear combination");
        for (std::size_t i = 0; i < n; ++i) {
          const double y = static_cast<double>(n - 1 - i);
          const double f = cs[i].fraction;
          if (!std::isfinite(f)) continue;
          fill_area({0, f, f, 0}, {y - 0.32, y - 0.32, y + 0.32, y + 0.32}, kBlue);
          if (std::isfinite(cs[i].successes))
            text(f + 0.01, y - 0.2, count_text(cs[i].successes), 0.0, kBlack, Font::annotation);
        }
        if (std::isfinite(baseline)) {
          line({baseline, baseline}, {-0.5, static_cast<double>(n) - 0.5}, kVermillion, 1.4, 2);
          legend(0, "baseline", kVermillion, 2);
        }
        legend(std::isfinite(baseline) ? 1 : 0, "best found", kBlue, 1);
      });
}

}  // namespace

std::string opt_combinations_section(const fs::path& dir, const json& manifest, double baseline,
                                     const fs::path& figs, std::vector<std::string>& notes) {
  std::vector<Combo> cs = from_manifest(manifest);
  std::string source = "manifest.json";
  if (cs.empty() && fs::exists(dir / "evaluations.csv")) {
    Table e = read_table(dir / "evaluations.csv");
    if (e.torn && !e.rows.empty()) e.rows.pop_back();  // the row being written
    cs = from_evaluations(e);
    source = "evaluations.csv";
    if (!cs.empty())
      notes.push_back(
          "manifest.json has no gear_combinations: the best per combination is recounted from "
          "evaluations.csv (the NLopt results are not known)");
  }
  if (cs.empty()) {
    notes.push_back("no gear combination to show (no manifest gear_combinations, no evaluations)");
    return "";
  }
  std::vector<std::vector<std::string>> rows;
  for (const Combo& k : cs) {
    rows.push_back({k.gears, k.evaluations, k.global, k.local, k.best_eval, count_text(k.successes),
                    fmt(k.fraction, 4), fmt(k.margin, 4), k.driver});
  }
  const FigureFiles f = combinations_figure(cs, baseline, figs);
  return "<h2 id=\"combinations\">Best per gear combination</h2>\n<p>" + std::to_string(cs.size()) +
         " gear combinations (lowest-highest gear, start gear), each searched in turn; the "
         "best of each by the ranking above (from " +
         source + ").</p>\n" + figure_html(f, "fig-combinations") +
         table_html({"gears", "evaluations", "global phase", "local phase", "best evaluation",
                     "best successes", "best success fraction", "best margin [m/s]", "best driver"},
                    rows);
}

std::string opt_search_section(const fs::path& dir, const fs::path& figs,
                               std::vector<std::string>& notes) {
  const Table e = read_table(dir / "evaluations.csv");
  if (e.torn) notes.push_back("evaluations.csv: the last row was being written and is left out");
  std::vector<std::size_t> rows_ok;
  for (std::size_t r = 0; r < e.rows.size(); ++r)
    if (!(e.torn && r + 1 == e.rows.size())) rows_ok.push_back(r);
  const int ci = e.col("eval_id"), cs = e.col("status"), co = e.col("objective"),
            cp = e.col("phase"), csa = e.col("sample"), cb = e.col("best_objective");
  if (ci < 0 || co < 0) {
    notes.push_back("evaluations.csv has no eval_id or objective column: no search history");
    return "";
  }
  // Series by phase (training sample), validation runs apart.
  struct Series {
    const char* name;
    const char* shown;  ///< in the caption
    int colour;
    std::vector<double> x, y;
  };
  std::vector<Series> series = {
      {"baseline", "the baseline (vermillion)", kVermillion, {}, {}},
      {"single", "single-gear combinations (green)", kGreen, {}, {}},
      {"global", "global phase (blue)", kBlue, {}, {}},
      {"local", "local polish (orange)", kOrange, {}, {}},
      {"probe", "probes around the recommendation (purple)", kPurple, {}, {}},
      {"validation", "validation-sample runs, J over that sample (sky blue)", kSky, {}, {}}};
  std::vector<double> bx, by;
  double base = kNaN, run_best = -1e300;
  std::map<std::string, long> status;
  for (const std::size_t r : rows_ok) {
    const double id = e.num(r, ci), obj = e.num(r, co);
    const std::string& phase = e.cell(r, cp);
    const bool validation = csa >= 0 && e.cell(r, csa) == "validation";
    ++status[e.cell(r, cs).empty() ? "unknown" : e.cell(r, cs)];
    if (phase == "baseline" && !validation) base = obj;
    if (e.cell(r, cs) == "infeasible" || !std::isfinite(obj) || !std::isfinite(id)) continue;
    const std::string key = validation ? "validation" : phase;
    for (Series& s : series) {
      if (key == s.name) {
        s.x.push_back(id);
        s.y.push_back(obj);
      }
    }
    if (validation) continue;
    const double b = cb >= 0 ? e.num(r, cb) : kNaN;
    run_best = std::max(run_best, std::isfinite(b) ? b : obj);
    bx.push_back(id);
    by.push_back(run_best);
  }
  std::vector<double> all, ids;
  for (const Series& s : series) {
    all.insert(all.end(), s.y.begin(), s.y.end());
    ids.insert(ids.end(), s.x.begin(), s.x.end());
  }
  std::string counts;
  for (const auto& [k, v] : status)
    counts += (counts.empty() ? "" : ", ") + std::to_string(v) + " " + k;
  const std::string intro =
      "<p>" + std::to_string(rows_ok.size()) + " objective calls (" + counts + ").</p>\n";
  if (all.empty()) return "<h2 id=\"objective\">Search</h2>\n" + intro;
  std::string legend_text;
  for (const Series& s : series)
    if (!s.x.empty()) legend_text += (legend_text.empty() ? "" : ", ") + std::string(s.shown);
  const auto yr = padded(range_of(all), 0.08);
  const auto xr = padded(range_of(ids), 0.02);
  const FigureFiles f =
      render(figs, "objective",
             "Objective J against evaluation, one circle per simulated or cached evaluation: " +
                 legend_text +
                 ". Black: the best so far on the training scenarios; dashed: the baseline. "
                 "Infeasible points were never simulated and are not shown.",
             1000, 380, [&] {
               panel({.x0 = 0.1, .x1 = 0.76, .y0 = 0.15, .y1 = 0.92},
                     {.x0 = xr.first, .x1 = xr.second, .y0 = yr.first, .y1 = yr.second},
                     "evaluation", "objective J [-]", "");
               for (const Series& s : series) {
                 if (s.x.empty()) continue;
                 std::vector<PLFLT> px(s.x.begin(), s.x.end()), py(s.y.begin(), s.y.end());
                 plcol0(s.colour);
                 use_font(Font::marker);
                 plpoin(static_cast<PLINT>(px.size()), px.data(), py.data(), 4);  // circles
                 plcol0(kBlack);
               }
               line(bx, by, kBlack, 1.6);
               if (std::isfinite(base))
                 line({xr.first, xr.second}, {base, base}, kVermillion, 1.2, 2);
               legend(0, "best so far", kBlack, 1);
               legend(1, "baseline", kVermillion, 2);
             });
  return "<h2 id=\"objective\">Search</h2>\n" + intro + figure_html(f, "fig-objective");
}

}  // namespace egress::report
