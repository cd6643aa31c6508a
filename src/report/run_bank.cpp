// The run report's bank figures: the vehicle on the bank to scale (the scene of
// run_scene.cpp: water, soil zones, original and rutted profile, the goal line, the vehicle's
// snapshots with their labels, a key above) and the rut depth along the bank.
#include <plplot/plplot.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common.hpp"
#include "egress/report/report.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

/// Water (under the surface), ground by soil zone, then the profiles, zone ends and goal line.
void draw_ground(const Scene& s) {
  fill_area({s.x0, s.x1, s.x1, s.x0}, {s.y0, s.y0, s.water_level, s.water_level}, kWater);
  std::vector<double> cuts = {s.x0};
  for (double z : s.zone_ends) {
    if (z > s.x0 && z < s.x1) cuts.push_back(z);
  }
  cuts.push_back(s.x1);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    std::vector<double> fx, fy;
    for (const Point& q : clip_polyline(s.current, cuts[k], cuts[k + 1])) {
      fx.push_back(q.x);
      fy.push_back(q.y);
    }
    if (fx.size() < 2) continue;
    fx.push_back(fx.back());
    fy.push_back(s.y0);
    fx.push_back(fx.front());
    fy.push_back(s.y0);
    fill_area(fx, fy, k % 2 == 0 ? kSoil1 : kSoil2);
  }
  std::vector<double> ox, oy, cx, cy;
  for (const Point& q : s.original) {
    ox.push_back(q.x);
    oy.push_back(q.y);
  }
  for (const Point& q : s.current) {
    cx.push_back(q.x);
    cy.push_back(q.y);
  }
  line({s.x0, s.x1}, {s.water_level, s.water_level}, kBlue, 1.2, 1);
  line(ox, oy, kDarkGrey, 1.0, 2);
  line(cx, cy, kRut, 1.6, 1);
  for (double z : s.zone_ends) {
    if (z > s.x0 && z < s.x1) line({z, z}, {s.y0, s.y1}, kGrey, 0.8, 3);
  }
  if (std::isfinite(s.goal_x) && s.goal_x > s.x0 && s.goal_x < s.x1) {
    line({s.goal_x, s.goal_x}, {s.y0, s.y1}, kBlack, 1.0, 2);
    text(s.goal_x - 0.1, s.y1 - 0.25 * (s.y1 - s.y0) / 4, "goal x = " + fmt(s.goal_x, 3) + " m",
         1.0, kBlack, Font::annotation);
  }
}

/// One snapshot: body boxes, wheels, struts and its label (placed by place_labels: no two
/// overlap).
void draw_snapshot(const VehicleSnapshot& v) {
  const int c = v.colour;
  for (const auto& box : v.boxes) {
    std::vector<double> bx, by;
    for (const Point& q : box) {
      bx.push_back(q.x);
      by.push_back(q.y);
    }
    bx.push_back(box.front().x);
    by.push_back(box.front().y);
    line(bx, by, c, 1.4);
  }
  for (std::size_t a = 0; a < v.wheel_centres.size(); ++a) {
    std::vector<double> wx, wy;
    for (int j = 0; j <= 48; ++j) {
      const double th = 2 * std::numbers::pi * j / 48;
      wx.push_back(v.wheel_centres[a].x + v.wheel_radii[a] * std::cos(th));
      wy.push_back(v.wheel_centres[a].y + v.wheel_radii[a] * std::sin(th));
    }
    line(wx, wy, c, 1.4);
    line({v.struts[a].first.x, v.struts[a].second.x}, {v.struts[a].first.y, v.struts[a].second.y},
         c, 0.8);
  }
  text(v.label_at.x, v.label_at.y, v.label, 0.5, c, Font::annotation);
}

/// The key, above the panel (outside the data).
void draw_key(const Scene& s) {
  plvpor(s.vx0, s.vx1, s.vy1 + 0.01, 1.0);
  plwind(0, 1, 0, 1);
  const std::pair<const char*, std::pair<int, int>> keys[] = {
      {"original bank", {kDarkGrey, 2}},
      {"bank after the run (ruts)", {kRut, 1}},
      {"water surface", {kBlue, 1}},
      {"goal line", {kBlack, 2}}};
  double x = 0.01;
  for (std::size_t k = 0; k < std::size(keys); ++k) {
    line({x, x + 0.04}, {0.5, 0.5}, keys[k].second.first, 1.6, keys[k].second.second);
    text(x + 0.05, 0.38, keys[k].first, 0.0, kBlack, Font::legend);
    // Next entry after this one's text (its width bound, as for the snapshot labels).
    x += 0.09 + text_width_bound(Font::legend, std::string(keys[k].first).size()) /
                    (s.page_w * (s.vx1 - s.vx0));
  }
}

void draw_scene(const Scene& s) {
  panel({.x0 = s.vx0, .x1 = s.vx1, .y0 = s.vy0, .y1 = s.vy1},
        {.x0 = s.x0, .x1 = s.x1, .y0 = s.y0, .y1 = s.y1}, "x [m] (bank coordinate)",
        "elevation [m]", "");
  draw_ground(s);
  for (const VehicleSnapshot& v : s.snapshots) draw_snapshot(v);
  draw_key(s);
}

std::string rut_depth(const Table& bank, const Scene& s, const fs::path& figs) {
  std::vector<Point> rut;
  for (std::size_t r = 0; r < bank.rows.size(); ++r) {
    rut.push_back(
        {bank.num(r, bank.col("x_m")), 1000.0 * (bank.num(r, bank.col("original_elevation_m")) -
                                                 bank.num(r, bank.col("current_elevation_m")))});
  }
  std::vector<double> bx, depth;
  for (const Point& q : clip_polyline(rut, s.x0, s.x1)) {  // rows at any spacing
    bx.push_back(q.x);
    depth.push_back(q.y);
  }
  auto dr = range_of(depth);
  dr.first = 0.0;
  dr = padded(dr, 0.1);
  const FigureFiles figure =
      render(figs, "rut_depth", "Rut depth: original minus rutted bank elevation.", 1000, 260, [&] {
        panel({.x0 = 0.1, .x1 = 0.98, .y0 = 0.22, .y1 = 0.88},
              {.x0 = s.x0, .x1 = s.x1, .y0 = dr.first, .y1 = dr.second}, "x [m] (bank coordinate)",
              "rut depth [mm]", "");
        line(bx, depth, kRut, 1.6);
      });
  return figure_html(figure, "fig-rut-depth");
}

}  // namespace

std::string bank_figures(const fs::path& dir, const Table& hist, const json& summary,
                         const json& inputs, const fs::path& figs) {
  const Table bank = read_table(dir / "bank.csv");
  const Scene s = build_scene(
      bank, hist, inputs, first_contact(summary),
      summary.is_object() ? summary.value("outcome", std::string("end")) : "end", goal_of(summary));
  const FigureFiles f =
      render(figs, "vehicle_on_bank",
             "The vehicle on the bank, to scale: original (dashed) and rutted profile, water "
             "surface, soil zones shaded, the vehicle at regular times and at the events.",
             s.page_w, s.page_h, [&] { draw_scene(s); });
  return "<h2 id=\"vehicle-on-bank\">Vehicle on the bank</h2>\n" +
         figure_html(f, "fig-vehicle-on-bank") + rut_depth(bank, s, figs);
}

}  // namespace egress::report
