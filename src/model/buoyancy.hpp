// Buoyancy of the body boxes (eqs. 28-38) and of the wheels (eqs. 20-21).
#pragma once

#include "egress/model/params.hpp"

namespace egress {

/// Submerged part of one body box.
struct BoxBuoyancy {
  double area = 0.0;  ///< submerged area of the side view [m^2]
  double xc = 0.0;    ///< centroid of the submerged area, vehicle frame x [m] (0 if none)
  double zc = 0.0;    ///< centroid, vehicle frame z (down) [m] (0 if none)
};

/// Clips the box by the waterline z' = 0 of a vehicle whose CG is at depth z_cg (z' down)
/// with pitch theta. Replaces the report's nine cases (eqs. 30-38) by one polygon clip; the
/// cases are its special cases and the tests compare the two. Unlike the report, no
/// |theta| < 0.01 shortcut: the clip is exact at every attitude.
BoxBuoyancy clip_box(const BodyBox& box, double z_cg, double theta);
/// The same given s, c = sin, cos of the pitch (the derivative has them already).
BoxBuoyancy clip_box(const BodyBox& box, double z_cg, double s, double c);

/// Submerged area of a disc of radius r whose centre is at depth d below the surface
/// (eq. 20): r^2 acos(-d/r) + d sqrt(r^2 - d^2), 0 above, pi r^2 below.
double submerged_disc_area(double r, double d);

/// Buoyant force on one wheel, the annulus between tyre and rim (eq. 21) [N].
double wheel_buoyancy(const Wheel& wheel, double depth, double rho_g);

/// Fraction of the tyre circumference under water, for the spin drag (eq. 22, UPDATE).
double submerged_circumference_fraction(double r, double depth);

/// One wheel in the water: wheel_buoyancy and submerged_circumference_fraction together, the
/// tyre's acos(-depth / r) taken once.
struct WheelWater {
  double buoyancy = 0.0;  ///< [N], up
  double circumference_fraction = 0.0;
};
WheelWater wheel_water(const Wheel& wheel, double depth, double rho_g);

}  // namespace egress
