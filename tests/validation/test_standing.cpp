// A wheel at rest stands on its whole rim (issue 22 point 1, MODEL-NOTES 2.25): a start from rest
// settles on the report's contact over the whole interference arc (eqs. 1-4, symmetric for a wheel
// that has not moved) and sinks to the static sinkage of the report's stress shape; the standing
// contact becomes the rolling wheel's loading arc continuously as the wheel starts to move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/bank.hpp"
#include "model/soil_wheel.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

// The M151 at rest (speed 0, settled) on the level flat top of the default bank (x = 9 m: the
// crest is at 4.2 m, the top runs 10 m on; the water is 1.5 m below it), on `soil`; the goal
// moved out of reach so that the run starts.
RunInputs standing_on(const std::string& soil) {
  return io::load_run(kStudies + "run.json",
                      {"/bank/soil_zones/0/soil=" + soil, "/initial/x_m=9", "/initial/speed_m_s=0",
                       R"(/outcome={"goal_x_m": 100})", "/simulation/time_limit_s=0.01"});
}

// The static sinkage of the report's stress shape, exactly: the symmetric parabola of eqs. 1-2
// over the whole contact [-b1, b1], sigma = k z^n (1 - beta^2 / b1^2) (eq. 3, k = kc / b + kphi,
// z the depth of the rim's bottom, cos b1 = 1 - z / r), carries
//   W = b r int sigma cos(beta) = 4 b r k z^n (sin b1 - b1 cos b1) / b1^2,
// solved for z by bisection (W grows with z).
double report_static_sinkage(const Soil& soil, double load, double r, double b) {
  const double k = soil.kc / b + soil.kphi;
  auto carried = [&](double z) {
    const double b1 = std::acos(1.0 - z / r);
    return 4.0 * b * r * k * std::pow(z, soil.n) * (std::sin(b1) - b1 * std::cos(b1)) / (b1 * b1);
  };
  double lo = 0.0, hi = r;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double z = 0.5 * (lo + hi);
    (carried(z) < load ? lo : hi) = z;
  }
  return 0.5 * (lo + hi);
}

// Its small-angle limit (sin b1 - b1 cos b1 ~ b1^3 / 3, b1 ~ sqrt(2 z / r)): Bekker's rigid-wheel
// z0 = [3 W / ((3 - n)(kc + b kphi) sqrt(D))]^(2/(2n+1)) times [(3 - n)/4]^(2/(2n+1)), good to
// O(z / D).
double small_angle_static_sinkage(const Soil& soil, double load, double r, double b) {
  const double e = 2.0 / (2.0 * soil.n + 1.0);
  const double z0 =
      std::pow(3.0 * load / ((3.0 - soil.n) * (soil.kc + b * soil.kphi) * std::sqrt(2.0 * r)), e);
  return std::pow((3.0 - soil.n) / 4.0, e) * z0;
}

// Every bundled soil, each axle: the t = 0 row's sinkage (the settled start) against the static
// sinkage of the report's stress shape under that row's wheel load (the axle's normal force over
// its wheels). Tolerance 0.5 %: the settle solves the balance to 1e-10 m, the 6-point Gauss
// rule integrates the parabola times cos over the patch to ~1e-6, the level ground is exact on
// the bank's grid, and the row's load and depth are the same pose's; what is left is the pitch
// (0.2 deg: each rim's deepest point is off its bottom by r (1 - cos theta), 2e-6 m). The small-
// angle form (Bekker's z0 times the parabola's factor) is checked within 5 % where the sinkage is
// small enough for it (z / D < 0.1; its error is O(z / D), measured 1-4 % there).
TEST(Standing, StartFromRestSinksToTheReportsStaticSinkageOnEveryBundledSoil) {
  std::vector<std::string> soils;
  for (const auto& e : std::filesystem::directory_iterator(kStudies + "soils"))
    if (e.path().extension() == ".json") soils.push_back(e.path().string());
  std::sort(soils.begin(), soils.end());
  ASSERT_GE(soils.size(), 20u);
  int checked = 0;
  for (const std::string& file : soils) {
    const RunInputs in = standing_on(file);
    const Soil& soil = in.bank.zones[0].soil;
    const std::string name = std::filesystem::path(file).stem().string();
    const RunResult res = simulate(in);
    ASSERT_FALSE(res.history.empty()) << name << ": " << res.reason;
    const HistoryRow& row = res.history.front();
    ASSERT_EQ(row.t, 0.0);
    for (std::size_t i = 0; i < row.axles.size(); ++i) {
      const Wheel& w = in.vehicle.axles[i].wheel;
      const double load = row.axles[i].normal_force / w.count;
      const double z = row.axles[i].sinkage;
      const double exact = report_static_sinkage(soil, load, w.radius, w.width);
      const double small = small_angle_static_sinkage(soil, load, w.radius, w.width);
      ++checked;
      const std::string what = name + " axle " + std::to_string(i + 1);
      EXPECT_NEAR(z / exact, 1.0, 0.005)
          << what << ": z = " << z << " m, report's stress shape " << exact << " m, W = " << load;
      // The page: one row per soil (the front axle); the test checks both.
      if (i == 0)
        validation::record(name + ": M151 front wheel sinkage at rest [m]",
                           "report's parabola over the whole contact, W of the row", exact, z,
                           "0.5 % relative", std::abs(z / exact - 1.0) <= 0.005);
      if (exact < 0.1 * 2.0 * w.radius) {
        EXPECT_NEAR(z / small, 1.0, 0.05) << what << ": small-angle form " << small << " m";
      }
    }
  }
  EXPECT_GE(checked, 2 * 20);
}

TEST(Standing, StandingArcIsTheWholeRimAtRestAndTheLoadingArcFromTheBlendSpeed) {
  const double v0 = 0.2;
  EXPECT_EQ(standing_weight(0.0, v0), 1.0);
  EXPECT_EQ(standing_weight(v0, v0), 0.0);
  EXPECT_EQ(standing_weight(2.0 * v0, v0), 0.0);
  // C1 at v0: the slope just below it vanishes with the distance (8 h / v0^2 at v0 - h; a kink
  // would leave a slope of order 1 / v0 there).
  const double h = 1e-6 * v0;
  EXPECT_LT((standing_weight(v0 - h, v0) - standing_weight(v0, v0)) / h * v0, 1e-4);
  for (double psi : {0.0, 0.3, -0.4, 3.0, -2.0}) {
    const ContactArc load = loading_arc(psi);
    const ContactArc same = standing_arc(load, 0.0);
    ASSERT_EQ(same.has_value(), load.has_value());
    if (load) {
      EXPECT_EQ(same->lo, load->lo);
      EXPECT_EQ(same->hi, load->hi);
      EXPECT_EQ(same->sin_lo, load->sin_lo);
      EXPECT_EQ(same->sin_hi, load->sin_hi);
    }
    const ContactArc whole = standing_arc(load, 1.0);
    ASSERT_TRUE(whole);
    // 1e-15 rad: the ends' round-off (lo + 1 x (-pi/2 - lo)).
    EXPECT_NEAR(whole->lo, -0.5 * std::numbers::pi, 1e-15);
    EXPECT_NEAR(whole->hi, 0.5 * std::numbers::pi, 1e-15);
  }
}

// A wheel standing in the hole it pressed: its soil force changes continuously as its centre
// starts to move forward (no new discontinuity in the derivative), reaching the rolling wheel's
// force (loading arc, full shear) bit for bit at the loading-arc speed. Continuity is measured
// as the largest change of the force between speeds 1e-4 v0 apart, which for a continuous force
// with the blend's slope (at most ~2 / v0 of the force) is at most ~2e-4 of the force.
TEST(Standing, StandingForceIsContinuousInSpeedAndEqualsTheRollingForceFromTheBlendSpeed) {
  const RunInputs in = standing_on(kStudies + "soils/sandy_loam_michigan_23.json");
  const BankModel bank(in.bank, in.numerics.bank_grid_spacing);
  BankState state(bank);
  const Wheel& w = in.vehicle.axles[0].wheel;
  const double r = w.radius, x = 9.0;
  const GaussRule rule(in.numerics.soil_quadrature_points);
  SoilWheelSettings settings;
  const double v0 = in.numerics.loading_arc_speed;
  // The centre 30 mm below the rim's touch of the ground.
  const double zc = bank.original_z(x) - r + 0.03;
  auto force = [&](double u) {
    const double qw = u / r;  // rolling without slip
    const ContactArc arc = standing_arc(loading_arc(0.0), standing_weight(u, v0));
    return soil_wheel(bank, state, w, {.x = x, .z = zc, .vx = u, .spin = qw}, arc, rule, settings,
                      1.0 - standing_weight(std::hypot(u, r * qw), v0));
  };
  const WheelSoil at_rest = force(0.0);
  ASSERT_TRUE(at_rest.contact);
  const double scale = std::abs(at_rest.fz);
  double worst = 0.0;
  WheelSoil prev = at_rest;
  for (int k = 1; k <= 10000; ++k) {
    const WheelSoil s = force(1e-4 * k * v0);
    worst = std::max(worst, std::hypot(s.fx - prev.fx, s.fz - prev.fz) / scale);
    prev = s;
  }
  EXPECT_LT(worst, 1e-3);
  // At v0 the rolling wheel's force, bit for bit.
  const WheelSoil rolling = soil_wheel(bank, state, w, {.x = x, .z = zc, .vx = v0, .spin = v0 / r},
                                       loading_arc(0.0), rule, settings);
  const WheelSoil at_v0 = force(v0);
  EXPECT_EQ(at_v0.fx, rolling.fx);
  EXPECT_EQ(at_v0.fz, rolling.fz);
  // At rest the whole interference arc carries the load: more than the loading arc (its front
  // half) does at the same depth, and symmetric on level ground (no horizontal force, no shear).
  EXPECT_GT(-at_rest.fz, -rolling.fz);
  EXPECT_LT(std::abs(at_rest.fx), 1e-9 * scale);
  EXPECT_EQ(at_rest.shear_moment, 0.0);
}

}  // namespace
}  // namespace egress
