// A vehicle that floats starts afloat (issue 22, point 3; MODEL-NOTES 2.24, 2.27): the settled
// start of a floating box is Archimedes' draft and trim; the M151 under deep water starts on
// its wheels and runs; a start with no balance at all is a numerical_failure that names the
// residual; the summary's bounds include the t = 0 row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/model/params.hpp"
#include "egress/sim/simulate.hpp"
#include "model/dynamics.hpp"
#include "model/vehicle_sheet.hpp"
#include "sim/equilibrium.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

constexpr double kLength = 4.0, kWidth = 2.0, kHeight = 1.0;
constexpr double kDraft = 0.4;      // mean draft the mass is chosen for, along the box's normal [m]
constexpr double kUnsprung = 1e-3;  // per axle [kg]: the hanging axles' moment, 2 m_u g z sin
                                    // theta ~ 2e-3 N m, is 1e-8 of the buoyancy's righting moment

// One wall-sided box 4 m x 2 m x 1 m whose centre is `ahead` (m) ahead of the CG, at the CG's
// height; the whole mass M = rho L B d. Two tiny axles 1 m above the CG, their wheels (0.05 m)
// clear of the water; the bed 20 m down, the ramp far ahead. Settled at the start (settle).
RunInputs floating_box(double ahead) {
  RunInputs in;
  in.name = "floating box";
  const double rho = in.numerics.water_density;
  const double total_mass = rho * kLength * kWidth * kDraft;  // Archimedes: M = rho L B d

  Vehicle& v = in.vehicle;
  v.name = "box";
  v.body_mass = total_mass - 2 * kUnsprung;
  v.body_pitch_inertia = v.body_mass * (kLength * kLength + kHeight * kHeight) / 12.0;
  BodyBox box;
  box.x_front = ahead + 0.5 * kLength;
  box.x_rear = ahead - 0.5 * kLength;
  box.z_top = -0.5 * kHeight;
  box.z_bottom = 0.5 * kHeight;
  box.width = kWidth;
  v.boxes = {box};
  const double g = in.numerics.gravity;
  for (double x : {1.5, -1.5}) {
    Axle a;
    a.x = x;
    a.unsprung_mass = kUnsprung;
    a.wheel.count = 2;
    a.wheel.radius = 0.05;
    a.wheel.width = 0.05;
    a.wheel.rim_radius = 0.03;
    a.wheel.spin_inertia = 1.0;
    Suspension& s = a.suspension;
    s.spring_rate = 1.0e6;
    s.bump_stop_rate = s.rebound_stop_rate = s.spring_rate;
    s.free_position = -1.0;
    s.bump_stop_position = s.free_position - 0.1;
    s.rebound_stop_position = s.free_position + 0.1 + kUnsprung * g / s.spring_rate;
    s.damping_compression = s.damping_rebound = 2.0 * std::sqrt(s.spring_rate * kUnsprung);
    v.axles.push_back(a);
  }
  v.drivetrain.map_speed = {0.0, 300.0};  // an engine that gives no torque, one gear
  v.drivetrain.map_torque = {0.0, 0.0};
  v.drivetrain.governor_band = 20.0;
  v.drivetrain.gear_ratios = {1.0};
  v.drivetrain.final_drive_ratio = 5.0;

  Bank& b = in.bank;
  b.name = "deep";
  b.parametric = true;
  b.shape.bed_depth = 20.0;
  b.shape.slope = 0.35;
  b.shape.bank_height = 1.5;
  b.shape.top_length = 10.0;
  b.shape.approach_length = 200.0;
  b.zones.resize(1);
  Soil& soil = b.zones[0].soil;
  soil.name = "any";
  soil.n = 1.0;
  soil.kc = 1.0e4;
  soil.kphi = 1.0e6;
  soil.cohesion = 1000.0;
  soil.friction_angle = 0.5;
  soil.shear_modulus_k = 0.025;

  Driver& d = in.driver;
  d.name = "idle";
  d.lowest_gear = d.highest_gear = d.start_gear = 1;
  d.set_shift_speeds(250.0, 100.0);

  in.initial.x = -150.0;
  in.initial.speed = 0.0;
  in.initial.settle = true;
  in.numerics.time_limit = 0.5;
  in.numerics.bank_grid_spacing = 0.05;
  in.outcome.stuck_window = 100.0;
  return in;
}

// The settled pose of a run's start, as simulate finds it.
struct Settled {
  explicit Settled(const RunInputs& in) : model(in), bank(model.bank()) {
    disc.gear = in.driver.start_gear;
    disc.held_direction.assign(model.layout().n_axles, 0.0);
    y.assign(model.layout().size(), 0.0);
    y[StateLayout::x] = in.initial.x;
    y[StateLayout::u] = in.initial.speed;
    y[StateLayout::qw] = in.initial.speed / in.vehicle.axles[0].wheel.radius;
    eq = settle(model, bank, disc, y);
  }
  VehicleModel model;
  BankState bank;
  DiscreteState disc;
  std::vector<double> y;
  EquilibriumResult eq;
};

// The wall-sided formula for a box trimmed by theta with both ends in the water: the submerged
// side view is a trapezoid of heights h_f = d - delta and h_r = d + delta (along the box's
// normal) at its ends, tan theta = 2 delta / L (nose up: the rear deeper), its area L d whatever
// the trim, its centroid L delta / (6 d) behind the box's centre and (3 d^2 + delta^2) / (6 d)
// above its bottom. The balance (eqs. 28-38 and 45: the buoyancy's line through the CG,
// z_c sin theta + x_c cos theta = 0 about the CG, z down) gives the box-centre offset ahead of
// the CG for which the trim delta is the equilibrium:
//   a = L delta / (6 d) - (z_b - (3 d^2 + delta^2) / (6 d)) 2 delta / L,
// z_b = H / 2 the bottom below the CG.
double offset_for_trim(double delta) {
  const double d = kDraft, zb = 0.5 * kHeight;
  return kLength * delta / (6.0 * d) -
         (zb - (3.0 * d * d + delta * delta) / (6.0 * d)) * 2.0 * delta / kLength;
}

// Tolerances: the settle accepts 1e-6 of the weight (31.4 kN) in heave and of weight x span
// (1.5 m) in pitch; against the heave stiffness rho g L B = 78.5 kN/m and the pitch stiffness
// W GM_L (GM_L = L^2 / (12 d) - (H/2 - d/2) = 3.13 m: ~1e5 N m/rad) that is 4e-7 m and 5e-7 rad
// (Newton goes on to 1e-10 of the weight). 1e-6 m and 1e-6 rad: a draft wrong by the axles'
// 2 g (6e-8 m) passes, one wrong by 0.01 % of the mass (4e-5 m) fails.
TEST(FloatingStart, LevelBoxFloatsAtTheArchimedesDraft) {
  const RunInputs in = floating_box(0.0);
  Settled s(in);
  ASSERT_TRUE(s.eq.converged) << s.eq.message;
  const double draft = s.y[StateLayout::z] + 0.5 * kHeight;  // depth of the level box's bottom
  const double expected = (in.vehicle.body_mass + 2 * kUnsprung) /
                          (in.numerics.water_density * kLength * kWidth);  // m / (rho L B)
  EXPECT_NEAR(draft, expected, 1e-6);
  EXPECT_NEAR(s.y[StateLayout::theta], 0.0, 1e-6);
  validation::record("floating start: level box draft [m]", "Archimedes: M / (rho L B)", expected,
                     draft, "1e-6 m", std::abs(draft - expected) <= 1e-6);
  // And the run goes on from it, afloat: nothing touches, the wheels spin in the air.
  const RunResult r = simulate(in);
  EXPECT_EQ(r.outcome, Outcome::timeout) << r.reason;
  EXPECT_NEAR(r.end_time, in.numerics.time_limit, 1e-9);
}

TEST(FloatingStart, TrimmedBoxFloatsAtTheWallSidedTrim) {
  const double delta = 0.1;  // half the difference of the end drafts: 2.86 deg nose up
  const RunInputs in = floating_box(offset_for_trim(delta));
  Settled s(in);
  ASSERT_TRUE(s.eq.converged) << s.eq.message;
  const double th = s.y[StateLayout::theta], expected_th = std::atan(2.0 * delta / kLength);
  // The box bottom's midpoint (x = a, z = H / 2 in the vehicle frame) is d along the normal
  // below the waterline: d cos theta below it (eq. 29).
  const double a = offset_for_trim(delta);
  const double mid_depth =
      s.y[StateLayout::z] - a * std::sin(th) + 0.5 * kHeight * std::cos(th);  // eq. 29
  EXPECT_NEAR(th, expected_th, 1e-6);
  EXPECT_NEAR(mid_depth, kDraft * std::cos(expected_th), 1e-6);
  validation::record("floating start: trimmed box pitch [rad]",
                     "wall-sided box: tan theta = 2 delta / L, CG on the buoyancy's line",
                     expected_th, th, "1e-6 rad", std::abs(th - expected_th) <= 1e-6);
  validation::record("floating start: trimmed box mean draft [m]",
                     "Archimedes: d cos theta, d = M / (rho L B)", kDraft * std::cos(expected_th),
                     mid_depth, "1e-6 m",
                     std::abs(mid_depth - kDraft * std::cos(expected_th)) <= 1e-6);
}

// No balance anywhere in reach: the box's CG at its rear face. The buoyancy's centroid stays
// ahead of the CG at every trim short of vertical, so the pitch moment turns it nose up all
// the way to the capsize limit (60 deg) with nothing to touch 20 m above the bed: no start.
// The outcome says so, with the residual, and is not a body contact.
TEST(FloatingStart, NoEquilibriumIsANumericalFailureWithItsResidual) {
  const RunInputs in = floating_box(0.5 * kLength);
  Settled s(in);
  EXPECT_FALSE(s.eq.converged);
  EXPECT_FALSE(s.eq.tipped);
  const RunResult r = simulate(in);
  EXPECT_EQ(r.outcome, Outcome::numerical_failure) << r.reason;
  EXPECT_EQ(r.reason.rfind("no static equilibrium at the start (residual ", 0), 0u) << r.reason;
  EXPECT_NE(r.reason.find("capsize pitch limit"), std::string::npos) << r.reason;
  EXPECT_EQ(r.end_time, 0.0);
}

// The M151 under 1.79 m of water on the flat bed (run 49 of studies/sensitivity_indicator.json:
// slope 25.7 deg, a softer loam). Its boxes and tyres displace 74 % of its mass fully submerged
// (studies/vehicles/m151.json), so it does not float: it rests on the bed on both axles with
// the buoyancy carrying most of the weight. Newton found the other balance, 12 deg nose down on
// the front wheels with the tail afloat, which is unstable (the tub's buoyancy turns it further
// nose down the more it pitches) and was not within 1e-6 of the weight: the run ended at t = 0
// as high_centred with no body touching. Now it starts on both axles, near level, and drives.
TEST(FloatingStart, DeepWaterStartStandsOnItsWheelsAndRuns) {
  const RunInputs in = io::load_run(
      kStudies + "run.json", {"/bank/parametric/slope_deg=25.73500457080081",
                              "/bank/soil_zones/0/soil/kphi_N_per_m_n2=569933.6332622957",
                              "/bank/soil_zones/0/soil/cohesion_Pa=7506.165944334456",
                              "/bank/soil_zones/0/soil/friction_angle_deg=32.964004193614095",
                              "/bank/water_level_m=0.7946703564375639",
                              // 1.79 m of water: past the M151's fording depth (1.52 m), which
                              // would end the run at t = 0; the start's physics is tested here.
                              "/vehicle/fording_depth_m=1000"});
  const RunResult r = simulate(in);
  EXPECT_NE(r.outcome, Outcome::high_centred) << r.reason;
  EXPECT_NE(r.outcome, Outcome::numerical_failure) << r.reason;
  EXPECT_GT(r.end_time, 1.0) << r.reason;
  EXPECT_GT(r.final_x - in.initial.x, 1.0) << r.reason;
  ASSERT_FALSE(r.history.empty());
  const HistoryRow& h = r.history.front();
  EXPECT_LT(std::abs(h.pitch), 3.0 * M_PI / 180.0);  // near level (seen: -1.34 deg)
  for (const AxleSample& a : h.axles) EXPECT_GT(a.normal_force, 0.0) << "both axles on the bed";
}

// The amphibian over a 5 m deep stream floats clear of the bed (float depth 0.77 m): it starts
// afloat, the wheels spinning in the water, and drifts on at its entry speed.
TEST(FloatingStart, AfloatStartDriftsOn) {
  const RunInputs in = io::load_run(
      kStudies + "amphibian_run.json",
      {"/bank/parametric/bed_depth_m=5", "/simulation/time_limit_s=3", "/initial/x_m=-30"});
  const RunResult r = simulate(in);
  EXPECT_EQ(r.outcome, Outcome::timeout) << r.reason;
  ASSERT_FALSE(r.history.empty());
  for (const AxleSample& a : r.history.front().axles) EXPECT_EQ(a.normal_force, 0.0);
  EXPECT_GT(r.final_x - in.initial.x, 1.0);
  EXPECT_GT(r.history.back().wheel_speed, 0.0);
}

// The summary's pitch, slip and sinkage bounds include the t = 0 row: for a run that ends at
// t = 0 they are that row's (the M151 sunk to its belly on a very soft soil: test
// Engine.BelliedStartIsHighCentred), and for any run they bound it (the default run).
TEST(FloatingStart, SummaryBoundsIncludeTheStartRow) {
  auto check = [](const RunResult& r, bool only_row) {
    ASSERT_FALSE(r.history.empty());
    const HistoryRow& h = r.history.front();
    double slip = 0.0, sink = 0.0;
    for (const AxleSample& a : h.axles) {
      if (a.normal_force <= 0.0) continue;
      slip = std::max(slip, std::abs(a.slip));
      sink = std::max(sink, a.sinkage);
    }
    EXPECT_GE(r.max_pitch, h.pitch);
    EXPECT_LE(r.min_pitch, h.pitch);
    EXPECT_GE(r.max_slip, slip);
    EXPECT_GE(r.max_sinkage, sink);
    if (only_row) {
      EXPECT_EQ(r.max_pitch, h.pitch);
      EXPECT_EQ(r.min_pitch, h.pitch);
      EXPECT_GT(r.max_sinkage, 0.0);
      EXPECT_NEAR(r.max_sinkage, sink, 1e-12);
      EXPECT_NEAR(r.max_slip, slip, 1e-12);
    }
  };
  const RunResult bellied =
      simulate(io::load_run(kStudies + "run.json", {"/bank/soil_zones/0/soil/kphi_N_per_m_n2=5000",
                                                    "/bank/soil_zones/0/soil/kc_N_per_m_n1=10"}));
  ASSERT_EQ(bellied.end_time, 0.0) << bellied.reason;
  check(bellied, true);
  check(simulate(io::load_run(kStudies + "run.json", {})), false);
}

// --check's float warning: the amphibian over its 1 m stream (float depth 0.77 m) is warned, the
// M151 default run (it never floats) and the M151 under 2.8 m of water (likewise) are not.
TEST(FloatingStart, SheetWarnsWhenTheStartIsAfloat) {
  auto floats_warned = [](const RunInputs& in) {
    const VehicleSheet s = vehicle_sheet(in);
    for (const PlausibilityWarning& w : plausibility_warnings(in, s))
      if (w.text.find("floats at the start") != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(floats_warned(io::load_run(kStudies + "amphibian_run.json", {})));
  EXPECT_FALSE(floats_warned(io::load_run(kStudies + "run.json", {})));
  EXPECT_FALSE(floats_warned(io::load_run(kStudies + "run.json", {"/bank/water_level_m=1.79"})));
}

}  // namespace
}  // namespace egress
