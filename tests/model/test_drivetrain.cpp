// Engine map, gears and final drive (report eqs. 23-24) and the driver's gear choice
// (MODEL-NOTES 2.10-2.11).
#include <gtest/gtest.h>

#include <cmath>

#include "egress/model/params.hpp"
#include "model/drivetrain.hpp"

namespace egress {
namespace {

Drivetrain test_drivetrain() {
  Drivetrain d;
  d.map_speed = {100.0, 200.0, 400.0};   // rad/s
  d.map_torque = {150.0, 200.0, 120.0};  // N m
  d.governor_band = 50.0;
  d.gear_ratios = {4.0, 2.5, 1.6, 1.0};
  d.final_drive_ratio = 5.0;
  d.gear_efficiency = 0.95;
  d.final_drive_efficiency = 0.9;
  d.engine_inertia = 0.3;
  d.driveline_inertia = 1.7;
  return d;
}

// Round-off of a linear interpolation or a product of a few O(1e2) numbers: relative 1e-15;
// 1e-12 relative (of the quantity's scale) leaves margin and catches any wrong formula.
constexpr double kRel = 1e-12;

TEST(Engine, InterpolatesLinearlyInsideTheMap) {
  const Drivetrain d = test_drivetrain();
  for (std::size_t k = 0; k < d.map_speed.size(); ++k)
    EXPECT_NEAR(engine_torque(d, d.map_speed[k]), d.map_torque[k], kRel * 200) << k;
  // Inside each segment, the straight line between its end points.
  for (std::size_t k = 0; k + 1 < d.map_speed.size(); ++k) {
    for (double f : {0.1, 0.5, 0.77}) {
      const double e = d.map_speed[k] + f * (d.map_speed[k + 1] - d.map_speed[k]);
      const double want = (1 - f) * d.map_torque[k] + f * d.map_torque[k + 1];
      EXPECT_NEAR(engine_torque(d, e), want, kRel * 200) << e;
    }
  }
}

TEST(Engine, ClutchHoldsTheFirstTorqueBelowTheMap) {
  const Drivetrain d = test_drivetrain();
  for (double e : {99.0, 50.0, 0.0, -30.0, -1e4})
    EXPECT_EQ(engine_torque(d, e), d.map_torque.front()) << e;
}

TEST(Engine, GovernorFallsLinearlyToZero) {
  const Drivetrain d = test_drivetrain();
  const double top = d.map_speed.back(), t_top = d.map_torque.back(), band = d.governor_band;
  for (double f : {0.0, 0.25, 0.5, 0.9, 1.0})
    EXPECT_NEAR(engine_torque(d, top + f * band), (1 - f) * t_top, kRel * 200) << f;
  for (double e : {top + band + 1e-9, top + 2 * band, 1e6})
    EXPECT_EQ(engine_torque(d, e), 0.0) << e;
  // Continuous at the top of the map (one-sided values within slope x step).
  const double h = 1e-6;
  EXPECT_NEAR(engine_torque(d, top - h), engine_torque(d, top + h), 2 * h * t_top / band * 1.01);
}

TEST(Drivetrain, EngineSpeedAndWheelTorqueEqs23And24) {
  const Drivetrain d = test_drivetrain();
  for (int g = 1; g <= 4; ++g) {
    const double G = d.gear_ratios[g - 1];
    for (double qw : {0.0, 3.0, 12.5, 40.0}) {
      const double e = G * d.final_drive_ratio * qw;  // eq. 23
      EXPECT_NEAR(engine_speed(d, g, qw), e, kRel * (1 + e));
      const double tw = engine_torque(d, e) * G * d.gear_efficiency * d.final_drive_ratio *
                        d.final_drive_efficiency;  // eq. 24
      EXPECT_NEAR(wheel_torque(d, g, qw), tw, kRel * (1 + std::abs(tw)));
    }
  }
  // A value worked by hand: gear 2, q_w = 12 rad/s -> E = 2.5 * 5 * 12 = 150 rad/s, T_E = 175 N m,
  // T_w = 175 * 2.5 * 0.95 * 5 * 0.9 = 1870.3125 N m.
  EXPECT_NEAR(wheel_torque(d, 2, 12.0), 1870.3125, 1e-9);
}

TEST(Drivetrain, SpinInertiaReflectsTheEngine) {
  Vehicle v;
  v.drivetrain = test_drivetrain();
  Axle a;
  a.wheel.count = 2;
  a.wheel.spin_inertia = 1.1;
  v.axles = {a, a};
  v.axles[1].wheel.count = 4;
  v.axles[1].wheel.spin_inertia = 0.8;
  const double wheels = 2 * 1.1 + 4 * 0.8;
  for (int g = 1; g <= 4; ++g) {
    const double ratio = v.drivetrain.gear_ratios[g - 1] * v.drivetrain.final_drive_ratio;
    const double want =
        wheels + v.drivetrain.driveline_inertia + v.drivetrain.engine_inertia * ratio * ratio;
    EXPECT_NEAR(spin_inertia(v, g), want, kRel * want) << g;
  }
  // Kinetic energy check: 1/2 I q_w^2 = wheels + driveline at q_w, engine at E = G G_F q_w.
  const double qw = 7.0;
  const int g = 3;
  const double e = engine_speed(v.drivetrain, g, qw);
  const double ke = 0.5 * (wheels + v.drivetrain.driveline_inertia) * qw * qw +
                    0.5 * v.drivetrain.engine_inertia * e * e;
  EXPECT_NEAR(0.5 * spin_inertia(v, g) * qw * qw, ke, kRel * ke);
}

// Gear choice. Overall ratios G_i G_F = 20, 12.5, 8, 5; upshift above 300 rad/s, downshift
// below 150 rad/s.
Driver test_driver(ShiftLogic logic) {
  Driver dr;
  dr.lowest_gear = 1;
  dr.highest_gear = 4;
  dr.start_gear = 1;
  dr.set_shift_speeds(300.0, 150.0);
  dr.min_time_in_gear = 0.5;
  dr.logic = logic;
  return dr;
}

// q_w that puts the engine at speed e in gear g.
double qw_for(const Drivetrain& d, int g, double e) {
  return e / (d.gear_ratios[g - 1] * d.final_drive_ratio);
}

TEST(Driver, HysteresisShiftsOneGearAtTheShiftPoints) {
  const Drivetrain d = test_drivetrain();
  const Driver dr = test_driver(ShiftLogic::hysteresis);
  const double t_ok = 1.0;  // longer than min_time_in_gear
  for (int g = 1; g <= 4; ++g) {
    SCOPED_TRACE(::testing::Message() << "gear " << g);
    // Above the upshift speed: one gear up (never more in one call, even far above).
    for (double e : {301.0, 600.0, 5000.0})
      EXPECT_EQ(choose_gear(dr, d, g, t_ok, qw_for(d, g, e)), std::min(g + 1, 4)) << e;
    // Below the downshift speed: one gear down.
    for (double e : {149.0, 50.0, 0.0})
      EXPECT_EQ(choose_gear(dr, d, g, t_ok, qw_for(d, g, e)), std::max(g - 1, 1)) << e;
    // Between (and at) the shift points: no change.
    for (double e : {150.0, 151.0, 220.0, 299.0, 300.0})
      EXPECT_EQ(choose_gear(dr, d, g, t_ok, qw_for(d, g, e)), g) << e;
  }
}

TEST(Driver, HysteresisWaitsForTheMinimumTimeInGear) {
  const Drivetrain d = test_drivetrain();
  const Driver dr = test_driver(ShiftLogic::hysteresis);
  EXPECT_EQ(choose_gear(dr, d, 2, 0.49, qw_for(d, 2, 400.0)), 2);
  EXPECT_EQ(choose_gear(dr, d, 2, 0.0, qw_for(d, 2, 100.0)), 2);
  EXPECT_EQ(choose_gear(dr, d, 2, 0.5, qw_for(d, 2, 400.0)), 3);
  EXPECT_EQ(choose_gear(dr, d, 2, 0.5, qw_for(d, 2, 100.0)), 1);
}

TEST(Driver, NeverLeavesTheAllowedRange) {
  const Drivetrain d = test_drivetrain();
  for (ShiftLogic logic : {ShiftLogic::hysteresis, ShiftLogic::report_rule}) {
    Driver dr = test_driver(logic);
    dr.lowest_gear = 2;
    dr.highest_gear = 3;
    for (int g = 2; g <= 3; ++g) {
      for (double qw = 0.0; qw <= 200.0; qw += 0.5) {
        const int next = choose_gear(dr, d, g, 10.0, qw);
        EXPECT_GE(next, 2) << qw;
        EXPECT_LE(next, 3) << qw;
        if (logic == ShiftLogic::hysteresis) {
          EXPECT_LE(std::abs(next - g), 1) << qw;
        }
      }
    }
  }
}

TEST(Driver, ReportRuleLowestGearInTheBand) {
  const Drivetrain d = test_drivetrain();
  const Driver dr = test_driver(ShiftLogic::report_rule);
  // For each q_w, the lowest gear with S_R < E_i <= U_R, found by brute force, else the
  // documented fallback: the lowest gear with E_i <= U_R, else the highest.
  for (double qw = 0.0; qw <= 100.0; qw += 0.25) {
    int want = -1, fallback = -1;
    for (int g = dr.lowest_gear; g <= dr.highest_gear && want < 0; ++g) {
      const double e = d.gear_ratios[g - 1] * d.final_drive_ratio * qw;
      if (e > dr.downshift_speed_in(g) && e <= dr.upshift_speed_in(g)) want = g;
      if (fallback < 0 && e <= dr.upshift_speed_in(g)) fallback = g;
    }
    if (want < 0) want = fallback > 0 ? fallback : dr.highest_gear;
    // Memoryless: the same answer whatever the current gear and the time in it.
    for (int g = 1; g <= 4; ++g)
      for (double t : {0.0, 10.0}) EXPECT_EQ(choose_gear(dr, d, g, t, qw), want) << qw << " " << g;
  }
  // Hand-worked points. q_w = 10: E = 200, 125, 80, 50 -> gear 1 in the band.
  EXPECT_EQ(choose_gear(dr, d, 3, 0.0, 10.0), 1);
  // q_w = 20: E = 400, 250, 160, 100 -> gear 2 (lowest in the band), although 3 is too.
  EXPECT_EQ(choose_gear(dr, d, 3, 0.0, 20.0), 2);
  // q_w = 1: every E <= S_R -> the lowest gear with E <= U_R, gear 1.
  EXPECT_EQ(choose_gear(dr, d, 4, 0.0, 1.0), 1);
  // q_w = 100: E = 2000, 1250, 800, 500, all above U_R -> the highest gear.
  EXPECT_EQ(choose_gear(dr, d, 1, 0.0, 100.0), 4);
  // At the band edges: E = U_R is in the band, E = S_R is not.
  EXPECT_EQ(choose_gear(dr, d, 4, 0.0, qw_for(d, 1, 300.0)), 1);
  // q_w = 7.5: E_1 = 150 = S_R (not in the band), E_2 = 93.75 -> fallback gear 1.
  EXPECT_EQ(choose_gear(dr, d, 4, 0.0, 7.5), 1);
}

// With hysteresis, a wheel speed at which two adjacent gears both put the engine between the
// shift points keeps whichever gear is engaged: repeated calls never change gear (no chatter),
// while the memoryless report rule always goes to the lower of the two.
TEST(Driver, NoChatterBetweenTheShiftPoints) {
  const Drivetrain d = test_drivetrain();
  const Driver hy = test_driver(ShiftLogic::hysteresis);
  const Driver rr = test_driver(ShiftLogic::report_rule);
  // q_w = 20: E_2 = 250 and E_3 = 160, both in [150, 300].
  for (int g : {2, 3}) {
    int gear = g;
    for (int call = 0; call < 100; ++call) {
      const double qw =
          20.0 + 0.5 * std::sin(0.7 * call);  // small wobble: E_2 in [244, 256], E_3 in [156, 164]
      gear = choose_gear(hy, d, gear, 10.0, qw);
    }
    EXPECT_EQ(gear, g);
    EXPECT_EQ(choose_gear(rr, d, g, 10.0, 20.0), 2);
  }
}

// Per-gear shift points: each gear's own U_g and S_g decide, in both logics. Points chosen so
// that a scalar driver would decide differently in each case below.
TEST(Driver, PerGearShiftPointsApplyInTheirGear) {
  const Drivetrain d = test_drivetrain();
  Driver dr = test_driver(ShiftLogic::hysteresis);
  dr.upshift_speed = {300.0, 250.0, 200.0, 999.0};  // the highest gear's is unused
  dr.downshift_speed = {0.0, 100.0, 120.0, 150.0};  // the lowest gear's is unused
  const double t_ok = 1.0;
  EXPECT_EQ(choose_gear(dr, d, 1, t_ok, qw_for(d, 1, 280.0)), 1);  // below gear 1's 300
  EXPECT_EQ(choose_gear(dr, d, 2, t_ok, qw_for(d, 2, 280.0)), 3);  // above gear 2's 250
  EXPECT_EQ(choose_gear(dr, d, 3, t_ok, qw_for(d, 3, 210.0)), 4);  // above gear 3's 200
  EXPECT_EQ(choose_gear(dr, d, 2, t_ok, qw_for(d, 2, 110.0)), 2);  // above gear 2's 100
  EXPECT_EQ(choose_gear(dr, d, 3, t_ok, qw_for(d, 3, 110.0)), 2);  // below gear 3's 120
  EXPECT_EQ(choose_gear(dr, d, 4, t_ok, qw_for(d, 4, 140.0)), 3);  // below gear 4's 150
  // Report rule: the lowest gear i with S_i < E_i <= U_i, by brute force as above.
  dr.logic = ShiftLogic::report_rule;
  for (double qw = 0.0; qw <= 100.0; qw += 0.25) {
    int want = -1, fallback = -1;
    for (int g = 1; g <= 4 && want < 0; ++g) {
      const double e = d.gear_ratios[g - 1] * d.final_drive_ratio * qw;
      if (e > dr.downshift_speed[g - 1] && e <= dr.upshift_speed[g - 1]) want = g;
      if (fallback < 0 && e <= dr.upshift_speed[g - 1]) fallback = g;
    }
    if (want < 0) want = fallback > 0 ? fallback : 4;
    EXPECT_EQ(choose_gear(dr, d, 1, 0.0, qw), want) << qw;
  }
  // One case by hand: E = 20 qw in gear 1, 12.5 qw in gear 2. At qw = 14, E_1 = 280 is in
  // gear 1's band (0, 300]: gear 1; a scalar driver with gear 2's points (100, 250] would not.
  EXPECT_EQ(choose_gear(dr, d, 3, 0.0, 14.0), 1);
}

// Per-gear arrays all equal to the scalar decide exactly as the scalar (set_shift_speeds).
TEST(Driver, EqualPerGearPointsAreTheScalarDriver) {
  const Drivetrain d = test_drivetrain();
  for (ShiftLogic logic : {ShiftLogic::hysteresis, ShiftLogic::report_rule}) {
    const Driver a = test_driver(logic);
    Driver b = a;
    b.upshift_speed = {300.0, 300.0, 300.0, 300.0};
    b.downshift_speed = {150.0, 150.0, 150.0, 150.0};
    for (int g = 1; g <= 4; ++g)
      for (double qw = 0.0; qw <= 100.0; qw += 0.5)
        EXPECT_EQ(choose_gear(a, d, g, 1.0, qw), choose_gear(b, d, g, 1.0, qw)) << qw;
  }
}

// The hold-gear-on-bank cap: above it, straight down to the cap (not one gear per decision)
// even within min_time_in_gear; at or below it, no upshift past it; downshifts as usual.
TEST(Driver, GearCapForcesTheHoldGearAndBlocksUpshifts) {
  const Drivetrain d = test_drivetrain();
  const Driver dr = test_driver(ShiftLogic::hysteresis);
  EXPECT_EQ(choose_gear(dr, d, 4, 0.0, qw_for(d, 4, 220.0), 1), 1);   // 0 s < 0.5 s in gear
  EXPECT_EQ(choose_gear(dr, d, 3, 1.0, qw_for(d, 3, 220.0), 2), 2);   // directly
  EXPECT_EQ(choose_gear(dr, d, 2, 1.0, qw_for(d, 2, 5000.0), 2), 2);  // would upshift
  EXPECT_EQ(choose_gear(dr, d, 1, 1.0, qw_for(d, 1, 5000.0), 2), 2);  // up to the cap only
  EXPECT_EQ(choose_gear(dr, d, 2, 1.0, qw_for(d, 2, 100.0), 2), 1);   // below S: down
  // The report rule searches the capped range only: at qw = 50 gear 4 alone is in the band
  // (E_4 = 250 in (150, 300]); capped at 2, no gear of 1-2 is in it or below U = 300 (E_2 = 625):
  // the highest allowed, 2.
  const Driver rr = test_driver(ShiftLogic::report_rule);
  EXPECT_EQ(choose_gear(rr, d, 1, 0.0, 50.0), 4);
  EXPECT_EQ(choose_gear(rr, d, 1, 0.0, 50.0, 2), 2);
  for (double qw = 0.0; qw <= 100.0; qw += 0.5) EXPECT_LE(choose_gear(rr, d, 4, 0.0, qw, 2), 2);
}

// Part throttle: T = f T_full - (1 - f) T_drag (a linear interpolation between the full-throttle
// and the motoring curve). Closed forms at kRel: products of O(1e2) numbers.
TEST(Engine, ThrottleInterpolatesBetweenFullAndClosedThrottle) {
  Drivetrain d = test_drivetrain();
  for (double e : {50.0, 150.0, 300.0, 420.0}) {
    // Without drag the throttle scales the torque: half at f = 0.5, wheel torque too.
    EXPECT_NEAR(engine_torque(d, e, 0.5), 0.5 * engine_torque(d, e), kRel * 200) << e;
    EXPECT_EQ(engine_torque(d, e, 1.0), engine_torque(d, e)) << e;  // f = 1: the map itself
    const double qw = e / 20.0;                                     // gear 1: G_1 G_F = 20
    EXPECT_NEAR(wheel_torque(d, 1, qw, 0.5), 0.5 * wheel_torque(d, 1, qw), kRel * 4000) << e;
  }
  d.closed_throttle_drag = 30.0;
  // Above the map's lowest speed (100 rad/s) the whole drag acts against the rotation.
  for (double e : {150.0, 300.0, 420.0}) {
    for (double f : {0.0, 0.3, 1.0}) {
      const double want = f * engine_torque(d, e) - (1.0 - f) * 30.0;
      EXPECT_NEAR(engine_torque(d, e, f), want, kRel * 200) << e << " " << f;
    }
  }
  // Closed throttle, reversed engine: the drag turns with it (against the rotation).
  EXPECT_NEAR(engine_torque(d, -150.0, 0.0), 30.0, kRel * 200);
}

// The drag near E = 0: odd, zero at 0, the smoothstep D x (3 - x^2) / 2 below e_ref = 100 rad/s
// (the map's lowest speed), and C1 at e_ref (slope 0 on both sides) and at 0 (1.5 D / e_ref).
TEST(Engine, ClosedThrottleDragIsSmoothThroughZero) {
  Drivetrain d = test_drivetrain();
  d.closed_throttle_drag = 30.0;
  EXPECT_EQ(engine_drag_torque(d, 0.0), 0.0);
  for (double e : {1.0, 25.0, 50.0, 99.0}) {
    const double x = e / 100.0;
    EXPECT_NEAR(engine_drag_torque(d, e), 30.0 * 0.5 * x * (3.0 - x * x), kRel * 30) << e;
    EXPECT_EQ(engine_drag_torque(d, -e), -engine_drag_torque(d, e)) << e;
  }
  // One-sided difference quotients over 1e-4 rad/s: the curvature 3 D / e_ref^2 = 9e-3 N m per
  // (rad/s)^2 gives them an error of at most 9e-3 * 1e-4 / 2 = 4.5e-7 N m per rad/s; 1e-6 holds
  // that, while a kink (a plain E / e_ref ramp: slope 0.3 below, 0 above) is 3e5 times larger.
  const double de = 1e-4;
  const auto slope_left = [&](double e) {
    return (engine_drag_torque(d, e) - engine_drag_torque(d, e - de)) / de;
  };
  const auto slope_right = [&](double e) {
    return (engine_drag_torque(d, e + de) - engine_drag_torque(d, e)) / de;
  };
  EXPECT_NEAR(slope_left(100.0), 0.0, 1e-6);
  EXPECT_NEAR(slope_right(100.0), 0.0, 1e-6);
  EXPECT_NEAR(slope_left(0.0), 1.5 * 30.0 / 100.0, 1e-6);
  EXPECT_NEAR(slope_right(0.0), 1.5 * 30.0 / 100.0, 1e-6);
}

// The slip limiter's rule at one sample (drivetrain.hpp): the throttle in force is
// min(driver's throttle, limit); above the target it drops by the step to the floor, never up;
// at or below the target it comes back by the step and, on reaching the driver's throttle, the
// limit is lifted (1). The comparisons are of sums of one or two decimals: 1e-15 is their
// round-off, kRel (1e-12) is ample, and a wrong branch is off by a whole step (0.1).
TEST(SlipLimit, DropsAboveTheTargetOnlyAndComesBackToTheDriversThrottle) {
  SlipLimit rule;
  rule.target = 0.3;
  rule.throttle_step = 0.1;
  rule.min_throttle = 0.25;
  const double driver = 0.8;
  EXPECT_NEAR(slip_limited_throttle(rule, driver, 1.0, 0.31), 0.7, kRel);  // from f = 0.8
  EXPECT_NEAR(slip_limited_throttle(rule, driver, 0.5, 0.9), 0.4, kRel);
  EXPECT_EQ(slip_limited_throttle(rule, driver, 0.3, 0.9), 0.25);   // the floor
  EXPECT_EQ(slip_limited_throttle(rule, driver, 0.25, 0.9), 0.25);  // stays there
  // At the target or below (or no wheel in contact, -inf): back up by the step.
  EXPECT_NEAR(slip_limited_throttle(rule, driver, 0.25, 0.3), 0.35, kRel);
  EXPECT_NEAR(slip_limited_throttle(rule, driver, 0.5, -1e300), 0.6, kRel);
  EXPECT_EQ(slip_limited_throttle(rule, driver, 0.75, 0.0), 1.0);  // 0.85 >= 0.8: lifted
  EXPECT_EQ(slip_limited_throttle(rule, driver, 1.0, 0.0), 1.0);   // not limited, stays so
  // A floor above the throttle in force (a limit below the floor, not reachable from a valid
  // file) never raises the throttle while the slip is above the target.
  EXPECT_EQ(slip_limited_throttle(rule, driver, 0.1, 0.9), 0.1);
  // Off (target 1): never a limit, whatever the slip.
  rule.target = 1.0;
  EXPECT_EQ(slip_limited_throttle(rule, driver, 1.0, 1.0), 1.0);
  EXPECT_EQ(slip_limited_throttle(rule, driver, 0.4, 1.0), 1.0);
}

}  // namespace
}  // namespace egress
