#include "model/buoyancy.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace egress {

BoxBuoyancy clip_box(const BodyBox& box, double z_cg, double theta) {
  return clip_box(box, z_cg, std::sin(theta), std::cos(theta));
}

BoxBuoyancy clip_box(const BodyBox& box, double z_cg, double s, double c) {
  // Corners counter-clockwise in the (x, z) plane; eq. 29 gives their depth below water.
  const double px[4] = {box.x_front, box.x_rear, box.x_rear, box.x_front};
  const double pz[4] = {box.z_bottom, box.z_bottom, box.z_top, box.z_top};
  double depth[4];
  for (int j = 0; j < 4; ++j) depth[j] = z_cg - px[j] * s + pz[j] * c;  // eq. 29
  BoxBuoyancy out;
  const bool wet0 = depth[0] >= 0.0;
  if (wet0 == (depth[1] >= 0.0) && wet0 == (depth[2] >= 0.0) && wet0 == (depth[3] >= 0.0)) {
    if (!wet0) return out;  // dry
    // Wholly under water: the whole rectangle (what the clip below returns, without it).
    out.area = std::abs((box.x_front - box.x_rear) * (box.z_top - box.z_bottom));
    if (out.area < 0.5e-300) return BoxBuoyancy{};  // degenerate, as the clip has it
    out.xc = 0.5 * (box.x_front + box.x_rear);
    out.zc = 0.5 * (box.z_bottom + box.z_top);
    return out;
  }

  // Sutherland-Hodgman clip against depth >= 0 (at most 5 vertices remain).
  double qx[8], qz[8];
  int m = 0;
  for (int j = 0; j < 4; ++j) {
    const int k = (j + 1) % 4;
    const bool in_j = depth[j] >= 0.0, in_k = depth[k] >= 0.0;
    if (in_j) {
      qx[m] = px[j];
      qz[m] = pz[j];
      ++m;
    }
    if (in_j != in_k) {
      const double f = depth[j] / (depth[j] - depth[k]);
      qx[m] = px[j] + f * (px[k] - px[j]);
      qz[m] = pz[j] + f * (pz[k] - pz[j]);
      ++m;
    }
  }
  if (m < 3) return out;
  // Shoelace area and centroid.
  double a2 = 0.0, cx = 0.0, cz = 0.0;
  for (int j = 0; j < m; ++j) {
    const int k = (j + 1) % m;
    const double cross = qx[j] * qz[k] - qx[k] * qz[j];
    a2 += cross;
    cx += (qx[j] + qx[k]) * cross;
    cz += (qz[j] + qz[k]) * cross;
  }
  if (std::abs(a2) < 1e-300) return out;
  out.area = std::abs(0.5 * a2);
  out.xc = cx / (3.0 * a2);
  out.zc = cz / (3.0 * a2);
  return out;
}

namespace {
// eq. 20 for a disc cut by the surface (|d| < r), given a = acos(-d / r).
double cut_disc_area(double r, double d, double a) {
  return r * r * a + d * std::sqrt(r * r - d * d);
}
}  // namespace

double submerged_disc_area(double r, double d) {
  if (r <= 0.0 || d <= -r) return 0.0;
  if (d >= r) return std::numbers::pi * r * r;
  return cut_disc_area(r, d, std::acos(-d / r));  // eq. 20
}

double wheel_buoyancy(const Wheel& wheel, double depth, double rho_g) {
  return rho_g * wheel.width *
         (submerged_disc_area(wheel.radius, depth) -
          submerged_disc_area(wheel.rim_radius, depth));  // eq. 21
}

double submerged_circumference_fraction(double r, double depth) {
  if (depth <= -r) return 0.0;
  if (depth >= r) return 1.0;
  return std::acos(-depth / r) / std::numbers::pi;
}

WheelWater wheel_water(const Wheel& wheel, double depth, double rho_g) {
  WheelWater w;
  const double r = wheel.radius;
  if (r <= 0.0 || depth <= -r) return w;  // clear of the water
  if (depth >= r) {
    w.circumference_fraction = 1.0;
    w.buoyancy = wheel_buoyancy(wheel, depth, rho_g);
    return w;
  }
  const double a = std::acos(-depth / r);  // eqs. 20 and 22 share it
  w.circumference_fraction = a / std::numbers::pi;
  w.buoyancy =
      rho_g * wheel.width *
      (cut_disc_area(r, depth, a) - submerged_disc_area(wheel.rim_radius, depth));  // eq. 21
  return w;
}

}  // namespace egress
