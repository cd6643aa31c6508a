// The study report's probability map of an uncertain design (probability.csv): per combination
// the estimated fraction of the sampled runs that egress and its 95 % interval.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

std::string probability_section(const fs::path& dir, const fs::path& figs) {
  const Table t = read_table(dir / "probability.csv");
  const int c_runs = t.col("runs"), c_p = t.col("p_egress"), c_lo = t.col("p_lo"),
            c_hi = t.col("p_hi");
  if (c_runs < 0 || c_p < 0 || t.rows.empty()) return "";
  // Rows: levels of the first factor; columns: levels of the second (one column if none).
  const int ca = c_runs >= 1 ? 0 : -1, cb = c_runs >= 2 ? 1 : -1;
  const std::vector<std::string> la = ca >= 0 ? levels(t, ca) : std::vector<std::string>{"all"};
  const std::vector<std::string> lb = cb >= 0 ? levels(t, cb) : std::vector<std::string>{"all"};
  const std::size_t na = la.size(), nb = lb.size();
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> row_of;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::size_t i =
        ca >= 0
            ? static_cast<std::size_t>(std::find(la.begin(), la.end(), t.cell(r, ca)) - la.begin())
            : 0;
    const std::size_t j =
        cb >= 0
            ? static_cast<std::size_t>(std::find(lb.begin(), lb.end(), t.cell(r, cb)) - lb.begin())
            : 0;
    row_of.emplace(std::make_pair(i, j), r);  // further factors: the first row of a cell
  }
  const std::string an = ca >= 0 ? human_label(t.header[0]) : "",
                    bn = cb >= 0 ? human_label(t.header[1]) : "";
  const double prob_h = std::max(320.0, 90.0 + 56.0 * static_cast<double>(na));
  const MapMargin margin = map_margin(la, 1000, 0.16);
  constexpr double kRight = 0.86;  // room for the colour bar
  std::string key;
  const std::vector<std::string> cols_shown = category_labels(
      lb, 1000.0 * (kRight - margin.vx0) / static_cast<double>(std::max<std::size_t>(1, nb)), false,
      bn, "column", key);
  const FigureFiles f = render(
      figs, "probability_map",
      "Egress probability per combination" + (an.empty() ? "" : " of " + an + " (rows)") +
          (bn.empty() ? "" : " x " + bn + " (columns)") +
          ": colour and upper number the estimated fraction of the sampled runs that egress, "
          "lower line its 95 % interval (the `interval` column names the method: Wilson for "
          "independent draws, Student t over the scramblings of a scrambled set; none for one "
          "set); uncertain inputs sampled per combination." +
          key,
      1000, prob_h, [&] {
        const CellSize cell{.w = 1000.0 * (kRight - margin.vx0) / static_cast<double>(nb),
                            .h = prob_h * (0.93 - 0.2) / static_cast<double>(na)};
        plvpor(margin.vx0, kRight, 0.2, 0.93);
        plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
        for (const auto& [ij, r] : row_of) {
          const double x = static_cast<double>(ij.second), y = static_cast<double>(ij.first);
          const double p = t.num(r, c_p);
          const int tc = fill_fraction_cell(x, y, p);
          std::string interval;
          if (c_lo >= 0 && c_hi >= 0 && std::isfinite(t.num(r, c_lo))) {
            // Appended piece by piece: GCC 12 gives a false -Wrestrict for "[" + std::string.
            interval += '[';
            interval += fmt(t.num(r, c_lo), 3);
            interval += ", ";
            interval += fmt(t.num(r, c_hi), 3);
            interval += ']';
          }
          annotate_cell(x, y, cell, fmt(p, 3) + " (" + t.cell(r, c_runs) + " runs)", interval, tc);
        }
        plscol0(kYellow, 240, 228, 66);
        plcol0(kBlack);
        plbox("bc", 0, 0, "bc", 0, 0);
        category_axis_labels(cols_shown, false);
        map_row_labels(la, cell.h * static_cast<double>(na));
        if (!bn.empty()) plmtex("b", 3.0, 0.5, 0.5, bn.c_str());
        if (!an.empty()) plmtex("l", margin.label_disp, 0.5, 0.5, an.c_str());
        draw_fraction_colour_bar(0.2, 0.93);
      });
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    std::vector<std::string> row;
    for (std::size_t c = 0; c < t.header.size(); ++c) {
      const double v = t.num(r, static_cast<int>(c));
      row.push_back(static_cast<int>(c) >= c_p && std::isfinite(v)
                        ? fmt(v, 4)
                        : t.cell(r, static_cast<int>(c)));
    }
    rows.push_back(row);
  }
  // The sample size per cell and the interval method, in words (point 4 of issue 24: a map of
  // sampled scenario factors too says what each cell's estimate rests on).
  std::string runs_text;
  {
    long lo = -1, hi = -1;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const auto n = static_cast<long>(t.num(r, c_runs));
      lo = lo < 0 ? n : std::min(lo, n);
      hi = std::max(hi, n);
    }
    runs_text = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
  }
  std::string methods;
  const int c_method = t.col("interval"), c_scr = t.col("scramblings");
  if (c_method >= 0) {
    std::vector<std::string> seen;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const std::string m = t.cell(r, c_method);
      if (std::find(seen.begin(), seen.end(), m) != seen.end()) continue;
      seen.push_back(m);
      const std::string scr = c_scr >= 0 ? t.cell(r, c_scr) : "";
      const std::string what =
          m == "wilson"      ? "95 % Wilson score interval (independent draws)"
          : m == "student_t" ? "95 % Student t interval over the " + scr + " scramblings (" + scr +
                                   " - 1 degrees of freedom)"
          : m == "wilson_pooled" ? "the pooled Wilson interval (every scrambling gave the same "
                                   "fraction: no spread to measure)"
          : m == "none"          ? "no interval (one scrambled set: its samples are not "
                                   "independent; set \"scramblings\")"
                                 : m;
      methods += (methods.empty() ? "" : "; ") + what;
    }
  }
  const std::string text = "<p>Each cell's estimate rests on " + runs_text +
                           " sampled runs (the column <i>runs</i>); its interval: " +
                           escape(methods.empty() ? std::string("not given") : methods) +
                           " (docs/study.md, \"Estimators\").</p>\n";
  return "<h2 id=\"probability\">Egress probability (probability.csv)</h2>\n" + text +
         figure_html(f, "fig-probability") + table_html(column_headings(t.header), rows);
}

}  // namespace egress::report
