// The vehicle sheet (egress-sim --check) against closed forms and the engine's own statics.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "egress/io/load.hpp"
#include "model/vehicle_sheet.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

TEST(VehicleSheet, TwoAxleLoadsAndDeflectionsFollowTheLeverRule) {
  const RunInputs in = io::load_run(kStudies + "run.json");
  const VehicleSheet s = vehicle_sheet(in);
  const Vehicle& v = in.vehicle;
  ASSERT_EQ(s.axles.size(), 2u);
  const double ws = v.body_mass * in.numerics.gravity;
  const double xf = v.axles[0].x, xr = v.axles[1].x;
  const double spring[2] = {ws * (-xr) / (xf - xr), ws * xf / (xf - xr)};
  for (int i = 0; i < 2; ++i) {
    const double expected = spring[i] / v.axles[i].suspension.spring_rate;
    // Tolerance 1e-9 relative: the sheet's 2x2 solve is exact for two axles (rounding only).
    EXPECT_NEAR(s.axles[i].static_deflection, expected, 1e-9 * expected);
    validation::record("sheet: axle " + std::to_string(i + 1) + " static deflection [m]",
                       "lever rule W_i / k_i", expected, s.axles[i].static_deflection,
                       "1e-9 relative",
                       std::abs(s.axles[i].static_deflection - expected) <= 1e-9 * expected);
    EXPECT_NEAR(s.axles[i].ground_load, spring[i] + v.axles[i].unsprung_mass * in.numerics.gravity,
                1e-9 * ws);
  }
  EXPECT_NEAR(s.axles[0].ground_load + s.axles[1].ground_load, s.weight, 1e-9 * s.weight);
}

TEST(VehicleSheet, ApproachLineIsTangentToTheFrontTyre) {
  // The approach angle recomputed by hand in the body frame from the front wheel's static
  // position (free position - static deflection) and each box corner ahead of it; and the
  // line at that angle through the limiting corner lies one tyre radius from the wheel centre.
  RunInputs in = io::load_run(kStudies + "run.json");
  const VehicleSheet s = vehicle_sheet(in);
  const Vehicle& v = in.vehicle;
  const Axle& front = v.axles[0];
  const double z_wheel = front.suspension.free_position - s.axles[0].static_deflection;
  double best = 10.0;
  for (const BodyBox& b : v.boxes) {
    if (b.x_front <= front.x) continue;
    const double dx = b.x_front - front.x,
                 dy = z_wheel - b.z_bottom;  // corner above the wheel centre: dy > 0
    // The angle at which this corner's line is tangent; the smallest is the approach angle.
    const double R = std::hypot(dx, dy);
    const double a = std::atan2(dy, dx) + std::asin(front.wheel.radius / R);
    if (a < best) {
      best = a;
      // Distance from the wheel centre to the line through the corner at angle a.
      EXPECT_NEAR(std::abs(dx * std::sin(a) - dy * std::cos(a)), front.wheel.radius, 1e-12);
    }
  }
  // Tolerance 1e-3 rad: the sheet measures heights normal to the static ground line (pitch
  // 4e-5 deg here), this hand computation in the body frame.
  EXPECT_NEAR(s.approach_angle, best, 1e-3);
  validation::record("sheet: approach angle [deg]",
                     "tangent to the front tyre through the lowest front corner", best * 180 / M_PI,
                     s.approach_angle * 180 / M_PI, "1e-3 rad",
                     std::abs(s.approach_angle - best) <= 1e-3);
  // The slope the engine high-centres at (tests/validation/test_physics.cpp) is steeper.
  EXPECT_LT(s.approach_angle, 60.0 * M_PI / 180.0);
}

TEST(VehicleSheet, OneBoxFloatsAtArchimedesDepth) {
  // One 2 m x 1 m x 1 m box, tyres without volume, symmetric axles: it floats when the water
  // depth above its bottom is M / (rho L W) (Archimedes).
  RunInputs in = io::load_run(kStudies + "run.json");
  Vehicle& v = in.vehicle;
  v.boxes = {BodyBox{1.0, -1.0, -0.5, 0.5, 1.0}};
  for (Axle& a : v.axles) {
    a.wheel.width = 0.0;
    a.suspension.spring_rate = 50000.0;
  }
  v.axles[0].x = 1.2;
  v.axles[1].x = -1.2;
  const VehicleSheet s = vehicle_sheet(in);
  const double rho = in.numerics.water_density;
  EXPECT_NEAR(s.float_ratio, rho * 2.0 / s.total_mass, 1e-12);
  const double bottom = s.cg_height - 0.5;  // level: the box bottom is 0.5 m below the CG
  const double expected = bottom + s.total_mass / (rho * 2.0 * 1.0);
  // Tolerance 1e-9 m: 60 bisection steps over the vehicle height.
  EXPECT_NEAR(s.float_depth, expected, 1e-9);
  validation::record("sheet: float depth of one box [m]", "Archimedes: bottom + M / (rho L W)",
                     expected, s.float_depth, "1e-9 m", std::abs(s.float_depth - expected) <= 1e-9);
}

}  // namespace
}  // namespace egress
