// Driver file and run file readers (docs/input-spec.md, "driver file", "run file").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "io/number.hpp"
#include "io/readers.hpp"
#include "io/units.hpp"
#include "io/validate.hpp"
#include "model/bank.hpp"

namespace egress::io {

using nlohmann::json;

namespace {

constexpr double kMinSlipLimitInterval = 1e-3;  // [s], slip_limit.interval_s

/// A shift point in rpm: one number for every gear (as the report has it) or an array of
/// exactly `gears` numbers, entry g - 1 for gear g (gears <= 0: not known, any length).
/// Returns one value per gear (nullopt where missing or bad, with a problem), and in
/// `pointers` the JSON pointer that names each gear's value.
std::vector<std::optional<double>> read_shift_points(ObjectReader& r, const char* key,
                                                     const Range& range, int gears,
                                                     std::vector<std::string>& pointers) {
  const json* v = r.find(key);
  const std::size_t n = gears > 0 ? static_cast<std::size_t>(gears) : 1;
  if (v == nullptr || !v->is_array()) {  // a number (or the missing / mistyped key's problem)
    const std::optional<double> one = r.number(key, range);
    pointers.assign(n, r.pointer_to(key));
    return std::vector<std::optional<double>>(n, one);
  }
  if (gears > 0 && v->size() != n) {
    r.problem(key, "must be a number or an array of highest_gear (" + std::to_string(gears) +
                       ") numbers, one per gear");
  }
  std::vector<std::optional<double>> out(std::max(n, v->size()));
  pointers.resize(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    pointers[i] = child_pointer(r.pointer_to(key), i);
    if (i < v->size()) out[i] = read_number((*v)[i], pointers[i], r.problems(), range);
  }
  out.resize(n);
  pointers.resize(n);
  return out;
}

}  // namespace

Driver read_driver(const json& node, const std::string& pointer, Problems& problems,
                   std::optional<std::size_t> vehicle_gear_count,
                   std::optional<double>* approach_speed) {
  Driver d;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return d;
  d.name = r.string("name").value_or("");

  // Gears: lowest <= start <= highest <= number of gears of the vehicle (cross-file).
  std::optional<long long> lowest = 1;
  if (r.find("lowest_gear") != nullptr) lowest = r.integer("lowest_gear", IntRange::ge(1));
  const std::optional<long long> highest = r.integer("highest_gear");
  if (highest && lowest && *highest < *lowest) {
    r.problem("highest_gear", "must be >= lowest_gear (" + std::to_string(*lowest) + ")");
  } else if (highest && vehicle_gear_count &&
             *highest > static_cast<long long>(*vehicle_gear_count)) {
    r.problem("highest_gear", "must be <= the number of gears of the vehicle (" +
                                  std::to_string(*vehicle_gear_count) + ")");
  }
  d.lowest_gear = static_cast<int>(lowest.value_or(1));
  d.highest_gear = static_cast<int>(highest.value_or(d.lowest_gear));
  d.start_gear = d.lowest_gear;
  if (r.find("start_gear") != nullptr) {
    if (const std::optional<long long> start = r.integer("start_gear")) {
      if (lowest && highest && (*start < *lowest || *start > *highest)) {
        r.problem("start_gear", "must be in [lowest_gear, highest_gear] = [" +
                                    std::to_string(*lowest) + ", " + std::to_string(*highest) +
                                    "]");
      }
      d.start_gear = static_cast<int>(*start);
    }
  }

  // Shift points, per gear (a single number: the same in every gear).
  const int gears = highest && *highest >= 1 ? d.highest_gear : 0;
  std::vector<std::string> up_at, down_at;
  const std::vector<std::optional<double>> up =
      read_shift_points(r, "upshift_rpm", Range::gt(0), gears, up_at);
  const std::vector<std::optional<double>> down =
      read_shift_points(r, "downshift_rpm", Range::ge(0), gears, down_at);
  const json* up_node = r.find("upshift_rpm");
  const json* down_node = r.find("downshift_rpm");
  const bool up_per_gear = up_node != nullptr && up_node->is_array();
  const bool down_per_gear = down_node != nullptr && down_node->is_array();
  for (std::size_t g = 0; g < up.size(); ++g) {
    if (!(up[g] && down[g]) || *down[g] < *up[g]) continue;
    const std::string rule = "must be < upshift_rpm" +
                             (up_per_gear ? " of gear " + std::to_string(g + 1) : std::string()) +
                             " (" + format_double(*up[g]) + ")";
    if (!down_per_gear) {
      r.problem("downshift_rpm", rule);
      break;  // one number: said once
    }
    problems.add(down_at[g], &(*down_node)[g], rule);
  }
  d.upshift_speed.resize(up.size());
  d.downshift_speed.resize(down.size());
  for (std::size_t g = 0; g < up.size(); ++g) {
    d.upshift_speed[g] = rpm_to_rad_per_s(up[g].value_or(0.0));
    d.downshift_speed[g] = rpm_to_rad_per_s(down[g].value_or(0.0));
  }
  d.min_time_in_gear = r.number_or("min_time_in_gear_s", 0.0, Range::ge(0));
  const std::string logic = r.choice_or("logic", "hysteresis", {"hysteresis", "report_rule"});
  d.logic = logic == "report_rule" ? ShiftLogic::report_rule : ShiftLogic::hysteresis;

  // The levers (docs/input-spec.md, "driver file"), all optional.
  if (const json* hold = r.find("hold_gear_on_bank")) {
    ObjectReader h(*hold, r.pointer_to("hold_gear_on_bank"), problems);
    if (h.is_object()) {
      const std::optional<long long> g = h.integer("gear", IntRange::ge(1));
      if (g && lowest && highest && (*g < *lowest || *g > *highest)) {
        h.problem("gear", "must be in [lowest_gear, highest_gear] = [" + std::to_string(*lowest) +
                              ", " + std::to_string(*highest) + "]");
      }
      d.hold_gear_on_bank.gear = static_cast<int>(g.value_or(d.lowest_gear));
      d.hold_gear_on_bank.from_toe = h.number("from_toe_m", Range::ge(0)).value_or(0.0);
    }
  }
  d.throttle = r.number_or("throttle", 1.0, Range::closed(0, 1));
  if (const json* limit = r.find("slip_limit")) {
    ObjectReader s(*limit, r.pointer_to("slip_limit"), problems);
    if (s.is_object()) {
      SlipLimit& l = d.slip_limit;
      l.target = s.number("target", Range::open_closed(0, 1)).value_or(1.0);
      l.throttle_step = s.number_or("throttle_step", l.throttle_step, Range::open_closed(0, 1));
      l.min_throttle = s.number_or("min_throttle", l.min_throttle, Range::closed(0, 1));
      if (l.min_throttle > d.throttle) {
        s.problem("min_throttle", "must be <= throttle (" + format_double(d.throttle) + ")");
      }
      // Below a millisecond nearly every step would end at a sample; no throttle acts faster.
      l.interval = s.number_or("interval_s", l.interval, Range::ge(kMinSlipLimitInterval));
    }
  }
  if (r.find("approach_speed_m_s") != nullptr) {
    const std::optional<double> v = r.number("approach_speed_m_s", Range::ge(0));
    if (approach_speed != nullptr) *approach_speed = v;
  }
  return d;
}

InitialState read_initial(const json& node, const std::string& pointer, Problems& problems,
                          double water_level) {
  InitialState s;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return s;
  s.x = r.number_or("x_m", -8.0);
  s.speed = r.number_or("speed_m_s", 1.0, Range::ge(0));
  s.settle = r.boolean_or("settle", true);
  if (s.settle) {
    // Allowed (e.g. left over from an unsettled variant) but not used.
    r.allow("elevation_m");
    r.allow("pitch_deg");
  } else {
    if (const std::optional<double> e = r.number("elevation_m")) s.z_cg = water_level - *e;
    s.pitch = degrees_to_radians(r.number("pitch_deg").value_or(0.0));
  }
  return s;
}

Numerics read_numerics(const json& node, const std::string& pointer, Problems& problems) {
  const Numerics d;  // the defaults, in one place (params.hpp)
  Numerics n;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return n;
  const Range positive = Range::gt(0);
  n.integrator = r.choice_or("integrator", "bs3", {"bs3", "dopri5"}) == "dopri5"
                     ? Integrator::dopri5
                     : Integrator::bs3;
  n.time_limit = r.number_or("time_limit_s", d.time_limit, positive);
  n.output_interval = r.number_or("output_interval_s", d.output_interval, positive);
  n.rel_tol = r.number_or("rel_tol", d.rel_tol, positive);
  n.abs_tol = r.number_or("abs_tol", d.abs_tol, positive);
  n.min_step = r.number_or("min_step_s", d.min_step, positive);
  n.max_step = r.number_or("max_step_s", d.max_step, positive);
  if (n.max_step < n.min_step) {  // compared with the given or the default value
    if (r.find("max_step_s") != nullptr) {
      r.problem("max_step_s", "must be >= min_step_s (" + format_double(n.min_step) + ")");
    } else {
      r.problem("min_step_s", "must be <= max_step_s (default " + format_double(n.max_step) + ")");
    }
  }
  n.max_steps = static_cast<long>(
      r.integer_or("max_steps", d.max_steps, IntRange{1, std::numeric_limits<long long>::max()}));
  n.bank_grid_spacing = r.number_or("bank_grid_spacing_m", d.bank_grid_spacing, positive);
  n.soil_quadrature_points = static_cast<int>(
      r.integer_or("soil_quadrature_points", d.soil_quadrature_points, IntRange::closed(2, 64)));
  n.slip_speed_floor = r.number_or("slip_speed_floor_m_s", d.slip_speed_floor, positive);
  n.loading_arc_speed = r.number_or("loading_arc_speed_m_s", d.loading_arc_speed, positive);
  n.rut_recovery = r.number_or("rut_recovery_fraction", d.rut_recovery, Range::closed(0, 0.5));
  n.rest_speed = r.number_or("rest_speed_m_s", d.rest_speed, positive);
  n.rest_max_step = r.number_or("rest_max_step_s", d.rest_max_step, positive);
  n.gravity = r.number_or("gravity_m_s2", d.gravity, positive);
  n.water_density = r.number_or("water_density_kg_m3", d.water_density, positive);
  return n;
}

OutcomeRules read_outcome_rules(const json& node, const std::string& pointer, Problems& problems) {
  const OutcomeRules d;  // the defaults (params.hpp)
  OutcomeRules o;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return o;
  o.goal_x = r.number_or("goal_x_m", o.goal_x);  // NaN: the engine uses the bank's crest
  o.stuck_speed = r.number_or("stuck_speed_m_s", d.stuck_speed, Range::gt(0));
  o.stuck_window = r.number_or("stuck_window_s", d.stuck_window, Range::gt(0));
  o.slide_back_distance = r.number_or("slide_back_distance_m", d.slide_back_distance, Range::gt(0));
  o.pitch_limit =
      // 60 deg, OutcomeRules::pitch_limit in the file's unit (a literal: the round trip through
      // radians_to_degrees would not give 60 exactly).
      degrees_to_radians(r.number_or("pitch_limit_deg", 60.0, Range::open_closed(0, 90)));
  o.body_clearance = r.number_or("body_clearance_m", d.body_clearance, Range::ge(0));
  return o;
}

namespace {

/// 4 significant figures, for derived numbers in messages (a stated lower bound is first
/// raised by 1e-4 so that the printed value satisfies it).
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// Validation-time bounds on what a run allocates (docs/input-spec.md, "simulation"): a grid
/// spacing or an output interval typed a few orders of magnitude too small is reported with
/// its key instead of exhausting memory.
void check_sizes(const json& doc, const RunInputs& run, Problems& problems) {
  const json* simulation = doc.contains("simulation") ? &doc["simulation"] : nullptr;
  const auto value_of = [&](const char* key) -> std::string {
    if (simulation != nullptr && simulation->is_object() && simulation->contains(key)) {
      return value_text((*simulation)[key]);
    }
    return "";
  };
  const auto given_or_default = [&](const char* key) {
    return value_of(key).empty() ? std::string(" (the default)") : std::string();
  };
  const Numerics& n = run.numerics;
  if (n.output_interval > 0 && n.time_limit > 0) {
    const double rows = std::floor(n.time_limit / n.output_interval) + 2.0;
    if (rows > static_cast<double>(kMaxHistoryRows)) {
      problems.add("/simulation/output_interval_s", value_of("output_interval_s"),
                   "gives " + short_number(rows) + " history rows over time_limit_s " +
                       short_number(n.time_limit) + given_or_default("output_interval_s") +
                       "; at most " + std::to_string(kMaxHistoryRows) +
                       " rows: must be >= time_limit_s / " + std::to_string(kMaxHistoryRows) +
                       " = " +
                       short_number(1.0001 * n.time_limit / static_cast<double>(kMaxHistoryRows)));
    }
  }
  double x_min = 0.0, x_max = 0.0;
  if (run.bank.parametric) {
    parametric_extent(run.bank.shape, x_min, x_max);
  } else if (run.bank.points_x.size() >= 2) {
    x_min = run.bank.points_x.front();
    x_max = run.bank.points_x.back();
  }
  const double length = x_max - x_min;
  if (n.bank_grid_spacing > 0 && std::isfinite(length) && length > 0) {
    const double points = std::floor(length / n.bank_grid_spacing) + 1.0;
    if (points > static_cast<double>(kMaxBankGridPoints)) {
      problems.add("/simulation/bank_grid_spacing_m", value_of("bank_grid_spacing_m"),
                   "gives " + short_number(points) + " grid points over the bank's " +
                       short_number(length) + " m" + given_or_default("bank_grid_spacing_m") +
                       "; at most " + std::to_string(kMaxBankGridPoints) + " points: must be >= " +
                       short_number(1.0001 * length / static_cast<double>(kMaxBankGridPoints - 1)) +
                       " m");
    }
  }
}

}  // namespace

RunInputs read_run(const json& doc, Problems& problems) {
  static const json kEmpty = json::object();
  RunInputs run;
  ObjectReader r(doc, "", problems);
  if (!r.is_object()) return run;
  run.name = r.string("name").value_or("");
  // "provenance": how egress-sim made an inputs.json (command line, version, date); a record, not
  // an input, so that an inputs.json runs again as a run file.
  if (const json* p = r.find("provenance"); p != nullptr && !p->is_object()) {
    r.problem("provenance", "must be an object (the record egress-sim writes into inputs.json)");
  }
  if (const json* v = r.require("vehicle")) run.vehicle = read_vehicle(*v, "/vehicle", problems);
  if (const json* b = r.require("bank")) run.bank = read_bank(*b, "/bank", problems);
  std::optional<double> approach_speed;  // the driver's approach_speed_m_s
  if (const json* d = r.require("driver")) {
    std::optional<std::size_t> gears;
    if (!run.vehicle.drivetrain.gear_ratios.empty()) {
      gears = run.vehicle.drivetrain.gear_ratios.size();
    }
    run.driver = read_driver(*d, "/driver", problems, gears, &approach_speed);
  }
  const json* initial = r.find("initial");
  run.initial =
      read_initial(initial ? *initial : kEmpty, "/initial", problems, run.bank.water_level);
  // The driver decides how fast to arrive: the engine sees one initial speed.
  if (approach_speed) run.initial.speed = *approach_speed;
  const json* simulation = r.find("simulation");
  run.numerics = read_numerics(simulation ? *simulation : kEmpty, "/simulation", problems);
  const json* outcome = r.find("outcome");
  run.outcome = read_outcome_rules(outcome ? *outcome : kEmpty, "/outcome", problems);
  check_sizes(doc, run, problems);
  return run;
}

}  // namespace egress::io
