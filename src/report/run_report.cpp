// The report of one run (egress-sim's folder, or a study's runs/<id>/): the vehicle on the
// bank at regular times and at the events, the rut depth, time histories, summary and inputs.
#include <plplot/plplot.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "common.hpp"
#include "egress/io/load.hpp"
#include "egress/report/report.hpp"
#include "model/vehicle_sheet.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

double deg(double d) { return d * std::numbers::pi / 180.0; }

/// Body point (forward of the CG, above the CG) to the world, pitch nose-up positive.
Point to_world(double xcg, double ecg, double pitch, double bx, double bz) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  return {xcg + bx * c - bz * s, ecg + bx * s + bz * c};
}

std::vector<double> column(const Table& t, const std::string& name) {
  const int c = t.col(name);
  std::vector<double> v(t.rows.size(), std::numeric_limits<double>::quiet_NaN());
  if (c < 0) return v;
  for (std::size_t r = 0; r < t.rows.size(); ++r) v[r] = t.num(r, c);
  return v;
}

/// First bank contact time, or -1 (null in summary.json when the wheels never touched the bank).
double first_contact(const nlohmann::ordered_json& summary) {
  if (!summary.is_object() || !summary.contains("first_contact_time_s")) return -1.0;
  const json& v = summary["first_contact_time_s"];
  return v.is_number() ? v.get<double>() : -1.0;
}

int axle_count(const Table& h) {
  int n = 0;
  while (h.col("axle" + std::to_string(n + 1) + "_x_m") >= 0) ++n;
  return n;
}

}  // namespace

namespace {

/// Snapshot colours, readable on white and on the water and soil fills (no yellow, no sky).
constexpr int kSnapshotColours[] = {kBlue, kVermillion, kGreen, kPurple, kOrange, kDarkGrey};

/// Label size on the page: the font of text(..., 0.7) is 0.7 x PLplot's default 3.5 mm
/// character height (~6.9 pt); widths are taken at 0.62 em per character, wider than the
/// DejaVu Sans average (digits 0.64, lower case ~0.55, space 0.32), so the boxes over-cover.
constexpr double kLabelEm = 0.7 * 3.5 / 25.4 * 72.0 * 1.45,
                 kLabelHeight = 0.7 * 3.5 / 25.4 * 72.0 * 1.7;

/// Places each snapshot's label above its vehicle, raising it until its box overlaps no label
/// placed before it (page coordinates: the scene's mapping of world to page).
void place_labels(Scene& s) {
  const auto page_x = [&](double x) {
    return s.page_w * (s.vx0 + (x - s.x0) / (s.x1 - s.x0) * (s.vx1 - s.vx0));
  };
  const auto page_y = [&](double y) {
    return s.page_h * (s.vy0 + (y - s.y0) / (s.y1 - s.y0) * (s.vy1 - s.vy0));
  };
  const double metres_per_point = (s.y1 - s.y0) / (s.page_h * (s.vy1 - s.vy0));
  for (std::size_t k = 0; k < s.snapshots.size(); ++k) {
    VehicleSnapshot& v = s.snapshots[k];
    v.colour = kSnapshotColours[k % std::size(kSnapshotColours)];
    double top = -1e300, mid = 0.0;
    for (const auto& box : v.boxes) {
      for (const Point& q : box) top = std::max(top, q.y);
    }
    for (std::size_t a = 0; a < v.wheel_centres.size(); ++a) {
      top = std::max(top, v.wheel_centres[a].y + v.wheel_radii[a]);
      mid += v.wheel_centres[a].x / static_cast<double>(v.wheel_centres.size());
    }
    const double w = 0.62 * kLabelEm * static_cast<double>(v.label.size());
    double y = top + 4.0 * metres_per_point;
    for (int tries = 0; tries < 200; ++tries) {
      const double x0 = page_x(mid) - w / 2, x1 = page_x(mid) + w / 2, y0 = page_y(y) - 1.0,
                   y1 = page_y(y) + kLabelHeight;
      bool clear = true;
      for (std::size_t j = 0; j < k; ++j) {
        const VehicleSnapshot& o = s.snapshots[j];
        clear =
            clear && (x1 <= o.label_x0 || o.label_x1 <= x0 || y1 <= o.label_y0 || o.label_y1 <= y0);
      }
      if (clear) {
        v.label_at = {mid, y};
        v.label_x0 = x0;
        v.label_x1 = x1;
        v.label_y0 = y0;
        v.label_y1 = y1;
        break;
      }
      y += 2.0 * metres_per_point;
    }
  }
}

/// The scene from the run's files, read once by the caller. t_contact: first bank contact
/// (-1: none); outcome: the label of the last snapshot.
Scene build_scene(const Table& bank, const Table& hist, const json& inputs, double t_contact,
                  const std::string& outcome, double goal_x) {
  if (hist.rows.empty()) throw std::runtime_error("history.csv has no rows");
  Scene s;
  s.goal_x = goal_x;
  const std::vector<double> bx = column(bank, "x_m"), bo = column(bank, "original_elevation_m"),
                            bc = column(bank, "current_elevation_m");
  const json& bankj = inputs.at("bank");
  s.water_level = bankj.value("water_level_m", 0.0);
  if (bankj.contains("soil_zones")) {
    for (const json& z : bankj["soil_zones"]) {
      if (z.contains("end_x_m")) s.zone_ends.push_back(z["end_x_m"].get<double>());
    }
  }
  const json& veh = inputs.at("vehicle");
  std::vector<double> radii, axle_x;
  for (const json& a : veh.at("axles")) {
    radii.push_back(a.at("wheel").at("radius_m").get<double>());
    axle_x.push_back(a.at("x_m").get<double>());
  }
  const std::vector<double> t = column(hist, "t_s"), x = column(hist, "x_m"),
                            e = column(hist, "elevation_m"), p = column(hist, "pitch_deg");
  const int na = axle_count(hist);

  // Snapshot times: 3 regular ones over the run, plus first contact, maximum pitch and the end
  // (at most 6 vehicles: more overprint each other).
  const double t_end = t.back();
  std::vector<std::pair<double, std::string>> times;
  for (int k = 0; k < 3; ++k) times.emplace_back(t_end * k / 3.0, "");
  if (t_contact >= 0) times.emplace_back(t_contact, "first contact");
  std::size_t imax = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] > p[imax]) imax = i;
  }
  times.emplace_back(t[imax], "max pitch");
  times.emplace_back(t_end, outcome);
  std::sort(times.begin(), times.end());
  // Nearest history row per time; drop regular times that fall within 0.4 s of an event.
  std::vector<std::pair<std::size_t, std::string>> picks;
  for (const auto& [tt, label] : times) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (std::abs(t[i] - tt) < std::abs(t[best] - tt)) best = i;
    }
    if (label.empty()) {
      bool near_event = false;
      for (const auto& [t2, l2] : times)
        near_event = near_event || (!l2.empty() && std::abs(t2 - tt) < 0.4);
      if (near_event) continue;
    }
    if (!picks.empty() && picks.back().first == best) {
      if (!label.empty()) picks.back().second += (picks.back().second.empty() ? "" : ", ") + label;
      continue;
    }
    picks.emplace_back(best, label);
  }
  for (const auto& [i, label] : picks) {
    VehicleSnapshot v;
    v.t = t[i];
    v.label = "t = " + fmt(t[i], 3) + " s" + (label.empty() ? "" : " (" + label + ")");
    const double pitch = deg(p[i]);
    for (int a = 0; a < na; ++a) {
      const std::string k = "axle" + std::to_string(a + 1);
      const Point c{hist.num(i, hist.col(k + "_x_m")), hist.num(i, hist.col(k + "_elevation_m"))};
      v.wheel_centres.push_back(c);
      v.wheel_radii.push_back(
          a < static_cast<int>(radii.size()) ? radii[static_cast<std::size_t>(a)] : 0.3);
      const double ax =
          a < static_cast<int>(axle_x.size()) ? axle_x[static_cast<std::size_t>(a)] : 0.0;
      v.struts.emplace_back(to_world(x[i], e[i], pitch, ax, 0.0), c);
    }
    for (const json& b : veh.at("body").at("boxes")) {
      const double xf = b.at("x_front_m"), xr = b.at("x_rear_m"), zt = b.at("top_m"),
                   zb = b.at("bottom_m");
      v.boxes.push_back({to_world(x[i], e[i], pitch, xr, zb), to_world(x[i], e[i], pitch, xf, zb),
                         to_world(x[i], e[i], pitch, xf, zt), to_world(x[i], e[i], pitch, xr, zt)});
    }
    s.snapshots.push_back(std::move(v));
  }

  // Window: the snapshots with 2 m either side, the bank below, 1 m above the highest roof.
  double xmin = 1e300, xmax = -1e300, ymax = s.water_level, ymin = 1e300;
  for (const VehicleSnapshot& v : s.snapshots) {
    for (const auto& box : v.boxes) {
      for (const Point& q : box) {
        xmin = std::min(xmin, q.x);
        xmax = std::max(xmax, q.x);
        ymax = std::max(ymax, q.y);
      }
    }
    for (std::size_t a = 0; a < v.wheel_centres.size(); ++a) {
      xmin = std::min(xmin, v.wheel_centres[a].x - v.wheel_radii[a]);
      xmax = std::max(xmax, v.wheel_centres[a].x + v.wheel_radii[a]);
      ymin = std::min(ymin, v.wheel_centres[a].y - v.wheel_radii[a]);
    }
  }
  s.x0 = xmin - 2.0;
  s.x1 = xmax + 2.0;
  // The whole climb: up to past the goal line (the crest by default), also for a run that
  // stopped short of it.
  if (std::isfinite(s.goal_x)) s.x1 = std::max(s.x1, s.goal_x + 2.0);
  for (std::size_t i = 0; i < bx.size(); ++i) {
    if (bx[i] < s.x0 || bx[i] > s.x1) continue;
    ymin = std::min({ymin, bo[i], bc[i]});
    ymax = std::max(ymax, bo[i]);
  }
  s.y0 = ymin - 0.4;
  s.y1 = ymax + 1.2;
  // To scale: one metre is as long across as up. Page height follows; if it would exceed
  // 900 points, the x window widens instead.
  const double scale = s.page_w * (s.vx1 - s.vx0) / (s.x1 - s.x0);  // points per metre
  double h = (s.y1 - s.y0) * scale / (s.vy1 - s.vy0);
  if (h < 340) {
    const double extra = (340 * (s.vy1 - s.vy0) / scale - (s.y1 - s.y0)) / 2;
    s.y0 -= extra;
    s.y1 += extra;
    h = 340;
  }
  if (h > 900) {
    h = 900;
    const double width_m = (s.y1 - s.y0) * s.page_w * (s.vx1 - s.vx0) / (h * (s.vy1 - s.vy0));
    const double mid = 0.5 * (s.x0 + s.x1);
    s.x0 = mid - width_m / 2;
    s.x1 = mid + width_m / 2;
  }
  s.page_h = std::round(h);
  // The profile over the final window.
  for (std::size_t i = 0; i < bx.size(); ++i) {
    if (bx[i] < s.x0 || bx[i] > s.x1) continue;
    s.original.push_back({bx[i], bo[i]});
    s.current.push_back({bx[i], bc[i]});
  }
  // The rounding of the page height changes the scale slightly: recompute y1 so the aspect
  // is exact.
  s.y1 = s.y0 + (s.x1 - s.x0) * s.page_h * (s.vy1 - s.vy0) / (s.page_w * (s.vx1 - s.vx0));
  place_labels(s);
  return s;
}

}  // namespace

double goal_of(const nlohmann::ordered_json& summary) {
  if (summary.is_object() && summary.contains("goal_x_m") && summary["goal_x_m"].is_number()) {
    return summary["goal_x_m"].get<double>();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Scene vehicle_scene(const fs::path& dir) {
  const nlohmann::ordered_json summary = fs::exists(dir / "summary.json")
                                             ? read_json(dir / "summary.json")
                                             : nlohmann::ordered_json::object();
  return build_scene(read_table(dir / "bank.csv"), read_table(dir / "history.csv"),
                     read_json(dir / "inputs.json"), first_contact(summary),
                     summary.value("outcome", std::string("end")), goal_of(summary));
}

namespace {

void draw_scene(const Scene& s) {
  panel(s.vx0, s.vx1, s.vy0, s.vy1, s.x0, s.x1, s.y0, s.y1, "x [m] (bank coordinate)",
        "elevation [m]", "");
  // Water (under the surface), ground by soil zone, then the profiles.
  fill_area({s.x0, s.x1, s.x1, s.x0}, {s.y0, s.y0, s.water_level, s.water_level}, kWater);
  std::vector<double> cuts = {s.x0};
  for (double z : s.zone_ends) {
    if (z > s.x0 && z < s.x1) cuts.push_back(z);
  }
  cuts.push_back(s.x1);
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    std::vector<double> fx, fy;
    for (const Point& q : s.current) {
      if (q.x < cuts[k] || q.x > cuts[k + 1]) continue;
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
         1.0, kBlack, 0.7);
  }
  for (std::size_t k = 0; k < s.snapshots.size(); ++k) {
    const VehicleSnapshot& v = s.snapshots[k];
    const int c = v.colour;
    double top = -1e300, mid = 0.0;
    for (const auto& box : v.boxes) {
      std::vector<double> bx, by;
      for (const Point& q : box) {
        bx.push_back(q.x);
        by.push_back(q.y);
        top = std::max(top, q.y);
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
      mid += v.wheel_centres[a].x / static_cast<double>(v.wheel_centres.size());
    }
    (void)top;
    (void)mid;
    // Placed by place_labels: no two overlap.
    text(v.label_at.x, v.label_at.y, v.label, 0.5, c, 0.7);
  }
  // The key, above the panel (outside the data).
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
    text(x + 0.05, 0.38, keys[k].first, 0.0, kBlack, 0.75);
    // Next entry after this one's text (0.62 em per character, as for the snapshot labels).
    x += 0.09 + 0.62 * 0.75 * 3.5 / 25.4 * 72.0 * 1.45 *
                    static_cast<double>(std::string(keys[k].first).size()) /
                    (s.page_w * (s.vx1 - s.vx0));
  }
}

}  // namespace

namespace {

std::string g4(double v) { return fmt(v, 4); }

/// Vehicle data (masses, axles, tyres, suspension, drivetrain, and the static sheet of
/// egress-sim --check) and soil data (Bekker and Janosi-Hanamoto values per zone), from the
/// resolved inputs; numbers to 4 significant figures. Inputs that no longer validate (an older
/// format): a sentence instead of the tables.
std::string vehicle_and_soil_tables(const json& inputs, const fs::path& dir, const fs::path& figs);

/// Side view of the vehicle at rest on flat ground, to scale: body boxes (filled, outlined),
/// wheels at their static positions, axle positions, the CG.
std::string side_view(const RunInputs& in, const VehicleSheet& sh, const fs::path& figs) {
  const Vehicle& v = in.vehicle;
  double x0 = 1e300, x1 = -1e300, ytop = 0;
  for (const BodyBox& b : v.boxes) {
    x0 = std::min(x0, b.x_rear);
    x1 = std::max(x1, b.x_front);
    ytop = std::max(ytop, sh.cg_height - b.z_top);
  }
  std::vector<double> wheel_y;
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const Axle& a = v.axles[i];
    const double y = sh.cg_height - (a.suspension.free_position - sh.axles[i].static_deflection);
    wheel_y.push_back(y);
    x0 = std::min(x0, a.x - a.wheel.radius);
    x1 = std::max(x1, a.x + a.wheel.radius);
    ytop = std::max(ytop, y + a.wheel.radius);
  }
  x0 -= 0.4;
  x1 += 0.4;
  const double y0 = -0.25, y1 = ytop + 0.45;
  const double vx0 = 0.09, vx1 = 0.98, vy0 = 0.16, vy1 = 0.95, w = 1000;
  const double h = std::round(w * (vx1 - vx0) / (x1 - x0) * (y1 - y0) / (vy1 - vy0));
  const FigureFiles f = render(
      figs, "vehicle_side_view",
      "Side view of the vehicle at rest on flat ground, to scale: body boxes, wheels at their "
      "static positions, "
      "axle positions (dashed) and the CG.",
      w, std::clamp(h, 200.0, 700.0), [&] {
        panel(vx0, vx1, vy0, vy1, x0, x1, y0, y1, "x forward of the CG [m]",
              "height above ground [m]", "");
        fill_area({x0, x1, x1, x0}, {y0, y0, 0, 0}, kSoil1);
        line({x0, x1}, {0, 0}, kDarkGrey, 1.0);
        for (const BodyBox& b : v.boxes) {
          const double yb = sh.cg_height - b.z_bottom, yt = sh.cg_height - b.z_top;
          fill_area({b.x_rear, b.x_front, b.x_front, b.x_rear}, {yb, yb, yt, yt}, kLightGrey);
          line({b.x_rear, b.x_front, b.x_front, b.x_rear, b.x_rear}, {yb, yb, yt, yt, yb}, kBlack,
               1.2);
        }
        for (std::size_t i = 0; i < v.axles.size(); ++i) {
          const Axle& a = v.axles[i];
          std::vector<double> wx, wy, rx, ry;
          for (int j = 0; j <= 64; ++j) {
            const double th = 2 * 3.141592653589793 * j / 64;
            wx.push_back(a.x + a.wheel.radius * std::cos(th));
            wy.push_back(wheel_y[i] + a.wheel.radius * std::sin(th));
            rx.push_back(a.x + a.wheel.rim_radius * std::cos(th));
            ry.push_back(wheel_y[i] + a.wheel.rim_radius * std::sin(th));
          }
          line(wx, wy, kBlue, 1.6);
          line(rx, ry, kBlue, 0.8);
          line({a.x, a.x}, {0, y1}, kGrey, 0.8, 2);
          text(a.x, y1 - 0.12, "axle " + std::to_string(i + 1) + ": x = " + fmt(a.x, 4) + " m", 0.5,
               kBlack, 0.7);
        }
        // The CG: a marked circle and its height.
        std::vector<double> cx, cy;
        for (int j = 0; j <= 32; ++j) {
          const double th = 2 * 3.141592653589793 * j / 32;
          cx.push_back(0.06 * std::cos(th));
          cy.push_back(sh.cg_height + 0.06 * std::sin(th));
        }
        line(cx, cy, kVermillion, 1.6);
        line({-0.06, 0.06}, {sh.cg_height, sh.cg_height}, kVermillion, 1.2);
        line({0, 0}, {sh.cg_height - 0.06, sh.cg_height + 0.06}, kVermillion, 1.2);
        text(0.1, sh.cg_height + 0.08, "CG, " + fmt(sh.cg_height, 3) + " m up", 0.0, kVermillion,
             0.7);
      });
  return figure_html(f, "fig-vehicle-side-view");
}

std::string vehicle_and_soil_tables(const json& inputs, const fs::path& dir, const fs::path& figs) {
  RunInputs in;
  io::ResolvedRun resolved;
  try {
    resolved = io::resolve_run_document(inputs, dir / "inputs.json");
    in = io::parse_run(resolved);
  } catch (const io::InputError& e) {
    return "<p>No vehicle and soil tables: inputs.json does not validate with this version (" +
           escape(e.what()) + ").</p>\n";
  }
  const VehicleSheet sh = vehicle_sheet(in);
  const double deg = 180.0 / 3.141592653589793;
  std::string o = "<h2 id=\"vehicle\">Vehicle data</h2>\n" + side_view(in, sh, figs);
  std::vector<std::pair<std::string, std::string>> kv = {
      {"vehicle", in.vehicle.name},
      {"sprung mass [kg]", g4(in.vehicle.body_mass)},
      {"total mass [kg]", g4(sh.total_mass)},
      {"pitch inertia [kg m^2]", g4(in.vehicle.body_pitch_inertia)},
      {"wheelbase [m]", g4(sh.wheelbase)},
      {"CG height above flat ground, static [m]", g4(sh.cg_height)},
      {"approach / departure / break-over angle [deg]",
       g4(sh.approach_angle * deg) + " / " + g4(sh.departure_angle * deg) + " / " +
           g4(sh.breakover_angle * deg) + " (bank slope " + g4(sh.bank_slope * deg) + ")"},
      {"displaced volume [m^3], buoyancy / weight [-]",
       g4(sh.displaced_volume) + ", " + g4(sh.float_ratio)},
  };
  double t_max = 0, w_max = 0;
  for (double t : in.vehicle.drivetrain.map_torque) t_max = std::max(t_max, t);
  for (double w : in.vehicle.drivetrain.map_speed) w_max = std::max(w_max, w);
  kv.emplace_back("max engine torque [N m], at most [rpm]",
                  g4(t_max) + ", " + g4(w_max * 60 / (2 * 3.141592653589793)));
  std::string ratios;
  for (double g : in.vehicle.drivetrain.gear_ratios) ratios += (ratios.empty() ? "" : ", ") + g4(g);
  kv.emplace_back("gear ratios [-]", ratios);
  kv.emplace_back("final drive ratio [-]", g4(in.vehicle.drivetrain.final_drive_ratio));
  o += kv_table(kv);
  std::vector<std::vector<std::string>> axles;
  for (std::size_t i = 0; i < in.vehicle.axles.size(); ++i) {
    const Axle& a = in.vehicle.axles[i];
    const AxleSheet& as = sh.axles[i];
    axles.push_back({std::to_string(i + 1), g4(a.x), g4(a.unsprung_mass),
                     std::to_string(a.wheel.count), g4(a.wheel.radius), g4(a.wheel.width),
                     g4(a.suspension.spring_rate), g4(as.ground_load), g4(as.static_deflection),
                     g4(as.travel_to_bump_stop) + (as.on_bump_stop ? " (on the stop)" : "")});
  }
  o += table_html(
      {"axle", "x [m]", "unsprung mass [kg]", "wheels", "tyre radius [m]", "tyre width [m]",
       "spring rate [N/m]", "static load [N]", "static deflection [m]", "travel to bump stop [m]"},
      axles);
  std::vector<std::vector<std::string>> gears;
  for (const GearSheet& g : sh.gears) {
    gears.push_back({std::to_string(g.gear), g4(g.overall_ratio), g4(g.tractive_effort),
                     g4(g.effort_to_grade), g4(g.top_speed)});
  }
  o += table_html({"gear", "overall ratio [-]", "tractive effort [N]",
                   "effort / (weight sin slope) [-]", "speed at max rpm [m/s]"},
                  gears);
  o += "<h2 id=\"soil\">Soil data</h2>\n";
  std::vector<std::vector<std::string>> soils;
  for (std::size_t z = 0; z < in.bank.zones.size(); ++z) {
    const SoilZone& zone = in.bank.zones[z];
    const Soil& soil = zone.soil;
    soils.push_back({std::to_string(z + 1), soil.name,
                     z + 1 < in.bank.zones.size() ? g4(zone.end_x) : "end", g4(soil.n), g4(soil.kc),
                     g4(soil.kphi), g4(soil.cohesion), g4(soil.friction_angle * deg),
                     g4(soil.shear_modulus_k)});
  }
  o += table_html({"zone", "soil", "to x [m]", "n [-]", "kc [N/m^(n+1)]", "kphi [N/m^(n+2)]",
                   "c [Pa]", "phi [deg]", "K [m]"},
                  soils);
  // The bank's name describes its soil when written; a --set or a design factor may have changed
  // it.
  const auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  const std::string bank_name = lower(in.bank.name);
  bool named = false;
  for (const SoilZone& zone : in.bank.zones) {
    const std::string first = lower(zone.soil.name.substr(0, zone.soil.name.find(',')));
    if (!first.empty() && bank_name.find(first) != std::string::npos) named = true;
  }
  bool names_a_soil = false;
  for (const char* word : {"loam", "sand", "clay", "snow", "silt", "mud", "gravel", "peat"}) {
    names_a_soil = names_a_soil || bank_name.find(word) != std::string::npos;
  }
  if (names_a_soil && !named) {
    o += "<p class=\"notes\"><b>Note:</b> the bank's name \"" + escape(in.bank.name) +
         "\" names a soil that is not among its soil zones (changed by --set or a design "
         "factor?).</p>\n";
  }
  return o;
}

/// The validation page's verdict line (docs/validation.md of the sources this program was
/// built from), for the provenance of the numbers.
std::string validation_section() {
  std::string o = "<h2 id=\"validation\">Provenance: validation</h2>\n";
  std::ifstream in(fs::path(EGRESS_REPORT_SOURCE_DIR) / "docs" / "validation.md");
  std::string line, verdict;
  while (std::getline(in, line)) {
    if (line.find("cases pass.") != std::string::npos) verdict = line;
  }
  if (verdict.empty())
    return o + "<p>docs/validation.md was not found with the sources of this build.</p>\n";
  return o + "<p>" + escape(verdict) +
         " Each physics case of the test suite (closed form, expected, computed, tolerance) "
         "is listed in docs/validation.md, regenerated by <code>bash "
         "scripts/validation-page.sh</code>.</p>\n";
}

}  // namespace

std::string run_report(const fs::path& dir, const fs::path& figs, std::vector<std::string>& notes) {
  std::string body;
  nlohmann::ordered_json summary;  // in the file's order, for the table
  if (fs::exists(dir / "summary.json")) {
    summary = read_json(dir / "summary.json");
  } else {
    notes.push_back("summary.json is missing (the run did not finish writing its outputs)");
  }
  json inputs;
  if (fs::exists(dir / "inputs.json")) {
    inputs = read_json(dir / "inputs.json");
  } else {
    notes.push_back("inputs.json is missing: no vehicle drawing and no inputs table");
  }

  // Summary table.
  if (summary.is_object()) {
    std::vector<std::pair<std::string, std::string>> rows;
    for (const auto& [k, v] : summary.items()) {
      if (k == "wall_time_s") continue;
      rows.emplace_back(k, v.is_number_float() ? fmt(v.get<double>(), 4) : value_text(v));
    }
    body += "<h2 id=\"summary\">Summary</h2>\n" + kv_table(rows);
  }

  const bool have_hist = fs::exists(dir / "history.csv");
  if (!have_hist)
    notes.push_back("history.csv is missing: no time histories and no vehicle drawing");
  const Table h = have_hist ? read_table(dir / "history.csv") : Table{};
  const bool hist_rows = !h.rows.empty();
  if (have_hist && !hist_rows)
    notes.push_back("history.csv has no rows (the run ended before its first output)");
  if (hist_rows && fs::exists(dir / "bank.csv") && inputs.is_object()) {
    const Table bank = read_table(dir / "bank.csv");
    const Scene s =
        build_scene(bank, h, inputs, first_contact(summary),
                    summary.is_object() ? summary.value("outcome", std::string("end")) : "end",
                    goal_of(summary));
    const FigureFiles f =
        render(figs, "vehicle_on_bank",
               "The vehicle on the bank, to scale: original (dashed) and rutted profile, water "
               "surface, soil zones shaded, the vehicle at regular times and at the events.",
               s.page_w, s.page_h, [&] { draw_scene(s); });
    body += "<h2 id=\"vehicle-on-bank\">Vehicle on the bank</h2>\n" +
            figure_html(f, "fig-vehicle-on-bank");

    // Rut depth along the bank.
    std::vector<double> bx, depth;
    for (std::size_t r = 0; r < bank.rows.size(); ++r) {
      const double x = bank.num(r, bank.col("x_m"));
      if (x < s.x0 || x > s.x1) continue;
      bx.push_back(x);
      depth.push_back(1000.0 * (bank.num(r, bank.col("original_elevation_m")) -
                                bank.num(r, bank.col("current_elevation_m"))));
    }
    auto dr = range_of(depth);
    dr.first = 0.0;
    dr = padded(dr, 0.1);
    const FigureFiles rut = render(
        figs, "rut_depth", "Rut depth: original minus rutted bank elevation.", 1000, 260, [&] {
          panel(0.1, 0.98, 0.22, 0.88, s.x0, s.x1, dr.first, dr.second, "x [m] (bank coordinate)",
                "rut depth [mm]", "");
          line(bx, depth, kRut, 1.6);
        });
    body += figure_html(rut, "fig-rut-depth");
  }

  if (hist_rows) {
    const int na = axle_count(h);
    const std::vector<double> t = column(h, "t_s");
    const auto tr = range_of(t);
    const double t_contact = first_contact(summary);
    const auto events = [&](double y0, double y1) {
      if (t_contact >= 0) line({t_contact, t_contact}, {y0, y1}, kGrey, 0.8, 2);
    };
    struct Series {
      std::string label;
      std::vector<double> v;
    };
    struct Panel {
      std::string ylabel;
      std::vector<Series> series;
    };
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
    std::vector<double> wheel_buoy(t.size(), 0.0);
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
            panel(0.12, 0.68, y0, y1, tr.first, tr.second, yr.first, yr.second,
                  last ? "time t [s]" : "", panels[k].ylabel, "", last);
            events(yr.first, yr.second);
            for (std::size_t j = 0; j < panels[k].series.size(); ++j) {
              line(t, panels[k].series[j].v, series_colour(j), 1.5, 1 + static_cast<int>(j % 4));
              legend(static_cast<int>(j), panels[k].series[j].label, series_colour(j),
                     1 + static_cast<int>(j % 4));
            }
            if (panels[k].ylabel == "engine [rpm]") {
              const auto gr = range_of(gear);
              const double g1 = std::isfinite(gr.second) ? gr.second + 0.5 : 1.5;
              plwind(tr.first, tr.second, 0.5, g1);
              plcol0(kBlack);
              plbox("", 0, 0, "cmstv", 1, 0);
              plmtex("r", 3.0, 0.5, 0.5, "gear [-]");
              // A discrete signal: held between samples, changing at the sample where it
              // changed (drawn as steps, not as ramps between samples).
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
          }
        });
    body +=
        "<h2 id=\"time-histories\">Time histories</h2>\n" + figure_html(f, "fig-time-histories");
  }

  if (inputs.is_object()) {
    std::vector<std::pair<std::string, std::string>> rows;
    const auto name_of = [&](const char* key) {
      return inputs.contains(key) && inputs[key].is_object()
                 ? inputs[key].value("name", std::string("-"))
                 : std::string("-");
    };
    rows.emplace_back("run", inputs.value("name", std::string("-")));
    rows.emplace_back("vehicle", name_of("vehicle"));
    rows.emplace_back("bank", name_of("bank"));
    rows.emplace_back("driver", name_of("driver"));
    if (inputs.contains("bank") && inputs["bank"].contains("soil_zones")) {
      for (const json& z : inputs["bank"]["soil_zones"]) {
        std::string soil = z.contains("soil") && z["soil"].is_object()
                               ? z["soil"].value("name", std::string("-"))
                               : "-";
        rows.emplace_back(
            "soil zone" + (z.contains("end_x_m") ? " to x = " + value_text(z["end_x_m"]) + " m"
                                                 : std::string(" (last)")),
            soil);
      }
    }
    if (inputs.contains("bank") && inputs["bank"].contains("parametric")) {
      for (const auto& [k, v] : inputs["bank"]["parametric"].items())
        rows.emplace_back("bank " + k, value_text(v));
    }
    rows.emplace_back("water level [m]",
                      value_text(inputs["bank"].value("water_level_m", json(0))));
    if (inputs.contains("driver")) {
      for (const auto& [k, v] : inputs["driver"].items()) {
        if (k != "description" && k != "name") rows.emplace_back("driver " + k, value_text(v));
      }
    }
    if (inputs.contains("initial")) {
      for (const auto& [k, v] : inputs["initial"].items())
        rows.emplace_back("initial " + k, value_text(v));
    }
    body += "<h2 id=\"inputs\">Inputs</h2>\n" + kv_table(rows) +
            "<p>The complete resolved inputs are in inputs.json.</p>\n";
    body += vehicle_and_soil_tables(inputs, dir, figs);
  }
  body += validation_section();
  if (body.empty())
    throw std::runtime_error("no run outputs (summary.json, history.csv, bank.csv, inputs.json)");
  return page("Run report: " + (summary.is_object() ? summary.value("name", std::string("run"))
                                                    : std::string("run")),
              summary.is_object() ? summary.value("outcome", std::string("")) + ": " +
                                        summary.value("reason", std::string(""))
                                  : dir.generic_string(),
              notes, body);
}

}  // namespace egress::report
