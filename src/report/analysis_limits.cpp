// The study report's limit curves of a limit search (limits.csv): the bracket [critical_lo,
// critical_hi] of each combination's first success-to-failure transition against the first
// numeric factor, one curve per level of another factor.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

/// x: the first numeric factor (else the first factor, as categories); series: another factor.
void limit_axes(const Table& t, const std::vector<int>& factors, int& cx, int& cs) {
  cx = factors.empty() ? -1 : factors[0];
  for (int c : factors) {
    if (numeric_column(t, c)) {
      cx = c;
      break;
    }
  }
  cs = -1;
  for (int c : factors) {
    if (c != cx) {
      cs = c;
      break;
    }
  }
}

/// The limit factor's name, from the manifest's analysis spec.
std::string limit_label(const fs::path& dir) {
  if (fs::exists(dir / "manifest.json")) {
    const auto m = read_json(dir / "manifest.json");
    if (m.contains("analysis") && m["analysis"].contains("column")) {
      return "critical " + human_label(m["analysis"]["column"].get<std::string>());
    }
  }
  return "critical value of the limit factor";
}

/// What the figure draws: the table's columns, the x axis and the series.
struct LimitPlot {
  explicit LimitPlot(const Table& table) : t(table) {}
  const Table& t;
  int c_lo = -1, c_hi = -1, c_out_lo = -1, c_out_hi = -1, cx = -1, cs = -1;
  bool numeric_x = false;
  std::vector<std::string> xl, sl;  ///< x levels (categories), series levels
  std::pair<double, double> xr{0, 1}, yr{0, 1};
  double x_of(std::size_t r) const {
    if (numeric_x) return t.num(r, cx);
    const std::string& v = cx >= 0 ? t.cell(r, cx) : xl[0];
    return static_cast<double>(std::find(xl.begin(), xl.end(), v) - xl.begin());
  }
};

/// The failure mode of a bracket: the one of its two outcomes that is not "egressed" (the
/// upper one if neither is).
std::string failure_mode(const LimitPlot& p, std::size_t r) {
  const std::string lo = p.c_out_lo >= 0 ? p.t.cell(r, p.c_out_lo) : "";
  const std::string hi = p.c_out_hi >= 0 ? p.t.cell(r, p.c_out_hi) : "";
  return hi != "egressed" ? hi : lo;
}

/// Panel geometry of the figure (1000 x 420 page points; the viewport draw_limits sets).
constexpr double kFigW = 1000.0, kFigH = 420.0;
constexpr Viewport kView{.x0 = 0.1, .x1 = 0.72, .y0 = 0.15, .y1 = 0.92};

/// A label's box in page points, for placing the failure modes apart.
struct Box {
  double x0, x1, y0, y1;
  bool meets(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

/// Every series: at each computed combination its bracket (bar), midpoint (marker) and failure
/// mode (label, moved up where it would cover another); the series side by side around the
/// combination's x. No line joins the points: the factor levels between them were not run.
void draw_points(const LimitPlot& p) {
  const Table& t = p.t;
  const double ns = static_cast<double>(p.sl.size());
  const double xspan = p.xr.second - p.xr.first, yspan = p.yr.second - p.yr.first;
  const double pt_x = kFigW * (kView.x1 - kView.x0) / xspan,
               pt_y = kFigH * (kView.y1 - kView.y0) / yspan;
  const double label_h = 1.2 * font_size(Font::annotation);
  std::vector<Box> placed;
  for (std::size_t s = 0; s < p.sl.size(); ++s) {
    const double dodge = (static_cast<double>(s) - 0.5 * (ns - 1.0)) * 0.012 * xspan;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      if (p.cs >= 0 && t.cell(r, p.cs) != p.sl[s]) continue;
      const double lo = t.num(r, p.c_lo), hi = t.num(r, p.c_hi);
      if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
      const double px = p.x_of(r) + dodge, py = 0.5 * (lo + hi);
      error_bar(px, lo, hi, 0.006 * xspan, series_colour(s));
      // The midpoint: a filled diamond 10 points across.
      const double mx = 5.0 / pt_x, my = 5.0 / pt_y;
      fill_area({px - mx, px, px + mx, px}, {py, py - my, py, py + my}, series_colour(s));
      const std::string mode = failure_mode(p, r);
      if (mode.empty()) continue;
      // Right of the marker, in page points from the panel's corner; up a line at a time while
      // it covers a label already placed.
      const double w = text_width_bound(Font::annotation, mode.size());
      Box b{(px - p.xr.first) * pt_x + 6.0, 0.0, (py - p.yr.first) * pt_y - 0.4 * label_h, 0.0};
      b.x1 = b.x0 + w;
      b.y1 = b.y0 + label_h;
      for (int k = 0; k < 20; ++k) {
        bool clear = true;
        for (const Box& o : placed) clear = clear && !b.meets(o);
        if (clear) break;
        b.y0 += label_h;
        b.y1 += label_h;
      }
      placed.push_back(b);
      text(p.xr.first + b.x0 / pt_x, p.yr.first + (b.y0 + 0.3 * label_h) / pt_y, mode, 0.0,
           series_colour(s), Font::annotation);
    }
  }
}

void draw_limits(const LimitPlot& p, const std::string& xlabel, const std::string& ylabel) {
  panel(kView, {.x0 = p.xr.first, .x1 = p.xr.second, .y0 = p.yr.first, .y1 = p.yr.second}, xlabel,
        ylabel, "", p.numeric_x);
  draw_points(p);
  if (!p.numeric_x) {
    use_font(Font::tick_label);
    for (std::size_t i = 0; i < p.xl.size(); ++i) {
      plmtex("b", 1.4, (static_cast<double>(i) - p.xr.first) / (p.xr.second - p.xr.first), 0.5,
             p.xl[i].c_str());
    }
    use_font(Font::axis_label);
  }
  // Legend outside the data, right of the panel; a long name (a soil) whole on two lines.
  plvpor(0.74, 0.99, kView.y0, kView.y1);
  plwind(0, 1, 0, 1);
  const double line_h = 1.25 * font_size(Font::legend) / (420.0 * (0.92 - 0.15));
  double y = 0.95;
  for (std::size_t s = 0; s < p.sl.size() && p.cs >= 0; ++s) {
    const double dx = 5.0 / (kFigW * 0.25), dy = 5.0 / (kFigH * (kView.y1 - kView.y0));
    fill_area({0.06 - dx, 0.06, 0.06 + dx, 0.06}, {y, y - dy, y, y + dy}, series_colour(s));
    const auto [first, second] = wrap_label(p.sl[s]);
    text(0.15, y - 0.015, first, 0.0, kBlack, Font::legend);
    if (!second.empty()) text(0.15, y - 0.015 - line_h, second, 0.0, kBlack, Font::legend);
    y -= 0.08 + (second.empty() ? 0.0 : line_h);
  }
}

}  // namespace

std::string limit_section(const fs::path& dir, const fs::path& figs,
                          std::vector<std::string>& notes) {
  const Table t = read_table(dir / "limits.csv");
  LimitPlot p(t);
  p.c_lo = t.col("critical_lo");
  p.c_hi = t.col("critical_hi");
  p.c_out_lo = t.col("outcome_lo");
  p.c_out_hi = t.col("outcome_hi");
  const int c_status = t.col("status");
  if (p.c_lo < 0 || p.c_hi < 0 || c_status < 0 || t.rows.empty()) return "";
  std::vector<int> factors;
  for (int c = 0; c < p.c_lo; ++c) factors.push_back(c);
  limit_axes(t, factors, p.cx, p.cs);
  if (factors.size() > 2)
    notes.push_back("limit curves: factors beyond the first two are pooled in the table only");
  p.numeric_x = p.cx >= 0 && numeric_column(t, p.cx);
  p.xl = p.cx >= 0 ? levels(t, p.cx) : std::vector<std::string>{""};
  p.sl = p.cs >= 0 ? levels(t, p.cs) : std::vector<std::string>{""};
  std::vector<double> all, xs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    all.push_back(t.num(r, p.c_lo));
    all.push_back(t.num(r, p.c_hi));
  }
  p.yr = padded(range_of(all), 0.1);
  for (std::size_t r = 0; r < t.rows.size(); ++r) xs.push_back(p.x_of(r));
  p.xr = padded(range_of(xs), 0.08);
  p.xr.second += 0.2 * (p.xr.second - p.xr.first);  // room for the failure modes' labels
  const std::string xlabel = p.cx >= 0 ? human_label(t.header[static_cast<std::size_t>(p.cx)]) : "";
  const std::string ylabel = limit_label(dir);
  long flagged = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) flagged += t.cell(r, c_status) == "ok" ? 0 : 1;
  const FigureFiles f = render(
      figs, "limit_curves",
      "Critical value of the limit factor against " + xlabel +
          (p.cs >= 0 ? ", one curve per " + human_label(t.header[static_cast<std::size_t>(p.cs)])
                     : "") +
          ": at each combination run, the bracket [critical_lo, critical_hi] of the first "
          "success-to-failure transition (bar), its midpoint (marker) and the failure mode above "
          "it; no line joins them, the levels between were not run. Combinations without such a "
          "transition are left out" +
          (flagged > 0 ? " (" + std::to_string(flagged) + " flagged in the table)" : "") + ".",
      kFigW, kFigH, [&] { draw_limits(p, xlabel, ylabel); });
  std::vector<std::vector<std::string>> rows = t.rows;
  return "<h2 id=\"limits\">Critical limits (limits.csv)</h2>\n" + figure_html(f, "fig-limits") +
         table_html(column_headings(t.header), rows);
}

}  // namespace egress::report
