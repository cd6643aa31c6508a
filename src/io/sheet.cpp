// Vehicle sheet and warning text (see io/sheet.hpp).
#include "io/sheet.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include "io/validate.hpp"

namespace egress::io {

namespace {

std::string num(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string subject_pointer(const RunInputs& inputs, const PlausibilityWarning& w) {
  const std::string zone = "/bank/soil_zones/" + std::to_string(w.zone) + "/soil";
  switch (w.subject) {
    case WarningSubject::bank_slope:
      return inputs.bank.parametric ? "/bank/parametric/slope_deg" : "/bank/profile";
    case WarningSubject::soil_moduli:
      return zone + "/kphi_N_per_m_n2";
    case WarningSubject::soil_cohesion:
      return zone + "/cohesion_Pa";
    case WarningSubject::water_level:
      return "/bank/water_level_m";
    case WarningSubject::start_x:
      return "/initial/x_m";
    case WarningSubject::fording_depth:
      return "/vehicle/fording_depth_m";
    case WarningSubject::body_interference:
      return "/vehicle/body/boxes/" + std::to_string(w.zone) + "/bottom_m";
  }
  return "";
}

/// "label ......... value unit" lines.
void row(std::ostringstream& o, const std::string& label, const std::string& value) {
  o << "  " << label;
  for (std::size_t i = label.size(); i < 44; ++i) o << ' ';
  o << value << '\n';
}

double rpm(double rad_per_s) { return rad_per_s * 60.0 / (2.0 * std::numbers::pi); }

/// The driver: gears, per-gear shift points, and the levers (hold rule, approach speed,
/// throttle, shift time), each with where its value comes from.
void driver_section(std::ostringstream& o, const ResolvedRun& run, const RunInputs& in,
                    const VehicleSheet& s) {
  const Driver& d = in.driver;
  const Drivetrain& dt = in.vehicle.drivetrain;
  o << "\nDriver '" << d.name << "' ("
    << (d.logic == ShiftLogic::report_rule ? "report_rule" : "hysteresis") << " logic)\n";
  row(o, "gears used",
      std::to_string(d.lowest_gear) + " to " + std::to_string(d.highest_gear) + ", start in " +
          std::to_string(d.start_gear));
  row(o, "minimum time in gear [s]", num(d.min_time_in_gear));
  o << "  gear  upshift [rpm]  downshift [rpm]\n";
  for (int g = 1; g <= d.highest_gear && g <= static_cast<int>(d.upshift_speed.size()); ++g) {
    char line[120];
    std::snprintf(line, sizeof line, "  %-5d %-14s %s\n", g,
                  num(rpm(d.upshift_speed_in(g))).c_str(),
                  num(rpm(d.downshift_speed_in(g))).c_str());
    o << line;
  }
  const HoldGearOnBank& hold = d.hold_gear_on_bank;
  row(o, "hold gear on bank",
      hold.enabled() ? "at most gear " + std::to_string(hold.gear) +
                           " from CG x >= " + num(s.hold_from_x) + " m (" + num(hold.from_toe) +
                           " m before the toe at x = " + num(s.hold_toe_x) + " m)"
                     : std::string("none"));
  const nlohmann::json* driver = run.doc.contains("driver") ? &run.doc.at("driver") : nullptr;
  const bool approach =
      driver != nullptr && driver->is_object() && driver->contains("approach_speed_m_s");
  row(o, "approach speed [m/s]",
      num(in.initial.speed) +
          (approach ? " (the driver's approach_speed_m_s)" : " (initial.speed_m_s)"));
  row(o, "throttle [-]",
      d.throttle == 1.0
          ? std::string("1 (full: the engine map)")
          : num(d.throttle) + " (closed-throttle drag " + num(dt.closed_throttle_drag) + " N m)");
  const SlipLimit& limit = d.slip_limit;
  row(o, "slip limit",
      limit.enabled() ? "throttle down by " + num(limit.throttle_step) + " (to " +
                            num(limit.min_throttle) + ") at slip > " + num(limit.target) +
                            ", back up at or below it; every " + num(limit.interval) + " s"
                      : std::string("none"));
  row(o, "shift time [s]",
      dt.shift_time > 0.0 ? num(dt.shift_time) + " (no engine torque after each gear change)"
                          : std::string("0 (instantaneous shifts)"));
}

/// The fording depth against the water under the wheels at the start and ahead.
void fording_rows(std::ostringstream& o, const VehicleSheet& s) {
  if (!std::isfinite(s.fording_depth)) {
    row(o, "fording depth [m]", "none (no limit: no fording_depth_m in the vehicle file)");
    return;
  }
  const auto versus = [&](double water) {
    return num(water) + (water >= s.fording_depth ? "  >= " : "  < ") + num(s.fording_depth) +
           (water >= s.fording_depth ? " fording depth: FLOODED" : " fording depth");
  };
  row(o, "fording depth [m]",
      num(s.fording_depth) + " (water above the ground under a wheel centre)");
  row(o, "water under the wheels at the start [m]", versus(s.start_wheel_water_depth));
  row(o, "deepest water ahead, to the goal [m]",
      versus(s.deepest_water_ahead) + " (at x = " + num(s.deepest_water_x) + " m)");
}

/// The body outline against the bank's toe and crest, per suspension position.
void body_section(std::ostringstream& o, const RunInputs& in, const VehicleSheet& s) {
  o << "\nBody outline against the bank (the whole outline of the boxes; the rigid vehicle on "
       "two wheels swept over toe, ramp and crest"
    << (in.bank.parametric ? ", crest radius " + num(in.bank.shape.crest_radius) + " m" : "")
    << "; rigid ground, no sinkage)\n";
  const double slope = deg(s.bank_slope);
  for (const InterferenceCase& c : s.interference) {
    o << "  " << c.suspension << ":\n";
    const auto versus = [&](double angle) {
      return num(deg(angle)) + (deg(angle) >= slope ? " >= " : " < ") + num(slope);
    };
    row(o, "  approach, departure, break-over [deg]",
        versus(c.approach_angle) + ", " + versus(c.departure_angle) + ", " +
            versus(c.breakover_angle));
    for (int k = 0; k < kBodyParts; ++k) {
      const PartClearance& p = c.parts[k];
      const std::string label =
          std::string("  ") + body_part_name(k) + " (" + body_part_angle(k) + ") [m]";
      if (!std::isfinite(p.clearance)) {
        row(o, label, "- (never over the bank)");
        continue;
      }
      row(o, label,
          num(p.clearance, 3) + (p.clearance < 0.0 ? " INTO THE BANK" : " clear") +
              " at x = " + num(p.at_x) + " m, box " + std::to_string(p.box + 1) + " (CG x " +
              num(p.cg_x) + " m, pitch " + num(deg(p.pitch), 3) + " deg)");
    }
  }
}

}  // namespace

std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs) {
  return warning_lines(run, inputs, vehicle_sheet(inputs));
}

std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs,
                                       const VehicleSheet& sheet) {
  std::vector<std::string> lines;
  for (const PlausibilityWarning& w : plausibility_warnings(inputs, sheet)) {
    const std::string pointer = subject_pointer(inputs, w);
    std::string value;
    const nlohmann::json::json_pointer jp(pointer);
    if (run.doc.contains(jp) && !run.doc.at(jp).is_structured()) value = value_text(run.doc.at(jp));
    auto [file, inner] = locate(run.origins, pointer);
    lines.push_back("warning: " + format_problem({file, inner, value, w.text}));
  }
  return lines;
}

std::string sheet_text(const ResolvedRun& run, const RunInputs& in) {
  const VehicleSheet s = vehicle_sheet(in, true);
  std::ostringstream o;
  o << "Vehicle and scenario sheet: " << in.name << " (" << run.run_file.generic_string()
    << "; nothing simulated)\n\n";
  o << "Vehicle '" << in.vehicle.name << "'\n";
  row(o, "total mass [kg]", num(s.total_mass));
  row(o, "weight [N]", num(s.weight));
  row(o, "wheelbase [m]", num(s.wheelbase));
  row(o, "CG height above flat ground, static [m]", num(s.cg_height));
  row(o, "static pitch on flat ground [deg]", num(deg(s.static_pitch)));
  row(o, "height (highest box or tyre top) [m]", num(s.vehicle_height));
  o << "\nAxles (static, flat dry ground; bump stops not engaged in the solve)\n";
  o << "  axle  x [m]     load [N]    share [%]  deflection [m]  travel to bump stop [m]\n";
  for (std::size_t i = 0; i < s.axles.size(); ++i) {
    const AxleSheet& a = s.axles[i];
    char line[200];
    std::snprintf(line, sizeof line, "  %-5zu %-9s %-11s %-10s %-15s %s%s\n", i + 1,
                  num(a.x).c_str(), num(a.ground_load).c_str(), num(100 * a.load_fraction).c_str(),
                  num(a.static_deflection).c_str(), num(a.travel_to_bump_stop).c_str(),
                  a.on_bump_stop ? "  ON THE BUMP STOP" : "");
    o << line;
  }
  const double slope = deg(s.bank_slope);
  const auto versus = [&](double angle, const char* where) {
    return num(deg(angle)) + (deg(angle) >= slope ? "  >= " : "  < ") + num(slope) +
           " deg slope (" + where + (deg(angle) >= slope ? ": clears)" : ": touches)");
  };
  o << "\nGeometry against the bank (slope " << num(slope) << " deg)\n";
  row(o, "approach angle [deg]", versus(s.approach_angle, "toe, front overhang"));
  row(o, "departure angle [deg]", versus(s.departure_angle, "toe, rear overhang"));
  row(o, "break-over angle [deg]", versus(s.breakover_angle, "crest, belly"));
  body_section(o, in, s);
  o << "\nWater (level " << num(in.bank.water_level) << " m, bank top " << num(s.bank_top_elevation)
    << " m)\n";
  row(o, "displaced volume, submerged [m^3]", num(s.displaced_volume));
  row(o, "buoyancy / weight, submerged [-]",
      num(s.float_ratio) + (s.float_ratio > 1 ? "  (floats)" : "  (does not float)"));
  row(o, "water depth at which it floats [m]",
      std::isnan(s.float_depth) ? "never (sinks)" : num(s.float_depth));
  row(o, "water depth at the start [m]",
      num(s.start_water_depth) + " (ground " + num(s.start_ground_elevation) +
          " m at x = " + num(in.initial.x) + " m)");
  row(o, "start x [m] vs toe x [m]", num(in.initial.x) + " vs " + num(s.toe_x));
  fording_rows(o, s);
  o << "\nTractive effort at the wheels (max map torque) vs weight x sin(slope) = "
    << num(s.grade_resistance) << " N\n";
  o << "  gear  ratio G_i G_F  effort [N]   effort / grade [-]  speed at max map rpm [m/s]\n";
  for (const GearSheet& g : s.gears) {
    char line[200];
    std::snprintf(line, sizeof line, "  %-5d %-14s %-12s %-19s %s\n", g.gear,
                  num(g.overall_ratio).c_str(), num(g.tractive_effort).c_str(),
                  num(g.effort_to_grade).c_str(), num(g.top_speed).c_str());
    o << line;
  }
  driver_section(o, run, in, s);
  const std::vector<std::string> warnings = warning_lines(run, in, s);
  o << "\nWarnings: " << (warnings.empty() ? "none" : std::to_string(warnings.size())) << "\n";
  for (const std::string& w : warnings) o << "  " << w << "\n";
  return o.str();
}

}  // namespace egress::io
