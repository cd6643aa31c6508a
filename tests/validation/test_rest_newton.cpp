// Every history row obeys Newton (issue 22 point 2, MODEL-NOTES 2.26): over a coasting run the
// change of horizontal momentum of body + axles equals the impulse of the rows' axle forces,
// rolling and resting, and the mechanical energy never rises while nothing drives.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/drivetrain.hpp"
#include "model/dynamics.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

// The M151 coasting (throttle 0 and no closed-throttle drag: zero engine torque; first gear
// only, so the rotor's inertia does not change) from 2 m/s on the level, dry approach of the
// default bank (x = -12 m: the ramp's toe at -2.75 m is out of its reach), with the stuck rule
// held off so that it rests to the time limit. Rows every 0.01 s.
RunInputs coasting(const std::string& soil, double time_limit,
                   const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"/driver=" + kStudies + "drivers/first_gear.json",
                                "/driver/throttle=0",
                                "/bank/water_level_m=-2",
                                "/bank/soil_zones/0/soil=" + kStudies + soil,
                                "/initial/x_m=-12",
                                "/initial/speed_m_s=2",
                                R"(/outcome={"stuck_window_s": 100, "slide_back_distance_m": 100})",
                                "/simulation/time_limit_s=" + std::to_string(time_limit),
                                "/simulation/output_interval_s=0.01"};
  o.insert(o.end(), extra.begin(), extra.end());
  return io::load_run(kStudies + "run.json", o);
}

// The axle heave rates, not in the rows: central differences of the rows' suspension offsets
// (one-sided at the ends and where the vehicle rests, where they are zero).
std::vector<std::vector<double>> axle_rates(const RunResult& r) {
  const std::size_t n = r.history.size(), na = r.history[0].axles.size();
  std::vector<std::vector<double>> zd(n, std::vector<double>(na, 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    const HistoryRow& h = r.history[k];
    if (h.u == 0.0 && h.w == 0.0 && h.pitch_rate == 0.0) continue;  // at rest: held
    const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
    for (std::size_t i = 0; i < na; ++i)
      zd[k][i] = (r.history[b].axles[i].suspension_z - r.history[a].axles[i].suspension_z) /
                 (r.history[b].t - r.history[a].t);
  }
  return zd;
}

// World-horizontal momentum of body + axles at row k (vehicle-frame velocities rotated by the
// pitch; axle i at (x_i, z_i) below the CG moves with (u + Q z_i, w - Q x_i + zdot_i)).
double momentum(const RunInputs& in, const HistoryRow& h, const std::vector<double>& zd) {
  const double s = std::sin(h.pitch), c = std::cos(h.pitch);
  double p = in.vehicle.body_mass * (h.u * c + h.w * s);
  for (std::size_t i = 0; i < h.axles.size(); ++i) {
    const Axle& ax = in.vehicle.axles[i];
    const double zi = h.axles[i].suspension_z;
    p += ax.unsprung_mass *
         ((h.u + h.pitch_rate * zi) * c + (h.w - h.pitch_rate * ax.x + zd[i]) * s);
  }
  return p;
}

// The rows' world-horizontal external force: on the level, dry approach the reported patches
// lie on the level original ground (normal vertical), so each axle's thrust is its horizontal
// soil force; gravity and the (absent) buoyancy are vertical, and there is no hull drag dry.
double horizontal_force(const HistoryRow& h) {
  double f = 0.0;
  for (const AxleSample& a : h.axles) f += a.thrust;
  return f;
}

// Spring energy of axle i at offset z: -int_{free}^{z} S_p (eq. 25), exact for the piecewise
// linear spring (Simpson on each linear piece).
double spring_energy(const Suspension& s, double z) {
  const double a = s.free_position;
  std::vector<double> knots = {a, z};
  for (double k : {s.bump_stop_position, s.rebound_stop_position})
    if ((k - a) * (k - z) < 0.0) knots.push_back(k);
  std::sort(knots.begin(), knots.end());
  double e = 0.0;
  for (std::size_t j = 0; j + 1 < knots.size(); ++j) {
    const double lo = knots[j], hi = knots[j + 1];
    e += (hi - lo) / 6.0 *
         (spring_force(s, lo) + 4.0 * spring_force(s, 0.5 * (lo + hi)) + spring_force(s, hi));
  }
  return z >= a ? -e : e;
}

// Mechanical energy at row k: kinetic (body translation and pitch, axles, the wheel-spin rotor
// of eq. 47 in first gear), potential (z' is down) and spring energy.
double energy(const RunInputs& in, const HistoryRow& h, const std::vector<double>& zd) {
  const Vehicle& v = in.vehicle;
  const double g = in.numerics.gravity;
  double e = 0.5 * v.body_mass * (h.u * h.u + h.w * h.w) +
             0.5 * v.body_pitch_inertia * h.pitch_rate * h.pitch_rate - v.body_mass * g * h.z +
             0.5 * spin_inertia(v, h.gear) * h.wheel_speed * h.wheel_speed;
  for (std::size_t i = 0; i < h.axles.size(); ++i) {
    const Axle& ax = v.axles[i];
    const double zi = h.axles[i].suspension_z;
    const double vx = h.u + h.pitch_rate * zi, vz = h.w - h.pitch_rate * ax.x + zd[i];
    e += 0.5 * ax.unsprung_mass * (vx * vx + vz * vz) - ax.unsprung_mass * g * h.axles[i].z +
         spring_energy(ax.suspension, zi);
  }
  return e;
}

bool resting(const HistoryRow& h) { return h.u == 0.0 && h.w == 0.0 && h.pitch_rate == 0.0; }

struct Balance {
  double rolling = 0.0;      ///< worst |dP - J| / P0 over a rolling stretch
  double resting = 0.0;      ///< worst |dP - J| / P0 over a resting stretch
  double whole = 0.0;        ///< |dP - J| / P0 over the run
  double sticks = 0.0;       ///< sum over the sticks of the momentum zeroed / P0
  double transitions = 0.0;  ///< sum of |dP - J| / P0 over the row intervals holding a switch
  int rest_stretches = 0;
  double rest_start = -1.0;
  double worst_rise = 0.0;  ///< largest rise of the energy over its running minimum [J]
  double worst_rise_t = 0.0;
  double strict_rise = 0.0;  ///< the same over the coast-down (to u = 0) and the rests [J]
  double e0 = 0.0;
};

Balance balance(const RunInputs& in, const RunResult& r) {
  const std::vector<std::vector<double>> zd = axle_rates(r);
  const std::size_t n = r.history.size();
  Balance b;
  std::vector<double> p(n), impulse(n, 0.0);  // trapezoidal, over the rows' own intervals
  for (std::size_t k = 0; k < n; ++k) p[k] = momentum(in, r.history[k], zd[k]);
  for (std::size_t k = 1; k < n; ++k)
    impulse[k] = impulse[k - 1] +
                 0.5 * (horizontal_force(r.history[k - 1]) + horizontal_force(r.history[k])) *
                     (r.history[k].t - r.history[k - 1].t);
  const double p0 = std::abs(p[0]);
  auto gap = [&](std::size_t a, std::size_t z) {
    return std::abs(p[z] - p[a] - (impulse[z] - impulse[a])) / p0;
  };
  // Stretches of rows rolling or resting; the row interval between two stretches holds the
  // switch (a stick, which zeroes the velocities, or a release).
  std::size_t first = 0;
  for (std::size_t k = 1; k <= n; ++k) {
    if (k < n && resting(r.history[k]) == resting(r.history[first])) continue;
    const bool rest = resting(r.history[first]);
    (rest ? b.resting : b.rolling) = std::max(rest ? b.resting : b.rolling, gap(first, k - 1));
    if (k < n) {
      b.transitions += gap(k - 1, k);
      if (!rest) {  // a stick between rows k - 1 and k
        b.sticks += std::abs(p[k - 1]) / p0;
        ++b.rest_stretches;
        if (b.rest_start < 0.0) b.rest_start = r.history[k].t;
      }
    }
    first = k;
  }
  b.whole = gap(0, n - 1);
  b.e0 = energy(in, r.history[0], zd[0]);
  double low = b.e0;
  bool coasting_down = true;
  for (std::size_t k = 1; k < n; ++k) {
    const HistoryRow& h = r.history[k];
    const double e = energy(in, h, zd[k]);
    coasting_down = coasting_down && h.u > 0.0;
    if (coasting_down || (resting(h) && resting(r.history[k - 1])))
      b.strict_rise = std::max(b.strict_rise, e - energy(in, r.history[k - 1], zd[k - 1]));
    if (e - low > b.worst_rise) {
      b.worst_rise = e - low;
      b.worst_rise_t = h.t;
    }
    low = std::min(low, e);
  }
  return b;
}

// The momentum balance within 1 % of the initial momentum (the issue's bound; 3582755 met it
// before the rest state) over every rolling and every resting stretch of rows and over the whole
// run: the trapezoidal impulse over 0.01 s rows is second order where the force is smooth
// (measured 1e-5 of P0 over the whole rolling stretch on frictionless soil). The row interval
// holding a stick has the force jump from the rolling law's to the holding reaction inside it,
// and the stick sets the remaining velocities to zero without an impulse: it ends its step where
// the surge speed passes through zero (or below rest_speed_m_s, 0.002 m/s), so that is only the
// heave and pitch rates (measured: the whole run within 0.35 % of P0 on frictionless soil, 0.06 %
// on firm ground; with a 0.02 m/s threshold and no cut, 0.7 % and 2.0 %). These figures are not
// stable to round-off: the force jumps where a wheel starts to stand (each zero of u) and where
// the vehicle sticks fall anywhere inside a row interval, and the trapezoid's error there is of
// the order of the jump times the row interval; where the rocking sticks depends on the start to
// round-off (a start pose moved by 1e-10 m moved the first rest on firm ground from 4.62 s to
// 5.77 s), and with it the figures: 0.88 % on frictionless soil and 0.09 % on firm ground.
// The energy: nothing drives (zero engine torque); the soil dissipates (compaction, shear) and
// at rest nothing moves. From row to row over the coast-down (from the start to the first u = 0)
// and over the rests it never rises by more than 1e-4 of the vehicle's weight times 1 m (1 J:
// the rows' heave rates are differenced, their kinetic energy is good to O(dt^2 zddot); the
// integrator's error per step is 1e-4 relative at most). Over the whole run, rocking included,
// it never rises above its running minimum by more than 2.5e-4 of the initial energy (5 J): the
// same two errors, measured 1.4 J on frictionless soil (3.7 J with rows every 2 ms, where the
// differencing of the axles' fast heave is noisier) and 1.3 J on firm ground. Where the stopped
// vehicle rocks (u through zero, before it sticks) the wheels stand from each zero of u
// (MODEL-NOTES 2.25); on the loading arc held from the motion before, a reversing wheel went on
// loading the arc of its former direction, the soil pushed it along the new one, and the energy
// rose by 23.6 J (frictionless), 1 % of the initial kinetic energy.
void check_coast(const std::string& soil, const std::vector<std::string>& extra = {}) {
  SCOPED_TRACE(soil);
  const RunInputs in = coasting(soil, 8.0, extra);
  const RunResult r = simulate(in);
  ASSERT_EQ(r.outcome, Outcome::timeout) << r.reason;
  ASSERT_GT(r.rests, 0) << "never rested";
  const Balance b = balance(in, r);
  std::printf(
      "%s: %d rest(s), the first from t = %.3f s; |dP - J| / P0: worst rolling stretch %.3g %%, "
      "worst resting stretch %.3g %%, whole run %.3g %%; momentum zeroed at the stick(s) %.3g %% "
      "of P0, the switch intervals' gap %.3g %%; energy rise %.3g J at t = %.3f s (coast-down and "
      "rests: %.3g J; E0 %.6g J)\n",
      soil.c_str(), r.rests, b.rest_start, 100 * b.rolling, 100 * b.resting, 100 * b.whole,
      100 * b.sticks, 100 * b.transitions, b.worst_rise, b.worst_rise_t, b.strict_rise, b.e0);
  ASSERT_GT(b.rest_start, 0.0);
  EXPECT_LT(b.rolling, 0.01);
  EXPECT_LT(b.resting, 0.01);
  // The whole run, rolling, sticking and resting: the stick ends its step where the surge speed
  // passes through zero and zeroes only the small heave and pitch rates.
  EXPECT_LT(b.whole, 0.01);
  const std::string soil_name =
      soil.substr(soil.find('/') + 1, soil.find('.') - soil.find('/') - 1);
  validation::record(soil_name + ": coast to rest, |dP - J| / P0 over the whole run [-]",
                     "momentum change = impulse of the rows' axle forces", 0.0, b.whole,
                     "0.01 (of P0)", b.whole < 0.01);
  double weight = in.vehicle.body_mass;
  for (const Axle& a : in.vehicle.axles) weight += a.unsprung_mass;
  weight *= in.numerics.gravity;
  EXPECT_LT(b.strict_rise, 1e-4 * weight * 1.0);
  validation::record(soil_name + ": coast to rest, largest energy rise row to row [J]",
                     "nothing drives: the energy never rises (coast-down and rests)", 0.0,
                     b.strict_rise, "1e-4 W x 1 m", b.strict_rise < 1e-4 * weight);
  EXPECT_LT(b.worst_rise, 2.5e-4 * b.e0);
  validation::record(
      soil_name + ": coast to rest, largest energy rise over its running minimum [J]",
      "nothing drives: the energy never rises (whole run, rocking included)", 0.0, b.worst_rise,
      "2.5e-4 E0", b.worst_rise < 2.5e-4 * b.e0);
  // At rest on level ground the rows' axle forces have no net horizontal part (on frictionless
  // soil none at all on any axle) and carry the weight: the reaction holds the frozen vehicle as
  // one body (rest.hpp), whatever its springs, frozen mid-oscillation, do inside it (before:
  // each axle's own heave balance, 2 % off the weight). 1e-9 of the weight: the 7 x 7 solve's
  // round-off.
  const HistoryRow& last = r.history.back();
  ASSERT_TRUE(resting(last));
  double normal = 0.0;
  for (const AxleSample& a : last.axles) normal += a.normal_force;
  std::printf("  last row: horizontal %.3g N, normal %.6g N against the weight %.6g N\n",
              horizontal_force(last), normal, weight);
  EXPECT_NEAR(horizontal_force(last), 0.0, 1e-6 * weight);
  EXPECT_NEAR(normal, weight, 1e-9 * weight);
  if (soil == "soils/frictionless.json") {
    for (const AxleSample& a : last.axles) EXPECT_EQ(a.thrust, 0.0);
  }
}

TEST(RestNewton, CoastingMomentumAndEnergyOnFrictionlessSoil) {
  check_coast("soils/frictionless.json");
}
// On firm ground (kphi 5e7) the stopped vehicle rocks on its stiff wheels before it sticks (at
// 4.4 s here; 5.5 s at the default tolerance, rel 1e-4, where before the stick at a zero of the
// surge speed it rocked on past 30 s). The rocking's forces change at every step (the loading
// direction is held step by step below the loading-arc speed), so the rows are taken at rel
// 1e-6 and every 2 ms, for an impulse that follows them (a limit of the rolling rows, not of the
// rest; MODEL-NOTES 2.26).
TEST(RestNewton, CoastingMomentumAndEnergyOnFirmGround) {
  check_coast("soils/firm_ground.json", {"/simulation/rel_tol=1e-6", "/simulation/abs_tol=1e-8",
                                         "/simulation/output_interval_s=0.002"});
}

// On a slope the holding reaction is the weight's: the M151 stalled on the 10 deg dry-sand ramp
// (StalledVehicleComesToRest's run) rests with both axles on the plane ramp, and its rows at rest
// report thrusts and normal forces in the ratio tan 10 deg (the ground chord is the ramp's; the
// reaction balances the frozen vehicle's weight in surge and heave, so to the solve's round-off,
// 1e-9), well inside the sand's capacity (tan 28 deg = 0.53).
TEST(RestNewton, RestingOnARampIsHeldAlongTheRamp) {
  const RunResult r = simulate(io::load_run(
      kStudies + "run.json", {"/bank/parametric/slope_deg=10",
                              "/bank/soil_zones/0/soil=" + kStudies + "soils/dry_sand.json",
                              R"(/outcome={"stuck_window_s": 100, "slide_back_distance_m": 100})",
                              "/simulation/time_limit_s=30"}));
  ASSERT_EQ(r.outcome, Outcome::timeout) << r.reason;
  const HistoryRow& last = r.history.back();
  ASSERT_TRUE(resting(last));
  double thrust = 0.0, normal = 0.0;
  for (const AxleSample& a : last.axles) {
    ASSERT_GT(a.x, 0.5);  // on the plane ramp (its toe at x = -5.7 m, the crest at 8.5 m)
    ASSERT_LT(a.x, 8.0);
    thrust += a.thrust;
    normal += a.normal_force;
  }
  EXPECT_NEAR(thrust / normal, std::tan(10.0 * 3.141592653589793 / 180.0), 1e-9);
}

}  // namespace
}  // namespace egress
