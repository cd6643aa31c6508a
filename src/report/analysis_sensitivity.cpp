// The study report's Sobol' index bars of a sensitivity design (sensitivity.csv): first order
// and total indices per uncertain input with their bootstrap intervals.
#include <plplot/plplot.h>

#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

std::string sensitivity_section(const fs::path& dir, const fs::path& figs) {
  const Table t = read_table(dir / "sensitivity.csv");
  const int c_f = t.col("factor"), s1 = t.col("S1"), st = t.col("ST");
  if (c_f < 0 || s1 < 0 || st < 0 || t.rows.empty()) return "";
  const int s1lo = t.col("S1_lo"), s1hi = t.col("S1_hi"), stlo = t.col("ST_lo"),
            sthi = t.col("ST_hi");
  const std::size_t k = t.rows.size();
  std::vector<double> all{0.0, 1.0};
  for (std::size_t r = 0; r < k; ++r) {
    for (int c : {s1, st, s1lo, s1hi, stlo, sthi}) all.push_back(t.num(r, c));
  }
  const auto yr = padded(range_of(all), 0.05);
  const FigureFiles f = render(
      figs, "sensitivity_bars",
      "Sobol' indices of the study's output per uncertain input: first order S1 (Saltelli 2010, "
      "blue) and total ST (Jansen 1999, orange), with their bootstrap confidence intervals.",
      1000, 380, [&] {
        panel(0.1, 0.8, 0.2, 0.92, -0.5, static_cast<double>(k) - 0.5, yr.first, yr.second, "",
              "Sobol' index", "", false);
        for (std::size_t r = 0; r < k; ++r) {
          const double x = static_cast<double>(r);
          const double a = t.num(r, s1), b = t.num(r, st);
          if (std::isfinite(a))
            fill_area({x - 0.35, x - 0.02, x - 0.02, x - 0.35}, {0, 0, a, a}, kBlue);
          if (std::isfinite(b))
            fill_area({x + 0.02, x + 0.35, x + 0.35, x + 0.02}, {0, 0, b, b}, kOrange);
          if (s1lo >= 0 && s1hi >= 0)
            error_bar(x - 0.185, t.num(r, s1lo), t.num(r, s1hi), 0.05, kBlack);
          if (stlo >= 0 && sthi >= 0)
            error_bar(x + 0.185, t.num(r, stlo), t.num(r, sthi), 0.05, kBlack);
        }
        std::vector<std::string> names;
        for (std::size_t r = 0; r < k; ++r) names.push_back(t.cell(r, c_f));
        category_axis_labels(names, true);
        line({-0.5, static_cast<double>(k) - 0.5}, {0, 0}, kBlack, 1.0);
        plvpor(0.82, 0.99, 0.2, 0.92);
        plwind(0, 1, 0, 1);
        fill_area({0.0, 0.15, 0.15, 0.0}, {0.9, 0.9, 0.96, 0.96}, kBlue);
        text(0.2, 0.91, "S1 first order", 0.0, kBlack, Font::legend);
        fill_area({0.0, 0.15, 0.15, 0.0}, {0.8, 0.8, 0.86, 0.86}, kOrange);
        text(0.2, 0.81, "ST total", 0.0, kBlack, Font::legend);
      });
  std::vector<std::vector<std::string>> rows;
  for (std::size_t r = 0; r < k; ++r) {
    std::vector<std::string> row{t.cell(r, c_f)};
    for (std::size_t c = 1; c < t.header.size(); ++c) {
      const double v = t.num(r, static_cast<int>(c));
      row.push_back(std::isfinite(v) ? fmt(v, 3) : t.cell(r, static_cast<int>(c)));
    }
    rows.push_back(row);
  }
  // What the intervals resolve (sensitivity.csv's resolution columns, docs/study.md): the
  // factors whose S1 interval includes 0, and whether the ranking by ST is resolved.
  std::string resolved;
  const int c_zero = t.col("S1_excludes_0"), c_rank = t.col("ST_rank_resolved"),
            c_pos = t.col("ST_rank");
  if (c_zero >= 0 && c_rank >= 0 && c_pos >= 0) {
    std::string zero, unresolved, top;
    for (std::size_t r = 0; r < k; ++r) {
      if (t.cell(r, c_zero) == "no") zero += (zero.empty() ? "" : ", ") + t.cell(r, c_f);
      if (t.cell(r, c_rank) == "no")
        unresolved += (unresolved.empty() ? "" : ", ") + t.cell(r, c_f);
      if (t.cell(r, c_pos) == "1")
        top = t.cell(r, c_f) + (t.cell(r, c_rank) == "yes" ? "" : " (not resolved)");
    }
    resolved =
        "<p>Largest total effect: " + escape(top) + ". " +
        (unresolved.empty()
             ? std::string("The ranking by ST is resolved (no two intervals overlap).")
             : "Not resolved at this N (overlapping ST intervals): " + escape(unresolved) + ".") +
        (zero.empty() ? std::string() : " S1 interval includes 0: " + escape(zero) + ".") +
        " Columns S1_n4 .. ST_n2: the estimates from the first N/4 and N/2 base samples.</p>\n";
  }
  return "<h2 id=\"sensitivity\">Global sensitivity (sensitivity.csv)</h2>\n" + resolved +
         figure_html(f, "fig-sensitivity") + table_html(t.header, rows);
}

}  // namespace egress::report
