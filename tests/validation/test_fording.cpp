// The fording-depth rule (Vehicle::fording_depth, docs/model.md "Fording depth"): the run ends as
// flooded where the water under a wheel centre reaches the vehicle's fording depth, found inside
// the step; a start that deep ends at t = 0; a vehicle file without the key runs as before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "validation_page.hpp"

namespace egress {
namespace {

const std::string kStudies = std::string(EGRESS_SOURCE_DIR) + "/studies/";

// The M151 driving down a plane descent into deeper water: the bed is level at elevation -0.5 m
// (0.5 m of water) up to x = -20 m, then falls 0.1 m per m (5.7 deg), its points 1 m apart so
// that the report's 4-point cubic is the line itself away from the corner at -20 m. The water
// under a wheel centre at x is 0.5 + 0.1 (x + 20) m there: it reaches the fording depth 1.5 m
// at x = -20 + (1.5 - 0.5) / 0.1 = -10 m (closed form), first under the front axle.
RunInputs descent_run(double fording_depth) {
  RunInputs in = io::load_run(kStudies + "run.json");
  Bank& b = in.bank;
  b.parametric = false;
  b.points_x.clear();
  b.points_elevation.clear();
  for (double x : {-40.0, -35.0, -30.0, -25.0}) {
    b.points_x.push_back(x);
    b.points_elevation.push_back(-0.5);
  }
  for (int k = 20; k >= 0; --k) {  // x = -20 .. 0 every metre, on the line
    const double x = -static_cast<double>(k);
    b.points_x.push_back(x);
    b.points_elevation.push_back(-0.5 - 0.1 * (x + 20.0));
  }
  b.water_level = 0.0;
  in.initial.x = -27.0;  // on the level bed, the front wheel 6 m before the descent
  in.outcome.goal_x = 50.0;
  in.vehicle.fording_depth = fording_depth;
  return in;
}

TEST(Fording, DescentFloodsWhereTheWaterReachesTheFordingDepth) {
  const double ford = 1.5, x_flood = -20.0 + (ford - 0.5) / 0.1;  // -10 m
  const RunResult r = simulate(descent_run(ford));
  ASSERT_EQ(r.outcome, Outcome::flooded) << r.reason;
  ASSERT_GE(r.history.size(), 3u);
  // The run ends at the instant of the crossing (bisection on the step's dense output to 1e-12
  // of a step of at most 0.02 s: the wheel moves < 1e-12 m in that time; the bank's grid and its
  // Hermite curve reproduce a line to round-off): the front wheel centre is at the closed-form
  // x. 1e-6 m leaves room for that round-off and for the front wheel's x being read from the
  // history row, not from the rule itself.
  const HistoryRow& end = r.history.back();
  EXPECT_NEAR(end.axles[0].x, x_flood, 1e-6) << r.reason;
  validation::record("fording: x where the front wheel floods on a 0.1 m/m descent [m]",
                     "water 0.5 + 0.1 (x + 20) m reaches the fording depth 1.5 m", x_flood,
                     end.axles[0].x, "1e-6 m", std::abs(end.axles[0].x - x_flood) <= 1e-6);
  EXPECT_NEAR(r.end_time, end.t, 1e-12);
  EXPECT_LT(end.axles[1].x, end.axles[0].x);  // axle 1 is the front one, the first to flood
  // Every row before the end had less water under both wheel centres than the fording depth: the
  // run did not end late (the rows are 0.05 s apart; at ~1-2 m/s a wheel moves 5-10 cm).
  for (std::size_t k = 0; k + 1 < r.history.size(); ++k)
    EXPECT_LT(r.history[k].axles[0].x, x_flood) << "row " << k << " t = " << r.history[k].t;
  // The reason names the depth, the water and where.
  EXPECT_NE(r.reason.find("the water reached the fording depth 1.500 m: 1.500 m deep under axle 1 "
                          "at x = -10.00 m at t = "),
            std::string::npos)
      << r.reason;
  // Without a fording depth the same vehicle drives on past that place.
  const RunResult dry = simulate(descent_run(std::numeric_limits<double>::infinity()));
  EXPECT_NE(dry.outcome, Outcome::flooded);
  EXPECT_GT(dry.final_x, x_flood) << dry.reason;
}

TEST(Fording, StartThatDeepEndsAtTimeZero) {
  // studies/run.json with the water 0.6 m higher: 1.6 m over the bed at the start, deeper than
  // the M151's 1.52 m (its file's fording_depth_m).
  const RunResult r = simulate(io::load_run(kStudies + "run.json", {"/bank/water_level_m=0.6"}));
  EXPECT_EQ(r.outcome, Outcome::flooded);
  EXPECT_EQ(r.end_time, 0.0);
  EXPECT_EQ(r.reason.rfind("started flooded: the water reached the fording depth 1.520 m: 1.600 m "
                           "deep under axle ",
                           0),
            0u)
      << r.reason;
  EXPECT_EQ(r.history.size(), 1u);
}

TEST(Fording, DefaultRunStillEgresses) {
  // 1 m of water, 0.52 m short of the fording depth.
  const RunInputs in = io::load_run(kStudies + "run.json");
  EXPECT_EQ(in.vehicle.fording_depth, 1.52);
  EXPECT_EQ(simulate(in).outcome, Outcome::egressed);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A vehicle file without the key (the default run's M151 with fording_depth_m erased, as every
// file written before the key) has no limit, and its run is the run with a fording depth that is
// never reached, bit for bit: every summary figure and history value. (Without the key the
// rule evaluates nothing: flood_fraction and the monitor return before reading the state.)
TEST(Fording, WithoutTheKeyTheRunIsBitIdentical) {
  io::ResolvedRun resolved = io::resolve_run_file(kStudies + "run.json");
  ASSERT_TRUE(resolved.doc["vehicle"].contains("fording_depth_m"));
  resolved.doc["vehicle"].erase("fording_depth_m");
  const RunInputs without = io::parse_run(resolved);
  EXPECT_TRUE(std::isinf(without.vehicle.fording_depth));
  const RunInputs with = io::load_run(kStudies + "run.json");  // 1.52 m, never reached
  SimulateOptions opt;
  opt.record_bank = true;
  const RunResult a = simulate(without, opt), b = simulate(with, opt);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_TRUE(same_bits(a.egress_time, b.egress_time));
  EXPECT_TRUE(same_bits(a.end_time, b.end_time));
  EXPECT_TRUE(same_bits(a.max_sinkage, b.max_sinkage));
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.rejected_steps, b.rejected_steps);
  EXPECT_EQ(a.derivative_evaluations, b.derivative_evaluations);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t k = 0; k < a.history.size(); ++k) {
    const HistoryRow &p = a.history[k], &q = b.history[k];
    for (auto [u, v] : {std::pair{p.x, q.x},
                        {p.z, q.z},
                        {p.pitch, q.pitch},
                        {p.u, q.u},
                        {p.wheel_speed, q.wheel_speed},
                        {p.body_buoyancy, q.body_buoyancy}})
      ASSERT_TRUE(same_bits(u, v)) << "row " << k;
    for (std::size_t i = 0; i < p.axles.size(); ++i)
      ASSERT_TRUE(same_bits(p.axles[i].normal_force, q.axles[i].normal_force)) << "row " << k;
  }
  EXPECT_EQ(a.bank.current, b.bank.current);
  // The amphibian's file carries none.
  EXPECT_TRUE(std::isinf(io::load_run(kStudies + "amphibian_run.json").vehicle.fording_depth));
}

}  // namespace
}  // namespace egress
