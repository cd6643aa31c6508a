// Suspension spring (report eq. 25) and damper (eq. 26). Positions z are of the wheel centre
// below the CG along the vehicle z axis (down); forces that separate wheel and body are
// positive; the damper force S_d enters D = S_p - S_d (eq. 27).
#include <gtest/gtest.h>

#include <cmath>

#include "egress/model/params.hpp"
#include "model/dynamics.hpp"

namespace egress {
namespace {

Suspension test_suspension() {
  Suspension s;
  s.spring_rate = 60000.0;         // k
  s.free_position = 0.55;          // z_R
  s.bump_stop_position = 0.30;     // z_u (jounce: wheel up, smaller z)
  s.bump_stop_rate = 400000.0;     // k_u
  s.rebound_stop_position = 0.62;  // z_l
  s.rebound_stop_rate = 900000.0;  // k_l
  s.damping_compression = 3000.0;  // d_c, zdot < 0
  s.damping_rebound = 7000.0;      // d_r, zdot >= 0
  s.blowoff_compression = 1500.0;  // F_dc
  s.blowoff_rebound = 2800.0;      // F_dr
  return s;
}

// Round-off of a product of O(1e5) N/m and O(1) m: relative 1e-15, i.e. ~1e-10 N on forces
// of ~1e4 N; 1e-9 N absolute.
constexpr double kForceTol = 1e-9;

TEST(Spring, Eq25ThreeBranches) {
  const Suspension s = test_suspension();
  const double k = s.spring_rate, ku = s.bump_stop_rate, kl = s.rebound_stop_rate;
  const double zR = s.free_position, zu = s.bump_stop_position, zl = s.rebound_stop_position;
  // Between the stops: (z_R - z) k, zero at z_R.
  for (double z : {0.30, 0.35, 0.5, 0.55, 0.6, 0.62})
    EXPECT_NEAR(spring_force(s, z), (zR - z) * k, kForceTol) << z;
  EXPECT_NEAR(spring_force(s, zR), 0.0, kForceTol);
  // Beyond the bump stop (z < z_u): (z_R - z_u) k + (z_u - z) k_u.
  for (double z : {0.29, 0.2, 0.0, -0.1})
    EXPECT_NEAR(spring_force(s, z), (zR - zu) * k + (zu - z) * ku, kForceTol) << z;
  // Beyond the rebound stop (z > z_l): (z_R - z_l) k - (z - z_l) k_l.
  for (double z : {0.63, 0.7, 1.0})
    EXPECT_NEAR(spring_force(s, z), (zR - zl) * k - (z - zl) * kl, kForceTol) << z;
}

TEST(Spring, ContinuousAtTheStopsWithTheBranchRates) {
  const Suspension s = test_suspension();
  const double e = 1e-7;
  for (double zs : {s.bump_stop_position, s.rebound_stop_position}) {
    // Continuous: the jump across a stop is only the slope times 2e (at most k_l 2e ~ 0.2 N);
    // a discontinuity of the branch constants would be ~1e3 N.
    EXPECT_NEAR(spring_force(s, zs - e), spring_force(s, zs + e),
                2 * e * s.rebound_stop_rate * (1 + 1e-6));
  }
  // Slopes (central differences inside each branch are exact for a linear function up to
  // round-off ~1e-16 * 1e4 N / 1e-3 m = 1e-9 N/m, relative 1e-12 of the rates).
  const double d = 1e-3;
  auto slope = [&](double z) {
    return (spring_force(s, z + d) - spring_force(s, z - d)) / (2 * d);
  };
  EXPECT_NEAR(slope(0.45), -s.spring_rate, 1e-6 * s.spring_rate);
  EXPECT_NEAR(slope(0.1), -s.bump_stop_rate, 1e-6 * s.bump_stop_rate);
  EXPECT_NEAR(slope(0.8), -s.rebound_stop_rate, 1e-6 * s.rebound_stop_rate);
  // Sign convention: a wheel pushed up beyond its free position (z < z_R) is pushed back down
  // (positive, separating); hanging below it, it is pulled up.
  EXPECT_GT(spring_force(s, 0.4), 0.0);
  EXPECT_LT(spring_force(s, 0.6), 0.0);
}

TEST(Damper, Eq26RatesByDirectionAndBlowOff) {
  const Suspension s = test_suspension();
  // Below blow-off: d_c zdot for zdot < 0 (compression, wheel moving up), d_r zdot for >= 0.
  for (double v : {-0.4, -0.1, -0.01})
    EXPECT_NEAR(damper_force(s, v), s.damping_compression * v, kForceTol) << v;
  for (double v : {0.01, 0.1, 0.39})
    EXPECT_NEAR(damper_force(s, v), s.damping_rebound * v, kForceTol) << v;
  // Blow-off: the force saturates at -F_dc and F_dr.
  for (double v : {-0.6, -2.0, -50.0}) EXPECT_EQ(damper_force(s, v), -s.blowoff_compression) << v;
  for (double v : {0.41, 2.0, 50.0}) EXPECT_EQ(damper_force(s, v), s.blowoff_rebound) << v;
  // Exactly at the blow-off speeds both expressions agree.
  EXPECT_NEAR(damper_force(s, -s.blowoff_compression / s.damping_compression),
              -s.blowoff_compression, kForceTol);
  EXPECT_NEAR(damper_force(s, s.blowoff_rebound / s.damping_rebound), s.blowoff_rebound, kForceTol);
}

TEST(Damper, ContinuousAtZeroAndOpposesTheMotion) {
  const Suspension s = test_suspension();
  EXPECT_EQ(damper_force(s, 0.0), 0.0);
  // One-sided limits at 0 are 0: |S_d(+-e)| <= max(d_c, d_r) e.
  const double e = 1e-9;
  EXPECT_LE(std::abs(damper_force(s, e)), s.damping_rebound * e * (1 + 1e-12));
  EXPECT_LE(std::abs(damper_force(s, -e)), s.damping_compression * e * (1 + 1e-12));
  // S_d has the sign of zdot, so D = S_p - S_d opposes the wheel's motion relative to the body.
  for (double v : {-3.0, -0.2, -1e-6, 1e-6, 0.2, 3.0}) {
    EXPECT_GT(damper_force(s, v) * v, 0.0) << v;
  }
  // Monotone non-decreasing in zdot (a damper never pushes harder the slower it moves).
  double last = -1e300;
  for (double v = -2.0; v <= 2.0; v += 0.01) {
    const double f = damper_force(s, v);
    EXPECT_GE(f, last) << v;
    last = f;
  }
}

}  // namespace
}  // namespace egress
