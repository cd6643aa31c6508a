// Physics of whole runs against closed forms, balances and convergence (docs/model-notes.md 4 and
// the engine issue's tests 3-8 and 11). Inputs are the bundled presets, changed with the
// same --set mechanism the programs use.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/bank.hpp"
#include "model/drivetrain.hpp"
#include "model/dynamics.hpp"
#include "model/rut.hpp"
#include "model/soil_wheel.hpp"
#include "sim/equilibrium.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

RunInputs load(const std::vector<std::string>& overrides) {
  return io::load_run(kStudies + "run.json", overrides);
}

// A long flat dry bed (the water far below it) of the given soil; the CG at x = -20 m.
std::vector<std::string> flat_dry(const std::string& soil) {
  return {"/bank/parametric/approach_length_m=60", "/bank/water_level_m=-5",
          "/bank/soil_zones/0/soil=" + kStudies + "soils/" + soil + ".json", "/initial/x_m=-30"};
}

// The state vector of a history row (the rows carry every state component).
std::vector<double> state_from_row(const HistoryRow& r, const StateLayout& L) {
  std::vector<double> y(L.size(), 0.0);
  y[StateLayout::u] = r.u;
  y[StateLayout::w] = r.w;
  y[StateLayout::q] = r.pitch_rate;
  y[StateLayout::qw] = r.wheel_speed;
  y[StateLayout::x] = r.x;
  y[StateLayout::z] = r.z;
  y[StateLayout::theta] = r.pitch;
  for (int i = 0; i < L.n_axles; ++i) y[L.zi(i)] = r.axles[i].suspension_z;  // zdot_i: 0
  return y;
}

// ---- Test 3: static equilibrium on firm flat ground ------------------------------------
TEST(Physics, StaticDeflectionIsAxleLoadOverSpringRate) {
  RunInputs in = load(flat_dry("firm_ground"));
  VehicleModel model(in);
  BankState bank(model.bank());
  std::vector<double> y(model.layout().size());
  y[StateLayout::x] = in.initial.x;
  DiscreteState rest;  // a wheel at rest: the whole rim loads, no shear (the static contact)
  rest.held_direction.assign(2, kRestDirection);
  const EquilibriumResult eq = settle(model, bank, rest, y);
  ASSERT_TRUE(eq.converged) << eq.message;

  // Lever rule for the sprung weight on two axles (pitch ~0 on flat ground).
  const Vehicle& v = in.vehicle;
  ASSERT_EQ(v.axles.size(), 2u);
  const double w_s = v.body_mass * in.numerics.gravity;
  const double xf = v.axles[0].x, xr = v.axles[1].x;
  const double load[2] = {w_s * (-xr) / (xf - xr), w_s * xf / (xf - xr)};
  const StateLayout& L = model.layout();
  double sinkage[2];
  std::vector<double> dy(y.size());
  Diagnostics diag;
  diag.axles.resize(2);
  model.derivatives(bank, rest, y.data(), dy.data(), &diag);
  for (int i = 0; i < 2; ++i) {
    const Suspension& s = v.axles[i].suspension;
    const double zi = y[L.zi(i)];
    ASSERT_GT(zi, s.bump_stop_position);
    ASSERT_LT(zi, s.rebound_stop_position);
    // Deflection from the spring's free position = load / rate. Tolerance: the pitch is
    // not exactly zero (cos(theta) and the soil's horizontal forces at the wheel centres
    // move the loads by well under 0.5 %).
    const double deflection = s.free_position - zi;
    EXPECT_NEAR(deflection, load[i] / s.spring_rate, 0.005 * load[i] / s.spring_rate)
        << "axle " << i;
    validation::record(
        "axle " + std::to_string(i + 1) + " static deflection [m]", "W_i / k_i (lever rule)",
        load[i] / s.spring_rate, deflection, "0.5 % relative",
        std::abs(deflection - load[i] / s.spring_rate) <= 0.005 * load[i] / s.spring_rate);
    sinkage[i] = diag.axles[i].soil.sinkage;
  }
  // Pitch as the CG position dictates: the wheel centres sit at ground + sinkage - r, and
  // z'_i = z'_cg - x_i sin(theta) + z_i cos(theta) for both; solve for theta.
  const double r = v.axles[0].wheel.radius;
  const double ground = model.bank().original_z(in.initial.x);
  const double zw[2] = {ground - r + sinkage[0], ground - r + sinkage[1]};
  // zw_f - zw_r = -(xf - xr) sin th + (z_f - z_r) cos th; small th: sin th ~ th, cos th ~ 1.
  const double th_expected = ((y[L.zi(0)] - y[L.zi(1)]) - (zw[0] - zw[1])) / (xf - xr);
  // Tolerance: the small-angle solution of the geometry, error ~ th^3 and the 1e-10 m solves.
  EXPECT_NEAR(y[StateLayout::theta], th_expected, 1e-5);
  validation::record("static pitch [rad]", "small-angle geometry of the wheel centres", th_expected,
                     y[StateLayout::theta], "1e-5 rad",
                     std::abs(y[StateLayout::theta] - th_expected) <= 1e-5);
}

// ---- Test 4: Bekker static sinkage of a rigid wheel ----------------------------------------
// A wheel at rest on flat soil under load W. Closed form (docs/reference-data.md):
//   z0 = [3 W / ((3 - n)(kc + b kphi) sqrt(D))]^(2 / (2n + 1)),
// and the report's parabolic stress over the whole (static) contact carries more load for the
// same sinkage: its sinkage is [(3 - n)/4]^(2/(2n+1)) times z0 in the small-angle limit.
double static_sinkage(const Soil& soil, double load, double r, double b) {
  Bank bank;
  bank.parametric = false;
  bank.points_x = {-2.0, -1.0, 1.0, 2.0};
  bank.points_elevation = {0.0, 0.0, 0.0, 0.0};
  bank.water_level = 10.0;  // z' = 10 everywhere
  bank.zones = {SoilZone{1e300, soil}};
  const BankModel profile(bank, 0.0005);
  const BankState state(profile);
  Wheel wheel;
  wheel.radius = r;
  wheel.width = b;
  GaussRule rule(24);
  SoilWheelSettings settings;
  // Bisection on the centre depth for the vertical force (upward = -fz) equal to the load.
  double lo = 10.0 - r, hi = 10.0 - r + 0.5 * r;
  for (int it = 0; it < 100; ++it) {
    const double zc = 0.5 * (lo + hi);
    const WheelSoil s =
        soil_wheel(profile, state, wheel, {.z = zc, .direction = kRestDirection}, rule, settings);
    if (-s.fz < load)
      lo = zc;
    else
      hi = zc;
  }
  return 0.5 * (lo + hi) - (10.0 - r);
}

TEST(Physics, RigidWheelStaticSinkageMatchesBekkerForThreeSoils) {
  const double r = 0.3747, b = 0.178, d = 2 * r;
  for (const char* name : {"dry_sand", "sandy_loam_lll_15", "clayey_soil_thailand_38"}) {
    const RunInputs in = load({"/bank/soil_zones/0/soil=" + kStudies + "soils/" + name + ".json"});
    const Soil& soil = in.bank.zones[0].soil;
    // A light load keeps the contact angle small (z0 / D ~ 1 %), where the closed form holds.
    const double load = 1000.0;
    const double z0 = std::pow(3 * load / ((3 - soil.n) * (soil.kc + b * soil.kphi) * std::sqrt(d)),
                               2.0 / (2 * soil.n + 1));
    const double factor = std::pow((3 - soil.n) / 4.0, 2.0 / (2 * soil.n + 1));
    const double z = static_sinkage(soil, load, r, b);
    // Tolerance 5 %: the closed form's small-angle approximations (sin, cos of the contact
    // angle; the chord depth vs the arc) err by O(z0 / r), here 1-3 %.
    EXPECT_NEAR(z / (factor * z0), 1.0, 0.05)
        << name << " n=" << soil.n << " z=" << z << " z0=" << z0;
    validation::record(std::string(name) + " sinkage [m], W = 1000 N",
                       "Bekker z0 x ((3 - n)/4)^(2/(2n+1))", factor * z0, z, "5 % relative",
                       std::abs(z / (factor * z0) - 1.0) <= 0.05);
  }
}

// ---- Test 5: submerged spinning wheels on frictionless soil (Table 1) -----------------------
TEST(Physics, SubmergedWheelSpeedBalancesEngineTorqueAgainstSpinDrag) {
  // Deep water, frictionless soil, vehicle on the bed, one fixed gear, start at rest.
  const double table1_rpm[4] = {208, 232, 232, 174};  // report Table 1, "4 wheel" rows
  for (int gear = 1; gear <= 4; ++gear) {
    std::vector<std::string> o = flat_dry("frictionless");
    o.push_back("/bank/water_level_m=3");          // later --set wins: 4 m of water over the bed
    o.push_back("/vehicle/fording_depth_m=1000");  // the wheels' balance, not the engine's limit
    const std::string g = std::to_string(gear);
    o.insert(o.end(), {"/driver/lowest_gear=" + g, "/driver/highest_gear=" + g,
                       "/driver/start_gear=" + g, "/initial/speed_m_s=0",
                       "/simulation/time_limit_s=6", "/outcome={\"stuck_window_s\": 100}"});
    const RunInputs in = load(o);
    const RunResult res = simulate(in);
    ASSERT_FALSE(res.history.empty());
    const HistoryRow& last = res.history.back();
    const double q = last.wheel_speed;
    int wheels = 0;
    for (const Axle& a : in.vehicle.axles) wheels += a.wheel.count;
    const Wheel& w = in.vehicle.axles[0].wheel;
    const double drag = wheels * w.spin_drag_coefficient * std::pow(q, w.spin_drag_exponent);
    const double torque = wheel_torque(in.vehicle.drivetrain, gear, q);
    // 0.5 % (issue): after 6 s the spin-up has settled (in gear 1, the slowest, the wheel speed
    // changes by 3e-5 relative over the last 0.4 s, its error shrinking ~3x per 0.4 s).
    EXPECT_NEAR(torque / drag, 1.0, 0.005) << "gear " << gear;
    validation::record("gear " + g + " wheel torque / spin drag [-]",
                       "steady spin: T_w = n a q^b (eq. 22, 24)", 1.0, torque / drag,
                       "0.5 % relative", std::abs(torque / drag - 1.0) <= 0.005);
    const double rpm = q * 60.0 / (2 * std::numbers::pi);
    // Table 1 is measured data through which eq. 22 is a regression with ~40 % scatter
    // (docs/reference-data.md): agreement within that scatter.
    EXPECT_NEAR(rpm / table1_rpm[gear - 1], 1.0, 0.4) << "gear " << gear << ": " << rpm << " rpm";
    validation::record("gear " + g + " submerged wheel speed [rpm]",
                       "report Table 1 (measured, 4 wheels)", table1_rpm[gear - 1], rpm,
                       "40 % (scatter of the drag fit)",
                       std::abs(rpm / table1_rpm[gear - 1] - 1.0) <= 0.4);
    RecordProperty("gear" + g + "_wheel_rpm", std::to_string(rpm));
  }
}

// ---- Test 6: driving off on flat soil ------------------------------------------------------
// The M151 driving off from rest in first gear on flat Michigan sandy loam, for 1.5 s.
RunInputs driving_off_inputs() {
  std::vector<std::string> o = flat_dry("sandy_loam_michigan_23");
  o.insert(o.end(),
           {"/initial/speed_m_s=0", "/simulation/time_limit_s=1.5", "/driver/highest_gear=1"});
  return load(o);
}

TEST(Physics, DrivingOffSquatsNoseUpWithPositiveBoundedSlip) {
  const RunInputs in = driving_off_inputs();
  const RunResult res = simulate(in);
  ASSERT_GE(res.history.size(), 20u);
  const HistoryRow& first = res.history.front();
  bool squat = false;
  for (const HistoryRow& row : res.history) {
    if (row.t < 0.1) continue;
    EXPECT_GT(row.u, 0.0) << "t=" << row.t;
    for (const AxleSample& a : row.axles) {
      EXPECT_GT(a.slip, 0.0) << "t=" << row.t;  // driven wheel: rim faster than ground
      EXPECT_LE(a.slip, 1.0) << "t=" << row.t;
      EXPECT_GT(a.thrust, 0.0) << "t=" << row.t;  // shear drives the vehicle forward
    }
    squat |= row.pitch > first.pitch + 1e-3;  // > 0.06 deg nose up from rest
  }
  EXPECT_TRUE(squat);
  // Soil shear resists the driven wheel: T_tau > 0 opposes forward spin (eq. 47).
  VehicleModel model(in);
  const BankState bank(model.bank());
  const HistoryRow& r = res.history[res.history.size() / 2];
  std::vector<double> y = state_from_row(r, model.layout());
  DiscreteState d;
  d.gear = 1;
  d.held_direction.assign(2, 0.0);
  Diagnostics diag;
  diag.axles.resize(2);
  std::vector<double> dy(y.size());
  model.derivatives(bank, d, y.data(), dy.data(), &diag);
  for (int i = 0; i < 2; ++i) EXPECT_GT(diag.axles[i].soil.shear_moment, 0.0);
}

// The stages of an evaluation agree with each other on a driven state on loam (mid-run of the
// driving-off case): derivatives' diagnostics are diagnostics(), bit for bit; its surge, pitch
// and spin rates are accelerations(gather(...)) of the same loads; static_residuals are the loads
// without the drive torque; and the drive torque enters the pitch balance once, nose up (eq. 46's
// +T_w), and nothing else (the same soil forces: the axles' net forces and the surge are
// unchanged, to round-off of the sums: 1e-9 of the weight).
TEST(Physics, EvaluationStagesAgree) {
  const RunInputs in = driving_off_inputs();
  const RunResult res = simulate(in);
  ASSERT_GE(res.history.size(), 20u);
  VehicleModel model(in);
  const BankState bank(model.bank());
  const StateLayout& L = model.layout();
  const std::vector<double> y = state_from_row(res.history[res.history.size() / 2], L);
  DiscreteState d;
  d.gear = 1;
  d.held_direction.assign(L.n_axles, 0.0);
  Diagnostics from_rates, alone;
  from_rates.axles.resize(L.n_axles);
  alone.axles.resize(L.n_axles);
  std::vector<double> dy(y.size());
  model.derivatives(bank, d, y.data(), dy.data(), &from_rates);
  model.diagnostics(bank, d, y.data(), alone);
  EXPECT_EQ(from_rates.free_surge_acceleration, alone.free_surge_acceleration);
  EXPECT_EQ(from_rates.wheel_torque, alone.wheel_torque);
  for (int i = 0; i < L.n_axles; ++i) {
    EXPECT_EQ(from_rates.axles[i].soil.fx, alone.axles[i].soil.fx);
    EXPECT_EQ(from_rates.axles[i].soil.fz, alone.axles[i].soil.fz);
  }
  std::vector<double> net_drive(L.n_axles), net_static(L.n_axles);
  const Loads drive = model.gather(bank, d, y.data(), true, net_drive.data(), nullptr);
  const Loads still = model.gather(bank, d, y.data(), false, net_static.data(), nullptr);
  const Accelerations a = model.accelerations(drive, y.data(), d.gear);
  EXPECT_EQ(dy[StateLayout::u], a.udot);
  EXPECT_EQ(dy[StateLayout::q], a.qdot);
  EXPECT_EQ(dy[StateLayout::qw], a.qw_dot);
  std::vector<double> residual(2 + L.n_axles);
  model.static_residuals(bank, d, y.data(), residual.data());
  EXPECT_EQ(residual[0], still.heave);
  EXPECT_EQ(residual[1], still.pitch);
  for (int i = 0; i < L.n_axles; ++i) EXPECT_EQ(residual[2 + i], net_static[i]);
  ASSERT_GT(drive.wheel_torque, 100.0);  // first gear, driving off: a real torque
  EXPECT_EQ(still.wheel_torque, 0.0);
  const double weight = (in.vehicle.body_mass + in.vehicle.axles[0].unsprung_mass +
                         in.vehicle.axles[1].unsprung_mass) *
                        in.numerics.gravity;
  EXPECT_NEAR(drive.pitch - still.pitch, drive.wheel_torque, 1e-9 * weight);
  EXPECT_EQ(drive.surge, still.surge);
  EXPECT_EQ(drive.heave, still.heave);
  for (int i = 0; i < L.n_axles; ++i) EXPECT_EQ(net_drive[i], net_static[i]);
}

// ---- Test 7: frictional soil, c = 0: no ramp steeper than phi --------------------------------
// Energy: starting at 0.3 m/s the vehicle's kinetic energy lifts it by v^2 / 2g = 5 mm, far
// below the 1.5 m bank: momentum cannot carry it up; only traction can, and with c = 0 the
// Mohr-Coulomb limit is tan(slope) <= tan(phi) (docs/reference-data.md), minus compaction
// resistance.
TEST(Physics, CohesionlessSoilNeverClimbsSteeperThanPhi) {
  auto run = [&](double slope_deg) {
    std::vector<std::string> o = {"/bank/soil_zones/0/soil=" + kStudies + "soils/firm_ground.json",
                                  "/bank/soil_zones/0/soil/cohesion_Pa=0",
                                  "/bank/soil_zones/0/soil/friction_angle_deg=25",
                                  "/bank/parametric/slope_deg=" + std::to_string(slope_deg),
                                  "/initial/speed_m_s=0.3",
                                  "/simulation/time_limit_s=40"};
    return simulate(load(o), SimulateOptions{false, false});
  };
  for (double steep : {27.0, 32.0}) {
    const RunResult r = run(steep);
    EXPECT_NE(r.outcome, Outcome::egressed) << steep << " deg: " << r.reason;
  }
  const RunResult gentle = run(12.0);
  EXPECT_EQ(gentle.outcome, Outcome::egressed) << gentle.reason;
}

// ---- Test 8: integrator tolerance convergence of the default run ----------------------------
TEST(Physics, DefaultRunEgressTimeConvergesWithTolerance) {
  const RunResult base = simulate(load({}), SimulateOptions{false, false});
  ASSERT_EQ(base.outcome, Outcome::egressed) << base.reason;
  // 100x tighter than the defaults (rel_tol 1e-4, abs_tol 1e-6).
  const RunInputs tight_in = load({"/simulation/rel_tol=1e-6", "/simulation/abs_tol=1e-8"});
  const RunResult tight = simulate(tight_in, SimulateOptions{false, false});
  ASSERT_EQ(tight.outcome, Outcome::egressed) << tight.reason;
  // 0.5 % (issue): the default tolerance is converged to this.
  EXPECT_NEAR(base.egress_time / tight.egress_time, 1.0, 0.005);
  validation::record("default run egress time [s]", "same run at 100x tighter rel_tol and abs_tol",
                     tight.egress_time, base.egress_time, "0.5 % relative",
                     std::abs(base.egress_time / tight.egress_time - 1.0) <= 0.005);
  RecordProperty("egress_time_default", std::to_string(base.egress_time));
  RecordProperty("egress_time_tight", std::to_string(tight.egress_time));
}

// ---- Test 11: contact and rut numerics ---------------------------------------------------------
TEST(Physics, DefaultRunEgressTimeConvergesWithBankGrid) {
  double t[3];
  const double grids[3] = {0.02, 0.01, 0.005};
  for (int k = 0; k < 3; ++k) {
    const RunResult r =
        simulate(load({"/simulation/bank_grid_spacing_m=" + std::to_string(grids[k])}),
                 SimulateOptions{false, false});
    ASSERT_EQ(r.outcome, Outcome::egressed) << grids[k] << ": " << r.reason;
    t[k] = r.egress_time;
  }
  // Within 1 % between the two finest grids (issue), and refining helps or is already flat.
  EXPECT_NEAR(t[1] / t[2], 1.0, 0.01) << t[0] << " " << t[1] << " " << t[2];
  validation::record("default run egress time [s], 1 cm grid", "same run on a 5 mm bank grid", t[2],
                     t[1], "1 % relative", std::abs(t[1] / t[2] - 1.0) <= 0.01);
}

TEST(Physics, RuttingAfterAStepDoesNotChangeTheForces) {
  // Drive for a while, then at several accepted states compare the derivative before and
  // after the rut update: soil is rutted only outside the loading arc, where it carries no load.
  const RunInputs in = load({"/simulation/time_limit_s=3"});
  const RunResult res = simulate(in);
  VehicleModel model(in);
  BankState bank(model.bank());
  const StateLayout& L = model.layout();
  DiscreteState d;
  d.held_direction.assign(2, 0.0);
  Diagnostics diag;
  diag.axles.resize(2);
  int compared = 0;
  for (std::size_t k = 2; k < res.history.size(); k += 5) {
    const HistoryRow& r = res.history[k];
    std::vector<double> y = state_from_row(r, L), before(L.size()), after(L.size());
    d.gear = r.gear;
    model.derivatives(bank, d, y.data(), before.data(), &diag);
    bool changed = false;
    for (int i = 0; i < 2; ++i) {
      const double r = in.vehicle.axles[i].wheel.radius;
      sweep_rim(model.bank(), bank, r, diag.axles[i].x, diag.axles[i].z);
      changed |= rut_bank(model.bank(), bank, r, diag.axles[i].x, diag.axles[i].direction, 0.0);
    }
    model.derivatives(bank, d, y.data(), after.data(), nullptr);
    if (!changed) continue;
    ++compared;
    for (int i = 0; i < L.size(); ++i)  // round-off of the run-end search: 1e-9 relative
      EXPECT_NEAR(after[i], before[i], 1e-9 * (1.0 + std::abs(before[i])))
          << "t=" << r.t << " i=" << i;
  }
  EXPECT_GT(compared, 5);
}

// ---- Test 9 (in process): determinism -------------------------------------------------------
TEST(Physics, SameInputsGiveTheSameBits) {
  const RunInputs in = load({"/simulation/time_limit_s=3"});
  const RunResult a = simulate(in), b = simulate(in);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    EXPECT_EQ(a.history[k].x, b.history[k].x);
    EXPECT_EQ(a.history[k].wheel_speed, b.history[k].wheel_speed);
  }
  EXPECT_EQ(a.bank.current, b.bank.current);
  EXPECT_EQ(a.steps, b.steps);
}

}  // namespace
}  // namespace egress

namespace egress {
namespace {

// ---- Body-bank interference (MODEL-NOTES 2.9) ------------------------------------------------
// The M151 preset's static approach angle is 49 deg (the ramp line tangent to the front tyre
// through the belly box's front lower corner, 0.6 m ahead of the axle and 0.495 m up). A 60 deg
// ramp must meet the body before the wheels climb it. Driving into the toe compresses the front
// suspension and dips the nose (42 deg already touches by 2 cm), so the clear case is 30 deg.
TEST(Physics, RampSteeperThanTheApproachAngleHighCentresTheBody) {
  const RunResult steep =
      simulate(load({"/bank/parametric/slope_deg=60", "/bank/parametric/crest_radius_m=0"}),
               SimulateOptions{false, false});
  EXPECT_EQ(steep.outcome, Outcome::high_centred) << steep.reason;
  const RunResult gentle =
      simulate(load({"/bank/parametric/slope_deg=30", "/bank/parametric/crest_radius_m=0"}),
               SimulateOptions{false, false});
  EXPECT_NE(gentle.outcome, Outcome::high_centred) << gentle.reason;
}

}  // namespace
}  // namespace egress
