// The run report's time histories on aligned axes: surge and rim speed, slip per axle, pitch,
// sinkage per axle, engine speed with the gear (steps, right axis), normal force per axle and
// buoyancy; first bank contact marked.
#include <plplot/plplot.h>

#include <cmath>

#include "common.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

struct Series {
  std::string label;
  std::vector<double> v;
};
struct Panel {
  std::string ylabel;
  std::vector<Series> series;
};

/// The panels, top to bottom, in display units.
std::vector<Panel> history_panels(const Table& h) {
  const int na = axle_count(h);
  const std::size_t rows = column(h, "t_s").size();
  std::vector<Panel> panels;
  panels.push_back({"speed [m/s]",
                    {{"surge speed", column(h, "surge_speed_m_s")},
                     {"wheel rim speed", column(h, "wheel_rim_speed_m_s")}}});
  Panel slip{"slip [-]", {}}, sink{"sinkage [mm]", {}}, force{"force [kN]", {}};
  for (int a = 1; a <= na; ++a) {
    const std::string k = "axle" + std::to_string(a);
    slip.series.push_back({"axle " + std::to_string(a), column(h, k + "_slip")});
    std::vector<double> z = column(h, k + "_sinkage_m");
    for (double& v : z) v *= 1000.0;
    sink.series.push_back({"axle " + std::to_string(a), z});
    std::vector<double> n = column(h, k + "_normal_force_N");
    for (double& v : n) v /= 1000.0;
    force.series.push_back({"normal force, axle " + std::to_string(a), n});
  }
  std::vector<double> buoy = column(h, "body_buoyancy_N");
  for (double& v : buoy) v /= 1000.0;
  force.series.push_back({"body buoyancy", buoy});
  std::vector<double> wheel_buoy(rows, 0.0);
  for (int a = 1; a <= na; ++a) {
    const std::vector<double> b = column(h, "axle" + std::to_string(a) + "_buoyancy_N");
    for (std::size_t i = 0; i < b.size(); ++i) wheel_buoy[i] += b[i] / 1000.0;
  }
  force.series.push_back({"wheel buoyancy (all)", wheel_buoy});
  panels.push_back(slip);
  panels.push_back({"pitch [deg]", {{"pitch (nose up +)", column(h, "pitch_deg")}}});
  panels.push_back(sink);
  panels.push_back({"engine [rpm]", {{"engine speed", column(h, "engine_rpm")}}});
  panels.push_back(force);
  return panels;
}

/// The gear on the right axis of the engine panel. A discrete signal: held between samples,
/// changing at the sample where it changed (drawn as steps, not as ramps between samples).
void draw_gear(const std::vector<double>& t, const std::vector<double>& gear,
               std::pair<double, double> tr, std::pair<double, double> yr) {
  const auto gr = range_of(gear);
  const double g1 = std::isfinite(gr.second) ? gr.second + 0.5 : 1.5;
  plwind(tr.first, tr.second, 0.5, g1);
  plcol0(kBlack);
  use_font(Font::tick_label);
  plbox("", 0, 0, "cmstv", 1, 0);
  use_font(Font::axis_label);
  plmtex("r", 3.0, 0.5, 0.5, "gear [-]");
  std::vector<double> ts, gs;
  for (std::size_t k = 0; k < t.size() && k < gear.size(); ++k) {
    if (k > 0) {
      ts.push_back(t[k]);
      gs.push_back(gear[k - 1]);
    }
    ts.push_back(t[k]);
    gs.push_back(gear[k]);
  }
  line(ts, gs, kPurple, 1.2, 1);  // a colour no other line of this figure uses
  plwind(tr.first, tr.second, yr.first, yr.second);
  legend(1, "gear (right axis)", kPurple, 1);
}

}  // namespace

std::string time_histories(const Table& h, const json& summary, const fs::path& figs) {
  const std::vector<double> t = column(h, "t_s");
  const auto tr = range_of(t);
  const double t_contact = first_contact(summary);
  const std::vector<Panel> panels = history_panels(h);
  const std::vector<double> gear = column(h, "gear");
  const FigureFiles f = render(
      figs, "time_histories",
      "Time histories on aligned axes (dashed grey: first bank contact); gear on the right axis "
      "of the engine panel.",
      1000, 1240, [&] {
        const double top = 0.97, bottom = 0.065, gap = 0.018;
        const double hgt =
            (top - bottom - gap * (panels.size() - 1)) / static_cast<double>(panels.size());
        for (std::size_t k = 0; k < panels.size(); ++k) {
          const double y1 = top - k * (hgt + gap), y0 = y1 - hgt;
          std::vector<double> all;
          for (const Series& s : panels[k].series) all.insert(all.end(), s.v.begin(), s.v.end());
          const auto yr = padded(range_of(all), 0.08);
          const bool last = k + 1 == panels.size();
          panel({.x0 = 0.12, .x1 = 0.68, .y0 = y0, .y1 = y1},
                {.x0 = tr.first, .x1 = tr.second, .y0 = yr.first, .y1 = yr.second},
                last ? "time t [s]" : "", panels[k].ylabel, "", last);
          if (t_contact >= 0) line({t_contact, t_contact}, {yr.first, yr.second}, kGrey, 0.8, 2);
          for (std::size_t j = 0; j < panels[k].series.size(); ++j) {
            line(t, panels[k].series[j].v, series_colour(j), 1.5, 1 + static_cast<int>(j % 4));
            legend(static_cast<int>(j), panels[k].series[j].label, series_colour(j),
                   1 + static_cast<int>(j % 4));
          }
          if (panels[k].ylabel == "engine [rpm]") draw_gear(t, gear, tr, yr);
        }
      });
  return "<h2 id=\"time-histories\">Time histories</h2>\n" + figure_html(f, "fig-time-histories");
}

}  // namespace egress::report
