// The run report's vehicle and soil data: a side view of the vehicle to scale, the vehicle
// table (masses, angles, buoyancy, drivetrain; the sheet of egress-sim --check), axles, gears
// and tractive effort, soil zones (Bekker and Janosi-Hanamoto values), and a note when the
// bank's name names a soil none of its zones has.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "common.hpp"
#include "egress/io/load.hpp"
#include "model/vehicle_sheet.hpp"

namespace egress::report {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the files' order

namespace {

std::string g4(double v) { return fmt(v, 4); }

const double deg = 180.0 / 3.141592653589793;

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
  const double vx0 = 0.09, vx1 = 0.98, w = 1000;
  // To scale (unless the page would be shorter than 200 or taller than 700 points), with fixed
  // margins for the axis labels: 62 points under the plot, 14 above.
  const double plot_h = w * (vx1 - vx0) / (x1 - x0) * (y1 - y0);
  const double h = std::clamp(std::round(plot_h + 76.0), 200.0, 700.0);
  const double vy0 = 62.0 / h, vy1 = 1.0 - 14.0 / h;
  const FigureFiles f = render(
      figs, "vehicle_side_view",
      "Side view of the vehicle at rest on flat ground, to scale: body boxes, wheels at their "
      "static positions, "
      "axle positions (dashed) and the CG.",
      w, h, [&] {
        panel({.x0 = vx0, .x1 = vx1, .y0 = vy0, .y1 = vy1},
              {.x0 = x0, .x1 = x1, .y0 = y0, .y1 = y1}, "x forward of the CG [m]",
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
               kBlack, Font::annotation);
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
             Font::annotation);
      });
  return figure_html(f, "fig-vehicle-side-view");
}

std::string vehicle_table(const RunInputs& in, const VehicleSheet& sh) {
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
  return kv_table(kv);
}

std::string axle_table(const RunInputs& in, const VehicleSheet& sh) {
  std::string o;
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
  return o;
}

std::string gear_table(const VehicleSheet& sh) {
  std::string o;
  std::vector<std::vector<std::string>> gears;
  for (const GearSheet& g : sh.gears) {
    gears.push_back({std::to_string(g.gear), g4(g.overall_ratio), g4(g.tractive_effort),
                     g4(g.effort_to_grade), g4(g.top_speed)});
  }
  o += table_html({"gear", "overall ratio [-]", "tractive effort [N]",
                   "effort / (weight sin slope) [-]", "speed at max rpm [m/s]"},
                  gears);
  return o;
}

std::string soil_table(const RunInputs& in) {
  std::string o;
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
  return o;
}

std::string bank_name_note(const RunInputs& in) {
  std::string o;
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

}  // namespace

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
  return "<h2 id=\"vehicle\">Vehicle data</h2>\n" + side_view(in, sh, figs) +
         vehicle_table(in, sh) + axle_table(in, sh) + gear_table(sh) + soil_table(in) +
         bank_name_note(in);
}

}  // namespace egress::report
