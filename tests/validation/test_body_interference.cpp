// egress-sim --check's body interference (model/vehicle_sheet.hpp): the whole outline of the
// body boxes swept over the bank's toe and crest with the suspension static and on its bump
// stops. It must agree with the run where the run meets the bank with its body, stay quiet where
// the run does not, and match the approach geometry in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/vehicle_sheet.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";
constexpr double kDeg = M_PI / 180.0;

int interference_warnings(const RunInputs& in, const VehicleSheet& s, int box = -1) {
  int n = 0;
  for (const PlausibilityWarning& w : plausibility_warnings(in, s))
    if (w.subject == WarningSubject::body_interference &&
        (box < 0 || w.zone == static_cast<std::size_t>(box)))
      ++n;
  return n;
}

// At 40 deg the run ends with the front body box (box 2, the belly under the engine bay ahead of
// the front axle) in the ramp; the sheet said the approach angle (49 deg, static) clears. The
// sweep finds the front overhang reaching the ramp with the front axle on its bump stop (the
// approach angle falls to 39 deg), and warns about box 2.
TEST(BodyInterference, FortyDegreesWarnsWhereTheRunMeetsTheBank) {
  const RunInputs in = io::load_run(kStudies + "run.json", {"/bank/parametric/slope_deg=40"});
  const RunResult r = simulate(in);
  ASSERT_EQ(r.outcome, Outcome::high_centred) << r.reason;
  ASSERT_NE(r.reason.find("body box 2 "), std::string::npos) << r.reason;
  const VehicleSheet s = vehicle_sheet(in, true);
  ASSERT_EQ(s.interference.size(), 4u);  // static, axle 1, axle 2, both on their bump stops
  EXPECT_GT(s.interference[0].approach_angle, 40.0 * kDeg);  // static: clears, as before
  EXPECT_GT(s.interference[0].parts[front_overhang].clearance, 0.0);
  const PartClearance& bumped = s.interference[1].parts[front_overhang];  // axle 1: front
  EXPECT_LT(s.interference[1].approach_angle, 40.0 * kDeg);
  EXPECT_LT(bumped.clearance, 0.0);
  EXPECT_EQ(bumped.box, 1);
  EXPECT_EQ(interference_warnings(in, s, 1), 1);
  // Without the sweep (the warnings every program prints per run) there is none of them.
  EXPECT_EQ(interference_warnings(in, vehicle_sheet(in)), 0);
}

// The default run (20 deg, crest radius 0.5 m) egresses without touching: no warning, every part
// clear in every suspension position.
TEST(BodyInterference, DefaultRunDoesNotWarn) {
  const RunInputs in = io::load_run(kStudies + "run.json");
  ASSERT_EQ(simulate(in).outcome, Outcome::egressed);
  const VehicleSheet s = vehicle_sheet(in, true);
  ASSERT_EQ(s.interference.size(), 4u);
  for (const InterferenceCase& c : s.interference)
    for (int k = 0; k < kBodyParts; ++k) EXPECT_GT(c.parts[k].clearance, 0.0) << c.suspension;
  EXPECT_EQ(interference_warnings(in, s), 0);
}

// Closed form: the M151 with one body box ahead of its front axle (front overhang only). Level on
// the bed, the front tyre touching a plane ramp of slope a at the toe: the ramp is the line at a
// tangent to the tyre, and the box's lowest front corner P is inside it by
// d = sin(a) dX - cos(a) dH - r (perpendicular; dX, dH: P from the tyre centre along and above
// the ground line), vertically d / cos(a). That pose is the sweep's worst for this corner (before
// it the vehicle closes on the ramp, after it the front wheel climbs and lifts the corner faster
// than the ramp rises), so the static case's front-overhang clearance is -d / cos(a); the
// approach angle is atan2(dH, dX) + asin(r / |(dX, dH)|). One slope where it reaches, one where
// it clears.
TEST(BodyInterference, FrontOverhangMatchesTheTangentLineAtTheToe) {
  for (const double slope_deg : {45.0, 35.0}) {
    RunInputs in = io::load_run(kStudies + "run.json",
                                {"/bank/parametric/slope_deg=" + std::to_string(slope_deg)});
    Vehicle& v = in.vehicle;
    v.boxes = {BodyBox{1.7, 1.2, -0.1, 0.1, 1.0}};  // 0.1 m above to 0.1 m below the CG
    const VehicleSheet s = vehicle_sheet(in, true);
    const Axle &f = v.axles[0], &rr = v.axles[1];
    const double hf = -(f.suspension.free_position - s.axles[0].static_deflection);
    const double hr = -(rr.suspension.free_position - s.axles[1].static_deflection);
    const double phi = std::atan2(hf - hr, f.x - rr.x);  // equal tyres: the ground's pitch
    const double px = 1.7 - f.x, ph = -0.1 - hf;         // the corner from the tyre centre
    const double dX = std::cos(phi) * px + std::sin(phi) * ph;
    const double dH = -std::sin(phi) * px + std::cos(phi) * ph;
    const double r = f.wheel.radius, a = slope_deg * kDeg;
    const double depth = (std::sin(a) * dX - std::cos(a) * dH - r) / std::cos(a);
    const double approach = std::atan2(dH, dX) + std::asin(r / std::hypot(dX, dH));
    const InterferenceCase& c = s.interference[0];
    ASSERT_EQ(c.suspension, "static");
    // 1e-12 rad: the same tangent formula in the same frame (rounding only).
    EXPECT_NEAR(c.approach_angle, approach, 1e-12);
    // 1e-5 m: the sweep's worst pose is refined by golden section to 1e-7 m of the rear wheel's
    // x (the corner moves ~tan(a) times that), the tyre's envelope and the ramp are exact on the
    // polyline of a plane, the wheel-centre distance is bisected to 1e-10 m.
    const double clearance = c.parts[front_overhang].clearance;
    EXPECT_NEAR(clearance, -depth, 1e-5) << slope_deg;
    EXPECT_EQ(clearance<0.0, slope_deg> approach / kDeg);
    // One warning (the only part there is) if any suspension position reaches (with the rear
    // axle on its stop the nose rises, with the front one it drops: not only the static case).
    bool any = false;
    for (const InterferenceCase& k : s.interference)
      any = any || k.parts[front_overhang].clearance < 0.0;
    EXPECT_EQ(interference_warnings(in, s), any ? 1 : 0);
    validation::record("check: front overhang clearance at the toe, " +
                           std::to_string(static_cast<int>(slope_deg)) + " deg [m]",
                       "ramp line tangent to the front tyre, vertical depth of the corner", -depth,
                       clearance, "1e-5 m", std::abs(clearance + depth) <= 1e-5);
  }
}

}  // namespace
}  // namespace egress
