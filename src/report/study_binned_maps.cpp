// The study report's conditioned and binned maps: the pivot files the study wrote for map
// specs with a facet, a where filter or bins of sampled factors (maps/*.csv), each as a heat
// map with its median egress times.
#include <plplot/plplot.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  // The run count of every cell (maps/<a>__<b>.runs.csv, written beside each map).
  const std::string runs_file = fs::path(file).replace_extension("").string() + ".runs.csv";
  const Table n = fs::exists(dir / runs_file) ? read_table(dir / runs_file) : Table{};
  const std::size_t na = t.rows.size(), nb = t.header.size() - 1;
  const std::string corner = t.header.empty() ? "" : t.header[0];
  const std::size_t slash = std::min(corner.find('\\'), corner.size());
  const std::string an(corner.begin(), corner.begin() + static_cast<std::ptrdiff_t>(slash));
  const std::string bn =
      slash < corner.size()
          ? std::string(corner.begin() + static_cast<std::ptrdiff_t>(slash) + 1, corner.end())
          : "";
  const std::string stem = fs::path(file).stem().string();
  std::vector<std::string> rows_l,
      cols_l(t.header.begin() + (t.header.empty() ? 0 : 1), t.header.end());
  for (std::size_t i = 0; i < na; ++i) rows_l.push_back(t.cell(i, 0));
  const double h = std::max(300.0, 90.0 + 46.0 * static_cast<double>(na));
  const MapMargin margin = map_margin(rows_l, 1000, 0.16);
  constexpr double kRight = 0.86;  // room for the colour bar
  const CellSize cell{.w = 1000.0 * (kRight - margin.vx0) / static_cast<double>(nb),
                      .h = h * (0.93 - 0.2) / static_cast<double>(na)};
  std::string key;
  const std::vector<std::string> cols_shown =
      category_labels(cols_l, cell.w, true, human_label(bn), "column", key);
  return render(
      figs, "conditioned_map_" + std::to_string(k),
      "Go/no-go map " + stem + " (maps/" + fs::path(file).filename().string() +
          "): egress fraction per cell (colour, upper number, with its run count where it fits; "
          "every cell's count in maps/" +
          fs::path(runs_file).filename().string() +
          "; no interval per cell: probability.csv has the intervals) and median egress time "
          "of the runs that egressed (lower "
          "number); bins of a sampled factor are its quantile bins; black "
          "line: the 50 % edge, on cell boundaries along numeric or binned axes." +
          key,
      1000, h, [&] {
        plvpor(margin.vx0, kRight, 0.2, 0.93);
        plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
        for (std::size_t i = 0; i < na; ++i) {
          for (std::size_t j = 0; j < nb; ++j) {
            const double x = static_cast<double>(j), y = static_cast<double>(i);
            const double f = t.num(i, static_cast<int>(j + 1));
            const int tc = fill_fraction_cell(x, y, f);
            const double med = i < m.rows.size() ? m.num(i, static_cast<int>(j + 1)) : kNaN;
            const double runs = i < n.rows.size() ? n.num(i, static_cast<int>(j + 1)) : kNaN;
            annotate_cell(
                x, y, cell,
                fraction_label(f, std::isfinite(runs) ? static_cast<long>(runs) : 0, cell.w),
                std::isfinite(med) ? fmt(med, 3) + " s" : "", tc);
          }
        }
        plscol0(kYellow, 240, 228, 66);
        std::vector<std::vector<double>> frac(na, std::vector<double>(nb));
        for (std::size_t i = 0; i < na; ++i)
          for (std::size_t j = 0; j < nb; ++j) frac[i][j] = t.num(i, static_cast<int>(j + 1));
        draw_fraction_edge(rows_l, cols_l, frac);
        plcol0(kBlack);
        plbox("bc", 0, 0, "bc", 0, 0);
        category_axis_labels(cols_shown, true);
        map_row_labels(rows_l, cell.h * static_cast<double>(na));
        if (!bn.empty()) plmtex("b", 3.6, 0.5, 0.5, human_label(bn).c_str());
        if (!an.empty()) plmtex("l", margin.label_disp, 0.5, 0.5, human_label(an).c_str());
        draw_fraction_colour_bar(0.2, 0.93);
      });
}

/// The maps the study conditioned (facet, where) or binned (sampled factors), from their files.
}  // namespace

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

}  // namespace egress::report
