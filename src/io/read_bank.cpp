// Soil and bank file readers (docs/input-spec.md, "soil file", "bank file").
#include <optional>

#include "io/number.hpp"
#include "io/readers.hpp"
#include "io/units.hpp"
#include "io/validate.hpp"

namespace egress::io {

using nlohmann::json;

Soil read_soil(const json& node, const std::string& pointer, Problems& problems) {
  Soil s;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return s;
  s.name = r.string("name").value_or("");
  s.n = r.number("n", Range::open(0, 2)).value_or(s.n);
  const std::optional<double> kc = r.number("kc_N_per_m_n1", Range::ge(0));
  const std::optional<double> kphi = r.number("kphi_N_per_m_n2", Range::ge(0));
  if (kc && kphi && !(*kc + *kphi > 0)) {
    r.problem("kphi_N_per_m_n2", "kc_N_per_m_n1 + kphi_N_per_m_n2 must be > 0");
  }
  s.kc = kc.value_or(0.0);
  s.kphi = kphi.value_or(0.0);
  s.cohesion = r.number("cohesion_Pa", Range::ge(0)).value_or(0.0);
  s.friction_angle =
      degrees_to_radians(r.number("friction_angle_deg", Range::closed(0, 60)).value_or(0.0));
  s.shear_modulus_k = r.number("shear_modulus_K_m", Range::gt(0)).value_or(s.shear_modulus_k);
  return s;
}

namespace {

/// profile: points [[x_m, elevation_m], ...], >= 4, x strictly increasing. Copied as given;
/// the engine smooths them and converts elevation to z'.
void read_profile(const json& node, const std::string& pointer, Problems& problems, Bank& b) {
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return;
  const json* points = r.array("points", 4);
  if (points == nullptr) return;
  std::optional<double> previous_x;
  for (std::size_t i = 0; i < points->size(); ++i) {
    const json& pt = (*points)[i];
    const std::string p = child_pointer(r.pointer_to("points"), i);
    if (!pt.is_array() || pt.size() != 2) {
      problems.add(p, &pt, "must be a point [x_m, elevation_m]");
      continue;
    }
    const std::optional<double> x = read_number(pt[0], child_pointer(p, 0), problems);
    const std::optional<double> e = read_number(pt[1], child_pointer(p, 1), problems);
    if (x && previous_x && !(*x > *previous_x)) {
      problems.add(child_pointer(p, 0), &pt[0],
                   "x must be strictly increasing (previous " + format_double(*previous_x) + ")");
    }
    if (x) previous_x = x;
    b.points_x.push_back(x.value_or(0.0));
    b.points_elevation.push_back(e.value_or(0.0));
  }
}

ParametricBank read_parametric(const json& node, const std::string& pointer, Problems& problems) {
  ParametricBank s;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return s;
  s.bed_depth = r.number_or("bed_depth_m", 1.0, Range::gt(0));
  s.slope = degrees_to_radians(r.number_or("slope_deg", 20.0, Range::open(0, 80)));
  s.bank_height = r.number_or("bank_height_m", 1.5, Range::gt(0));
  s.top_length = r.number_or("top_length_m", 10.0, Range::gt(0));
  s.approach_length = r.number_or("approach_length_m", 15.0, Range::gt(0));
  s.crest_radius = r.number_or("crest_radius_m", 0.0, Range::ge(0));
  return s;
}

/// soil_zones: every zone but the last has end_x_m, strictly increasing; the last has none.
void read_zones(const json& zones, const std::string& pointer, Problems& problems, Bank& b) {
  std::optional<double> previous_end;
  for (std::size_t i = 0; i < zones.size(); ++i) {
    SoilZone zone;
    ObjectReader r(zones[i], child_pointer(pointer, i), problems);
    if (r.is_object()) {
      if (const json* soil = r.require("soil")) {
        zone.soil = read_soil(*soil, r.pointer_to("soil"), problems);
      }
      const bool last = i + 1 == zones.size();
      if (last) {
        if (r.find("end_x_m") != nullptr) {
          r.problem("end_x_m", "must not be given for the last zone (it extends to +infinity)");
        }
      } else if (const std::optional<double> end = r.number("end_x_m")) {
        if (previous_end && !(*end > *previous_end)) {
          r.problem("end_x_m", "must be > end_x_m of the previous zone (" +
                                   format_double(*previous_end) + ")");
        }
        previous_end = end;
        zone.end_x = *end;
      }
    }
    b.zones.push_back(std::move(zone));
  }
}

}  // namespace

Bank read_bank(const json& node, const std::string& pointer, Problems& problems) {
  Bank b;
  ObjectReader r(node, pointer, problems);
  if (!r.is_object()) return b;
  b.name = r.string("name").value_or("");
  const json* profile = r.find("profile");
  const json* parametric = r.find("parametric");
  if ((profile == nullptr) == (parametric == nullptr)) {
    r.problem_here(R"(must have exactly one of "profile" and "parametric")");
  }
  if (profile != nullptr) read_profile(*profile, r.pointer_to("profile"), problems, b);
  if (parametric != nullptr) {
    b.parametric = profile == nullptr;
    b.shape = read_parametric(*parametric, r.pointer_to("parametric"), problems);
  }
  b.water_level = r.number_or("water_level_m", 0.0);
  if (const json* zones = r.array("soil_zones", 1)) {
    read_zones(*zones, r.pointer_to("soil_zones"), problems, b);
  }
  return b;
}

}  // namespace egress::io
