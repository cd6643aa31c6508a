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

// ---- Fording depth and body interference (issue 22, points 4 and 5) -------------------------
namespace {

/// A vehicle-frame point (x forward, h up = -z') of the body outline, with its box.
struct OutlinePoint {
  double x = 0.0, h = 0.0;
  int box = 0;
};

/// Every box's four edges, sampled at most `step` apart (corners included).
std::vector<OutlinePoint> body_outline(const Vehicle& v, double step) {
  std::vector<OutlinePoint> pts;
  for (std::size_t b = 0; b < v.boxes.size(); ++b) {
    const BodyBox& bx = v.boxes[b];
    const double cx[4] = {bx.x_front, bx.x_rear, bx.x_rear, bx.x_front};
    const double ch[4] = {-bx.z_bottom, -bx.z_bottom, -bx.z_top, -bx.z_top};
    for (int j = 0; j < 4; ++j) {
      const int k = (j + 1) % 4;
      const int n =
          std::max(1, static_cast<int>(std::ceil(std::hypot(cx[k] - cx[j], ch[k] - ch[j]) / step)));
      for (int m = 0; m < n; ++m) {
        const double t = static_cast<double>(m) / n;
        pts.push_back(
            {cx[j] + t * (cx[k] - cx[j]), ch[j] + t * (ch[k] - ch[j]), static_cast<int>(b)});
      }
    }
  }
  return pts;
}

/// The bank as the polyline of its elevations every dx over [x0, x0 + (n - 1) dx], level
/// beyond its ends (as the engine's grid).
struct Polyline {
  double x0 = 0.0, dx = 0.01;
  std::vector<double> e;

  double at(double x) const {
    const double u = (x - x0) / dx;
    if (!(u > 0.0)) return e.front();
    const auto last = static_cast<double>(e.size() - 1);
    if (!(u < last)) return e.back();
    const auto k = static_cast<std::size_t>(u);
    return e[k] + (u - static_cast<double>(k)) * (e[k + 1] - e[k]);
  }

  /// Height of the centre of a wheel of radius r at centre x resting on the polyline from
  /// above: the highest of the centres touching a segment (on its normal) or a vertex.
  double wheel_centre(double x, double r) const {
    const long last = static_cast<long>(e.size()) - 1;
    const long k0 = std::clamp(static_cast<long>(std::floor((x - r - x0) / dx)) - 1, 0L, last);
    const long k1 = std::clamp(static_cast<long>(std::ceil((x + r - x0) / dx)) + 1, 0L, last);
    double best = -std::numeric_limits<double>::infinity();
    if (x - r <= x0) best = e.front() + r;  // the level continuation before the first point
    if (x + r >= x0 + static_cast<double>(last) * dx) best = std::max(best, e.back() + r);
    for (long k = k0; k <= k1; ++k) {
      const double xk = x0 + static_cast<double>(k) * dx, d = x - xk;
      if (std::abs(d) <= r) best = std::max(best, e[k] + std::sqrt(r * r - d * d));
      if (k == k1) break;
      const double slope = (e[k + 1] - e[k]) / dx, len = std::sqrt(1.0 + slope * slope);
      const double nx = -slope / len, nh = 1.0 / len;  // upward unit normal
      const double xt = x - r * nx;                    // the touching point's x
      if (xt >= xk && xt <= xk + dx) best = std::max(best, e[k] + slope * (xt - xk) + r * nh);
    }
    return best;
  }
};

Polyline bank_polyline(const Bank& bank, double x_lo, double x_hi, double dx) {
  Polyline p;
  p.x0 = x_lo;
  p.dx = dx;
  const long n = static_cast<long>(std::ceil((x_hi - x_lo) / dx)) + 1;
  p.e.resize(static_cast<std::size_t>(std::max(2L, n)));
  for (std::size_t k = 0; k < p.e.size(); ++k)
    p.e[k] = bank_elevation(bank, x_lo + static_cast<double>(k) * dx);
  return p;
}

/// One suspension position of every axle: wheel-centre drops below the CG.
struct Stance {
  std::string name;
  std::vector<double> drop;
};

std::vector<Stance> stances(const Vehicle& v, const Pose& pose) {
  const std::size_t n = v.axles.size();
  std::vector<double> bump(n);
  for (std::size_t i = 0; i < n; ++i)  // a static drop past the stop stays where it is
    bump[i] = std::min(pose.zc[i], v.axles[i].suspension.bump_stop_position);
  std::vector<Stance> out{{"static", pose.zc}};
  if (n > 1) {
    for (std::size_t i = 0; i < n; ++i) {
      Stance st{"axle " + std::to_string(i + 1) + " (x = " + num(v.axles[i].x, 3) +
                    " m) on its bump stop",
                pose.zc};
      st.drop[i] = bump[i];
      out.push_back(st);
    }
  }
  out.push_back({n > 1 ? "all axles on their bump stops" : "on the bump stop", bump});
  return out;
}

/// Approach, departure and break-over angles of the whole outline with the wheels at `drop`,
/// in the frame of the ground line tangent to the outermost tyres (each pair of neighbouring
/// axles in its own tangent frame for the break-over).
void outline_angles(const Vehicle& v, const std::vector<OutlinePoint>& outline,
                    const std::vector<double>& drop, InterferenceCase& c) {
  c.approach_angle = c.departure_angle = std::numbers::pi / 2;
  c.breakover_angle = std::numbers::pi;
  const std::size_t n = v.axles.size();
  if (n == 0) return;
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t p, std::size_t q) { return v.axles[p].x < v.axles[q].x; });
  // The frame of the lower tangent of the tyres of axles a (behind) and b: X along it, H above.
  struct Frame {
    double ux = 1.0, uh = 0.0, c = 0.0;
    double X(double x, double h) const { return ux * x + uh * h; }
    double H(double x, double h) const { return -uh * x + ux * h - c; }
  };
  const auto frame = [&](std::size_t a, std::size_t b) {
    const double xa = v.axles[a].x, ha = -drop[a], ra = v.axles[a].wheel.radius;
    const double xb = v.axles[b].x, hb = -drop[b], rb = v.axles[b].wheel.radius;
    const double L = std::hypot(xb - xa, hb - ha);
    Frame f;
    if (L > 0.0) {
      const double phi =
          std::atan2(hb - ha, xb - xa) - std::asin(std::clamp((rb - ra) / L, -1.0, 1.0));
      f.ux = std::cos(phi);
      f.uh = std::sin(phi);
    }
    f.c = -f.uh * xa + f.ux * ha - ra;
    return f;
  };
  const std::size_t rear = order.front(), front = order.back();
  const Frame g = frame(rear, front);
  const auto centre = [&](const Frame& f, std::size_t i, double& X, double& H) {
    X = f.X(v.axles[i].x, -drop[i]);
    H = f.H(v.axles[i].x, -drop[i]);
  };
  double Xf, Hf, Xr, Hr;
  centre(g, front, Xf, Hf);
  centre(g, rear, Xr, Hr);
  for (const OutlinePoint& p : outline) {
    const double X = g.X(p.x, p.h), H = g.H(p.x, p.h);
    if (X > Xf) {
      const double a = tangent_angle(X - Xf, H - Hf, v.axles[front].wheel.radius);
      if (std::isfinite(a)) c.approach_angle = std::min(c.approach_angle, a);
    }
    if (X < Xr) {
      const double a = tangent_angle(Xr - X, H - Hr, v.axles[rear].wheel.radius);
      if (std::isfinite(a)) c.departure_angle = std::min(c.departure_angle, a);
    }
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const std::size_t ra = order[k], fa = order[k + 1];
    const Frame f = frame(ra, fa);
    double Xa, Ha, Xb, Hb;
    centre(f, ra, Xa, Ha);
    centre(f, fa, Xb, Hb);
    for (const OutlinePoint& p : outline) {
      const double X = f.X(p.x, p.h), H = f.H(p.x, p.h);
      if (!(X > Xa && X < Xb)) continue;
      const double ar = tangent_angle(X - Xa, H - Ha, v.axles[ra].wheel.radius);
      const double af = tangent_angle(Xb - X, H - Hb, v.axles[fa].wheel.radius);
      if (std::isfinite(ar) && std::isfinite(af))
        c.breakover_angle = std::min(c.breakover_angle, ar + af);
    }
  }
}

/// The rigid vehicle with the wheels at `drop` set on the polyline on two wheels (a behind b in
/// the vehicle frame): a's centre at x = xa on its envelope, b's on its own at the wheel-centre
/// distance; every other wheel clear of the ground (else no pose: those two do not carry it).
/// The smallest vertical clearance of each part of the outline above the bank into `parts`
/// (+inf: no pose, or no point of that part).
void pose_clearance(const Vehicle& v, const std::vector<OutlinePoint>& outline,
                    const std::vector<double>& drop, const Polyline& bank, std::size_t a,
                    std::size_t b, double xa, PartClearance* parts) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kBodyParts; ++k) parts[k] = PartClearance{};
  const double vxa = v.axles[a].x, vha = -drop[a], ra = v.axles[a].wheel.radius;
  const double vxb = v.axles[b].x, vhb = -drop[b], rb = v.axles[b].wheel.radius;
  const double L = std::hypot(vxb - vxa, vhb - vha);
  const double ha = bank.wheel_centre(xa, ra);
  const auto gap = [&](double xb) {
    return std::hypot(xb - xa, bank.wheel_centre(xb, rb) - ha) - L;
  };
  double lo = xa, hi = xa + L;
  if (!(gap(lo) < 0.0) || gap(hi) < 0.0) return;
  for (int it = 0; it < 48 && hi - lo > 1e-10; ++it) {
    const double mid = 0.5 * (lo + hi);
    (gap(mid) < 0.0 ? lo : hi) = mid;
  }
  const double xb = 0.5 * (lo + hi), hb = bank.wheel_centre(xb, rb);
  const double th = std::atan2(hb - ha, xb - xa) - std::atan2(vhb - vha, vxb - vxa);
  const double c = std::cos(th), s = std::sin(th);
  const auto place = [&](double x, double h, double& X, double& H) {
    X = xa + c * (x - vxa) - s * (h - vha);
    H = ha + s * (x - vxa) + c * (h - vha);
  };
  double xmin = kInf, xmax = -kInf;
  for (std::size_t k = 0; k < v.axles.size(); ++k) {
    xmin = std::min(xmin, v.axles[k].x);
    xmax = std::max(xmax, v.axles[k].x);
    if (k == a || k == b) continue;
    double X, H;
    place(v.axles[k].x, -drop[k], X, H);
    if (H < bank.wheel_centre(X, v.axles[k].wheel.radius) - 1e-6) return;
  }
  double cg_x, cg_h;
  place(0.0, 0.0, cg_x, cg_h);
  for (const OutlinePoint& p : outline) {
    double X, H;
    place(p.x, p.h, X, H);
    const double clear = H - bank.at(X);
    PartClearance& part = parts[p.x > xmax ? front_overhang : p.x < xmin ? rear_overhang : belly];
    if (clear < part.clearance) part = {clear, X, cg_x, th, p.box};
  }
}

/// The sweep of every supporting pair of axles over [x_lo, x_hi] of the rear support's centre,
/// every `step`, each part's least clearance refined by golden section around it; into c.
void sweep_clearance(const Vehicle& v, const std::vector<OutlinePoint>& outline,
                     const std::vector<double>& drop, const Polyline& bank, double x_lo,
                     double x_hi, double step, InterferenceCase& c) {
  for (std::size_t a = 0; a < v.axles.size(); ++a)
    for (std::size_t b = 0; b < v.axles.size(); ++b) {
      if (!(v.axles[a].x < v.axles[b].x)) continue;
      PartClearance probe[kBodyParts];
      const long n = std::max(1L, static_cast<long>(std::ceil((x_hi - x_lo) / step)));
      double best[kBodyParts], best_x[kBodyParts];
      for (int k = 0; k < kBodyParts; ++k) {
        best[k] = std::numeric_limits<double>::infinity();
        best_x[k] = x_lo;
      }
      for (long j = 0; j <= n; ++j) {
        const double xa = x_lo + (x_hi - x_lo) * static_cast<double>(j) / static_cast<double>(n);
        pose_clearance(v, outline, drop, bank, a, b, xa, probe);
        for (int k = 0; k < kBodyParts; ++k)
          if (probe[k].clearance < best[k]) {
            best[k] = probe[k].clearance;
            best_x[k] = xa;
          }
      }
      for (int k = 0; k < kBodyParts; ++k) {
        if (!std::isfinite(best[k])) continue;
        const auto f = [&](double xa) {
          pose_clearance(v, outline, drop, bank, a, b, xa, probe);
          return probe[k].clearance;
        };
        // Golden section on the step either side (the clearance has its minimum at a kink,
        // where a wheel meets the toe or the crest: unimodal nearby), to 1e-7 m.
        constexpr double kG = 0.6180339887498949;
        double l = best_x[k] - step, r = best_x[k] + step;
        double m1 = r - kG * (r - l), m2 = l + kG * (r - l), f1 = f(m1), f2 = f(m2);
        while (r - l > 1e-7) {
          if (f1 < f2) {
            r = m2;
            m2 = m1;
            f2 = f1;
            m1 = r - kG * (r - l);
            f1 = f(m1);
          } else {
            l = m1;
            m1 = m2;
            f1 = f2;
            m2 = l + kG * (r - l);
            f2 = f(m2);
          }
        }
        for (const double xa : {best_x[k], m1, m2}) {
          pose_clearance(v, outline, drop, bank, a, b, xa, probe);
          if (probe[k].clearance < c.parts[k].clearance) c.parts[k] = probe[k];
        }
      }
    }
}

/// The sheet's approach, departure and break-over angles: the whole outline, static.
void static_clearance_angles(const RunInputs& run, const Pose& pose, VehicleSheet& s) {
  InterferenceCase c;
  outline_angles(run.vehicle, body_outline(run.vehicle, 0.01), pose.zc, c);
  s.approach_angle = c.approach_angle;
  s.departure_angle = c.departure_angle;
  s.breakover_angle = c.breakover_angle;
}

/// Water under the wheels at the start and ahead of it; the body interference cases.
void fording_and_interference(const RunInputs& run, const Pose& pose, bool sweep, VehicleSheet& s) {
  const Vehicle& v = run.vehicle;
  const Bank& bank = run.bank;
  const double dx = run.numerics.bank_grid_spacing;
  s.fording_depth = v.fording_depth;
  double xmin = 0.0, xmax = 0.0, rmax = 0.0;
  for (const Axle& a : v.axles) {
    xmin = std::min(xmin, a.x);
    xmax = std::max(xmax, a.x);
    rmax = std::max(rmax, a.wheel.radius);
  }
  s.start_wheel_water_depth = -std::numeric_limits<double>::infinity();
  for (const Axle& a : v.axles)
    s.start_wheel_water_depth = std::max(
        s.start_wheel_water_depth, bank.water_level - bank_elevation(bank, run.initial.x + a.x));
  // Ahead: from the start's rearmost wheel centre to the goal with the front wheel centre.
  const double goal =
      std::isnan(run.outcome.goal_x) ? BankModel(bank, dx).crest_x() : run.outcome.goal_x;
  s.deepest_water_ahead = -std::numeric_limits<double>::infinity();
  s.deepest_water_x = run.initial.x + xmin;
  for (double x = run.initial.x + xmin; x <= goal + xmax; x += dx) {
    const double w = bank.water_level - bank_elevation(bank, x);
    if (w > s.deepest_water_ahead) {
      s.deepest_water_ahead = w;
      s.deepest_water_x = x;
    }
  }
  if (!sweep || v.axles.empty()) return;
  const std::vector<OutlinePoint> outline = body_outline(v, 0.01);
  double ox_min = xmin - rmax, ox_max = xmax + rmax;
  for (const OutlinePoint& p : outline) {
    ox_min = std::min(ox_min, p.x);
    ox_max = std::max(ox_max, p.x);
  }
  const double length = ox_max - ox_min;
  // The bank's non-level part (toe to the end of the crest), then the sweep of the rear support
  // wheel from a vehicle length before it to a vehicle length past it.
  double b0 = 0.0, b1 = 0.0;
  if (bank.parametric) {
    parametric_extent(bank.shape, b0, b1);
  } else {
    b0 = bank.points_x.front();
    b1 = bank.points_x.back();
  }
  const Polyline coarse = bank_polyline(bank, b0, b1, dx);
  long first = -1, last = -1;
  for (std::size_t k = 0; k + 1 < coarse.e.size(); ++k)
    if (std::abs(coarse.e[k + 1] - coarse.e[k]) > 1e-12) {
      if (first < 0) first = static_cast<long>(k);
      last = static_cast<long>(k + 1);
    }
  double x_lo = run.initial.x, x_hi = run.initial.x;
  if (first >= 0) {
    x_lo = b0 + static_cast<double>(first) * dx - length;
    x_hi = b0 + static_cast<double>(last) * dx + length;
  }
  const Polyline line = bank_polyline(bank, x_lo - 2.0 * length, x_hi + 2.0 * length, dx);
  for (const Stance& st : stances(v, pose)) {
    InterferenceCase c;
    c.suspension = st.name;
    outline_angles(v, outline, st.drop, c);
    sweep_clearance(v, outline, st.drop, line, x_lo, x_hi, 0.02, c);
    s.interference.push_back(c);
  }
}

}  // namespace

const char* body_part_name(int part) {
  return part == front_overhang  ? "front overhang"
         : part == rear_overhang ? "rear overhang"
                                 : "belly";
}
const char* body_part_angle(int part) {
  return part == front_overhang ? "approach" : part == rear_overhang ? "departure" : "break-over";
}
double InterferenceCase::clearance() const {
  return std::min({parts[0].clearance, parts[1].clearance, parts[2].clearance});
}

VehicleSheet vehicle_sheet(const RunInputs& run, bool body_sweep) {
  VehicleSheet s;
  const Pose pose = static_pose(run, s);
  vehicle_height(run, pose, s);
  static_clearance_angles(run, pose, s);
  flotation(run, pose, s);
  bank_figures(run, s);
  gear_table(run, s);
  fording_and_interference(run, pose, body_sweep, s);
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
  if (s.deepest_water_ahead >= s.fording_depth) {  // never without a fording depth (infinite)
    const bool at_start = s.start_wheel_water_depth >= s.fording_depth;
    out.push_back(
        {WarningSubject::fording_depth, 0,
         "the fording depth " + num(s.fording_depth) + " m is reached: " +
             (at_start ? "the water under a wheel centre at the start is " +
                             num(s.start_wheel_water_depth) + " m deep (the run ends at t = 0)"
                       : "the water ahead is " + num(s.deepest_water_ahead) +
                             " m deep at x = " + num(s.deepest_water_x) + " m") +
             ": the run ends as flooded where a wheel centre meets that depth"});
  }
  for (int k = 0; k < kBodyParts; ++k) {  // one warning per part of the outline that reaches
    const InterferenceCase* worst = nullptr;
    std::string reaching, clearing;
    for (const InterferenceCase& c : s.interference) {
      std::string& list = c.parts[k].clearance < 0.0 ? reaching : clearing;
      list += (list.empty() ? "" : ", ") + c.suspension;
      if (c.parts[k].clearance < 0.0 &&
          (worst == nullptr || c.parts[k].clearance < worst->parts[k].clearance))
        worst = &c;
    }
    if (worst == nullptr) continue;
    const PartClearance& p = worst->parts[k];
    out.push_back({WarningSubject::body_interference, static_cast<std::size_t>(p.box),
                   std::string("the body can reach the bank: box ") + std::to_string(p.box + 1) +
                       "'s " + body_part_name(k) + " (" + body_part_angle(k) + ") comes " +
                       num(-p.clearance, 3) + " m into it at x = " + num(p.at_x, 4) + " m with " +
                       worst->suspension + " (CG x = " + num(p.cg_x, 4) + " m, pitch " +
                       num(deg(p.pitch), 3) + " deg); it reaches with " + reaching +
                       (clearing.empty() ? "" : "; clears with " + clearing) +
                       " (rigid vehicle on rigid ground; the run ends high_centred beyond " +
                       num(run.outcome.body_clearance) + " m)"});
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
