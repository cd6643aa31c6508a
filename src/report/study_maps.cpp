// The study report's go/no-go maps: per map pair (the manifest's, else the first two factors)
// the egress fraction and median egress time per cell, recounted from the summary rows, with
// the 50 % edge along numeric axes and a colour bar.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

/// Rows: levels of a (bottom to top); columns: levels of b.
struct MapCells {
  std::vector<std::string> la, lb;
  std::vector<std::vector<double>> frac, med;  ///< [row][column], NaN: no runs / none egressed
  std::vector<std::vector<long>> runs;         ///< [row][column]
};

MapCells count_cells(const StudyRows& s, int ca, int cb, std::vector<std::string> la,
                     std::vector<std::string> lb) {
  const Table& t = s.t;
  MapCells m{std::move(la), std::move(lb), {}, {}, {}};
  const std::size_t na = m.la.size(), nb = m.lb.size();
  m.frac.assign(na, std::vector<double>(nb, std::numeric_limits<double>::quiet_NaN()));
  m.med.assign(na, std::vector<double>(nb, std::numeric_limits<double>::quiet_NaN()));
  m.runs.assign(na, std::vector<long>(nb, 0));
  std::map<std::pair<std::string, std::string>, std::pair<long, long>> cnt;
  std::map<std::pair<std::string, std::string>, std::vector<double>> times;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    auto& c = cnt[{t.cell(r, ca), t.cell(r, cb)}];
    ++c.second;
    if (t.cell(r, s.c_out) == "egressed") {
      ++c.first;
      times[{t.cell(r, ca), t.cell(r, cb)}].push_back(t.num(r, s.c_time));
    }
  }
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const auto it = cnt.find({m.la[i], m.lb[j]});
      if (it == cnt.end()) continue;
      m.frac[i][j] = static_cast<double>(it->second.first) / static_cast<double>(it->second.second);
      m.runs[i][j] = it->second.second;
      m.med[i][j] = median(times[{m.la[i], m.lb[j]}]);
    }
  }
  return m;
}

void draw_cells(const MapCells& m, const CellSize& cell) {
  for (std::size_t i = 0; i < m.la.size(); ++i) {
    for (std::size_t j = 0; j < m.lb.size(); ++j) {
      const double x = static_cast<double>(j), y = static_cast<double>(i);
      const double f = m.frac[i][j];
      const int tc = fill_fraction_cell(x, y, f);
      annotate_cell(x, y, cell, fraction_label(f, m.runs[i][j], cell.w),
                    std::isfinite(m.med[i][j]) ? fmt(m.med[i][j], 3) + " s" : "", tc);
    }
  }
  plscol0(kYellow, 240, 228, 66);
}

FigureFiles map_figure(const MapCells& m, const std::string& a, const std::string& b,
                       const std::string& pooled, const fs::path& figs, int map_no) {
  const std::size_t na = m.la.size(), nb = m.lb.size();
  const double w = 1000, h = std::max(320.0, 90.0 + 46.0 * static_cast<double>(na));
  const MapMargin margin = map_margin(m.la, w, 0.14);
  const double vx0 = margin.vx0, vx1 = 0.86, vy0 = 0.2, vy1 = 0.93;
  std::string key;
  const std::vector<std::string> cols_shown =
      category_labels(m.lb, w * (vx1 - vx0) / static_cast<double>(std::max<std::size_t>(1, nb)),
                      true, human_label(b), "column", key);
  return render(
      figs, "map_" + std::to_string(map_no),
      "Go/no-go map " + human_label(a) + " x " + human_label(b) +
          ": egress fraction per cell (colour, upper number, with the cell's run count where it "
          "fits) and median egress time [s] of the runs that egressed (lower number); black "
          "line: the 50 % edge, on cell boundaries along numeric axes." +
          (pooled.empty() ? std::string()
                          : " Each cell pools the runs of every level of " + pooled + ".") +
          key,
      w, h, [&] {
        plvpor(vx0, vx1, vy0, vy1);
        plwind(-0.5, static_cast<double>(nb) - 0.5, -0.5, static_cast<double>(na) - 0.5);
        draw_cells(m, {.w = w * (vx1 - vx0) / static_cast<double>(nb),
                       .h = h * (vy1 - vy0) / static_cast<double>(na)});
        draw_fraction_edge(m.la, m.lb, m.frac);
        plbox("bc", 0, 0, "bc", 0, 0);
        // Labels whole: wrapped onto two lines at a space when long (soil names), columns
        // staggered only when short labels would still crowd.
        category_axis_labels(cols_shown, true);
        map_row_labels(m.la, h * (vy1 - vy0));
        const double tick_chr = char_height_pt(Font::tick_label),
                     axis_chr = char_height_pt(Font::axis_label);
        plmtex("b", 4.6 * tick_chr / axis_chr, 0.5, 0.5, human_label(b).c_str());
        plmtex("l", margin.label_disp, 0.5, 0.5, human_label(a).c_str());
        draw_fraction_colour_bar(vy0, vy1);
      });
}

}  // namespace

std::string go_no_go_maps(const StudyRows& s, const json& manifest, const fs::path& figs,
                          std::vector<std::string>& notes) {
  // The manifest's pairs, else the first two factors with few levels.
  std::vector<std::pair<std::string, std::string>> pairs;
  if (manifest.contains("maps")) {
    for (const json& m : manifest["maps"]) {
      // A map that bins sampled factors is drawn from the study's binned file (the conditioned
      // and binned maps): its raw levels are one run each.
      if (m.contains("bins_a") || m.contains("bins_b")) continue;
      pairs.emplace_back(m.value("a", ""), m.value("b", ""));
    }
  } else if (s.factors.size() >= 2) {
    pairs.emplace_back(s.factors[0], s.factors[1]);
  }
  std::string html;
  int map_no = 0;
  for (const auto& [a, b] : pairs) {
    const int ca = s.t.col(a), cb = s.t.col(b);
    if (ca < 0 || cb < 0) continue;
    std::vector<std::string> la = levels(s.t, ca), lb = levels(s.t, cb);
    if (la.size() > 40 || lb.size() > 40) {
      notes.push_back("map " + a + " x " + b + " skipped: more than 40 levels (a sampled design)");
      continue;
    }
    const MapCells m = count_cells(s, ca, cb, std::move(la), std::move(lb));
    // The factors a cell pools (every factor but the map's two): said in the caption, since a
    // cell's fraction is then over all of their levels.
    std::string pooled;
    for (const std::string& f : s.factors)
      if (f != a && f != b) pooled += (pooled.empty() ? "" : ", ") + human_label(f);
    ++map_no;
    html +=
        figure_html(map_figure(m, a, b, pooled, figs, map_no), "fig-map-" + std::to_string(map_no));
  }
  return html;
}

}  // namespace egress::report
