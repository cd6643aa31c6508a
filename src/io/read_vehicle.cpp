// Vehicle file reader (docs/input-spec.md, "vehicle file").
#include <optional>

#include "io/number.hpp"
#include "io/readers.hpp"
#include "io/units.hpp"
#include "io/validate.hpp"

namespace egress::io {

using nlohmann::json;

namespace {

/// box: heights above the CG in the file, z down inside (z = -height).
BodyBox read_box(const json& node, const std::string& pointer, Problems& problems) {
  BodyBox box;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return box;
  const std::optional<double> front = r.number("x_front_m");
  const std::optional<double> rear = r.number("x_rear_m");
  if (front && rear && !(*rear < *front)) {
    r.problem("x_rear_m", "must be < x_front_m (" + format_double(*front) + ")");
  }
  const std::optional<double> top = r.number("top_m");
  const std::optional<double> bottom = r.number("bottom_m");
  if (top && bottom && !(*bottom < *top)) {
    r.problem("bottom_m", "must be < top_m (" + format_double(*top) + ")");
  }
  box.x_front = front.value_or(0.0);
  box.x_rear = rear.value_or(0.0);
  box.z_top = -top.value_or(0.0);
  box.z_bottom = -bottom.value_or(0.0);
  box.width = r.number("width_m", Range::gt(0)).value_or(0.0);
  return box;
}

Wheel read_wheel(const json& node, const std::string& pointer, Problems& problems) {
  Wheel w;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return w;
  w.count = static_cast<int>(r.integer_or("count", w.count, IntRange::ge(1)));
  const std::optional<double> radius = r.number("radius_m", Range::gt(0));
  w.radius = radius.value_or(0.0);
  w.width = r.number("width_m", Range::gt(0)).value_or(0.0);
  const std::optional<double> rim = r.number("rim_radius_m", Range::ge(0));
  if (rim && radius && !(*rim < *radius)) {
    r.problem("rim_radius_m", "must be < radius_m (" + format_double(*radius) + ")");
  }
  w.rim_radius = rim.value_or(0.0);
  w.spin_inertia = r.number("spin_inertia_kg_m2", Range::ge(0)).value_or(0.0);
  w.spin_drag_coefficient =
      r.number_or("spin_drag_coefficient_N_m", w.spin_drag_coefficient, Range::ge(0));
  w.spin_drag_exponent = r.number_or("spin_drag_exponent", w.spin_drag_exponent, Range::gt(0));
  return w;
}

/// suspension: positions are drops below the CG (the report's z, down positive): no flip.
Suspension read_suspension(const json& node, const std::string& pointer, Problems& problems) {
  Suspension s;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return s;
  s.spring_rate = r.number("spring_rate_N_per_m", Range::gt(0)).value_or(0.0);
  s.free_position = r.number("free_drop_m").value_or(0.0);
  const std::optional<double> bump = r.number("bump_stop_drop_m");
  s.bump_stop_position = bump.value_or(0.0);
  s.bump_stop_rate = r.number("bump_stop_rate_N_per_m", Range::ge(0)).value_or(0.0);
  const std::optional<double> rebound = r.number("rebound_stop_drop_m");
  if (bump && rebound && !(*rebound > *bump)) {
    r.problem("rebound_stop_drop_m", "must be > bump_stop_drop_m (" + format_double(*bump) + ")");
  }
  s.rebound_stop_position = rebound.value_or(0.0);
  s.rebound_stop_rate = r.number("rebound_stop_rate_N_per_m", Range::ge(0)).value_or(0.0);
  s.damping_compression = r.number("damping_compression_N_s_per_m", Range::ge(0)).value_or(0.0);
  s.damping_rebound = r.number("damping_rebound_N_s_per_m", Range::ge(0)).value_or(0.0);
  s.blowoff_compression = r.number_or("blowoff_compression_N", s.blowoff_compression, Range::gt(0));
  s.blowoff_rebound = r.number_or("blowoff_rebound_N", s.blowoff_rebound, Range::gt(0));
  return s;
}

Axle read_axle(const json& node, const std::string& pointer, Problems& problems) {
  Axle a;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return a;
  a.x = r.number("x_m").value_or(0.0);
  a.unsprung_mass = r.number("unsprung_mass_kg", Range::gt(0)).value_or(0.0);
  if (const json* wheel = r.require("wheel")) {
    a.wheel = read_wheel(*wheel, r.pointer_to("wheel"), problems);
  }
  if (const json* susp = r.require("suspension")) {
    a.suspension = read_suspension(*susp, r.pointer_to("suspension"), problems);
  }
  return a;
}

/// engine_map: rpm strictly increasing (-> rad/s), torque >= 0, equal lengths >= 2.
void read_engine_map(const json& node, const std::string& pointer, Problems& problems,
                     Drivetrain& d) {
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return;
  const json* rpm = r.array("rpm", 2);
  const json* torque = r.array("torque_N_m", 2);
  if (rpm != nullptr) {
    std::optional<double> previous;
    for (std::size_t i = 0; i < rpm->size(); ++i) {
      const std::string p = child_pointer(r.pointer_to("rpm"), i);
      const std::optional<double> v = read_number((*rpm)[i], p, problems);
      if (v && previous && !(*v > *previous)) {
        problems.add(p, &(*rpm)[i],
                     "rpm must be strictly increasing (previous " + format_double(*previous) + ")");
      }
      if (v) previous = v;
      d.map_speed.push_back(rpm_to_rad_per_s(v.value_or(0.0)));
    }
  }
  if (torque != nullptr) {
    for (std::size_t i = 0; i < torque->size(); ++i) {
      const std::string p = child_pointer(r.pointer_to("torque_N_m"), i);
      d.map_torque.push_back(read_number((*torque)[i], p, problems, Range::ge(0)).value_or(0.0));
    }
  }
  if (rpm != nullptr && torque != nullptr && rpm->size() != torque->size()) {
    r.problem("torque_N_m",
              "must have as many entries as rpm (" + std::to_string(rpm->size()) + ")");
  }
}

Drivetrain read_drivetrain(const json& node, const std::string& pointer, Problems& problems) {
  Drivetrain d;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return d;
  if (const json* map = r.require("engine_map")) {
    read_engine_map(*map, r.pointer_to("engine_map"), problems, d);
  }
  d.governor_band = rpm_to_rad_per_s(r.number_or("governor_band_rpm", 200.0, Range::gt(0)));
  if (const json* gears = r.array("gear_ratios", 1)) {
    for (std::size_t i = 0; i < gears->size(); ++i) {
      const std::string p = child_pointer(r.pointer_to("gear_ratios"), i);
      d.gear_ratios.push_back(read_number((*gears)[i], p, problems, Range::gt(0)).value_or(1.0));
    }
  }
  d.final_drive_ratio = r.number("final_drive_ratio", Range::gt(0)).value_or(1.0);
  d.gear_efficiency = r.number_or("gear_efficiency", 1.0, Range::open_closed(0, 1));
  d.final_drive_efficiency = r.number_or("final_drive_efficiency", 1.0, Range::open_closed(0, 1));
  d.engine_inertia = r.number_or("engine_inertia_kg_m2", 0.0, Range::ge(0));
  d.driveline_inertia = r.number_or("driveline_inertia_kg_m2", 0.0, Range::ge(0));
  d.closed_throttle_drag = r.number_or("closed_throttle_drag_N_m", 0.0, Range::ge(0));
  d.shift_time = r.number_or("shift_time_s", 0.0, Range::ge(0));
  return d;
}

HullDrag read_hull_drag(const json& node, const std::string& pointer, Problems& problems) {
  HullDrag h;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return h;
  h.drag_coefficient = r.number_or("drag_coefficient", 0.0, Range::ge(0));
  h.frontal_area = r.number_or("frontal_area_m2", 0.0, Range::ge(0));
  return h;
}

}  // namespace

Vehicle read_vehicle(const json& node, const std::string& pointer, Problems& problems) {
  Vehicle v;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return v;
  v.name = r.string("name").value_or("");

  if (const json* body = r.require("body")) {
    ObjectReader b(*body, r.pointer_to("body"), problems);
    if (b.is_object()) {
      v.body_mass = b.number("mass_kg", Range::gt(0)).value_or(0.0);
      v.body_pitch_inertia = b.number("pitch_inertia_kg_m2", Range::gt(0)).value_or(0.0);
      if (const json* boxes = b.array("boxes", 1)) {
        for (std::size_t i = 0; i < boxes->size(); ++i) {
          v.boxes.push_back(
              read_box((*boxes)[i], child_pointer(b.pointer_to("boxes"), i), problems));
        }
      }
    }
  }
  if (const json* axles = r.array("axles", 1)) {
    for (std::size_t i = 0; i < axles->size(); ++i) {
      v.axles.push_back(read_axle((*axles)[i], child_pointer(r.pointer_to("axles"), i), problems));
    }
  }
  if (const json* dt = r.require("drivetrain")) {
    v.drivetrain = read_drivetrain(*dt, r.pointer_to("drivetrain"), problems);
  }
  if (const json* hd = r.find("hull_drag")) {
    v.hull_drag = read_hull_drag(*hd, r.pointer_to("hull_drag"), problems);
  }
  v.fording_depth = r.number_or("fording_depth_m", v.fording_depth, Range::gt(0));
  return v;
}

}  // namespace egress::io
