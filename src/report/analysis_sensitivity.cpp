// The study report's Sobol' index bars of a sensitivity design (sensitivity.csv): first order
// and total indices per uncertain input with their bootstrap intervals.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

/// A sensitivity design whose output is a critical value: limits.csv has one row per Saltelli
/// point with its `matrix` and `critical_<column>`. The histogram of the critical values of the
/// A and B rows (2N independent draws of the inputs; the AB rows mix them) and the censoring
/// counts. "" if limits.csv is not of that kind.
std::string critical_histogram(const fs::path& dir, const fs::path& figs, std::string& column) {
  if (!fs::exists(dir / "limits.csv")) return "";
  const Table t = read_table(dir / "limits.csv");
  const int c_m = t.col("matrix"), c_cens = t.col("censored");
  int c_v = -1;
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const std::string& h = t.header[c];
    if (h.rfind("critical_", 0) == 0 && h != "critical_lo" && h != "critical_hi" && h.size() > 3 &&
        h.substr(h.size() - 3) != "_lo" && h.substr(h.size() - 3) != "_hi") {
      c_v = static_cast<int>(c);
      column = h.substr(9);
    }
  }
  if (c_m < 0 || c_v < 0 || c_cens < 0) return "";
  std::vector<double> v;
  long from = 0, to = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string m = t.cell(r, c_m);
    if (m != "A" && m != "B") continue;
    if (!std::isfinite(t.num(r, c_v))) continue;
    v.push_back(t.num(r, c_v));
    from += t.cell(r, c_cens) == "from" ? 1 : 0;
    to += t.cell(r, c_cens) == "to" ? 1 : 0;
  }
  if (v.size() < 2) return "";
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const auto q = [&](double p) {
    return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1) + 0.5)];
  };
  const auto rg = padded(range_of(v), 0.02);
  const int nbins = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(v.size()))), 5, 30);
  std::vector<long> hist(static_cast<std::size_t>(nbins), 0);
  const double bw = (rg.second - rg.first) / nbins;
  for (double x : v)
    ++hist[static_cast<std::size_t>(
        std::clamp(static_cast<int>((x - rg.first) / bw), 0, nbins - 1))];
  const long hmax = *std::max_element(hist.begin(), hist.end());
  const std::string label = "critical " + human_label(column);
  const FigureFiles f = render(
      figs, "critical_values",
      "Distribution of the " + label + " over the uncertain inputs: the " +
          std::to_string(v.size()) +
          " A and B points of the Saltelli design (independent draws of the inputs; limits.csv "
          "lists every point). Median " +
          fmt(q(0.5), 4) + ", 5 % and 95 % quantiles " + fmt(q(0.05), 4) + " and " +
          fmt(q(0.95), 4) + "; " + std::to_string(from) + " censored at the range's start, " +
          std::to_string(to) + " at its end.",
      1000, 340, [&] {
        panel({.x0 = 0.1, .x1 = 0.98, .y0 = 0.17, .y1 = 0.92},
              {.x0 = rg.first, .x1 = rg.second, .y0 = 0, .y1 = static_cast<double>(hmax) * 1.1},
              label, "points", "");
        for (int k = 0; k < nbins; ++k) {
          const double x0 = rg.first + k * bw;
          const double hh = static_cast<double>(hist[static_cast<std::size_t>(k)]);
          fill_area({x0, x0 + bw, x0 + bw, x0}, {0, 0, hh, hh}, kBlue);
          line({x0, x0 + bw, x0 + bw, x0, x0}, {0, 0, hh, hh, 0}, kWhite, 0.8);
        }
      });
  return figure_html(f, "fig-critical-values");
}

}  // namespace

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
        panel({.x0 = 0.1, .x1 = 0.8, .y0 = 0.2, .y1 = 0.92},
              {.x0 = -0.5, .x1 = static_cast<double>(k) - 0.5, .y0 = yr.first, .y1 = yr.second}, "",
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
  std::string critical_column;
  const std::string histogram = critical_histogram(dir, figs, critical_column);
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
    // The answer first: which input decides the output, resolved or not.
    std::string lead;
    for (std::size_t r = 0; r < k; ++r) {
      if (t.cell(r, c_pos) != "1") continue;
      const bool yes = t.cell(r, c_rank) == "yes";
      lead =
          "<p><b>" + escape(t.cell(r, c_f)) + " decides most</b>" +
          (critical_column.empty() ? std::string()
                                   : " of the critical " + escape(human_label(critical_column))) +
          ": total effect ST " + fmt(t.num(r, st), 2) +
          (stlo >= 0 && sthi >= 0
               ? " [" + fmt(t.num(r, stlo), 2) + ", " + fmt(t.num(r, sthi), 2) + "]"
               : std::string()) +
          ", first order S1 " + fmt(t.num(r, s1), 2) + "; " +
          (yes ? "resolved (its interval overlaps no other factor's)"
               : "not resolved (its interval overlaps the next one's: a larger N)") +
          ".</p>\n";
    }
    resolved =
        lead + "<p>Largest total effect: " + escape(top) + ". " +
        (unresolved.empty()
             ? std::string("The ranking by ST is resolved (no two intervals overlap).")
             : "Not resolved at this N (overlapping ST intervals): " + escape(unresolved) + ".") +
        (zero.empty() ? std::string() : " S1 interval includes 0: " + escape(zero) + ".") +
        " Columns <i>S1 at N/4</i> to <i>ST at N/2</i> (S1_n4 .. ST_n2 in sensitivity.csv): the "
        "estimates from the first N/4 and N/2 base samples.</p>\n";
  }
  return "<h2 id=\"sensitivity\">Global sensitivity (sensitivity.csv)</h2>\n" + resolved +
         figure_html(f, "fig-sensitivity") + histogram +
         table_html(column_headings(t.header), rows);
}

}  // namespace egress::report
