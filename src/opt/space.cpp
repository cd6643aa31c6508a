// The search space of egress-optimize: gear combinations, the constraints on the shift points
// and the driver block of a point (egress/opt/search.hpp).
#include "space.hpp"

#include <algorithm>
#include <cstdio>

#include "io/number.hpp"

namespace egress::opt {

using nlohmann::ordered_json;

namespace detail {

bool any_searched(const Problem& p) {
  bool any = false;
  for (const ContinuousVariable& v : p.variables.continuous) any = any || v.searched();
  return any;
}

std::vector<double> corner_values(const Problem& p) {
  const auto& c = p.variables.continuous;
  return {c[0].hi, c[1].lo, c[2].lo};
}

double violation(const Problem& p, const Strategy& s, std::string* rule) {
  const double up = s.values[0], down = s.values[1];
  const Constraints& c = p.constraints;
  double worst = 0.0;
  const auto note = [&](double amount, const std::string& text) {
    if (amount > worst) {
      worst = amount;
      if (rule != nullptr) *rule = text;
    }
  };
  if (!(down < up)) note(down - up + 1.0, "downshift_rpm must be < upshift_rpm");
  if (down + c.min_shift_gap_rpm > up) {
    note(down + c.min_shift_gap_rpm - up,
         "downshift_rpm + min_shift_gap_rpm must be <= upshift_rpm");
  }
  if (c.no_hunting) {
    for (const std::vector<double>& r : p.overall_ratios) {
      for (int g = s.gears.lowest_gear; g < s.gears.highest_gear; ++g) {
        // Upshift g -> g+1 at `up` rpm, clutch locked: the wheels keep their speed.
        const double after =
            up * r[static_cast<std::size_t>(g)] / r[static_cast<std::size_t>(g - 1)];
        const double need = down + c.hunting_margin_rpm;
        if (after < need) {
          note(need - after, "after the upshift " + std::to_string(g) + " -> " +
                                 std::to_string(g + 1) + " at " + io::format_double(up) +
                                 " rpm the engine turns " + io::format_double(after) +
                                 " rpm, below downshift_rpm + hunting_margin_rpm (hunting)");
        }
      }
    }
  }
  return worst;
}

std::string gears_text(const GearCombination& g) {
  return std::to_string(g.lowest_gear) + "-" + std::to_string(g.highest_gear) + " start " +
         std::to_string(g.start_gear);
}

}  // namespace detail

long minimum_budget(const Problem& p) {
  const bool any_searched = detail::any_searched(p);
  long n = 0;
  for (const GearCombination& g : gear_combinations(p))
    n += (g.lowest_gear == g.highest_gear || !any_searched) ? 1 : 2;
  return n;
}

std::vector<GearCombination> gear_combinations(const Problem& p) {
  std::vector<GearCombination> out;
  const Variables& v = p.variables;
  if (v.continuous.size() != 3) return out;
  for (int lo = v.lowest_gear.lo; lo <= v.lowest_gear.hi; ++lo) {
    for (int hi = std::max(lo, v.highest_gear.lo); hi <= v.highest_gear.hi; ++hi) {
      const int s0 = v.start_is_lowest ? lo : std::max(lo, v.start_gear.lo);
      const int s1 = v.start_is_lowest ? lo : std::min(hi, v.start_gear.hi);
      for (int st = s0; st <= s1; ++st) {
        const GearCombination g{lo, hi, st};
        if (detail::violation(p, Strategy{g, detail::corner_values(p)}, nullptr) == 0.0) {
          out.push_back(g);
        }
      }
    }
  }
  return out;
}

std::string infeasibility(const Problem& problem, const Strategy& s) {
  std::string rule;
  return detail::violation(problem, s, &rule) > 0.0 ? rule : std::string();
}

ordered_json driver_block(const Problem& p, const Strategy& s) {
  const GearCombination& g = s.gears;
  char name[200];
  std::snprintf(name, sizeof name,
                "Optimised (%s): gears %d-%d from %d, up %.0f rpm, down %.0f rpm, dwell %.2f s",
                p.driver_template.value("logic", "hysteresis").c_str(), g.lowest_gear,
                g.highest_gear, g.start_gear, s.values[0], s.values[1], s.values[2]);
  ordered_json d;
  d["name"] = name;
  d["description"] = "Found by egress-optimize over the scenarios of " +
                     p.file.lexically_normal().generic_string() + " (" + p.name + ").";
  d["logic"] = p.driver_template.value("logic", "hysteresis");
  d["lowest_gear"] = g.lowest_gear;
  d["highest_gear"] = g.highest_gear;
  d["start_gear"] = g.start_gear;
  d["upshift_rpm"] = s.values[0];
  d["downshift_rpm"] = s.values[1];
  d["min_time_in_gear_s"] = s.values[2];
  return d;
}

}  // namespace egress::opt
