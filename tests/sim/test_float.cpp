// A level box floats at its Archimedes draft in a free run (MODEL-NOTES 4, issue test 1).
//
// One wall-sided box 4 m x 2 m x 1 m, the whole vehicle's mass chosen for a draft of 0.4 m,
// released at rest with a draft of 0.3 m. The wheels sit high above the water and the bank
// is 20 m down, so only gravity and the body's buoyancy act; there is no damping in water,
// so the box heaves about the Archimedes draft d = M / (rho A_wp) with the undamped period of
// a wall-sided body, T = 2 pi sqrt(M / (rho g A_wp)), M the whole mass (body and axles).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "egress/model/params.hpp"
#include "egress/sim/result.hpp"
#include "egress/sim/simulate.hpp"

namespace egress {
namespace {

constexpr double kLength = 4.0, kWidth = 2.0, kHeight = 1.0;
constexpr double kDraft = 0.4;       // Archimedes draft the mass is chosen for [m]
constexpr double kStartDraft = 0.3;  // released here, at rest [m]
constexpr double kUnsprung = 5.0;    // per axle [kg]
constexpr int kAxles = 2;

// The box is centred on the CG (z_top = -h/2, z_bottom = +h/2), so the draft of the level box
// (depth of its bottom) is z'_CG + h/2.
double draft_of(double z_cg) { return z_cg + 0.5 * kHeight; }

RunInputs floating_box() {
  RunInputs in;
  in.name = "floating box";
  const double rho = in.numerics.water_density;
  const double total_mass = rho * kLength * kWidth * kDraft;  // Archimedes: M = rho A_wp d

  Vehicle& v = in.vehicle;
  v.name = "box";
  v.body_mass = total_mass - kAxles * kUnsprung;
  v.body_pitch_inertia = v.body_mass * (kLength * kLength + kHeight * kHeight) / 12.0;
  BodyBox box;
  box.x_front = 0.5 * kLength;
  box.x_rear = -0.5 * kLength;
  box.z_top = -0.5 * kHeight;
  box.z_bottom = 0.5 * kHeight;
  box.width = kWidth;
  v.boxes = {box};

  // Two symmetric axles whose wheel centres hang 1 m ABOVE the CG (z = -1, z down): the wheel
  // bottoms stay at least 0.7 m above the water for drafts up to 0.5 m, so no wheel buoyancy,
  // spin drag or soil force ever acts.
  const double g = in.numerics.gravity;
  for (double x : {1.5, -1.5}) {
    Axle a;
    a.x = x;
    a.unsprung_mass = kUnsprung;
    a.wheel.count = 2;
    a.wheel.radius = 0.3;
    a.wheel.width = 0.2;
    a.wheel.rim_radius = 0.2;
    a.wheel.spin_inertia = 1.0;
    Suspension& s = a.suspension;
    // A linear spring (the stop rates equal k) stiff enough that the axle mode,
    // sqrt(k / m_u) = 447 rad/s, is far above the heave (4.95 rad/s); critically damped.
    s.spring_rate = 1.0e6;
    s.bump_stop_rate = s.spring_rate;
    s.rebound_stop_rate = s.spring_rate;
    // The axle hanging in air rests where the spring carries its weight, z_R + m_u g / k. The
    // run starts the axle at the static deflection under the body's weight clamped to the
    // stops; placing the bump stop exactly at the hanging position makes it start at rest there.
    s.free_position = -1.0;
    s.bump_stop_position = s.free_position + kUnsprung * g / s.spring_rate;
    s.rebound_stop_position = s.free_position + 0.2;
    s.damping_compression = 2.0 * std::sqrt(s.spring_rate * kUnsprung);
    s.damping_rebound = s.damping_compression;
    v.axles.push_back(a);
  }
  // An engine that gives no torque, one gear.
  v.drivetrain.map_speed = {0.0, 300.0};
  v.drivetrain.map_torque = {0.0, 0.0};
  v.drivetrain.governor_band = 20.0;
  v.drivetrain.gear_ratios = {1.0};
  v.drivetrain.final_drive_ratio = 5.0;

  // A deep, long stream: bed 20 m down, the ramp toe more than 100 m ahead.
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
  in.initial.settle = false;
  in.initial.z_cg = kStartDraft - 0.5 * kHeight;
  in.initial.pitch = 0.0;

  in.numerics.time_limit = 6.0;
  in.numerics.output_interval = 0.001;
  in.numerics.rel_tol = 1e-9;
  in.numerics.abs_tol = 1e-11;
  in.numerics.bank_grid_spacing = 0.05;

  // Standing still is the point of this run: no stuck or slide-back verdict before the end.
  in.outcome.stuck_window = 100.0;
  return in;
}

TEST(FloatingBox, HeavesAboutTheArchimedesDraft) {
  const RunInputs in = floating_box();
  const RunResult res = simulate(in);
  ASSERT_EQ(res.outcome, Outcome::timeout) << res.reason;
  ASSERT_GT(res.history.size(), 1000u);

  const double rho_g = in.numerics.water_density * in.numerics.gravity;
  const double mass = in.vehicle.body_mass + kAxles * kUnsprung;
  const double waterplane = kLength * kWidth;
  const double period = 2.0 * std::numbers::pi * std::sqrt(mass / (rho_g * waterplane));

  // Upward crossings of the Archimedes draft, by linear interpolation between rows.
  std::vector<double> t, d;
  for (const HistoryRow& r : res.history) {
    t.push_back(r.t);
    d.push_back(draft_of(r.z));
  }
  std::vector<double> up;  // times at which the draft rises through kDraft
  for (std::size_t k = 1; k < d.size(); ++k)
    if (d[k - 1] < kDraft && d[k] >= kDraft)
      up.push_back(t[k - 1] + (kDraft - d[k - 1]) / (d[k] - d[k - 1]) * (t[k] - t[k - 1]));
  ASSERT_GE(up.size(), 3u) << "fewer than two whole periods";

  // Period: mean spacing of the upward crossings. The run is harmonic up to the stiff-
  // suspension coupling (relative (m_u / M) (omega_heave / omega_axle)^2 ~ 4e-7), the
  // integrator (rel_tol 1e-9) and the crossing interpolation (rows 1 ms apart; seen: 2e-7 of
  // the period in all). Tolerance 0.02 % of the period, tighter than the 2 % first asked for,
  // so that leaving the axles' 10 kg out of the heaving mass (a 0.16 % shorter period) fails.
  const double measured = (up.back() - up.front()) / static_cast<double>(up.size() - 1);
  EXPECT_NEAR(measured, period, 2e-4 * period);

  // Mean draft: the midpoint of max and min, and the time average over whole periods (from
  // the first to the last upward crossing, trapezoidal rule on the 1 ms rows). Tolerance 1 mm
  // (1/100 of the amplitude; a wrong mass or waterplane by 0.25 % fails); for a harmonic heave
  // of amplitude A = 0.1 m the sampling error of the extrema is ~0.5 A (omega dt / 2)^2 ~ 3e-7 m
  // and of the average ~ A (omega dt)^2 ~ 3e-6 m (seen: 1e-7 m).
  double dmax = -1e300, dmin = 1e300, area = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    dmax = std::max(dmax, d[k]);
    dmin = std::min(dmin, d[k]);
  }
  EXPECT_NEAR(0.5 * (dmax + dmin), kDraft, 1e-3);
  for (std::size_t k = 1; k < d.size(); ++k) {
    const double a = std::max(t[k - 1], up.front()), b = std::min(t[k], up.back());
    if (b <= a) continue;
    // Linear within the row interval: the trapezoid over the overlapping part.
    auto at = [&](double tt) {
      return d[k - 1] + (d[k] - d[k - 1]) * (tt - t[k - 1]) / (t[k] - t[k - 1]);
    };
    area += 0.5 * (at(a) + at(b)) * (b - a);
  }
  EXPECT_NEAR(area / (up.back() - up.front()), kDraft, 1e-3);

  // Released at rest 0.1 m high, the box swings 0.1 m either side: no damping in water.
  // Energy is conserved up to the suspension damper's work on the (tiny, ~1e-5 m) axle motion
  // (seen: 2e-7 m of amplitude lost in 6 s); 1 mm would catch any hydrodynamic damping.
  EXPECT_NEAR(dmin, kStartDraft, 1e-3);
  EXPECT_NEAR(dmax, 2 * kDraft - kStartDraft, 1e-3);

  // It stays level and in place (symmetric loads, no thrust): round-off only.
  for (const HistoryRow& r : res.history) {
    ASSERT_NEAR(r.pitch, 0.0, 1e-9) << r.t;
    ASSERT_NEAR(r.x, in.initial.x, 1e-9) << r.t;
  }
  // The buoyancy reported is rho g A_wp draft (wall-sided box); round-off of the clip and the
  // product, 1e-12 of the full-immersion force.
  for (std::size_t k = 0; k < res.history.size(); k += 97)
    EXPECT_NEAR(res.history[k].body_buoyancy, rho_g * waterplane * d[k],
                1e-12 * rho_g * waterplane * kHeight);
}

}  // namespace
}  // namespace egress
