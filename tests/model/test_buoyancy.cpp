// Body-box buoyancy (report eqs. 28-38) and wheel buoyancy (eqs. 20-21).
//
// clip_box replaces the report's nine cases by one polygon clip; here the report's case
// formulas are written out again, formula by formula, and the clip is compared with them at
// one pose per case. Conventions (the report's, MODEL-NOTES 1):
//  - vehicle frame x forward, z DOWN; the box's "lower" corners have the larger z (z_bottom);
//  - corners j = 1 lower front (x_front, z_bottom), 2 lower rear (x_rear, z_bottom),
//    3 upper front (x_front, z_top), 4 upper rear (x_rear, z_top);
//  - depth of a corner below the water (eq. 29): z'_j = z'_CG - x_j sin(theta) + z_j cos(theta);
//  - waterline in vehicle coordinates (eq. 28): z = s_w x + z_w, s_w = tan(theta),
//    z_w = -z'_CG / cos(theta); a point is under water when its z is GREATER than the
//    waterline's z at its x (z down).
// With these conventions every case formula as printed gives a positive area and the right
// centroid, except the known misprint of case 1 (MODEL-NOTES 2.2), which a test below shows.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "egress/model/params.hpp"
#include "model/buoyancy.hpp"

namespace egress {
namespace {

// Round-off tolerance for the comparisons of clip_box with the case formulas: both take a few
// dozen operations on numbers of order 1 m (areas up to 3.5 m^2), so their round-off is
// ~1e-15; 1e-12 absolute leaves three orders of margin and is still far below any geometric
// mistake (a wrong formula is off by centimetres).
constexpr double kGeomTol = 1e-12;

// An asymmetric box (not centred on the CG, l != h) so that a swapped corner or sign shows.
BodyBox test_box() {
  BodyBox b;
  b.x_front = 1.5;
  b.x_rear = -2.0;
  b.z_top = -0.6;
  b.z_bottom = 0.4;
  b.width = 1.8;
  return b;
}

struct Area {
  double area = 0.0, xc = 0.0, zc = 0.0;
};

// ---- The report's BBOX, case by case (eqs. 30-38). ---------------------------------------

struct ReportBox {
  // Corner coordinates in the vehicle frame, the report's subscripts.
  double xB1, zB1, xB2, zB2, xB3, zB3, xB4, zB4;
  double l, h;      // l = x_B1 - x_B2 (case 3), h = z_B1 - z_B3 (case 4)
  double sw, zw;    // waterline z = s_w x + z_w (eq. 28)
  double depth[4];  // eq. 29, j = 1..4 stored at 0..3
};

ReportBox report_box(const BodyBox& b, double z_cg, double theta) {
  ReportBox r;
  r.xB1 = b.x_front;
  r.zB1 = b.z_bottom;
  r.xB2 = b.x_rear;
  r.zB2 = b.z_bottom;
  r.xB3 = b.x_front;
  r.zB3 = b.z_top;
  r.xB4 = b.x_rear;
  r.zB4 = b.z_top;
  r.l = r.xB1 - r.xB2;
  r.h = r.zB1 - r.zB3;
  r.sw = std::tan(theta);
  r.zw = -z_cg / std::cos(theta);
  const double s = std::sin(theta), c = std::cos(theta);
  const double xs[4] = {r.xB1, r.xB2, r.xB3, r.xB4}, zs[4] = {r.zB1, r.zB2, r.zB3, r.zB4};
  for (int j = 0; j < 4; ++j) r.depth[j] = z_cg - xs[j] * s + zs[j] * c;  // eq. 29
  return r;
}

// The report's case number from which corners are under water (z' > 0).
int report_case(const ReportBox& r) {
  const bool w1 = r.depth[0] > 0, w2 = r.depth[1] > 0, w3 = r.depth[2] > 0, w4 = r.depth[3] > 0;
  const int n = w1 + w2 + w3 + w4;
  if (n == 0) return 0;
  if (n == 4) return 8;
  if (n == 1 && w1) return 1;
  if (n == 1 && w2) return 2;
  if (n == 2 && w1 && w2) return 3;
  if (n == 2 && w1 && w3) return 4;
  if (n == 2 && w2 && w4) return 5;
  if (n == 3 && !w3) return 6;
  if (n == 3 && !w4) return 7;
  return -1;  // impossible for a box with |theta| < pi/2
}

// Case 1, eq. 31, with the misprint corrected: z_B = x_B1 s_w + z_w (MODEL-NOTES 2.2).
// `as_printed` uses the report's "z_B = x_B1 s_w + s_w" to show that it is a misprint.
Area case1(const ReportBox& r, bool as_printed = false) {
  const double xA = (r.zB1 - r.zw) / r.sw;
  const double zB = as_printed ? r.xB1 * r.sw + r.sw : r.xB1 * r.sw + r.zw;
  Area a;
  a.area = 0.5 * (r.xB1 - xA) * (r.zB1 - zB);
  a.xc = (2 * r.xB1 + xA) / 3;
  a.zc = (2 * r.zB1 + zB) / 3;
  return a;
}

// Case 2, eq. 32.
Area case2(const ReportBox& r) {
  const double xA = (r.zB2 - r.zw) / r.sw;
  const double zB = r.xB2 * r.sw + r.zw;
  Area a;
  a.area = 0.5 * (r.zB2 - zB) * (xA - r.xB2);
  a.xc = (2 * r.xB2 + xA) / 3;
  a.zc = (2 * r.zB2 + zB) / 3;
  return a;
}

// Case 3, eq. 33.
Area case3(const ReportBox& r) {
  const double zA = r.xB2 * r.sw + r.zw;  // A = (x_B2, z_A)
  const double zB = r.xB1 * r.sw + r.zw;  // B = (x_B1, z_B)
  double xC, zC, zD;
  if (zB >= zA) {
    xC = r.xB2;
    zC = zB;
    zD = zA;
  } else {
    xC = r.xB1;
    zC = zA;
    zD = zB;
  }
  const double l = r.l;
  const double AT = 0.5 * l * (zC - zD);
  const double xT = (r.xB1 + xC + r.xB2) / 3;
  const double zT = (zA + zB + zC) / 3;
  const double AR = l * (r.zB2 - zC);
  const double xR = (r.xB1 + r.xB2) / 2;
  const double zR = (r.zB2 + zC) / 2;
  Area a;
  a.area = AT + AR;
  a.xc = (xT * AT + xR * AR) / a.area;
  a.zc = (zT * AT + zR * AR) / a.area;
  return a;
}

// Case 4, eq. 34.
Area case4(const ReportBox& r) {
  const double xA = (r.zB1 - r.zw) / r.sw;
  const double xB = (r.zB3 - r.zw) / r.sw;
  const double xC = xB;
  const double h = r.zB1 - r.zB3;
  const double AT = 0.5 * h * (xC - xA);
  const double xT = (xA + xB + xC) / 3;
  const double zT = (2 * r.zB1 + r.zB3) / 3;
  const double AR = h * (r.xB1 - xC);
  const double xR = (r.xB1 + xC) / 2;
  const double zR = (r.zB1 + r.zB3) / 2;
  Area a;
  a.area = AT + AR;
  a.xc = (xT * AT + xR * AR) / a.area;
  a.zc = (zT * AT + zR * AR) / a.area;
  return a;
}

// Case 5, eq. 35.
Area case5(const ReportBox& r) {
  const double xA = (r.zB2 - r.zw) / r.sw;
  const double xB = (r.zB4 - r.zw) / r.sw;
  const double xC = xB;
  const double h = r.h;
  const double AT = 0.5 * h * (xA - xC);
  const double xT = (xA + xB + xC) / 3;
  const double zT = (2 * r.zB2 + r.zB4) / 3;
  const double AR = h * (xC - r.xB2);
  const double xR = (xC + r.xB2) / 2;
  const double zR = (r.zB2 + r.zB4) / 2;
  Area a;
  a.area = AT + AR;
  a.xc = (xT * AT + xR * AR) / a.area;
  a.zc = (zT * AT + zR * AR) / a.area;
  return a;
}

// Case 6, eq. 36 (all but the upper front corner under water).
Area case6(const ReportBox& r) {
  const double zA = r.xB3 * r.sw + r.zw;    // A = (x_B3, z_A)
  const double xB = (r.zB3 - r.zw) / r.sw;  // B = (x_B, z_B3)
  const double AT = 0.5 * (zA - r.zB3) * (r.xB3 - xB);
  const double xT = (2 * r.xB3 + xB) / 3;
  const double zT = (2 * r.zB3 + zA) / 3;
  const double lh = r.l * r.h;
  Area a;
  a.area = lh - AT;
  a.xc = (0.5 * (r.xB1 + r.xB2) * lh - xT * AT) / a.area;
  a.zc = (0.5 * (r.zB1 + r.zB3) * lh - zT * AT) / a.area;
  return a;
}

// Case 7, eq. 37 (all but the upper rear corner under water).
Area case7(const ReportBox& r) {
  const double xA = (r.zB4 - r.zw) / r.sw;  // A = (x_A, z_B4)
  const double zB = r.xB4 * r.sw + r.zw;    // B = (x_B4, z_B)
  const double AT = 0.5 * (zB - r.zB4) * (xA - r.xB4);
  const double xT = (2 * r.xB4 + xA) / 3;
  const double zT = (2 * r.zB4 + zB) / 3;
  const double lh = r.l * r.h;
  Area a;
  a.area = lh - AT;
  a.xc = (0.5 * (r.xB1 + r.xB2) * lh - xT * AT) / a.area;
  a.zc = (0.5 * (r.zB1 + r.zB3) * lh - zT * AT) / a.area;
  return a;
}

// Case 8, eq. 38.
Area case8(const ReportBox& r) {
  Area a;
  a.area = r.l * r.h;
  a.xc = 0.5 * (r.xB1 + r.xB2);
  a.zc = 0.5 * (r.zB1 + r.zB3);
  return a;
}

// The report's BBOX without its |theta| < 0.01 shortcuts (which treat a nearly level box as
// entirely dry in cases 1-2 and entirely wet in cases 6-7, an approximation clip_box does not
// make; the poses below all have |theta| >= 0.05).
Area report_bbox(const ReportBox& r) {
  switch (report_case(r)) {
    case 1:
      return case1(r);
    case 2:
      return case2(r);
    case 3:
      return case3(r);
    case 4:
      return case4(r);
    case 5:
      return case5(r);
    case 6:
      return case6(r);
    case 7:
      return case7(r);
    case 8:
      return case8(r);
    default:
      return Area{};  // case 0 (eq. 30): no force, centroid undefined
  }
}

struct Pose {
  int expected_case;
  double z_cg, theta;
};

// One pose per case for test_box(), chosen from the corner depths of eq. 29 (checked in the
// test by report_case): nose down (theta < 0) wets the front, nose up the rear; cases 4 and 5
// need |tan theta| > h / l = 0.286.
constexpr Pose kPoses[] = {
    {0, -3.0, 0.1}, {1, -0.3, -0.2}, {2, -0.3, 0.2}, {3, 0.0, 0.05},  {3, 0.0, -0.05},
    {4, 0.0, -0.6}, {5, 0.0, 0.6},   {6, 0.45, 0.2}, {7, 0.45, -0.2}, {8, 3.0, 0.3},
};

TEST(BoxBuoyancy, EveryReportCaseMatchesTheClip) {
  const BodyBox box = test_box();
  bool seen[9] = {};
  for (const Pose& p : kPoses) {
    SCOPED_TRACE(::testing::Message()
                 << "case " << p.expected_case << ", z_cg " << p.z_cg << ", theta " << p.theta);
    const ReportBox r = report_box(box, p.z_cg, p.theta);
    ASSERT_EQ(report_case(r), p.expected_case) << "the pose does not produce the intended case";
    seen[p.expected_case] = true;
    const Area want = report_bbox(r);
    const BoxBuoyancy got = clip_box(box, p.z_cg, p.theta);
    if (p.expected_case == 0) {
      EXPECT_EQ(got.area, 0.0);
      continue;
    }
    ASSERT_GT(want.area, 0.0) << "the report's formula gives a non-positive area";
    ASSERT_LE(want.area, r.l * r.h + kGeomTol) << "the report's formula exceeds the box";
    EXPECT_NEAR(got.area, want.area, kGeomTol);
    EXPECT_NEAR(got.xc, want.xc, kGeomTol);
    EXPECT_NEAR(got.zc, want.zc, kGeomTol);
  }
  for (int c = 0; c <= 8; ++c) EXPECT_TRUE(seen[c]) << "no pose for case " << c;
}

// The same comparison over a sweep of poses through every case and both branches of case 3
// (|theta| >= 0.05, clear of the report's |theta| < 0.01 shortcuts, and of the degenerate
// s_w -> 0 divisions): no pose where a case formula as printed (case 1 corrected) disagrees.
// Tolerance: the divisions by s_w = tan(theta) amplify round-off by at most 1 / 0.05 = 20,
// so 1e-12 still holds.
TEST(BoxBuoyancy, CaseFormulasMatchTheClipOverASweep) {
  const BodyBox box = test_box();
  int count[9] = {};
  for (double theta = -1.2; theta <= 1.2 + 1e-9; theta += 0.05) {
    if (std::abs(theta) < 0.049) continue;
    for (double z_cg = -2.5; z_cg <= 2.5; z_cg += 0.01) {
      const ReportBox r = report_box(box, z_cg, theta);
      const int c = report_case(r);
      ASSERT_GE(c, 0);
      ++count[c];
      const Area want = report_bbox(r);
      const BoxBuoyancy got = clip_box(box, z_cg, theta);
      ASSERT_NEAR(got.area, want.area, kGeomTol)
          << "case " << c << " z_cg " << z_cg << " theta " << theta;
      if (c == 0) continue;  // centroid undefined
      // A sliver's centroid is ill-conditioned: the shoelace sums cross products of O(1 m)
      // coordinates (round-off ~1e-16 m^2 each) and divides by the area, so the centroid's
      // round-off is ~1e-16 m^3 / area; 1e-14 / area + 1e-12 bounds it. (Harmless in use: the
      // buoyant moment is area times centroid.)
      const double ctol = kGeomTol + 1e-14 / want.area;
      ASSERT_NEAR(got.xc, want.xc, ctol) << "case " << c << " z_cg " << z_cg << " theta " << theta;
      ASSERT_NEAR(got.zc, want.zc, ctol) << "case " << c << " z_cg " << z_cg << " theta " << theta;
    }
  }
  for (int c = 0; c <= 8; ++c) EXPECT_GT(count[c], 10) << "case " << c << " hardly sampled";
}

// Case 3 has two sub-cases (waterline lower at the front or at the rear); both are covered
// above (theta = +-0.05); this checks that they really are the two different branches.
TEST(BoxBuoyancy, Case3CoversBothBranches) {
  const BodyBox box = test_box();
  const ReportBox up = report_box(box, 0.0, 0.05), down = report_box(box, 0.0, -0.05);
  EXPECT_GE(up.xB1 * up.sw + up.zw, up.xB2 * up.sw + up.zw);              // z_B >= z_A
  EXPECT_LT(down.xB1 * down.sw + down.zw, down.xB2 * down.sw + down.zw);  // z_B < z_A
}

// MODEL-NOTES 2.2: case 1 as printed ("z_B = x_B1 s_w + s_w") is wrong; "+ z_w" is meant.
TEST(BoxBuoyancy, Case1AsPrintedIsAMisprint) {
  const BodyBox box = test_box();
  const ReportBox r = report_box(box, -0.3, -0.2);
  ASSERT_EQ(report_case(r), 1);
  const Area printed = case1(r, /*as_printed=*/true);
  const BoxBuoyancy clip = clip_box(box, -0.3, -0.2);
  // The printed formula misses the clipped triangle by far more than round-off: its B is not
  // on the waterline (here about 0.5 m above it on the front face).
  EXPECT_GT(std::abs(printed.area - clip.area), 0.1 * clip.area);
  // The corrected point B lies on the waterline: depth 0 by eq. 29.
  const double zB = r.xB1 * r.sw + r.zw;
  EXPECT_NEAR(-0.3 - r.xB1 * std::sin(-0.2) + zB * std::cos(-0.2), 0.0, kGeomTol);
}

TEST(BoxBuoyancy, FullyDryAndFullySubmerged) {
  const BodyBox box = test_box();
  const double l = box.x_front - box.x_rear, h = box.z_bottom - box.z_top;
  for (double theta : {-0.5, -0.1, 0.0, 0.1, 0.5}) {
    const BoxBuoyancy dry = clip_box(box, -5.0, theta);
    EXPECT_EQ(dry.area, 0.0);
    const BoxBuoyancy wet = clip_box(box, 5.0, theta);
    // Round-off of the shoelace sum on four O(1) vertices: 1e-12.
    EXPECT_NEAR(wet.area, l * h, kGeomTol);
    EXPECT_NEAR(wet.xc, 0.5 * (box.x_front + box.x_rear), kGeomTol);
    EXPECT_NEAR(wet.zc, 0.5 * (box.z_top + box.z_bottom), kGeomTol);
    // Archimedes: a fully submerged box feels rho g V.
    const double rho_g = 1000.0 * 9.80665;
    EXPECT_NEAR(rho_g * wet.area * box.width, rho_g * l * h * box.width, 1e-12 * rho_g * l * h);
  }
}

TEST(BoxBuoyancy, LevelBoxHalfSubmerged) {
  const BodyBox box = test_box();
  const double l = box.x_front - box.x_rear, h = box.z_bottom - box.z_top;
  // Level: the waterline is at vehicle z = -z_cg; put it at the middle of the box's height.
  const double z_mid = 0.5 * (box.z_top + box.z_bottom);
  const BoxBuoyancy b = clip_box(box, -z_mid, 0.0);
  EXPECT_NEAR(b.area, 0.5 * l * h, kGeomTol);
  EXPECT_NEAR(b.xc, 0.5 * (box.x_front + box.x_rear), kGeomTol);
  EXPECT_NEAR(b.zc, 0.5 * (z_mid + box.z_bottom), kGeomTol);  // middle of the wet (lower) half
  // Any level draft d: area l d, centroid d/2 above the bottom.
  for (double d : {0.1, 0.37, 0.9}) {
    const BoxBuoyancy bd = clip_box(box, d - box.z_bottom, 0.0);
    EXPECT_NEAR(bd.area, l * d, kGeomTol);
    EXPECT_NEAR(bd.zc, box.z_bottom - 0.5 * d, kGeomTol);
  }
}

// Wet part + dry part = the whole box. The dry part of (box, z_cg, theta) is the wet part of
// the box mirrored in z (z -> -z) at (-z_cg, -theta): its eq. 29 depth is minus the original.
// Swept over poses that cross every case boundary.
TEST(BoxBuoyancy, WetAndDryPartsMakeTheWholeBox) {
  const BodyBox box = test_box();
  BodyBox mirror = box;
  mirror.z_top = -box.z_bottom;
  mirror.z_bottom = -box.z_top;
  const double l = box.x_front - box.x_rear, h = box.z_bottom - box.z_top;
  const double xm = 0.5 * (box.x_front + box.x_rear), zm = 0.5 * (box.z_top + box.z_bottom);
  for (double theta = -1.2; theta <= 1.2; theta += 0.1) {
    double last_area = 0.0;
    for (double z_cg = -3.0; z_cg <= 3.0; z_cg += 0.05) {
      const BoxBuoyancy wet = clip_box(box, z_cg, theta);
      const BoxBuoyancy dry_m = clip_box(mirror, -z_cg, -theta);
      // Round-off: 1e-12 as above.
      EXPECT_NEAR(wet.area + dry_m.area, l * h, kGeomTol);
      // First moments add up to the box's (the mirrored dry centroid has z -> -z).
      EXPECT_NEAR(wet.area * wet.xc + dry_m.area * dry_m.xc, l * h * xm, kGeomTol);
      EXPECT_NEAR(wet.area * wet.zc - dry_m.area * dry_m.zc, l * h * zm, kGeomTol);
      // Deeper never means less submerged.
      EXPECT_GE(wet.area, last_area - kGeomTol);
      last_area = wet.area;
    }
  }
}

// ---- Wheels (eqs. 20-21) ----------------------------------------------------------------

// Eq. 20 as printed, for a disc whose centre is at depth z' (|z'| <= r), with the report's
// other two cases (UPDATE: wheel entirely out of / under water).
double eq20(double r, double zp) {
  if (zp <= -r) return 0.0;
  if (zp >= r) return std::numbers::pi * r * r;
  const double theta_w = std::acos(zp / r);
  return std::numbers::pi * r * r - r * r * theta_w + zp * std::sqrt(r * r - zp * zp);
}

// Independent: midpoint rule over 1e5 horizontal strips of the disc; a strip at offset zeta
// below the centre (depth d + zeta) has chord 2 sqrt(r^2 - zeta^2) and is wet when d + zeta > 0.
double strip_area(double r, double d) {
  const int n = 100000;
  const double lo = std::max(-r, -d), hi = r;
  if (hi <= lo) return 0.0;
  const double dz = (hi - lo) / n;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) {
    const double zeta = lo + (k + 0.5) * dz;
    sum += 2.0 * std::sqrt(r * r - zeta * zeta);
  }
  return sum * dz;
}

// Midpoint-rule error bound: the integrand is smooth inside and has a square-root endpoint
// singularity (chord ~ 2 sqrt(2 r s) a distance s from the rim) at one or both ends; there the
// error per end is ~ 0.3 sqrt(r) dz^1.5 (~1e-8 m^2 for r = 0.4, dz = 8e-6). 1e-6 relative
// bounds it with a margin and is still far tighter than any formula mistake.
constexpr double kStripTol = 1e-6;

TEST(WheelBuoyancy, DiscAreaMatchesEq20AndIntegral) {
  const double r = 0.4;
  for (double d : {-r, -r / 2, 0.0, r / 3, r, 2 * r}) {
    SCOPED_TRACE(::testing::Message() << "depth " << d);
    const double a = submerged_disc_area(r, d);
    EXPECT_NEAR(a, eq20(r, d), 1e-14);  // same closed form: round-off of O(0.5 m^2) values
    EXPECT_NEAR(a, strip_area(r, d), kStripTol * std::numbers::pi * r * r);
  }
  // Closed-form values: half the disc at d = 0, all of it below d = r, none above -r.
  EXPECT_NEAR(submerged_disc_area(r, 0.0), 0.5 * std::numbers::pi * r * r, 1e-15);
  EXPECT_EQ(submerged_disc_area(r, -r), 0.0);
  EXPECT_EQ(submerged_disc_area(r, -10 * r), 0.0);
  EXPECT_NEAR(submerged_disc_area(r, r), std::numbers::pi * r * r, 1e-15);
  // Symmetry: A(d) + A(-d) = pi r^2.
  for (double d : {0.05, 0.13, 0.31})
    EXPECT_NEAR(submerged_disc_area(r, d) + submerged_disc_area(r, -d), std::numbers::pi * r * r,
                1e-14);
}

// A tyre of 0.4 m on a 0.2 m rim, 0.25 m wide, and rho g of fresh water.
Wheel annulus_wheel() {
  Wheel w;
  w.radius = 0.4;
  w.rim_radius = 0.2;
  w.width = 0.25;
  return w;
}
constexpr double kRhoG = 1000.0 * 9.80665;

TEST(WheelBuoyancy, AnnulusForceEq21) {
  const Wheel w = annulus_wheel();
  const double rho_g = kRhoG;
  const double full =
      rho_g * w.width * std::numbers::pi * (w.radius * w.radius - w.rim_radius * w.rim_radius);
  for (double d : {-0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.133, 0.2, 0.3, 0.4, 0.8}) {
    SCOPED_TRACE(::testing::Message() << "depth " << d);
    const double want = rho_g * w.width * (eq20(w.radius, d) - eq20(w.rim_radius, d));
    // Round-off of the closed form, relative to the full-immersion force.
    EXPECT_NEAR(wheel_buoyancy(w, d, rho_g), want, 1e-13 * full);
    // And against the strip integral (tolerance as in DiscAreaMatchesEq20AndIntegral).
    const double strips = rho_g * w.width * (strip_area(w.radius, d) - strip_area(w.rim_radius, d));
    EXPECT_NEAR(wheel_buoyancy(w, d, rho_g), strips, 2 * kStripTol * full);
  }
  EXPECT_EQ(wheel_buoyancy(w, -0.4, rho_g), 0.0);
  EXPECT_EQ(wheel_buoyancy(w, -1.0, rho_g), 0.0);
  EXPECT_NEAR(wheel_buoyancy(w, 0.4, rho_g), full, 1e-13 * full);
  EXPECT_NEAR(wheel_buoyancy(w, 3.0, rho_g), full, 1e-13 * full);
  // Centre at the surface: half of the annulus.
  EXPECT_NEAR(wheel_buoyancy(w, 0.0, rho_g), 0.5 * full, 1e-13 * full);
}

TEST(WheelBuoyancy, SubmergedCircumferenceFraction) {
  const double r = 0.4;
  EXPECT_EQ(submerged_circumference_fraction(r, -r), 0.0);
  EXPECT_EQ(submerged_circumference_fraction(r, -2 * r), 0.0);
  EXPECT_NEAR(submerged_circumference_fraction(r, 0.0), 0.5, 1e-15);
  EXPECT_EQ(submerged_circumference_fraction(r, r), 1.0);
  EXPECT_EQ(submerged_circumference_fraction(r, 3 * r), 1.0);
  // Centre r/2 under water: the dry arc is where r cos(phi) < -r/2 from the downward vertical,
  // i.e. |phi| > 2 pi / 3; wet fraction 2/3 (round-off only).
  EXPECT_NEAR(submerged_circumference_fraction(r, 0.5 * r), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(submerged_circumference_fraction(r, -0.5 * r), 1.0 / 3.0, 1e-15);
}

// wheel_water (one acos for both) against wheel_buoyancy and submerged_circumference_fraction
// at depths from clear of the water to fully under, both edges of the rim included: the same
// numbers to round-off (1e-12 relative: the same formulas, the acos shared).
TEST(WheelBuoyancy, WheelWaterIsBuoyancyAndFractionTogether) {
  const Wheel w = annulus_wheel();
  const double rho_g = kRhoG;
  for (int i = 0; i <= 400; ++i) {
    const double d = -0.5 + 1.0 * i / 400.0;
    const WheelWater ww = wheel_water(w, d, rho_g);
    const double b = wheel_buoyancy(w, d, rho_g), f = submerged_circumference_fraction(w.radius, d);
    EXPECT_NEAR(ww.buoyancy, b, 1e-12 * std::max(1.0, b)) << d;
    EXPECT_NEAR(ww.circumference_fraction, f, 1e-12) << d;
  }
}

}  // namespace
}  // namespace egress
