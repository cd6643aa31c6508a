// The pieces every map figure of egress-report shares (go/no-go, binned and probability maps)
// and the category labels of bar charts: whole labels wrapped at a space, the left margin their
// rows need, the cells' text where it fits.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

std::pair<std::string, std::string> wrap_label(const std::string& s) {
  if (s.size() <= 22) return {s, ""};
  std::size_t best = std::string::npos;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != ' ') continue;
    const auto d = [&](std::size_t k) {
      return k > s.size() / 2 ? k - s.size() / 2 : s.size() / 2 - k;
    };
    if (best == std::string::npos || d(i) < d(best)) best = i;
  }
  if (best == std::string::npos) return {s, ""};
  return {s.substr(0, best), s.substr(best + 1)};
}

MapMargin map_margin(const std::vector<std::string>& rows, double w, double min_vx0) {
  std::size_t chars = 0;
  for (const std::string& l : rows) {
    const auto [first, second] = wrap_label(l);
    chars = std::max({chars, first.size(), second.size()});
  }
  const double tick = char_height_pt(Font::tick_label), axis = char_height_pt(Font::axis_label);
  // The labels end 0.8 tick heights left of the map; the axis label's middle 1.2 of its own
  // heights beyond them, and a height of room to the page's edge.
  const double labels = 0.8 * tick + text_width_bound(Font::tick_label, chars);
  MapMargin m;
  m.label_disp = std::max(5.5, labels / axis + 1.2);
  m.vx0 = std::max(min_vx0, (m.label_disp + 1.0) * axis / w);
  return m;
}

void map_row_labels(const std::vector<std::string>& rows, double plot_h) {
  use_font(Font::tick_label);
  const double half_line = 0.625 * font_size(Font::tick_label) / plot_h;  // lines 1.25 em apart
  const double n = static_cast<double>(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double pos = (static_cast<double>(i) + 0.5) / n;
    const auto [first, second] = wrap_label(rows[i]);
    if (second.empty()) {
      plmtex("lv", 0.8, pos, 1.0, first.c_str());
    } else {
      plmtex("lv", 0.8, pos + half_line, 1.0, first.c_str());
      plmtex("lv", 0.8, pos - half_line, 1.0, second.c_str());
    }
  }
  use_font(Font::axis_label);
}

void category_bar_frame(const MapMargin& mm, double xmax, const std::vector<std::string>& rows,
                        const std::string& x_label, const std::string& category) {
  // Margins in points, whatever the number of rows: the x axis's labels below, the legend above.
  const double h = plgpage_height();
  const double vy0 = 70.0 / h, vy1 = 1.0 - 40.0 / h;
  plvpor(mm.vx0, 0.76, vy0, vy1);
  plwind(0, xmax, -0.5, static_cast<double>(std::max<std::size_t>(rows.size(), 1)) - 0.5);
  plcol0(kLightGrey);
  plwidth(0.5);
  plbox("g", 0, 0, "", 0, 0);
  plcol0(kBlack);
  plwidth(1.0);
  use_font(Font::tick_label);
  plbox("bcnst", 0, 0, "bc", 0, 0);
  use_font(Font::axis_label);
  plmtex("b", 3.1, 0.5, 0.5, x_label.c_str());
  plmtex("l", mm.label_disp, 0.5, 0.5, (category + " (category)").c_str());
  map_row_labels(rows, (vy1 - vy0) * h);
}

std::vector<std::string> category_labels(const std::vector<std::string>& names, double pitch,
                                         bool stagger, const std::string& axis,
                                         const std::string& what, std::string& key) {
  bool wrap = false;
  std::size_t chars = 0;
  for (const std::string& l : names) {
    wrap |= l.size() > 22;
    const auto [first, second] = wrap_label(l);
    chars = std::max({chars, first.size(), second.size()});
  }
  const double room = 0.95 * pitch * (wrap || !stagger ? 1.0 : 2.0);
  if (text_width_bound(Font::tick_label, chars) <= room) return names;
  std::vector<std::string> numbers;
  // Appended piece by piece (GCC 12 warns, wrongly, on a chain of string + string here).
  key += ' ';
  key += axis;
  key += " by ";
  key += what;
  key += ':';
  for (std::size_t i = 0; i < names.size(); ++i) {
    numbers.push_back(std::to_string(i + 1));
    key += i == 0 ? " " : "; ";
    key += numbers.back();
    key += ' ';
    key += names[i];
  }
  key += '.';
  return numbers;
}

void category_axis_labels(const std::vector<std::string>& cols, bool stagger) {
  use_font(Font::tick_label);
  bool wrap = false;
  for (const std::string& l : cols) wrap |= l.size() > 22;
  const double n = static_cast<double>(cols.size());
  for (std::size_t j = 0; j < cols.size(); ++j) {
    const double pos = (static_cast<double>(j) + 0.5) / n;
    if (!wrap) {
      plmtex("b", 1.2 + (stagger ? 1.1 * static_cast<double>(j % 2) : 0.0), pos, 0.5,
             cols[j].c_str());
      continue;
    }
    // Lines 1.25 em (1.66 character heights) apart, clear of each other's boxes.
    const auto [first, second] = wrap_label(cols[j]);
    plmtex("b", 1.2, pos, 0.5, first.c_str());
    if (!second.empty()) plmtex("b", 2.86, pos, 0.5, second.c_str());
  }
  use_font(Font::axis_label);
}

void annotate_cell(double x, double y, const CellSize& cell, const std::string& upper,
                   const std::string& lower, int colour) {
  // Lines 1.25 em apart: a line's box (the font's ascent and descent) is 1.16 em high.
  const double line = 1.25 * font_size(Font::annotation);
  const auto fits = [&](const std::string& s, double lines) {
    return text_width_bound(Font::annotation, s.size()) <= 0.95 * cell.w && lines * line <= cell.h;
  };
  if (!fits(upper, 1.0)) return;
  const bool two = !lower.empty() && fits(lower, 2.0);
  // Two lines: either side of the middle (world units: the cell is 1 high). One line: where
  // the upper line of a neighbour is, so a row reads on one level.
  const double half = std::max(0.5 * line / cell.h, 0.165);
  text(x, y + half - 0.085, upper, 0.5, colour, Font::annotation);
  if (two) text(x, y - half - 0.085, lower, 0.5, colour, Font::annotation);
}

void draw_fraction_edge(const std::vector<std::string>& la, const std::vector<std::string>& lb,
                        const std::vector<std::vector<double>>& frac) {
  const std::size_t na = la.size(), nb = lb.size();
  // Ordered axes: numeric levels, or the quantile bins of a sampled factor ("[a, b)").
  const auto ordered = [](const std::vector<std::string>& l) {
    if (all_numeric(l)) return true;
    for (const std::string& x : l)
      if (x.empty() || x.front() != '[') return false;
    return !l.empty();
  };
  const bool a_numeric = ordered(la), b_numeric = ordered(lb);
  plcol0(kBlack);
  plwidth(2.5);
  const auto side = [&](std::size_t i, std::size_t j) {
    return std::isfinite(frac[i][j]) ? (frac[i][j] >= 0.5 ? 1 : 0) : -1;
  };
  for (std::size_t i = 0; i < na; ++i) {
    for (std::size_t j = 0; j < nb; ++j) {
      const double x = static_cast<double>(j), y = static_cast<double>(i);
      if (a_numeric && i + 1 < na && side(i, j) >= 0 && side(i + 1, j) >= 0 &&
          side(i, j) != side(i + 1, j)) {
        line({x - 0.5, x + 0.5}, {y + 0.5, y + 0.5}, kBlack, 2.5);
      }
      if (b_numeric && j + 1 < nb && side(i, j) >= 0 && side(i, j + 1) >= 0 &&
          side(i, j) != side(i, j + 1)) {
        line({x + 0.5, x + 0.5}, {y - 0.5, y + 0.5}, kBlack, 2.5);
      }
    }
  }
  plwidth(1.0);
  plcol0(kBlack);
}

void draw_fraction_colour_bar(double vy0, double vy1) {
  plvpor(0.89, 0.91, vy0, vy1);
  plwind(0, 1, 0, 1);
  for (int k = 0; k < 20; ++k) {
    int r, g, bl;
    fraction_rgb((k + 0.5) / 20.0, r, g, bl);
    plscol0(kYellow, r, g, bl);
    fill_area({0, 1, 1, 0}, {k / 20.0, k / 20.0, (k + 1) / 20.0, (k + 1) / 20.0}, kYellow);
  }
  plscol0(kYellow, 240, 228, 66);
  plcol0(kBlack);
  plbox("bc", 0, 0, "bcstv", 0.25, 0);
  // Tick labels written out: PLplot's own round 0.25 and 0.75 to one decimal.
  use_font(Font::tick_label);
  for (const char* tick : {"0", "0.25", "0.5", "0.75", "1"}) {
    plmtex("rv", 0.6, std::strtod(tick, nullptr), 0.0, tick);
  }
  use_font(Font::axis_label);
  plmtex("r", 4.0, 0.5, 0.5, "egress fraction [-]");
}

std::string fraction_label(double f, long runs, double cell_w) {
  if (!std::isfinite(f)) return "no runs";
  const std::string with = fmt(f, 2) + " (" + std::to_string(runs) + " runs)";
  const std::string shorter = fmt(f, 2) + " (" + std::to_string(runs) + ")";
  if (runs > 0 && text_width_bound(Font::annotation, with.size()) <= 0.95 * cell_w) return with;
  if (runs > 0 && text_width_bound(Font::annotation, shorter.size()) <= 0.95 * cell_w)
    return shorter;
  return fmt(f, 2);
}
}  // namespace egress::report
