// The vehicle-on-bank scene of a run report, from the run's files: snapshot times (regular ones
// and the events), the vehicle's wheels, struts and body boxes at each, the window to scale,
// the labels placed apart. The figure that draws it: run_bank.cpp.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "common.hpp"
#include "egress/report/report.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

std::vector<double> column(const Table& t, const std::string& name) {
  const int c = t.col(name);
  std::vector<double> v(t.rows.size(), std::numeric_limits<double>::quiet_NaN());
  if (c < 0) return v;
  for (std::size_t r = 0; r < t.rows.size(); ++r) v[r] = t.num(r, c);
  return v;
}

std::vector<Point> clip_polyline(const std::vector<Point>& pts, double a, double b) {
  std::vector<Point> out;
  const auto at = [](const Point& p, const Point& q, double x) {
    return Point{x, p.y + (q.y - p.y) * ((x - p.x) / (q.x - p.x))};
  };
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Point& q = pts[i];
    const Point* p = i > 0 ? &pts[i - 1] : nullptr;
    if (p != nullptr && p->x < a && q.x > a) out.push_back(at(*p, q, a));
    if (q.x >= a && q.x <= b) out.push_back(q);
    if (p != nullptr && p->x < b && q.x > b) out.push_back(at(*p, q, b));
  }
  return out;
}

double first_contact(const json& summary) {
  if (!summary.is_object() || !summary.contains("first_contact_time_s")) return -1.0;
  const json& v = summary["first_contact_time_s"];
  return v.is_number() ? v.get<double>() : -1.0;
}

int axle_count(const Table& h) {
  int n = 0;
  while (h.col("axle" + std::to_string(n + 1) + "_x_m") >= 0) ++n;
  return n;
}

double goal_of(const json& summary) {
  if (summary.is_object() && summary.contains("goal_x_m") && summary["goal_x_m"].is_number()) {
    return summary["goal_x_m"].get<double>();
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

double deg(double d) { return d * std::numbers::pi / 180.0; }

/// Body point (forward of the CG, above the CG) to the world, pitch nose-up positive.
Point to_world(double xcg, double ecg, double pitch, double bx, double bz) {
  const double c = std::cos(pitch), s = std::sin(pitch);
  return {xcg + bx * c - bz * s, ecg + bx * s + bz * c};
}

/// Snapshot colours, readable on white and on the water and soil fills (no yellow, no sky).
constexpr int kSnapshotColours[] = {kBlue, kVermillion, kGreen, kPurple, kOrange, kDarkGrey};

/// A snapshot label's box on the page [points] around its anchor. Width: text_width_bound
/// (0.62 em per character). Height: PLplot's SVG puts the baseline 0.4 em below the anchor,
/// and a line of DejaVu Sans reaches 0.93 em above and 0.24 em below its baseline (the
/// font's ascent and descent, what a browser's getBBox() reports), so 0.53 em above and 0.64
/// em below the anchor; the box takes 0.6 and 0.7. tests/report measures the rendered labels
/// in Chromium and checks that each lies inside its box.
constexpr double kLabelAboveEm = 0.6, kLabelBelowEm = 0.7;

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
    const double w = text_width_bound(Font::annotation, v.label.size());
    const double em = font_size(Font::annotation);
    double y = top + (4.0 + kLabelBelowEm * em) * metres_per_point;
    for (int tries = 0; tries < 200; ++tries) {
      const double x0 = page_x(mid) - w / 2, x1 = page_x(mid) + w / 2,
                   y0 = page_y(y) - kLabelBelowEm * em, y1 = page_y(y) + kLabelAboveEm * em;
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

/// The history rows to draw and their event labels: 3 regular times over the run, plus first
/// contact, maximum pitch and the end (at most 6 vehicles: more overprint each other); the
/// nearest row per time, regular times within 0.4 s of an event dropped, events on one row
/// joined.
std::vector<std::pair<std::size_t, std::string>> snapshot_rows(const std::vector<double>& t,
                                                               const std::vector<double>& p,
                                                               double t_contact,
                                                               const std::string& outcome) {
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
  return picks;
}

/// The vehicle at history row i: wheel centres and radii, struts, body boxes in the world.
VehicleSnapshot snapshot_at(const Table& hist, std::size_t i, const std::string& label,
                            const json& veh) {
  std::vector<double> radii, axle_x;
  for (const json& a : veh.at("axles")) {
    radii.push_back(a.at("wheel").at("radius_m").get<double>());
    axle_x.push_back(a.at("x_m").get<double>());
  }
  const double t = hist.num(i, hist.col("t_s")), x = hist.num(i, hist.col("x_m")),
               e = hist.num(i, hist.col("elevation_m"));
  const int na = axle_count(hist);
  VehicleSnapshot v;
  v.t = t;
  v.label = "t = " + fmt(t, 3) + " s" + (label.empty() ? "" : " (" + label + ")");
  const double pitch = deg(hist.num(i, hist.col("pitch_deg")));
  for (int a = 0; a < na; ++a) {
    const std::string k = "axle" + std::to_string(a + 1);
    const Point c{hist.num(i, hist.col(k + "_x_m")), hist.num(i, hist.col(k + "_elevation_m"))};
    v.wheel_centres.push_back(c);
    v.wheel_radii.push_back(a < static_cast<int>(radii.size()) ? radii[static_cast<std::size_t>(a)]
                                                               : 0.3);
    const double ax =
        a < static_cast<int>(axle_x.size()) ? axle_x[static_cast<std::size_t>(a)] : 0.0;
    v.struts.emplace_back(to_world(x, e, pitch, ax, 0.0), c);
  }
  for (const json& b : veh.at("body").at("boxes")) {
    const double xf = b.at("x_front_m"), xr = b.at("x_rear_m"), zt = b.at("top_m"),
                 zb = b.at("bottom_m");
    v.boxes.push_back({to_world(x, e, pitch, xr, zb), to_world(x, e, pitch, xf, zb),
                       to_world(x, e, pitch, xf, zt), to_world(x, e, pitch, xr, zt)});
  }
  return v;
}

/// The window: the snapshots with 2 m either side, the bank below, 1 m above the highest roof,
/// past the goal line; to scale, the page height following (340-900 points: a short scene
/// grows in height, a tall one in width). Fills the profiles over the window.
void fit_window(Scene& s, const Table& bank) {
  const std::vector<double> bx = column(bank, "x_m"), bo = column(bank, "original_elevation_m"),
                            bc = column(bank, "current_elevation_m");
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
  std::vector<Point> original, current;
  for (std::size_t i = 0; i < bx.size(); ++i) {
    original.push_back({bx[i], bo[i]});
    current.push_back({bx[i], bc[i]});
  }
  // The profiles' extremes over the window: at their rows or at the window's edges.
  for (const Point& q : clip_polyline(original, s.x0, s.x1)) ymax = std::max(ymax, q.y);
  for (const std::vector<Point>* profile : {&original, &current}) {
    for (const Point& q : clip_polyline(*profile, s.x0, s.x1)) ymin = std::min(ymin, q.y);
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
  s.original = clip_polyline(original, s.x0, s.x1);
  s.current = clip_polyline(current, s.x0, s.x1);
  // The rounding of the page height changes the scale slightly: recompute y1 so the aspect
  // is exact.
  s.y1 = s.y0 + (s.x1 - s.x0) * s.page_h * (s.vy1 - s.vy0) / (s.page_w * (s.vx1 - s.vx0));
}

}  // namespace

Scene build_scene(const Table& bank, const Table& hist, const json& inputs, double t_contact,
                  const std::string& outcome, double goal_x) {
  if (hist.rows.empty()) throw std::runtime_error("history.csv has no rows");
  Scene s;
  s.goal_x = goal_x;
  const json& bankj = inputs.at("bank");
  s.water_level = bankj.value("water_level_m", 0.0);
  if (bankj.contains("soil_zones")) {
    for (const json& z : bankj["soil_zones"]) {
      if (z.contains("end_x_m")) s.zone_ends.push_back(z["end_x_m"].get<double>());
    }
  }
  const json& veh = inputs.at("vehicle");
  const std::vector<double> t = column(hist, "t_s"), p = column(hist, "pitch_deg");
  for (const auto& [i, label] : snapshot_rows(t, p, t_contact, outcome)) {
    s.snapshots.push_back(snapshot_at(hist, i, label, veh));
  }
  fit_window(s, bank);
  place_labels(s);
  return s;
}

Scene vehicle_scene(const fs::path& dir) {
  const json summary =
      fs::exists(dir / "summary.json") ? read_json(dir / "summary.json") : json::object();
  return build_scene(read_table(dir / "bank.csv"), read_table(dir / "history.csv"),
                     read_json(dir / "inputs.json"), first_contact(summary),
                     summary.value("outcome", std::string("end")), goal_of(summary));
}

}  // namespace egress::report
