// The study report's figures of a limit search, an uncertain design and a sensitivity design:
// limit curves (limits.csv), probability maps with their Wilson intervals (probability.csv)
// and Sobol' index bars with their bootstrap intervals (sensitivity.csv). Called from
// study_report; each section is empty when its file is absent.
#include <plplot.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Levels of column c in order of first appearance.
std::vector<std::string> levels_of(const Table& t, int c) {
  std::vector<std::string> out;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (std::find(out.begin(), out.end(), t.cell(r, c)) == out.end()) out.push_back(t.cell(r, c));
  }
  return out;
}

bool numeric_column(const Table& t, int c) {
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (!std::isfinite(t.num(r, c))) return false;
  }
  return !t.rows.empty();
}

/// A vertical error bar with caps at x from y0 to y1.
void error_bar(double x, double y0, double y1, double cap, int colour) {
  line({x, x}, {y0, y1}, colour, 1.5);
  line({x - cap, x + cap}, {y0, y0}, colour, 1.5);
  line({x - cap, x + cap}, {y1, y1}, colour, 1.5);
}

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
      return "critical " + m["analysis"]["column"].get<std::string>();
    }
  }
  return "critical value of the limit factor";
}

std::string limit_section(const fs::path& dir, const fs::path& figs,
                          std::vector<std::string>& notes) {
  const Table t = read_table(dir / "limits.csv");
  const int c_lo = t.col("critical_lo"), c_hi = t.col("critical_hi"), c_status = t.col("status");
  if (c_lo < 0 || c_hi < 0 || c_status < 0 || t.rows.empty()) return "";
  std::vector<int> factors;
  for (int c = 0; c < c_lo; ++c) factors.push_back(c);
  int cx = -1, cs = -1;
  limit_axes(t, factors, cx, cs);
  if (factors.size() > 2)
    notes.push_back("limit curves: factors beyond the first two are pooled in the table only");
  const bool numeric_x = cx >= 0 && numeric_column(t, cx);
  const std::vector<std::string> xl = cx >= 0 ? levels_of(t, cx) : std::vector<std::string>{""};
  const std::vector<std::string> sl = cs >= 0 ? levels_of(t, cs) : std::vector<std::string>{""};
  std::vector<double> all;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    all.push_back(t.num(r, c_lo));
    all.push_back(t.num(r, c_hi));
  }
  const auto yr = padded(range_of(all), 0.1);
  const auto x_of = [&](std::size_t r) {
    if (numeric_x) return t.num(r, cx);
    const std::string& v = cx >= 0 ? t.cell(r, cx) : xl[0];
    return static_cast<double>(std::find(xl.begin(), xl.end(), v) - xl.begin());
  };
  std::vector<double> xs;
  for (std::size_t r = 0; r < t.rows.size(); ++r) xs.push_back(x_of(r));
  const auto xr = padded(range_of(xs), 0.08);
  const std::string xlabel = cx >= 0 ? t.header[static_cast<std::size_t>(cx)] : "";
  const std::string ylabel = limit_label(dir);
  long flagged = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) flagged += t.cell(r, c_status) == "ok" ? 0 : 1;
  const FigureFiles f = render(
      figs, "limit_curves",
      "Critical value of the limit factor against " + xlabel +
          (cs >= 0 ? ", one curve per " + t.header[static_cast<std::size_t>(cs)] : "") +
          ": the bracket [critical_lo, critical_hi] of the first success-to-failure transition "
          "(bars) and its midpoint (line). Combinations without such a transition are left out" +
          (flagged > 0 ? " (" + std::to_string(flagged) + " flagged in the table)" : "") + ".",
      1000, 420, [&] {
        panel(0.1, 0.72, 0.15, 0.92, xr.first, xr.second, yr.first, yr.second, xlabel, ylabel, "",
              numeric_x);
        use_font(Font::marker);
        for (std::size_t s = 0; s < sl.size(); ++s) {
          std::vector<double> x, y;
          for (std::size_t r = 0; r < t.rows.size(); ++r) {
            if (cs >= 0 && t.cell(r, cs) != sl[s]) continue;
            const double lo = t.num(r, c_lo), hi = t.num(r, c_hi);
            if (!std::isfinite(lo) || !std::isfinite(hi)) continue;
            x.push_back(x_of(r));
            y.push_back(0.5 * (lo + hi));
            error_bar(x.back(), lo, hi, 0.008 * (xr.second - xr.first), series_colour(s));
          }
          line(x, y, series_colour(s), 2.0);
          PLFLT px = 0.0, py = 0.0;
          for (std::size_t i = 0; i < x.size(); ++i) {
            px = x[i];
            py = y[i];
            plcol0(series_colour(s));
            plpoin(1, &px, &py, 17);
          }
        }
        if (!numeric_x) {
          use_font(Font::tick_label);
          for (std::size_t i = 0; i < xl.size(); ++i) {
            plmtex("b", 1.4, (static_cast<double>(i) - xr.first) / (xr.second - xr.first), 0.5,
                   xl[i].c_str());
          }
          use_font(Font::axis_label);
        }
        // Legend outside the data, right of the panel.
        plvpor(0.74, 0.99, 0.15, 0.92);
        plwind(0, 1, 0, 1);
        for (std::size_t s = 0; s < sl.size() && cs >= 0; ++s) {
          const double y = 0.95 - 0.08 * static_cast<double>(s);
          line({0.0, 0.12}, {y, y}, series_colour(s), 2.5);
          text(0.15, y - 0.015, sl[s].size() > 30 ? sl[s].substr(0, 29) + "~" : sl[s], 0.0, kBlack,
               Font::legend);
        }
      });
  std::vector<std::vector<std::string>> rows = t.rows;
  return "<h2 id=\"limits\">Critical limits (limits.csv)</h2>\n" + figure_html(f, "fig-limits") +
         table_html(t.header, rows);
}

std::string probability_section(const fs::path& dir, const fs::path& figs) {
  const Table t = read_table(dir / "probability.csv");
  const int c_runs = t.col("runs"), c_p = t.col("p_egress"), c_lo = t.col("p_lo"),
            c_hi = t.col("p_hi");
  if (c_runs < 0 || c_p < 0 || t.rows.empty()) return "";
  // Rows: levels of the first factor; columns: levels of the second (one column if none).
  const int ca = c_runs >= 1 ? 0 : -1, cb = c_runs >= 2 ? 1 : -1;
  const std::vector<std::string> la = ca >= 0 ? levels_of(t, ca) : std::vector<std::string>{"all"};
  const std::vector<std::string> lb = cb >= 0 ? levels_of(t, cb) : std::vector<std::string>{"all"};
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
  const std::string an = ca >= 0 ? t.header[0] : "", bn = cb >= 0 ? t.header[1] : "";
  const double prob_h = std::max(320.0, 90.0 + 56.0 * static_cast<double>(na));
  const MapMargin margin = map_margin(la, 1000, 0.16);
  const FigureFiles f = render(
      figs, "probability_map",
      "Egress probability per combination" + (an.empty() ? "" : " of " + an + " (rows)") +
          (bn.empty() ? "" : " x " + bn + " (columns)") +
          ": colour and upper number the fraction of the sampled runs that egressed, lower line "
          "its 95 % Wilson interval; uncertain inputs sampled per combination.",
      1000, prob_h, [&] {
        const double cell_w = 1000.0 * (0.96 - margin.vx0) / static_cast<double>(nb),
                     cell_h = prob_h * (0.93 - 0.2) / static_cast<double>(na);
        plvpor(margin.vx0, 0.96, 0.2, 0.93);
        plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
        for (const auto& [ij, r] : row_of) {
          const double x = static_cast<double>(ij.second), y = static_cast<double>(ij.first);
          const double p = t.num(r, c_p);
          int rr = 221, g = 221, b = 221;
          if (std::isfinite(p)) fraction_rgb(p, rr, g, b);
          plscol0(kYellow, rr, g, b);
          fill_area({x - 0.5, x + 0.5, x + 0.5, x - 0.5}, {y - 0.5, y - 0.5, y + 0.5, y + 0.5},
                    kYellow);
          const int tc = std::isfinite(p) && p < 0.55 ? kWhite : kBlack;
          std::string interval;
          if (c_lo >= 0 && c_hi >= 0) {
            // Appended piece by piece: GCC 12 gives a false -Wrestrict for "[" + std::string.
            interval += '[';
            interval += fmt(t.num(r, c_lo), 3);
            interval += ", ";
            interval += fmt(t.num(r, c_hi), 3);
            interval += ']';
          }
          annotate_cell(x, y, cell_w, cell_h, fmt(p, 3) + " (" + t.cell(r, c_runs) + " runs)",
                        interval, tc);
        }
        plscol0(kYellow, 240, 228, 66);
        plcol0(kBlack);
        plbox("bc", 0, 0, "bc", 0, 0);
        category_axis_labels(lb, false);
        map_row_labels(la, cell_h * static_cast<double>(na));
        if (!bn.empty()) plmtex("b", 3.0, 0.5, 0.5, bn.c_str());
        if (!an.empty()) plmtex("l", margin.label_disp, 0.5, 0.5, an.c_str());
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
  return "<h2 id=\"probability\">Egress probability (probability.csv)</h2>\n" +
         figure_html(f, "fig-probability") + table_html(t.header, rows);
}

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
    for (std::size_t c = 1; c < t.header.size(); ++c)
      row.push_back(fmt(t.num(r, static_cast<int>(c)), 3));
    rows.push_back(row);
  }
  return "<h2 id=\"sensitivity\">Global sensitivity (sensitivity.csv)</h2>\n" +
         figure_html(f, "fig-sensitivity") + table_html(t.header, rows);
}

/// The map file name rule of the study (maps.cpp): characters other than A-Z a-z 0-9 . - _
/// become '_', leading '_' dropped.
std::string sanitize(const std::string& s) {
  std::string out;
  for (const char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  const std::size_t first = out.find_first_not_of('_');
  return first == std::string::npos ? std::string("factor") : out.substr(first);
}

/// One pivot CSV of the study (first header cell "a\b") as a heat map with its medians.
FigureFiles pivot_figure(const fs::path& dir, const fs::path& figs, const std::string& file,
                         int k) {
  const Table t = read_table(dir / file);
  const std::string median_file =
      fs::path(file).replace_extension("").string() + ".median_egress_time_s.csv";
  const Table m = fs::exists(dir / median_file) ? read_table(dir / median_file) : Table{};
  const std::size_t na = t.rows.size(), nb = t.header.size() - 1;
  const std::string corner = t.header.empty() ? "" : t.header[0];
  const std::size_t slash = std::min(corner.find('\\'), corner.size());
  const std::string an(corner.begin(), corner.begin() + static_cast<std::ptrdiff_t>(slash));
  const std::string bn =
      slash < corner.size()
          ? std::string(corner.begin() + static_cast<std::ptrdiff_t>(slash) + 1, corner.end())
          : "";
  const std::string stem = fs::path(file).stem().string();
  std::vector<std::string> rows_l, cols_l(t.header.begin() + (t.header.empty() ? 0 : 1), t.header.end());
  for (std::size_t i = 0; i < na; ++i) rows_l.push_back(t.cell(i, 0));
  const double h = std::max(300.0, 90.0 + 46.0 * static_cast<double>(na));
  const MapMargin margin = map_margin(rows_l, 1000, 0.16);
  const double cell_w = 1000.0 * (0.96 - margin.vx0) / static_cast<double>(nb),
               cell_h = h * (0.93 - 0.2) / static_cast<double>(na);
  return render(
      figs, "conditioned_map_" + std::to_string(k),
      "Go/no-go map " + stem + " (maps/" + fs::path(file).filename().string() +
          "): egress fraction per cell (colour, upper number) and median egress time of the runs "
          "that egressed (lower number); bins of a sampled factor are its quantile bins.",
      1000, h, [&] {
        plvpor(margin.vx0, 0.96, 0.2, 0.93);
        plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
        for (std::size_t i = 0; i < na; ++i) {
          for (std::size_t j = 0; j < nb; ++j) {
            const double x = static_cast<double>(j), y = static_cast<double>(i);
            const double f = t.num(i, static_cast<int>(j + 1));
            int r = 221, g = 221, b = 221;
            if (std::isfinite(f)) fraction_rgb(f, r, g, b);
            plscol0(kYellow, r, g, b);
            fill_area({x - 0.5, x + 0.5, x + 0.5, x - 0.5}, {y - 0.5, y - 0.5, y + 0.5, y + 0.5},
                      kYellow);
            const int tc = std::isfinite(f) && f < 0.55 ? kWhite : kBlack;
            const double med = i < m.rows.size() ? m.num(i, static_cast<int>(j + 1)) : kNaN;
            annotate_cell(x, y, cell_w, cell_h, std::isfinite(f) ? fmt(f, 2) : "no runs",
                          std::isfinite(med) ? fmt(med, 3) + " s" : "", tc);
          }
        }
        plscol0(kYellow, 240, 228, 66);
        plcol0(kBlack);
        plbox("bc", 0, 0, "bc", 0, 0);
        category_axis_labels(cols_l, true);
        map_row_labels(rows_l, cell_h * static_cast<double>(na));
        plmtex("b", 3.6, 0.5, 0.5, bn.c_str());
        plmtex("l", margin.label_disp, 0.5, 0.5, an.c_str());
      });
}

/// The maps the study conditioned (facet, where) or binned (sampled factors), from their files.
std::string conditioned_maps_section(const fs::path& dir, const fs::path& figs) {
  if (!fs::exists(dir / "manifest.json")) return "";
  const auto m = read_json(dir / "manifest.json");
  if (!m.contains("maps") || !m.contains("map_files")) return "";
  std::vector<std::string> prefixes;
  for (const auto& spec : m["maps"]) {
    if (spec.contains("facet") || spec.contains("where") || spec.contains("bins_a") ||
        spec.contains("bins_b")) {
      prefixes.push_back("maps/" + sanitize(spec.value("a", "")) + "__" +
                         sanitize(spec.value("b", "")));
    }
  }
  std::string html;
  int k = 0;
  for (const auto& f : m["map_files"]) {
    const std::string file = f.get<std::string>();
    if (file.find(".median_egress_time_s.") != std::string::npos) continue;
    const bool conditioned =
        std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) {
          return file.rfind(p, 0) == 0 &&
                 (file.size() == p.size() + 4 || file[p.size()] == '_' || file[p.size()] == '.');
        });
    if (!conditioned || !fs::exists(dir / file)) continue;
    ++k;
    html += figure_html(pivot_figure(dir, figs, file, k), "fig-cmap-" + std::to_string(k));
  }
  return html.empty() ? ""
                      : "<h2 id=\"conditioned-maps\">Conditioned and binned maps</h2>\n" + html;
}

}  // namespace

std::string analysis_sections(const fs::path& dir, const fs::path& figs,
                              std::vector<std::string>& notes) {
  std::string html;
  if (fs::exists(dir / "limits.csv")) html += limit_section(dir, figs, notes);
  if (fs::exists(dir / "probability.csv")) html += probability_section(dir, figs);
  if (fs::exists(dir / "sensitivity.csv")) html += sensitivity_section(dir, figs);
  html += conditioned_maps_section(dir, figs);
  return html;
}

}  // namespace egress::report
