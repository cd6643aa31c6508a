// The scenarios of an optimisation report (comparison.csv): baseline against best, scenario by
// scenario, each scenario named by its factor values.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;

namespace {

/// More scenarios than this: the figure shows the first ones (the table has them all).
constexpr std::size_t kMaxFigureScenarios = 40;

/// "bank slope [deg]" -> {"bank slope", "deg"}; "[-]" gives no unit.
std::pair<std::string, std::string> label_and_unit(const std::string& label) {
  const std::size_t open = label.rfind(" [");
  if (open == std::string::npos || label.back() != ']') return {label, ""};
  std::string unit = label.substr(open + 2, label.size() - open - 3);
  return {label.substr(0, open), unit == "-" ? "" : unit};
}

}  // namespace

std::string scenario_name(const std::vector<std::string>& columns,
                          const std::vector<std::string>& values) {
  std::string o;
  for (std::size_t i = 0; i < columns.size() && i < values.size(); ++i) {
    const std::string label = human_label(columns[i]);
    std::string part;
    if (label.find("(category)") != std::string::npos || !all_numeric({values[i]})) {
      part = values[i];
    } else {
      const auto [words, unit] = label_and_unit(label);
      part = words + " " + table_number(values[i]) + (unit.empty() ? "" : " " + unit);
    }
    o += (o.empty() ? "" : ", ") + part;
  }
  return o;
}

std::string opt_scenarios_section(const fs::path& dir, const fs::path& figs,
                                  std::vector<std::string>& notes) {
  const Table c = read_table(dir / "comparison.csv");
  if (c.torn) notes.push_back("comparison.csv: the last row is torn and left out");
  const int bo = c.col("baseline_outcome"), bt = c.col("baseline_egress_time_s"),
            so = c.col("best_outcome"), st = c.col("best_egress_time_s"), id = c.col("scenario_id"),
            cw = c.col("weight"), cm = c.col("best_min_climb_speed_m_s"), cc = c.col("change");
  if (bo < 0 || so < 0) {
    notes.push_back("comparison.csv has no baseline_outcome or best_outcome column: not shown");
    return "";
  }
  // The factor columns: after scenario_id, before weight (or the first outcome).
  const int first = id + 1, end = cw >= 0 ? cw : bo;
  std::vector<std::string> factors;
  for (int k = first; k < end; ++k) factors.push_back(c.header[static_cast<std::size_t>(k)]);
  std::size_t n = c.rows.size();
  if (c.torn && n > 0) --n;
  std::vector<std::string> names;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<std::string> values;
    for (int k = first; k < end; ++k) values.push_back(c.cell(r, k));
    std::string name = scenario_name(factors, values);
    if (name.empty()) name = "scenario " + c.cell(r, id);
    names.push_back(name);
  }
  // The table: every scenario by name.
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header = {"scenario"};
  if (cw >= 0) header.emplace_back("weight");
  for (const char* h :
       {"baseline outcome", "baseline egress time [s]", "best outcome", "best egress time [s]"})
    header.emplace_back(h);
  if (cm >= 0) header.emplace_back("best lowest climb speed [m/s]");
  if (cc >= 0) header.emplace_back("change");
  long gained = 0, lost = 0;
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<std::string> row = {names[r]};
    if (cw >= 0) row.push_back(c.cell(r, cw));
    for (int k : {bo, bt, so, st}) row.push_back(c.cell(r, k));
    if (cm >= 0) row.push_back(c.cell(r, cm));
    if (cc >= 0) {
      row.push_back(c.cell(r, cc));
      gained += c.cell(r, cc) == "gained";
      lost += c.cell(r, cc) == "lost";
    }
    rows.push_back(row);
  }
  std::string intro = "<p>" + std::to_string(n) + " training scenarios";
  if (!factors.empty()) {
    std::string f;
    for (const std::string& k : factors) f += (f.empty() ? "" : ", ") + human_label(k);
    intro += ", named by their factors (" + f + ")";
  }
  intro += ".";
  if (cc >= 0)
    intro += " The recommendation gains " + std::to_string(gained) + " and loses " +
             std::to_string(lost) + " of them against the baseline.";
  intro += "</p>\n";

  // The figure: a row per scenario (the first at the top), two bars (egress times).
  const std::size_t m = std::min(n, kMaxFigureScenarios);
  std::vector<double> times;
  for (std::size_t r = 0; r < m; ++r) {
    times.push_back(c.num(r, bt));
    times.push_back(c.num(r, st));
  }
  const auto tr = range_of(times);
  const double tmax = std::isfinite(tr.second) && tr.second > 0 ? tr.second * 1.08 : 1.0;
  std::vector<std::string> shown(names.begin(), names.begin() + static_cast<long>(m));
  std::size_t longest = 0;
  for (const std::string& s : shown) {
    const auto [a, b] = wrap_label(s);
    longest = std::max({longest, a.size(), b.size()});
  }
  std::string key;
  if (longest > 40) {  // too long for the margin: numbers, and the names in the caption
    key = " Scenarios by number:";
    for (std::size_t i = 0; i < m; ++i) {
      key += (i == 0 ? " " : "; ") + std::to_string(i + 1) + " " + shown[i];
      shown[i] = std::to_string(i + 1);
    }
    key += ".";
  }
  std::vector<std::string> labels;  // bottom to top
  for (std::size_t i = m; i-- > 0;) labels.push_back(shown[i]);
  constexpr double kRow = 40.0, kW = 1000.0;
  const double h = kRow * static_cast<double>(std::max<std::size_t>(m, 1)) + 110.0;
  const MapMargin mm = map_margin(labels, kW, 0.12);
  const std::string more =
      m < n ? " The first " + std::to_string(m) + " of " + std::to_string(n) + " are shown." : "";
  const FigureFiles f = render(
      figs, "scenarios",
      "Baseline (orange) against the recommendation (blue), scenario by scenario: bar length = "
      "egress time; a cross = did not egress." +
          more + key,
      kW, h, [&] {
        category_bar_frame(mm, tmax, labels, "egress time [s]", "scenario");
        std::vector<PLFLT> fx, fy;
        for (std::size_t r = 0; r < m; ++r) {
          const double y = static_cast<double>(m - 1 - r);
          const auto bar = [&](double off, int oc, int tc, int colour) {
            const double t = c.num(r, tc);
            if (c.cell(r, oc) == "egressed" && std::isfinite(t)) {
              fill_area({0, t, t, 0},
                        {y + off - 0.17, y + off - 0.17, y + off + 0.17, y + off + 0.17}, colour);
            } else {
              fx.push_back(0.02 * tmax);
              fy.push_back(y + off);
            }
          };
          bar(0.19, bo, bt, kOrange);
          bar(-0.19, so, st, kBlue);
        }
        if (!fx.empty()) {
          use_font(Font::marker);
          plcol0(kBlack);
          plpoin(static_cast<PLINT>(fx.size()), fx.data(), fy.data(), 5);  // crosses
          use_font(Font::axis_label);
        }
        legend(0, "baseline", kOrange, 1);
        legend(1, "recommended", kBlue, 1);
      });
  return "<h2 id=\"scenarios\">Scenarios: baseline against the recommendation</h2>\n" + intro +
         figure_html(f, "fig-scenarios") + table_html(header, rows);
}

}  // namespace egress::report
