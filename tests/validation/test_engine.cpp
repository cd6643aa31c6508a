// The engine's convergence and robustness contract: the rut and the egress instant do not
// depend on the step pattern, a stalled vehicle comes to rest, the start is found in any water
// on any soil and is in balance (MODEL-NOTES 2.22-2.24).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/drivetrain.hpp"
#include "model/dynamics.hpp"
#include "sim/equilibrium.hpp"
#include "sim/integrator.hpp"
#include "sim/outcome_monitor.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";
// The M151's fording depth (1.52 m) out of reach: the tests of the start's physics in deeper
// water test the settle, not the engine's limit (tests/validation/test_fording.cpp).
const std::string kNoFordingLimit = "/vehicle/fording_depth_m=1000";

RunResult run(const std::vector<std::string>& overrides, const std::string& file = "run.json") {
  return simulate(io::load_run(kStudies + file, overrides));
}

double egress_time(const std::vector<std::string>& overrides) {
  const RunResult r = run(overrides);
  EXPECT_EQ(r.outcome, Outcome::egressed) << r.reason;
  return r.egress_time;
}

// A run's model, its untouched bank and its discrete state at the start (the start gear, the
// loading direction held forward), as simulate starts them.
struct StartOf {
  explicit StartOf(const RunInputs& in) : model(in), bank(model.bank()) {
    disc.gear = in.driver.start_gear;
    disc.held_direction.assign(model.layout().n_axles, 0.0);
  }
  VehicleModel model;
  BankState bank;
  DiscreteState disc;
};

// Tolerance convergence of the default run: between rel_tol 1e-6 / abs_tol 1e-8 and 100x
// tighter the egress time moves < 0.02 % (the engine issue's figure; measured 1.6e-4 % with
// the default Bogacki-Shampine pair, 2e-4 % with Dormand-Prince). Before the rut was traced
// from the dense path and the shifts and the egress were located inside the step, it moved
// 0.16 %. The same holds for either integrator.
TEST(Engine, EgressTimeConvergesWithTheTolerance) {
  for (const std::string method : {"bs3", "dopri5"}) {
    SCOPED_TRACE(method);
    const std::string m = "/simulation/integrator=" + method;
    const double a = egress_time({m, "/simulation/rel_tol=1e-6", "/simulation/abs_tol=1e-8"});
    const double b = egress_time({m, "/simulation/rel_tol=1e-8", "/simulation/abs_tol=1e-10"});
    EXPECT_NEAR(a / b, 1.0, 2e-4) << a << " " << b;
    // The default tolerance is converged: within 0.5 % of the 100x tighter run (measured
    // 3.6e-4 % with bs3, the default; 0.024 % with dopri5).
    const double d = egress_time({m});
    EXPECT_NEAR(d / a, 1.0, 5e-3) << d << " " << a;
  }
}

// Grid convergence: halving the bank grid to 5 mm moves the egress time < 0.3 % (issue figure;
// measured 0.006 % at the default tolerance, 7e-4 % at rel_tol 1e-6), at the default tolerance
// and at a tight one.
TEST(Engine, EgressTimeConvergesWithTheBankGrid) {
  for (const std::string tol : {"1e-4", "1e-6"}) {
    const std::vector<std::string> t = {"/simulation/rel_tol=" + tol};
    std::vector<std::string> fine = t;
    fine.push_back("/simulation/bank_grid_spacing_m=0.005");
    const double a = egress_time(t), b = egress_time(fine);
    EXPECT_NEAR(a / b, 1.0, 3e-3) << tol << ": " << a << " " << b;
  }
}

// The default run is cheap: at most 3500 derivative evaluations (issue target; 6518 before).
TEST(Engine, DefaultRunNeedsFewEvaluations) {
  const RunResult r = run({});
  ASSERT_EQ(r.outcome, Outcome::egressed);
  EXPECT_LE(r.derivative_evaluations, 3500);
  // And this round's integration holds: 1562 measured with the Bogacki-Shampine pair (1994
  // with Dormand-Prince, max_step_s 0.02 s and the rate scale at 0.01 s; 3272 with max_step_s
  // 0.01 s); 1900 leaves 20 % for round-off drift.
  EXPECT_LE(r.derivative_evaluations, 1900);
}

// The default quadrature (6 Gauss-Legendre points per patch part) is converged where runs go:
// at the settled poses on the bed (x' = -6 m, in 1 m of water) and on the ramp (x' = +1 m),
// at 2 m/s and slips from -0.3 (skidding) to 0.5, each axle's soil forces and shear moment
// agree with 48 points to 1e-9 relative (measured: 9e-11; 8 points: 7e-14, 4 points: 4e-6).
// The tolerance is five orders below the integrator's rel_tol (1e-4) and the 1e-4 an
// independent implementation is compared at: 6 points move the default run's egress time by
// less than 1e-7 (5.265869 s with 6, 8 and 48 points).
TEST(Engine, DefaultQuadratureIsConverged) {
  for (const double x : {-6.0, 1.0}) {
    RunInputs in = io::load_run(kStudies + "run.json");
    ASSERT_EQ(in.numerics.soil_quadrature_points, 6);
    in.initial.x = x;
    std::vector<double> settled;
    for (const double slip : {-0.3, -0.05, 0.0, 0.01, 0.5}) {
      Diagnostics diag[2];
      for (int pass = 0; pass < 2; ++pass) {
        RunInputs p = in;
        p.numerics.soil_quadrature_points = pass == 0 ? 6 : 48;
        const StartOf start(p);
        const VehicleModel& model = start.model;
        const BankState& bank = start.bank;
        const DiscreteState& disc = start.disc;
        const StateLayout& L = model.layout();
        std::vector<double> y(L.size(), 0.0), dy(L.size(), 0.0);
        if (settled.empty()) {
          y[StateLayout::x] = x;
          ASSERT_TRUE(settle(model, bank, disc, y).converged) << x;
          settled = y;
        }
        y = settled;
        y[StateLayout::u] = 2.0;
        y[StateLayout::qw] = (1.0 + slip) * 2.0 / p.vehicle.axles[0].wheel.radius;
        diag[pass].axles.resize(L.n_axles);
        model.derivatives(bank, disc, y.data(), dy.data(), &diag[pass]);
      }
      for (std::size_t i = 0; i < diag[0].axles.size(); ++i) {
        const WheelSoil& a = diag[0].axles[i].soil;
        const WheelSoil& b = diag[1].axles[i].soil;
        ASSERT_TRUE(b.contact) << x << " axle " << i;
        const double scale = std::hypot(b.fx, b.fz);
        EXPECT_NEAR(a.fx, b.fx, 1e-9 * scale) << x << " " << slip << " axle " << i;
        EXPECT_NEAR(a.fz, b.fz, 1e-9 * scale) << x << " " << slip << " axle " << i;
        EXPECT_NEAR(a.shear_moment, b.shear_moment, 1e-9 * std::abs(b.shear_moment) + 1e-9)
            << x << " " << slip << " axle " << i;
      }
    }
  }
}

// The integrator's error control on the vehicle itself: the default run's start (settled on the
// bed, 1 m/s) on its 20 deg ramp and on a 35 deg ramp of LLL sandy loam (grid run 264's bank,
// where the M151 stalls and slides back with its wheels spinning: bs3's steps there are bound by
// the stability of the axle heave, docs/model.md), integrated for 6 s with bs3 at the run's
// tolerances and error scale (rates against abs_tol / 0.01 s, as simulate.cpp), the bank and
// the discrete state held (no ruts, gear 1). Each accepted step is compared with a 64-substep
// Dormand-Prince integration of the same step from the same state (converged: 256 substeps give
// the same to the digits shown), in the integrator's own scaled norm. An accepted step has an
// estimate <= 1; bounds: a median of 2 and a 90th percentile of 3 tolerances, i.e. an estimate
// that under-reads the true error by at most about 2 (the factor measured at this model's
// contact kinks and at the stability bound: medians 0.44 and 1.43, 90th percentiles 1.69 and
// 1.53; through simulate on the default run 0.98 and 1.8). The IMEX pair tried for the stalls
// (branch imex-attempt, docs/model.md) fails it: on the 35 deg bank a 90th percentile of 7.1
// tolerances, the worst step 122.
TEST(Engine, AcceptedStepsKeepTheTrueLocalErrorNearTheTolerance) {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{}, std::vector<std::string>{"/bank/parametric/slope_deg=35",
                                                             "/bank/soil_zones/0/soil=" + kStudies +
                                                                 "soils/sandy_loam_lll_15.json"}}) {
    SCOPED_TRACE(overrides.empty() ? "default run" : "35 deg, sandy loam LLL 15 %");
    const RunInputs in = io::load_run(kStudies + "run.json", overrides);
    const StartOf start(in);
    const VehicleModel& model = start.model;
    const BankState& bank = start.bank;
    const DiscreteState& disc = start.disc;
    const StateLayout& L = model.layout();
    std::vector<double> y(L.size(), 0.0);
    y[StateLayout::x] = in.initial.x;
    y[StateLayout::u] = in.initial.speed;
    y[StateLayout::qw] = in.initial.speed / in.vehicle.axles[0].wheel.radius;
    ASSERT_TRUE(settle(model, bank, disc, y).converged);
    StepControl ctl;
    ctl.method = RkMethod::bs3;
    ctl.rel_tol = in.numerics.rel_tol;
    ctl.abs_tol = in.numerics.abs_tol;
    ctl.min_step = in.numerics.min_step;
    ctl.max_step = in.numerics.max_step;
    constexpr double kRateScale = 1.0 / 0.01;  // [1/s]: rates against abs_tol / (0.01 s)
    ctl.abs_scale.assign(L.size(), 1.0);
    for (int k : {StateLayout::u, StateLayout::w, StateLayout::q, StateLayout::qw})
      ctl.abs_scale[k] = kRateScale;
    for (int i = 0; i < L.n_axles; ++i) ctl.abs_scale[L.zdi(i)] = kRateScale;
    const ExplicitRk::Rhs f = [&](const double* yy, double* dy, bool) {
      model.derivatives(bank, disc, yy, dy, nullptr);
    };
    StepControl fine_ctl;
    fine_ctl.method = RkMethod::dopri5;
    fine_ctl.rel_tol = fine_ctl.abs_tol = 1e30;  // fixed steps
    fine_ctl.max_step = 1.0;
    ExplicitRk ode(L.size(), ctl);
    ode.start(f, y.data());
    std::vector<double> errors;
    double t = 0.0;
    for (int attempts = 0; t < 6.0 && attempts < 20000; ++attempts) {
      const double h = ode.proposed_step();
      double est = 0.0;
      if (!ode.try_step(f, h, est)) continue;
      t += h;
      ExplicitRk fine(L.size(), fine_ctl);
      fine.start(f, ode.y_previous().data());
      for (int k = 0; k < 64; ++k) {
        double e = 0.0;
        fine.try_step(f, h / 64, e);
      }
      double sum = 0.0;
      for (int i = 0; i < L.size(); ++i) {
        const double start = ode.y_previous()[i], end = ode.y()[i];
        const double scale =
            ctl.abs_tol * ctl.abs_scale[i] + ctl.rel_tol * std::max(std::abs(start), std::abs(end));
        const double e = (end - fine.y()[i]) / scale;
        sum += e * e;
      }
      errors.push_back(std::sqrt(sum / L.size()));
    }
    ASSERT_GE(t, 6.0);
    ASSERT_GT(errors.size(), 100u);
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2];
    const double p90 = errors[errors.size() * 9 / 10];
    EXPECT_LE(median, 2.0);
    EXPECT_LE(p90, 3.0);
    std::printf(
        "accepted %zu steps: true local error median %.2f, 90th percentile %.2f, worst %.2f "
        "tolerances\n",
        errors.size(), median, p90, errors.back());
  }
}

// A stalled vehicle rests: the M151 on a 10 deg dry-sand ramp cannot climb; with the stuck rule
// held off (a 100 s window) it stalls with its wheels spinning. It first slows below 1 cm/s after
// reaching the ramp at 7.4 s, then crawls on 2.4 cm at up to 0.12 m/s: standing on their whole
// rims (MODEL-NOTES 2.25) its spinning wheels would drive it forward, so it may not stick
// (rest.hpp) until they would not. Within 2 s of that first slow moment it sticks once and for
// all: from its first resting row its speed is exactly zero to the end (no rocking, no second
// release), at rest for most of the 30 s, in at most 50 steps (accepted and rejected) per
// simulated second (before the rest state: rocking at up to 68 mm/s, 1200 steps per second).
TEST(Engine, StalledVehicleComesToRest) {
  const RunResult r = run({"/bank/parametric/slope_deg=10",
                           "/bank/soil_zones/0/soil=" + kStudies + "soils/dry_sand.json",
                           R"(/outcome={"stuck_window_s": 100, "slide_back_distance_m": 100})",
                           "/simulation/time_limit_s=30"});
  ASSERT_EQ(r.outcome, Outcome::timeout) << r.reason;
  double slow = -1.0, rest = -1.0;
  for (const HistoryRow& h : r.history) {
    if (slow < 0.0 && h.x > 0.0 && h.u < 0.01) slow = h.t;
    if (rest < 0.0 && h.u == 0.0 && h.w == 0.0 && h.pitch_rate == 0.0 && h.t > 0.0) rest = h.t;
  }
  ASSERT_GT(slow, 0.0) << "no stall";
  ASSERT_GT(rest, 0.0) << "never at rest";
  EXPECT_LE(rest, slow + 2.0);
  double worst = 0.0;
  for (const HistoryRow& h : r.history)
    if (h.t >= rest) worst = std::max(worst, std::abs(h.u) + std::abs(h.w));
  EXPECT_EQ(worst, 0.0) << "rest from t = " << rest;
  EXPECT_EQ(r.rests, 1);
  EXPECT_GT(r.rest_time, 20.0);  // at rest for most of the 30 s
  EXPECT_LE(static_cast<double>(r.rest_steps) / r.rest_time, 50.0);
}

// With the stuck rule on, the same vehicle is found stuck as soon as the rule allows: one stuck
// window (3 s) after it came to rest.
TEST(Engine, StalledVehicleIsStuckOneWindowAfterTheStall) {
  const RunResult r = run({"/bank/parametric/slope_deg=10",
                           "/bank/soil_zones/0/soil=" + kStudies + "soils/dry_sand.json"});
  ASSERT_EQ(r.outcome, Outcome::stuck) << r.reason;
  double stall = -1.0;
  for (const HistoryRow& h : r.history)
    if (stall < 0.0 && h.x > 0.0 && h.u < 0.01) stall = h.t;
  ASSERT_GT(stall, 0.0);
  EXPECT_LE(r.end_time, stall + 3.0 + 1.0) << r.reason;  // the window plus the 1 s to rest
}

// A run that rolls slowly into a stall costs at most 3 times the default run's evaluations per
// simulated second: studies/grid.json's run 254 (35 deg LETE sand, no water, gears 1-3, upshift
// at 3000 rpm), which slows from 1.2 m/s, rocks at 0-0.27 m/s with its wheels spinning and is
// stuck at ~6.1 s. Its slow rolling is stiff (the soil on the axle heave: Jacobian eigenvalues
// from -400 1/s at 0.9 m/s to -2100 1/s at 0.22 m/s), its rocking accuracy-limited on the axle
// heave rates. How long it rocks, and so its evaluations, is decided by round-off: over slopes of
// 33-37 deg in 0.2 deg steps the ratio scatters with a standard deviation of 0.26-0.28 (1.9 to
// 3.2) about a mean of 2.7, and one run's ratio moved from 2.81 to 3.06 with a change of
// round-off alone. So the bound holds for the mean over the 11 slopes 34-36 deg (its scatter
// about 0.09). Bound 3: with Dormand-Prince steps one run took 3.9 times the default run's rate.
TEST(Engine, SlowStallCostsFewEvaluationsPerSecond) {
  const RunResult roll = run({});
  ASSERT_EQ(roll.outcome, Outcome::egressed) << roll.reason;
  const double rate_roll = roll.derivative_evaluations / roll.end_time;
  double sum = 0.0;
  constexpr int kSlopes = 11;
  for (int i = 0; i < kSlopes; ++i) {
    const double slope = 34.0 + 0.2 * i;
    const RunResult stall =
        run({"/bank/parametric/slope_deg=" + std::to_string(slope),
             "/bank/soil_zones/0/soil=" + kStudies + "soils/lete_sand.json",
             "/bank/water_level_m=0", "/driver/highest_gear=3", "/driver/upshift_rpm=3000"});
    ASSERT_EQ(stall.outcome, Outcome::stuck) << slope << ": " << stall.reason;
    sum += stall.derivative_evaluations / stall.end_time / rate_roll;
  }
  EXPECT_LE(sum / kSlopes, 3.0);
}

// Settle at the start: bed depths from 0.3 to 20 m. The M151 (which does not float) stands on the
// bed; the amphibian floats at its Archimedes draft with its wheels clear of the bed from 3.5 m
// on, at the same pose whatever the depth below it. Before, no equilibrium was found below ~3.5 m.
TEST(Engine, SettlesInAnyWaterDepth) {
  for (double depth : {0.3, 3.5, 10.0, 20.0}) {
    const std::string d = "/bank/parametric/bed_depth_m=" + std::to_string(depth);
    const RunResult m = run({d, "/simulation/time_limit_s=0.2"});
    EXPECT_NE(m.outcome, Outcome::numerical_failure) << depth << ": " << m.reason;
    ASSERT_FALSE(m.history.empty());
    double normal = 0.0;
    for (const AxleSample& a : m.history[0].axles) normal += a.normal_force;
    EXPECT_GT(normal, 0.0) << "the M151 stands on the bed at " << depth << " m";

    const RunResult a = run({d, "/simulation/time_limit_s=0.2"}, "amphibian_run.json");
    EXPECT_NE(a.outcome, Outcome::numerical_failure) << depth << ": " << a.reason;
    ASSERT_FALSE(a.history.empty());
    if (depth >= 3.5) {
      const HistoryRow& h = a.history[0];
      for (const AxleSample& s : h.axles)
        EXPECT_EQ(s.normal_force, 0.0) << "wheels clear at " << depth;
      // Archimedes: buoyancy (body + wheels) = weight; 1e-6 is the settle's acceptance.
      const RunInputs in = io::load_run(kStudies + "amphibian_run.json", {d});
      double mass = in.vehicle.body_mass;
      for (const Axle& x : in.vehicle.axles) mass += x.unsprung_mass;
      double buoyancy = h.body_buoyancy;
      for (const AxleSample& s : h.axles) buoyancy += s.buoyancy;
      EXPECT_NEAR(buoyancy, mass * in.numerics.gravity, 1e-6 * mass * in.numerics.gravity) << depth;
    }
  }
}

// The t = 0 row is the state the run starts from: the vertical forces on the settled vehicle
// (soil under every axle, body and wheel buoyancy) carry the weight within 1 % on every bundled
// soil, in and out of the water (before: 37 % on some, the settle using the whole rim and the row
// the loading arc). The residual part is the soil's tangential force's vertical share on a bed
// of slope 0.
//
// Every start is found (no numerical_failure): the n = 0.2 clays (lean clay 22 %, heavy clay
// 25 %) failed in 1 m of water and under 4 m until a rim's contact with the bank between two
// grid points was found (SoilWheel.ContactBetweenGridPointsStartsAtZeroForce). A start
// pitched by more than 5 deg (a vehicle on one axle, its buoyant tail lifted by the water) is
// balanced along the vehicle's axes, not the vertical, and is not counted; under 4 m of water
// the M151's buoyant tub tips most starts onto the front wheels or the body (its boxes are
// assumed, studies/vehicles/m151.json). At least two water levels a soil are counted.
TEST(Engine, StartIsInBalanceOnEverySoil) {
  int soils = 0, balanced = 0;
  std::set<std::string> failed;
  for (const auto& e : std::filesystem::directory_iterator(kStudies + "soils")) {
    ++soils;
    for (const char* water : {"0", "-2", "3"}) {  // bed under 1 m, dry (water below), 4 m deep
      const RunInputs in =
          io::load_run(kStudies + "run.json", {"/bank/soil_zones/0/soil=" + e.path().string(),
                                               std::string("/bank/water_level_m=") + water,
                                               "/simulation/time_limit_s=0.05", kNoFordingLimit});
      const RunResult r = simulate(in);
      const std::string key = e.path().filename().string() + " " + water;
      if (r.outcome == Outcome::numerical_failure) {
        failed.insert(key);
        continue;
      }
      ASSERT_FALSE(r.history.empty()) << key;
      if (r.end_time == 0.0) {  // a start resting on its body: no balance on the wheels
        EXPECT_EQ(r.outcome, Outcome::high_centred) << key << ": " << r.reason;
        continue;
      }
      EXPECT_EQ(r.reason.find("started at a jump"), std::string::npos) << key << ": " << r.reason;
      const HistoryRow& h = r.history[0];
      if (std::abs(h.pitch) > 5.0 * M_PI / 180.0) continue;
      double mass = in.vehicle.body_mass;
      for (const Axle& x : in.vehicle.axles) mass += x.unsprung_mass;
      double up = h.body_buoyancy;
      for (const AxleSample& s : h.axles) up += s.normal_force + s.buoyancy;
      const double weight = mass * in.numerics.gravity;
      EXPECT_NEAR(up / weight, 1.0, 0.01) << key;
      ++balanced;
    }
  }
  EXPECT_GE(soils, 20);
  for (const std::string& f : failed) ADD_FAILURE() << "settle failed: " << f;
  EXPECT_GE(balanced, 2 * soils);
}

// The settle of a run as simulate starts it (x'_CG and the velocities of the inputs).
EquilibriumResult settle_start(const RunInputs& in, StartOf& s, std::vector<double>& y) {
  y.assign(s.model.layout().size(), 0.0);
  y[StateLayout::x] = in.initial.x;
  y[StateLayout::u] = in.initial.speed;
  y[StateLayout::qw] = in.initial.speed / in.vehicle.axles[0].wheel.radius;
  return settle(s.model, s.bank, s.disc, y);
}

double weight_of(const RunInputs& in) {
  double mass = in.vehicle.body_mass;
  for (const Axle& a : in.vehicle.axles) mass += a.unsprung_mass;
  return mass * in.numerics.gravity;
}

// Starts where the soil force jumps (runs 183 and 630 of studies/scenario_sample.json, both a
// numerical_failure before): the M151 nearly afloat (water over the 1.5 m bank top, ~74 % of
// its weight buoyed) at the toe of a ramp of soft clay, its front wheel on bed and ramp. Where
// its two contact patches merge the ground chord (eq. 4) changes at once and the front axle's
// soil force jumps (by ~0.34 and ~0.05 of the weight), so the balance has no root. The settle
// takes the nested solve's pose at the jump and the run starts. Checked from outside the
// settle: the front axle's residual changes sign, by more than 1 % of the weight, within
// +-1e-9 m of its travel (its smooth slope there, ~0.05 of the weight per mm, gives 1e-7 of
// the weight over 2e-9 m), and the body heave and the rear axle meet the settle's acceptance
// (1e-6 of the weight). In run 630 Newton's polish after the nested solve spreads the jump's
// residual over the rear axle (to ~5e-3 of the weight): the rear axle's balance shows that the
// pose returned is the nested one.
TEST(Engine, StartsAtAJumpOfTheSoilForce) {
  struct Case {
    const char* soil;
    const char *slope, *water, *bed, *speed;
  };
  const Case cases[] = {{"clayey_soil_thailand_55", "22.82305023880816", "1.743784619091627",
                         "2.08217633459725", "1.6136078517229688"},
                        {"heavy_clay_wes_40", "16.93629421810735", "2.2509549667212796",
                         "1.5259123103899592", "0.8156356603201691"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.soil);
    const RunInputs in = io::load_run(
        kStudies + "run.json", {"/bank/soil_zones/0/soil=" + kStudies + "soils/" + c.soil + ".json",
                                std::string("/bank/parametric/slope_deg=") + c.slope,
                                std::string("/bank/water_level_m=") + c.water,
                                std::string("/bank/parametric/bed_depth_m=") + c.bed,
                                std::string("/initial/speed_m_s=") + c.speed,
                                "/simulation/time_limit_s=0.2", kNoFordingLimit});
    StartOf s(in);
    std::vector<double> y;
    const EquilibriumResult eq = settle_start(in, s, y);
    ASSERT_TRUE(eq.converged) << eq.message;
    EXPECT_TRUE(eq.at_jump) << eq.residual;

    const StateLayout& L = s.model.layout();
    const double weight = weight_of(in);
    std::vector<double> r(2 + L.n_axles);
    auto residuals_with_front_at = [&](double dz) {
      std::vector<double> p = y;
      p[L.zi(0)] += dz;
      s.model.static_residuals(s.bank, s.disc, p.data(), r.data());
      return r;
    };
    const double below = residuals_with_front_at(-1e-9)[2] / weight;
    const double above = residuals_with_front_at(1e-9)[2] / weight;
    EXPECT_LT(below * above, 0.0) << below << " " << above;
    EXPECT_GT(std::abs(above - below), 0.01) << below << " " << above;
    const std::vector<double> at = residuals_with_front_at(0.0);
    EXPECT_LE(std::abs(at[0]) / weight, 1e-6);  // body heave
    EXPECT_LE(std::abs(at[3]) / weight, 1e-6);  // rear axle

    const RunResult started = simulate(in);
    EXPECT_NE(started.outcome, Outcome::numerical_failure) << started.reason;
    EXPECT_GT(started.end_time, 0.0) << started.reason;
    // The reason says so (the t = 0 row is out of balance by the jump's residual).
    EXPECT_NE(started.reason.find("; started at a jump of the soil force"), std::string::npos)
        << started.reason;
  }
}

// A settle that fails without a jump stays failed: on snow under 3 m of water (Harrison) and
// dry (US) the M151 finds no balance on its wheels (its buoyant tub tips it, or it sinks to its
// body), no residual left changes sign within 1e-9 of its unknown, and the run ends at t = 0 as
// high_centred: the stepped pitch search of the settle (docs/model.md, "Initial state") brings a
// body box onto the bank with load on it before any balance. (Taking every failed settle as a
// jump turns the first into a run that times out with its pitch held at the search's edge.)
TEST(Engine, FailedSettleWithoutAJumpStaysFailed) {
  for (const auto& [soil, water] : {std::pair{"snow_harrison", "3"}, std::pair{"snow_us", "-2"}}) {
    SCOPED_TRACE(soil);
    const RunInputs in = io::load_run(
        kStudies + "run.json", {"/bank/soil_zones/0/soil=" + kStudies + "soils/" + soil + ".json",
                                std::string("/bank/water_level_m=") + water,
                                "/simulation/time_limit_s=0.2", kNoFordingLimit});
    StartOf s(in);
    std::vector<double> y;
    const EquilibriumResult eq = settle_start(in, s, y);
    EXPECT_FALSE(eq.converged) << eq.residual;
    EXPECT_FALSE(eq.at_jump);
    const RunResult r = simulate(in);
    EXPECT_EQ(r.outcome, Outcome::high_centred) << r.reason;
    EXPECT_EQ(r.reason.rfind("started high-centred: no static equilibrium", 0), 0u) << r.reason;
    EXPECT_EQ(r.end_time, 0.0);
  }
}

// A start with no pitch balance within reach tips until its body reaches the bank, and rests
// there: the M151 at x = 0 on a 40 deg bank under 1.9 m of water, its rear wheels in a Swedish
// snow bed (to x = 0.5 m), its front ones on Rubicon sandy loam. The pitch moment turns it nose
// up to the edge of the settle's pitch search (0.5 rad beyond the bank's slope); it ended as
// numerical_failure before. The pose is where a body box first touches (the bisection ends
// within 1e-6 rad of it, and the box's depth rises ~3.6 m per rad there, the heave rising with
// the pitch: below 1e-5 m), and the moment still turns the vehicle on there (the body takes it).
TEST(Engine, StartThatTipsRestsOnItsBody) {
  const std::string soils = kStudies + "soils/";
  const RunInputs in = io::load_run(
      kStudies + "run.json",
      {"/bank/soil_zones=[{\"soil\": \"" + soils + "snow_sweden.json\", \"end_x_m\": 0.5}, " +
           "{\"soil\": \"" + soils + "rubicon_sandy_loam_43.json\"}]",
       "/bank/parametric/slope_deg=40", "/bank/parametric/bed_depth_m=1", "/bank/water_level_m=1.9",
       "/initial/x_m=0", "/simulation/time_limit_s=0.2", kNoFordingLimit});
  StartOf s(in);
  std::vector<double> y;
  const EquilibriumResult eq = settle_start(in, s, y);
  EXPECT_FALSE(eq.converged) << eq.residual;
  EXPECT_FALSE(eq.at_jump);
  ASSERT_TRUE(eq.tipped) << eq.message;
  double at_x = 0.0;
  int box = 0;
  const double pen = body_penetration(in.vehicle, s.model.bank(), s.bank, y.data(), at_x, box);
  EXPECT_GE(pen, 0.0);
  EXPECT_LT(pen, 1e-5);
  std::vector<double> r(2 + in.vehicle.axles.size());
  s.model.static_residuals(s.bank, s.disc, y.data(), r.data());
  EXPECT_GT(r[1], 0.0);  // nose up, on past the touch
  const RunResult run = simulate(in);
  EXPECT_EQ(run.outcome, Outcome::high_centred) << run.reason;
  EXPECT_NE(run.reason.find("the pitch moment tips the vehicle until body box"), std::string::npos)
      << run.reason;
  EXPECT_EQ(run.end_time, 0.0);
  ASSERT_FALSE(run.history.empty());
  EXPECT_NEAR(run.history.front().pitch, y[StateLayout::theta], 1e-12);
}

// A settled pose with a body box in the soil ends at once as high_centred and says it started so:
// the M151 on very soft ground (moduli a few per mille of the loam's) sinks to its belly.
TEST(Engine, BelliedStartIsHighCentred) {
  const RunResult r = run(
      {"/bank/soil_zones/0/soil/kphi_N_per_m_n2=5000", "/bank/soil_zones/0/soil/kc_N_per_m_n1=10"});
  EXPECT_EQ(r.outcome, Outcome::high_centred) << r.reason;
  EXPECT_NE(r.reason.find("started high-centred"), std::string::npos) << r.reason;
  EXPECT_EQ(r.end_time, 0.0);
}

// ---- The driver's levers (docs/input-spec.md, "driver file"), each on the default run.

// Every history row and summary number of two runs, bit for bit (the wall time aside).
void expect_same_run(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.egress_time, b.egress_time);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.derivative_evaluations, b.derivative_evaluations);
  EXPECT_EQ(a.gear_changes, b.gear_changes);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    const HistoryRow &p = a.history[k], &q = b.history[k];
    EXPECT_EQ(p.t, q.t);
    EXPECT_EQ(p.x, q.x) << k;
    EXPECT_EQ(p.u, q.u) << k;
    EXPECT_EQ(p.wheel_speed, q.wheel_speed) << k;
    EXPECT_EQ(p.gear, q.gear) << k;
    EXPECT_EQ(p.wheel_torque, q.wheel_torque) << k;
  }
}

// Per-gear shift points all equal to the scalar: the same run bit for bit.
TEST(Levers, EqualPerGearShiftPointsGiveTheScalarRun) {
  expect_same_run(run({}), run({"/driver/upshift_rpm=[3800,3800,3800,3800]",
                                "/driver/downshift_rpm=[1600,1600,1600,1600]"}));
  // And they act per gear: a lower upshift of gear 2 alone changes the run (5.27 s to 5.52 s,
  // 7 to 10 gear changes); the same lowered upshift of gear 3 does not (the run leaves gear 3
  // only by downshifts).
  const RunResult a = run({});
  const RunResult b = run({"/driver/upshift_rpm=[3800,3000,3800,3800]"});
  const RunResult c = run({"/driver/upshift_rpm=[3800,3800,3000,3800]"});
  EXPECT_NE(a.egress_time, b.egress_time);
  EXPECT_NE(a.gear_changes, b.gear_changes);
  expect_same_run(a, c);
}

// Hold gear 1 from 2 m before the toe: every row from there on is in gear 1 (the forced
// downshift at the crossing, found inside the step), and without the rule some such row is not
// (so the test can fail).
TEST(Levers, HoldGearOnBankCapsTheGearFromItsPlace) {
  const RunInputs in = io::load_run(kStudies + "run.json");
  const double from = StartOf(in).model.bank().toe_x() - 2.0;
  const RunResult free_run = simulate(in);
  const RunResult held = run({R"(/driver/hold_gear_on_bank={"gear": 1, "from_toe_m": 2})"});
  bool above = false;
  for (const HistoryRow& h : free_run.history) above = above || (h.x >= from && h.gear > 1);
  EXPECT_TRUE(above) << "the free run is in gear 1 near the bank anyway: no test";
  int rows = 0;
  for (const HistoryRow& h : held.history) {
    if (h.x < from) continue;
    ++rows;
    EXPECT_LE(h.gear, 1) << "t = " << h.t << " x = " << h.x;
  }
  EXPECT_GT(rows, 10);
  EXPECT_NE(held.egress_time, free_run.egress_time);
  EXPECT_EQ(held.min_gear, 1);
}

// The toe of the parametric bank is where the ramp starts: x' = 0 - (bed depth) / tan(slope)
// for the bank meeting the water at 0, to the grid spacing (the last grid point of the bed).
TEST(Levers, ToeIsTheStartOfTheParametricRamp) {
  const RunInputs in = io::load_run(kStudies + "run.json");
  const ParametricBank& b = in.bank.shape;
  ASSERT_TRUE(in.bank.parametric);
  const double toe = -b.bed_depth / std::tan(b.slope);
  EXPECT_NEAR(StartOf(in).model.bank().toe_x(), toe, in.numerics.bank_grid_spacing);
}

// The approach speed replaces the initial speed: the t = 0 row's surge speed is 2 m/s.
TEST(Levers, ApproachSpeedIsTheInitialSpeed) {
  const RunInputs in = io::load_run(kStudies + "run.json", {"/driver/approach_speed_m_s=2"});
  EXPECT_EQ(in.initial.speed, 2.0);
  const RunResult r = simulate(in);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.front().u, 2.0);
  EXPECT_NE(r.history.front().u, run({}).history.front().u);
}

// Throttle 0.5 without drag: every row's wheel torque is half the full-throttle one at its
// engine speed, T_full(E) G_g eta_G G_F eta_F (eq. 24). Relative 1e-12: the row's torque and
// the closed form are the same few products, round-off 1e-15.
TEST(Levers, HalfThrottleHalvesTheWheelTorque) {
  const RunInputs in = io::load_run(kStudies + "run.json", {"/driver/throttle=0.5"});
  const Drivetrain& d = in.vehicle.drivetrain;
  const RunResult r = simulate(in);
  for (const HistoryRow& h : r.history) {
    const double full = engine_torque(d, h.engine_speed) * d.gear_ratios[h.gear - 1] *
                        d.gear_efficiency * d.final_drive_ratio * d.final_drive_efficiency;
    EXPECT_NEAR(h.wheel_torque, 0.5 * full, 1e-12 * std::abs(full)) << "t = " << h.t;
  }
  EXPECT_NE(r.egress_time, run({}).egress_time);
}

// Shift time 0.3 s: the wheel torque is 0 at every row within 0.3 s after a gear change; a shift
// time of 0 is today's run bit for bit.
TEST(Levers, ShiftTimeCutsTheTorqueAfterEachShift) {
  expect_same_run(run({}), run({"/vehicle/drivetrain/shift_time_s=0"}));
  const RunResult r = run({"/vehicle/drivetrain/shift_time_s=0.3"});
  int cut_rows = 0, changes = 0;
  for (std::size_t k = 1; k < r.history.size(); ++k) {
    if (r.history[k].gear == r.history[k - 1].gear) continue;
    ++changes;
    // The shift happened in (t_{k-1}, t_k]: rows from t_k to t_{k-1} + 0.3 lie inside the cut.
    for (std::size_t j = k; j < r.history.size() && r.history[j].t < r.history[k - 1].t + 0.3;
         ++j) {
      EXPECT_EQ(r.history[j].wheel_torque, 0.0) << "t = " << r.history[j].t;
      ++cut_rows;
    }
  }
  EXPECT_GT(changes, 0);
  EXPECT_GT(cut_rows, changes);  // 0.05 s rows: several per cut
  // And the torque comes back after the cut: some row in gear 2 or above drives.
  bool drives = false;
  for (const HistoryRow& h : r.history) drives = drives || (h.gear > 1 && h.wheel_torque > 0.0);
  EXPECT_TRUE(drives);
}

// The summary's gear range is the history's; the lowest climb speed follows the rows after the
// first bank contact to within 0.05 m/s: the rows are dense output between the step ends that
// the summary takes, at most max_step_s 0.02 s apart, and |du/dt| stays below 2.5 m/s^2 on this
// run's climb. A run that ends before it touches the bank has none (NaN).
// A start already on the ramp (CG at x = 1 m, both axles on the 20 deg slope after settling):
// the first bank contact is the t = 0 row's, and the lowest climb speed counts the start's
// speed (1 m/s), so it is at most that.
TEST(Levers, StartOnTheBankIsFirstContactAtZero) {
  const RunResult r = run({"/initial/x_m=1"});
  EXPECT_EQ(r.first_contact_time, 0.0) << r.reason;
  EXPECT_LE(r.min_climb_speed, 1.0);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.front().u, 1.0);
}

TEST(Levers, SummaryGearRangeAndClimbSpeed) {
  const RunResult r = run({});
  int lo = 99, hi = 0;
  double u_min = 1e300;
  for (const HistoryRow& h : r.history) {
    lo = std::min(lo, h.gear);
    hi = std::max(hi, h.gear);
    if (h.t >= r.first_contact_time && h.t <= r.egress_time) u_min = std::min(u_min, h.u);
  }
  EXPECT_EQ(r.min_gear, lo);
  EXPECT_EQ(r.max_gear, hi);
  EXPECT_GT(r.max_gear, r.min_gear);
  ASSERT_GT(r.first_contact_time, 0.0);
  EXPECT_NEAR(r.min_climb_speed, u_min, 0.05);
  const RunResult short_run = run({"/simulation/time_limit_s=0.5"});
  EXPECT_LT(short_run.first_contact_time, 0.0);
  EXPECT_TRUE(std::isnan(short_run.min_climb_speed));
}

// ---- Slip limiting (Driver::slip_limit): the throttle as a between-steps state.

// The throttle in force at a row: its wheel torque over the full-throttle one at its engine speed
// (no closed-throttle drag in the M151 file: T = f T_full); NaN where the full torque is 0.
double row_throttle(const Drivetrain& d, const HistoryRow& h) {
  const double full = engine_torque(d, h.engine_speed) * d.gear_ratios[h.gear - 1] *
                      d.gear_efficiency * d.final_drive_ratio * d.final_drive_efficiency;
  return full > 0.0 ? h.wheel_torque / full : std::nan("");
}

// A target of 1 (no slip exceeds it) is the unlimited run bit for bit: no sample boundaries,
// the throttle untouched.
TEST(SlipLimit, TargetOneIsTheUnlimitedRun) {
  expect_same_run(run({}), run({R"(/driver/slip_limit={"target": 1})"}));
}

// Same inputs, same bits (the samples are instants k interval, not a running sum).
TEST(SlipLimit, Deterministic) {
  const std::string limit = R"(/driver/slip_limit={"target": 0.3, "throttle_step": 0.1})";
  const RunResult a = run({limit}), b = run({limit});
  expect_same_run(a, b);
  EXPECT_EQ(a.max_slip, b.max_slip);
  EXPECT_EQ(a.end_time, b.end_time);
}

// The throttle is piecewise constant on the sample grid: with samples every 0.2 s, the rows at
// 0.05 s inside one period (t in (0.2 k, 0.2 (k + 1))) all have the same throttle (relative
// 1e-12: the same products as the closed form, round-off 1e-15), every value a multiple of the
// 0.1 step between the floor 0.3 and 1 (to 1e-9: a sum of at most ten 0.1 steps, round-off
// 1e-15), and the limiter does act (some period below full throttle). Rows inside a torque cut
// or at no full torque are skipped (no throttle to read).
TEST(SlipLimit, ThrottleChangesOnlyAtSamplesInStepsDownToTheFloor) {
  const RunInputs in =
      io::load_run(kStudies + "run.json",
                   {R"(/driver/slip_limit={"target": 0.3, "throttle_step": 0.1, "min_throttle": 0.3,
          "interval_s": 0.2})"});
  const Drivetrain& d = in.vehicle.drivetrain;
  const RunResult r = simulate(in);
  ASSERT_GT(r.history.size(), 20u);
  long period = -1;
  double in_period = std::nan("");
  int reduced = 0, compared = 0;
  for (const HistoryRow& h : r.history) {
    const double f = row_throttle(d, h);
    if (std::isnan(f)) continue;
    EXPECT_GE(f, 0.3 - 1e-9) << "t = " << h.t;
    EXPECT_LE(f, 1.0 + 1e-9) << "t = " << h.t;
    EXPECT_NEAR(f * 10.0, std::round(f * 10.0), 1e-9) << "t = " << h.t;
    if (f < 0.95) ++reduced;
    const double k = h.t / 0.2;
    if (std::abs(k - std::round(k)) < 1e-6) continue;  // a row at a sample instant: either side
    const long p = static_cast<long>(std::floor(k));
    if (p == period) {
      EXPECT_NEAR(f, in_period, 1e-12) << "t = " << h.t << ": the throttle moved inside a period";
      ++compared;
    }
    period = p;
    in_period = f;
  }
  EXPECT_GT(reduced, 5) << "the limiter never acted: no test";
  EXPECT_GT(compared, 20);
}

// On the default run (unlimited largest slip 0.785, at the bank) a limiter with the target 0.6
// and the floor 0.6 keeps the largest slip lower, over the whole run and over the rows after the
// first bank contact, and still egresses (later: less drive).
TEST(SlipLimit, KeepsTheSlipLowerOnTheBank) {
  const auto max_row_slip_after_contact = [](const RunResult& r) {
    double m = 0.0;
    for (const HistoryRow& h : r.history)
      if (h.t >= r.first_contact_time)
        for (const AxleSample& a : h.axles) m = std::max(m, std::abs(a.slip));
    return m;
  };
  const RunResult free_run = run({});
  const RunResult limited = run({R"(/driver/slip_limit={"target": 0.6, "min_throttle": 0.6})"});
  ASSERT_EQ(free_run.outcome, Outcome::egressed);
  ASSERT_GT(free_run.max_slip, 0.6) << "the free run never exceeds the target: no test";
  ASSERT_GT(limited.first_contact_time, 0.0);
  EXPECT_LT(limited.max_slip, free_run.max_slip);
  EXPECT_LT(max_row_slip_after_contact(limited), max_row_slip_after_contact(free_run));
  EXPECT_EQ(limited.outcome, Outcome::egressed) << limited.reason;
  EXPECT_GT(limited.egress_time, free_run.egress_time);
}

}  // namespace
}  // namespace egress
