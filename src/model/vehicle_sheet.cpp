// Vehicle and scenario sheet and plausibility warnings (see model/vehicle_sheet.hpp).
#include "model/vehicle_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "model/bank.hpp"

namespace egress {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string num(double v, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

/// Angle to the ground of the line tangent to a tyre (centre c, radius r) through point p
/// (both as (along-ground distance from the wheel, height above ground)); NaN if p is inside.
double tangent_angle(double dx, double dy, double r) {
  const double R = std::hypot(dx, dy);
  if (!(R > r)) return kNaN;
  return std::atan2(dy, dx) + std::asin(r / R);
}

/// Area of the part of a circle of radius rho (centre at height hc) below height d.
double circle_below(double rho, double hc, double d) {
  if (!(rho > 0.0)) return 0.0;
  const double u = std::clamp(d - (hc - rho), 0.0, 2.0 * rho);
  const double a = rho - u;
  return rho * rho * std::acos(std::clamp(a / rho, -1.0, 1.0)) -
         a * std::sqrt(std::max(0.0, 2.0 * rho * u - u * u));
}

double bank_elevation(const Bank& bank, double x) {
  if (bank.parametric) return parametric_elevation(bank.shape, x);
  if (bank.points_x.size() < 4) return kNaN;
  return smooth_profile_elevation(bank.points_x, bank.points_elevation, x);
}

}  // namespace

namespace {

/// The vehicle standing on level ground: each wheel centre's depth below the CG (zc, z' in the
/// vehicle frame) and the ground line under the tyres, depth h0 + slope x below the CG.
struct Pose {
  std::vector<double> zc;
  double h0 = 0.0, slope = 0.0, cosp = 1.0;
  /// Height above the ground of a vehicle-frame point (x, z').
  double height(double x, double z) const { return (h0 + slope * x - z) * cosp; }
};

/// Masses, axle loads and static deflections (the lever rule on the springs), CG height and
/// static pitch into `s`; returns the pose.
Pose static_pose(const RunInputs& run, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const double g = run.numerics.gravity;
  Pose pose;
  const std::size_t n = v.axles.size();
  double unsprung = 0.0;
  for (const Axle& a : v.axles) unsprung += a.unsprung_mass;
  s.total_mass = v.body_mass + unsprung;
  s.weight = s.total_mass * g;

  // Static spring compressions d_i = a + b x_i: sum k d = M_s g, sum k d x = 0.
  double K = 0, Kx = 0, Kxx = 0, xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  for (const Axle& a : v.axles) {
    K += a.suspension.spring_rate;
    Kx += a.suspension.spring_rate * a.x;
    Kxx += a.suspension.spring_rate * a.x * a.x;
    xmin = std::min(xmin, a.x);
    xmax = std::max(xmax, a.x);
  }
  const double Ws = v.body_mass * g;
  double ca = 0.0, cb = 0.0;
  const double det = K * Kxx - Kx * Kx;
  if (std::abs(det) > 1e-12 * std::max(1.0, K * Kxx)) {
    ca = Ws * Kxx / det;
    cb = -Ws * Kx / det;
  } else if (K > 0) {
    ca = Ws / K;  // one axle (or all at one x): heave only
  }
  s.wheelbase = n > 0 ? xmax - xmin : 0.0;

  // Contact depths below the CG and the ground line c(x) = h0 + slope x (least squares).
  std::vector<double>& zc = pose.zc;
  zc.assign(n, 0.0);
  std::vector<double> cdepth(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Axle& a = v.axles[i];
    AxleSheet as;
    as.x = a.x;
    as.static_deflection = ca + cb * a.x;
    const double spring = a.suspension.spring_rate * as.static_deflection;
    as.ground_load = spring + a.unsprung_mass * g;
    as.load_fraction = s.weight > 0 ? as.ground_load / s.weight : kNaN;
    as.travel_to_bump_stop = a.suspension.free_position - a.suspension.bump_stop_position;
    as.on_bump_stop = as.static_deflection >= as.travel_to_bump_stop;
    s.axles.push_back(as);
    zc[i] = a.suspension.free_position - as.static_deflection;
    cdepth[i] = zc[i] + a.wheel.radius;
  }
  double h0 = 0.0, gs = 0.0;
  if (n >= 2 && xmax > xmin) {
    double mx = 0, mc = 0;
    for (std::size_t i = 0; i < n; ++i) {
      mx += v.axles[i].x;
      mc += cdepth[i];
    }
    mx /= static_cast<double>(n);
    mc /= static_cast<double>(n);
    double sxx = 0, sxc = 0;
    for (std::size_t i = 0; i < n; ++i) {
      sxx += (v.axles[i].x - mx) * (v.axles[i].x - mx);
      sxc += (v.axles[i].x - mx) * (cdepth[i] - mc);
    }
    gs = sxc / sxx;
    h0 = mc - gs * mx;
  } else if (n == 1) {
    h0 = cdepth[0];
  }
  s.cg_height = h0;
  s.static_pitch = std::atan(gs);
  pose.h0 = h0;
  pose.slope = gs;
  pose.cosp = 1.0 / std::sqrt(1.0 + gs * gs);
  return pose;
}

/// Height of the vehicle above the ground (body tops, tyre tops).
void vehicle_height(const RunInputs& run, const Pose& pose, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const std::size_t n = v.axles.size();
  const std::vector<double>& zc = pose.zc;
  const auto height = [&pose](double x, double z) { return pose.height(x, z); };
  s.vehicle_height = 0.0;
  for (const BodyBox& b : v.boxes)
    s.vehicle_height = std::max(s.vehicle_height, height(b.x_front, b.z_top));
  for (const BodyBox& b : v.boxes)
    s.vehicle_height = std::max(s.vehicle_height, height(b.x_rear, b.z_top));
  for (std::size_t i = 0; i < n; ++i) {
    s.vehicle_height =
        std::max(s.vehicle_height, height(v.axles[i].x, zc[i]) + v.axles[i].wheel.radius);
  }
}

/// Approach, departure and break-over angles against the ground line.
void clearance_angles(const RunInputs& run, const Pose& pose, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const std::size_t n = v.axles.size();
  const std::vector<double>& zc = pose.zc;
  const auto height = [&pose](double x, double z) { return pose.height(x, z); };
  s.approach_angle = s.departure_angle = std::numbers::pi / 2;
  s.breakover_angle = std::numbers::pi;
  if (n > 0) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t p, std::size_t q) { return v.axles[p].x < v.axles[q].x; });
    const std::size_t rear = order.front(), front = order.back();
    const auto wheel_h = [&](std::size_t i) { return height(v.axles[i].x, zc[i]); };
    for (const BodyBox& b : v.boxes) {
      for (const double x : {b.x_front, b.x_rear}) {
        const double h = height(x, b.z_bottom);
        if (x > v.axles[front].x) {
          const double a =
              tangent_angle(x - v.axles[front].x, h - wheel_h(front), v.axles[front].wheel.radius);
          if (std::isfinite(a)) s.approach_angle = std::min(s.approach_angle, a);
        }
        if (x < v.axles[rear].x) {
          const double a =
              tangent_angle(v.axles[rear].x - x, h - wheel_h(rear), v.axles[rear].wheel.radius);
          if (std::isfinite(a)) s.departure_angle = std::min(s.departure_angle, a);
        }
      }
    }
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const std::size_t ra = order[k], fa = order[k + 1];
      const double xa = v.axles[ra].x, xb = v.axles[fa].x;
      if (!(xb > xa)) continue;
      for (const BodyBox& b : v.boxes) {
        const double lo = std::max(xa, b.x_rear), hi = std::min(xb, b.x_front);
        if (!(hi > lo)) continue;
        constexpr int kSamples = 64;  // points along the bottom edge between the axles
        for (int j = 0; j <= kSamples; ++j) {
          const double x = lo + (hi - lo) * j / kSamples;
          const double h = height(x, b.z_bottom);
          const double ar = tangent_angle(x - xa, h - wheel_h(ra), v.axles[ra].wheel.radius);
          const double af = tangent_angle(xb - x, h - wheel_h(fa), v.axles[fa].wheel.radius);
          if (std::isfinite(ar) && std::isfinite(af))
            s.breakover_angle = std::min(s.breakover_angle, ar + af);
        }
      }
    }
  }
}

/// Displaced volume, float ratio and the water depth at which the vehicle floats.
void flotation(const RunInputs& run, const Pose& pose, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const std::size_t n = v.axles.size();
  const std::vector<double>& zc = pose.zc;
  const auto height = [&pose](double x, double z) { return pose.height(x, z); };
  const double rho = run.numerics.water_density;
  for (const BodyBox& b : v.boxes)
    s.displaced_volume += (b.x_front - b.x_rear) * (b.z_bottom - b.z_top) * b.width;
  for (const Axle& a : v.axles) {
    s.displaced_volume +=
        a.wheel.count * std::numbers::pi *
        (a.wheel.radius * a.wheel.radius - a.wheel.rim_radius * a.wheel.rim_radius) * a.wheel.width;
  }
  s.float_ratio = s.total_mass > 0 ? rho * s.displaced_volume / s.total_mass : kNaN;
  const auto volume_below = [&](double d) {
    double vol = 0.0;
    for (const BodyBox& b : v.boxes) {
      const double hb = std::min(height(b.x_front, b.z_bottom), height(b.x_rear, b.z_bottom));
      const double ht = hb + (b.z_bottom - b.z_top);
      vol += (b.x_front - b.x_rear) * b.width * std::clamp(d - hb, 0.0, ht - hb);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Wheel& w = v.axles[i].wheel;
      const double hc = height(v.axles[i].x, zc[i]);
      vol +=
          w.count * w.width * (circle_below(w.radius, hc, d) - circle_below(w.rim_radius, hc, d));
    }
    return vol;
  };
  s.float_depth = kNaN;
  const double top = std::max(s.vehicle_height, 0.0);
  if (rho * volume_below(top) >= s.total_mass && s.total_mass > 0) {
    double lo = 0.0, hi = top;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (rho * volume_below(mid) >= s.total_mass ? hi : lo) = mid;
    }
    s.float_depth = hi;
  }
}

/// The bank's slope, top, toe and the water at the start.
void bank_figures(const RunInputs& run, VehicleSheet& s) {
  const Bank& bank = run.bank;
  if (bank.parametric) {
    s.bank_slope = bank.shape.slope;
    s.bank_top_elevation = bank.shape.bank_height;
    s.toe_x = -bank.shape.bed_depth / std::tan(bank.shape.slope);
  } else {
    s.bank_slope = 0.0;
    s.bank_top_elevation = -std::numeric_limits<double>::infinity();
    s.toe_x = bank.points_x.empty() ? kNaN : bank.points_x.front();
    bool rising = false;
    for (std::size_t k = 0; k < bank.points_x.size(); ++k) {
      s.bank_top_elevation = std::max(s.bank_top_elevation, bank.points_elevation[k]);
      if (k == 0) continue;
      const double dx = bank.points_x[k] - bank.points_x[k - 1];
      const double dz = bank.points_elevation[k] - bank.points_elevation[k - 1];
      if (dx > 0) s.bank_slope = std::max(s.bank_slope, std::atan(dz / dx));
      if (!rising && dz > 1e-3) {
        rising = true;
        s.toe_x = bank.points_x[k - 1];
      }
    }
  }
  s.start_ground_elevation = bank_elevation(bank, run.initial.x);
  s.start_water_depth = bank.water_level - s.start_ground_elevation;
  s.grade_resistance = s.weight * std::sin(s.bank_slope);
  const HoldGearOnBank& hold = run.driver.hold_gear_on_bank;
  if (hold.enabled()) {  // where simulate() measures it from
    s.hold_toe_x = BankModel(bank, run.numerics.bank_grid_spacing).toe_x();
    s.hold_from_x = s.hold_toe_x - hold.from_toe;
  }
}

/// Tractive effort, effort against the grade and top speed per gear.
void gear_table(const RunInputs& run, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const std::size_t n = v.axles.size();
  const Drivetrain& d = v.drivetrain;
  double t_max = 0.0, w_max = 0.0;
  for (double t : d.map_torque) t_max = std::max(t_max, t);
  for (double w : d.map_speed) w_max = std::max(w_max, w);
  const double r1 = n > 0 ? v.axles[0].wheel.radius : kNaN;
  for (std::size_t i = 0; i < d.gear_ratios.size(); ++i) {
    GearSheet gsh;
    gsh.gear = static_cast<int>(i + 1);
    gsh.overall_ratio = d.gear_ratios[i] * d.final_drive_ratio;
    gsh.tractive_effort =
        t_max * gsh.overall_ratio * d.gear_efficiency * d.final_drive_efficiency / r1;
    gsh.effort_to_grade = s.grade_resistance > 0 ? gsh.tractive_effort / s.grade_resistance
                                                 : std::numeric_limits<double>::infinity();
    gsh.top_speed = gsh.overall_ratio > 0 ? w_max / gsh.overall_ratio * r1 : kNaN;
    s.gears.push_back(gsh);
  }
}

}  // namespace

VehicleSheet vehicle_sheet(const RunInputs& run) {
  VehicleSheet s;
  const Pose pose = static_pose(run, s);
  vehicle_height(run, pose, s);
  clearance_angles(run, pose, s);
  flotation(run, pose, s);
  bank_figures(run, s);
  gear_table(run, s);
  return s;
}

std::vector<PlausibilityWarning> plausibility_warnings(const RunInputs& run,
                                                       const VehicleSheet& s) {
  std::vector<PlausibilityWarning> out;
  const Bank& bank = run.bank;
  const double slope_deg = deg(s.bank_slope);
  const std::string what =
      bank.parametric ? "the bank slope" : "the steepest slope of the bank profile";
  if (slope_deg < 1.0 || (bank.parametric && slope_deg <= std::numbers::pi / 2)) {
    std::string t = what + " is " + num(slope_deg) + " deg";
    if (slope_deg < 1.0) t += ", below 1 deg";
    if (bank.parametric && slope_deg <= std::numbers::pi / 2 && slope_deg > 0) {
      t += "; the value looks like radians (" + num(slope_deg) + " rad would be " +
           num(deg(slope_deg)) + " deg): slope_deg is in degrees";
    }
    if (bank.parametric) {
      double x0 = 0, x1 = 0;
      parametric_extent(bank.shape, x0, x1);
      t += " (the bank is " + num(x1 - x0) + " m long)";
    }
    out.push_back({WarningSubject::bank_slope, 0, t});
  }
  for (std::size_t z = 0; z < bank.zones.size(); ++z) {
    const Soil& soil = bank.zones[z].soil;
    if (soil.kphi < 1e4) {
      out.push_back(
          {WarningSubject::soil_moduli, z,
           "soil '" + soil.name + "': kphi " + num(soil.kphi) + " N/m^(n+2) (kc " + num(soil.kc) +
               " N/m^(n+1)) looks like kN units: every soil of Wong's Table 2.3 has kphi above "
               "4e4 N/m^(n+2); multiply kN values by 1000"});
    }
    if (soil.cohesion > 0 && soil.cohesion < 100) {
      out.push_back(
          {WarningSubject::soil_cohesion, z,
           "soil '" + soil.name + "': cohesion " + num(soil.cohesion) +
               " Pa looks like kPa (cohesive soils have 1e3-7e4 Pa); multiply kPa by 1000"});
    }
  }
  if (bank.water_level > s.bank_top_elevation) {
    out.push_back({WarningSubject::water_level, 0,
                   "the water level " + num(bank.water_level) + " m is above the bank top (" +
                       num(s.bank_top_elevation) + " m): the vehicle cannot leave the water"});
  }
  const double over_top = bank.water_level - s.bank_top_elevation;
  if (over_top > s.vehicle_height) {
    out.push_back({WarningSubject::water_level, 0,
                   "the water is " + num(over_top) + " m deep on the bank top, over the vehicle (" +
                       num(s.vehicle_height) + " m high): an 'egressed' run ends fully submerged"});
  }
  // Afloat at the start (issue 22, point 3): the water at the start position is deeper than the
  // depth at which the boxes and tyres, standing level, displace the vehicle's mass.
  if (std::isfinite(s.float_depth) && s.start_water_depth >= s.float_depth) {
    out.push_back({WarningSubject::water_level, 0,
                   "the vehicle floats at the start: the water there is " +
                       num(s.start_water_depth) + " m deep and the vehicle floats from " +
                       num(s.float_depth) +
                       " m (its boxes and tyres, level): it starts afloat, its wheels clear of "
                       "the bed or partly, and drifts until they touch down"});
  }
  if (std::isfinite(s.toe_x) && run.initial.x > s.toe_x) {
    out.push_back({WarningSubject::start_x, 0,
                   "the start position x = " + num(run.initial.x) +
                       " m (CG) is past the toe of the bank (x = " + num(s.toe_x) +
                       " m): the vehicle starts on the ramp"});
  }
  return out;
}

}  // namespace egress
