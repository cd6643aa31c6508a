// The search space of egress-optimize: gear combinations, the box of each, the constraints on
// the shift points and the driver block of a point (space.hpp, egress/opt/search.hpp).
#include "space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "io/number.hpp"

namespace egress::opt {

using nlohmann::json;
using nlohmann::ordered_json;

namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const ContinuousVariable& var(const Problem& p, int k) {
  return p.variables.continuous[static_cast<std::size_t>(k)];
}

/// The smallest ratio step r_{g+1} / r_g over every scenario vehicle (gear g, 1-based).
double ratio_step(const Problem& p, int g) {
  double rho = kInf;
  for (const std::vector<double>& r : p.overall_ratios) {
    if (static_cast<std::size_t>(g) < r.size()) {
      rho = std::min(rho, r[static_cast<std::size_t>(g)] / r[static_cast<std::size_t>(g - 1)]);
    }
  }
  return rho;
}

/// The least gap that keeps downshift < upshift [rpm].
double effective_gap(const Problem& p, double up) {
  return std::max(p.constraints.min_shift_gap_rpm, 1e-9 * up);
}

/// D_max of gear g's downshift point (space.hpp), given the upshift points.
double downshift_cap(const Problem& p, const Strategy& s, int g, bool per_gear) {
  const GearCombination& c = s.gears;
  const std::size_t k = static_cast<std::size_t>(g - 1);
  double cap = var(p, kDownshift).hi;
  if (!per_gear) {
    const double up = s.upshift_rpm[k];
    if (c.highest_gear > c.lowest_gear) {
      cap = std::min(cap, up - effective_gap(p, up));
      if (p.constraints.no_hunting) {
        for (int h = c.lowest_gear; h < c.highest_gear; ++h)
          cap = std::min(cap, up * ratio_step(p, h) - p.constraints.hunting_margin_rpm);
      }
    }
    return cap;
  }
  cap = std::min(cap, s.upshift_rpm[k] - effective_gap(p, s.upshift_rpm[k]));
  if (p.constraints.no_hunting && g > c.lowest_gear) {
    cap = std::min(cap,
                   s.upshift_rpm[k - 1] * ratio_step(p, g - 1) - p.constraints.hunting_margin_rpm);
  }
  return cap;
}

}  // namespace

bool any_searched(const Problem& p) {
  for (const ContinuousVariable& v : p.variables.continuous)
    if (v.searched()) return true;
  return false;
}

ComboSpace combo_space(const Problem& p, const GearCombination& g) {
  ComboSpace s{g, {}};
  const bool shifts = g.highest_gear > g.lowest_gear;
  const auto add = [&](int k, int gear, double lo, double hi) {
    s.coords.push_back({k, gear, lo, hi});
  };
  if (shifts) {
    const ContinuousVariable& up = var(p, kUpshift);
    const ContinuousVariable& down = var(p, kDownshift);
    if (p.variables.per_gear_shift_points) {
      if (up.searched())
        for (int k = g.lowest_gear; k < g.highest_gear; ++k) add(kUpshift, k, up.lo, up.hi);
      if (down.searched())
        for (int k = g.lowest_gear + 1; k <= g.highest_gear; ++k) add(kDownshift, k, 0.0, 1.0);
    } else {
      if (up.searched()) add(kUpshift, 0, up.lo, up.hi);
      if (down.searched()) add(kDownshift, 0, 0.0, 1.0);
    }
    if (var(p, kDwell).searched()) add(kDwell, 0, var(p, kDwell).lo, var(p, kDwell).hi);
  }
  if (g.hold_gear > 0 && var(p, kHoldFrom).searched())
    add(kHoldFrom, 0, var(p, kHoldFrom).lo, var(p, kHoldFrom).hi);
  for (int k :
       {static_cast<int>(kApproach), static_cast<int>(kThrottle), static_cast<int>(kSlipTarget)}) {
    if (var(p, k).searched()) add(k, 0, var(p, k).lo, var(p, k).hi);
  }
  return s;
}

Strategy decode(const Problem& p, const ComboSpace& space, const std::vector<double>& x) {
  Strategy s;
  s.gears = space.gears;
  const int n = space.gears.highest_gear;
  const ContinuousVariable &up = var(p, kUpshift), &down = var(p, kDownshift);
  // Unsearched values first: the fixed value (lo), the upshift of gears that never upshift
  // at the top of its range.
  s.upshift_rpm.assign(static_cast<std::size_t>(n), up.searched() ? up.hi : up.lo);
  if (!up.searched() || !p.variables.per_gear_shift_points) {
    std::fill(s.upshift_rpm.begin(), s.upshift_rpm.end(), up.searched() ? up.hi : up.lo);
  }
  s.min_time_in_gear_s = var(p, kDwell).lo;
  s.hold_from_toe_m = var(p, kHoldFrom).lo;
  s.approach_speed_m_s = var(p, kApproach).present ? var(p, kApproach).lo : -1.0;
  s.throttle = var(p, kThrottle).present ? var(p, kThrottle).lo : 1.0;
  s.slip_target = var(p, kSlipTarget).present ? var(p, kSlipTarget).lo : -1.0;
  std::vector<double> fraction(static_cast<std::size_t>(n) + 1, -1.0);  // by gear; 0: scalar
  for (std::size_t i = 0; i < space.coords.size(); ++i) {
    const Coord& c = space.coords[i];
    const double v = std::clamp(x[i], c.lo, c.hi);
    switch (c.var) {
      case kUpshift:
        if (c.gear == 0) {
          std::fill(s.upshift_rpm.begin(), s.upshift_rpm.end(), v);
        } else {
          s.upshift_rpm[static_cast<std::size_t>(c.gear - 1)] = v;
        }
        break;
      case kDownshift:
        fraction[static_cast<std::size_t>(c.gear)] = v;
        break;
      case kDwell:
        s.min_time_in_gear_s = v;
        break;
      case kHoldFrom:
        s.hold_from_toe_m = v;
        break;
      case kApproach:
        s.approach_speed_m_s = v;
        break;
      case kThrottle:
        s.throttle = v;
        break;
      case kSlipTarget:
        s.slip_target = v;
        break;
      default:
        break;
    }
  }
  // Downshift points: the fraction of the span the constraints leave (space.hpp), the low end
  // of the range where no span is left (the point is then infeasible).
  s.downshift_rpm.assign(static_cast<std::size_t>(n), down.lo);
  const bool per_gear = p.variables.per_gear_shift_points;
  const auto point = [&](int g, double t) {
    const double cap = downshift_cap(p, s, g, per_gear);
    if (t < 0.0) return down.lo;  // fixed
    return cap >= down.lo ? down.lo + t * (cap - down.lo) : down.lo;
  };
  if (per_gear) {
    for (int g = space.gears.lowest_gear + 1; g <= n; ++g)
      s.downshift_rpm[static_cast<std::size_t>(g - 1)] =
          point(g, fraction[static_cast<std::size_t>(g)]);
    // The lowest gear never shifts down: a value below its upshift point, for the driver file.
    for (int g = 1; g <= space.gears.lowest_gear; ++g) {
      const std::size_t k = static_cast<std::size_t>(g - 1);
      s.downshift_rpm[k] = std::min(down.lo, 0.5 * s.upshift_rpm[k]);
    }
  } else {
    std::fill(s.downshift_rpm.begin(), s.downshift_rpm.end(), point(n, fraction[0]));
  }
  return s;
}

std::vector<double> box_center(const ComboSpace& space) {
  std::vector<double> x;
  for (const Coord& c : space.coords) x.push_back(0.5 * (c.lo + c.hi));
  return x;
}

std::vector<double> feasible_corner(const ComboSpace& space) {
  std::vector<double> x;
  for (const Coord& c : space.coords) x.push_back(c.var == kUpshift ? c.hi : c.lo);
  return x;
}

double violation(const Problem& p, const Strategy& s, std::string* rule) {
  const Constraints& c = p.constraints;
  const GearCombination& g = s.gears;
  double worst = 0.0;
  const auto note = [&](double amount, const std::string& text) {
    if (amount > worst) {
      worst = amount;
      if (rule != nullptr) *rule = text;
    }
  };
  if (g.highest_gear <= g.lowest_gear) return 0.0;  // one gear: the shift points never act
  const bool per_gear = p.variables.per_gear_shift_points;
  for (int k = g.lowest_gear; k <= g.highest_gear; ++k) {
    const std::size_t i = static_cast<std::size_t>(k - 1);
    // Per gear, a gear's own pair matters where both act (neither end of the range).
    if (per_gear && (k == g.lowest_gear || k == g.highest_gear)) continue;
    const double up = s.upshift_rpm[i], down = s.downshift_rpm[i];
    const std::string at = per_gear ? " in gear " + std::to_string(k) : "";
    if (!(down < up)) note(down - up + 1.0, "downshift_rpm must be < upshift_rpm" + at);
    if (down + c.min_shift_gap_rpm > up) {
      note(down + c.min_shift_gap_rpm - up,
           "downshift_rpm + min_shift_gap_rpm must be <= upshift_rpm" + at);
    }
    if (!per_gear) break;
  }
  if (c.no_hunting) {
    for (const std::vector<double>& r : p.overall_ratios) {
      for (int k = g.lowest_gear; k < g.highest_gear; ++k) {
        const std::size_t i = static_cast<std::size_t>(k - 1);
        // Upshift k -> k+1 at U_k rpm, clutch locked: the wheels keep their speed.
        const double after = s.upshift_rpm[i] * r[i + 1] / r[i];
        const double need = s.downshift_rpm[i + 1] + c.hunting_margin_rpm;
        if (after < need) {
          note(need - after, "after the upshift " + std::to_string(k) + " -> " +
                                 std::to_string(k + 1) + " at " +
                                 io::format_double(s.upshift_rpm[i]) + " rpm the engine turns " +
                                 io::format_double(after) +
                                 " rpm, below downshift_rpm + hunting_margin_rpm (hunting)");
        }
      }
    }
  }
  return worst;
}

std::string gears_text(const GearCombination& g) {
  std::string t = std::to_string(g.lowest_gear) + "-" + std::to_string(g.highest_gear) + " start " +
                  std::to_string(g.start_gear);
  if (g.hold_gear > 0) t += " hold " + std::to_string(g.hold_gear);
  return t;
}

std::vector<std::string> value_columns(const Problem& p) {
  std::vector<std::string> cols;
  if (p.variables.per_gear_shift_points) {
    for (int g = 1; g <= p.max_gears; ++g) cols.push_back("upshift_rpm_" + std::to_string(g));
    for (int g = 1; g <= p.max_gears; ++g) cols.push_back("downshift_rpm_" + std::to_string(g));
  } else {
    cols = {"upshift_rpm", "downshift_rpm"};
  }
  for (const char* c : {"min_time_in_gear_s", "hold_from_toe_m", "approach_speed_m_s", "throttle",
                        "slip_limit_target"})
    cols.emplace_back(c);
  return cols;
}

std::vector<std::string> value_cells(const Problem& p, const Strategy& s) {
  std::vector<std::string> f;
  const auto at = [](const std::vector<double>& v, int g) {
    return static_cast<std::size_t>(g) <= v.size()
               ? io::format_double(v[static_cast<std::size_t>(g - 1)])
               : std::string();
  };
  if (p.variables.per_gear_shift_points) {
    for (int g = 1; g <= p.max_gears; ++g) f.push_back(at(s.upshift_rpm, g));
    for (int g = 1; g <= p.max_gears; ++g) f.push_back(at(s.downshift_rpm, g));
  } else {
    f.push_back(at(s.upshift_rpm, 1));
    f.push_back(at(s.downshift_rpm, 1));
  }
  f.push_back(io::format_double(s.min_time_in_gear_s));
  f.push_back(s.gears.hold_gear > 0 ? io::format_double(s.hold_from_toe_m) : "");
  f.push_back(s.approach_speed_m_s >= 0.0 ? io::format_double(s.approach_speed_m_s) : "");
  f.push_back(io::format_double(s.throttle));
  f.push_back(s.slip_target > 0.0 ? io::format_double(s.slip_target) : "");
  return f;
}

std::string strategy_key(const Problem& p, const Strategy& s) {
  std::string k = gears_text(s.gears);
  const auto bits = [&k](double v) {
    std::uint64_t b = 0;
    std::memcpy(&b, &v, sizeof b);
    // Appended in two steps: `":" + std::to_string(...)` inlined here trips GCC 12's
    // -Wrestrict false positive (an error with EGRESS_WERROR).
    k += ':';
    k += std::to_string(b);
  };
  const std::size_t n = p.variables.per_gear_shift_points ? s.upshift_rpm.size() : 1;
  for (std::size_t i = 0; i < n && i < s.upshift_rpm.size(); ++i) {
    bits(s.upshift_rpm[i]);
    bits(s.downshift_rpm[i]);
  }
  for (double v : {s.min_time_in_gear_s, s.gears.hold_gear > 0 ? s.hold_from_toe_m : 0.0,
                   s.approach_speed_m_s, s.throttle, s.slip_target})
    bits(v);
  return k;
}

}  // namespace detail

long minimum_budget(const Problem& p) {
  long n = 0;
  for (const GearCombination& g : gear_combinations(p))
    n += detail::combo_space(p, g).coords.empty() ? 1 : 2;
  return n;
}

std::vector<GearCombination> gear_combinations(const Problem& p) {
  std::vector<GearCombination> out;
  const Variables& v = p.variables;
  if (v.continuous.size() != kContinuousCount) return out;
  for (int lo = v.lowest_gear.lo; lo <= v.lowest_gear.hi; ++lo) {
    for (int hi = std::max(lo, v.highest_gear.lo); hi <= v.highest_gear.hi; ++hi) {
      const int s0 = v.start_is_lowest ? lo : std::max(lo, v.start_gear.lo);
      const int s1 = v.start_is_lowest ? lo : std::min(hi, v.start_gear.hi);
      for (int st = s0; st <= s1; ++st) {
        std::vector<int> holds;
        if (v.hold_gear.lo == 0) holds.push_back(0);
        // A hold gear at or above the highest gear restricts nothing: only gears below it.
        for (int h = std::max({1, lo, v.hold_gear.lo}); h <= std::min(hi - 1, v.hold_gear.hi); ++h)
          holds.push_back(h);
        for (int h : holds) {
          const GearCombination g{lo, hi, st, h};
          const detail::ComboSpace space = detail::combo_space(p, g);
          if (detail::violation(p, detail::decode(p, space, detail::feasible_corner(space)),
                                nullptr) == 0.0) {
            out.push_back(g);
          }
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
  const std::string logic = p.driver_template.value("logic", "hysteresis");
  const bool per_gear = p.variables.per_gear_shift_points;
  char name[240];
  std::snprintf(name, sizeof name, "Optimised (%s): gears %d-%d from %d", logic.c_str(),
                g.lowest_gear, g.highest_gear, g.start_gear);
  std::string label = name;
  if (g.highest_gear > g.lowest_gear) {
    if (per_gear) {
      label += ", per-gear shift points";
    } else {
      std::snprintf(name, sizeof name, ", up %.0f rpm, down %.0f rpm, dwell %.2f s",
                    s.upshift_rpm.front(), s.downshift_rpm.front(), s.min_time_in_gear_s);
      label += name;
    }
  }
  if (g.hold_gear > 0) {
    std::snprintf(name, sizeof name, ", gear %d from %.1f m before the toe", g.hold_gear,
                  s.hold_from_toe_m);
    label += name;
  }
  if (s.approach_speed_m_s >= 0.0) {
    std::snprintf(name, sizeof name, ", approach %.2f m/s", s.approach_speed_m_s);
    label += name;
  }
  if (p.variables.continuous[kThrottle].present) {
    std::snprintf(name, sizeof name, ", throttle %.2f", s.throttle);
    label += name;
  }
  if (s.slip_target > 0.0) {
    std::snprintf(name, sizeof name, ", slip limit %.2f", s.slip_target);
    label += name;
  }
  ordered_json d;
  d["name"] = label;
  d["description"] = "Found by egress-optimize over the scenarios of " +
                     p.file.lexically_normal().generic_string() + " (" + p.name + ").";
  d["logic"] = logic;
  d["lowest_gear"] = g.lowest_gear;
  d["highest_gear"] = g.highest_gear;
  d["start_gear"] = g.start_gear;
  if (per_gear) {
    d["upshift_rpm"] = s.upshift_rpm;
    d["downshift_rpm"] = s.downshift_rpm;
  } else {
    d["upshift_rpm"] = s.upshift_rpm.front();
    d["downshift_rpm"] = s.downshift_rpm.front();
  }
  d["min_time_in_gear_s"] = s.min_time_in_gear_s;
  if (g.hold_gear > 0)
    d["hold_gear_on_bank"] = {{"gear", g.hold_gear}, {"from_toe_m", s.hold_from_toe_m}};
  if (s.approach_speed_m_s >= 0.0) d["approach_speed_m_s"] = s.approach_speed_m_s;
  if (p.variables.continuous[kThrottle].present) d["throttle"] = s.throttle;
  if (s.slip_target > 0.0) d["slip_limit"] = {{"target", s.slip_target}};
  return d;
}

Strategy strategy_of(const Problem& /*problem*/, const json& d) {
  Strategy s;
  s.gears.lowest_gear = d.value("lowest_gear", 1);
  s.gears.highest_gear = d.value("highest_gear", s.gears.lowest_gear);
  s.gears.start_gear = d.value("start_gear", s.gears.lowest_gear);
  const auto per_gear = [&](const char* key, std::vector<double>& out) {
    const std::size_t n = static_cast<std::size_t>(std::max(1, s.gears.highest_gear));
    out.assign(n, 0.0);
    if (!d.contains(key)) return;
    const json& v = d[key];
    for (std::size_t i = 0; i < n; ++i) {
      if (v.is_number()) out[i] = v.get<double>();
      if (v.is_array() && i < v.size() && v[i].is_number()) out[i] = v[i].get<double>();
    }
  };
  per_gear("upshift_rpm", s.upshift_rpm);
  per_gear("downshift_rpm", s.downshift_rpm);
  s.min_time_in_gear_s = d.value("min_time_in_gear_s", 0.0);
  if (d.contains("hold_gear_on_bank") && d["hold_gear_on_bank"].is_object()) {
    s.gears.hold_gear = d["hold_gear_on_bank"].value("gear", 0);
    s.hold_from_toe_m = d["hold_gear_on_bank"].value("from_toe_m", 0.0);
  }
  s.approach_speed_m_s = d.value("approach_speed_m_s", -1.0);
  s.throttle = d.value("throttle", 1.0);
  if (d.contains("slip_limit") && d["slip_limit"].is_object())
    s.slip_target = d["slip_limit"].value("target", -1.0);
  return s;
}

}  // namespace egress::opt
