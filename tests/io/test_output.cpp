// Output files: number text, summary.json, history.csv, bank.csv, the output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bank_csv.hpp"
#include "egress/io/output.hpp"
#include "io/number.hpp"

namespace egress::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, sep)) cells.push_back(cell);
  if (!line.empty() && line.back() == sep) cells.emplace_back();
  return cells;
}

/// Lines without their '\n' (no empty last line).
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines = split(text, '\n');
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

TEST(FormatDouble, RoundTripsBitForBit) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      2.0 / 3.0,
                                      1e-300,
                                      5e-324 /* smallest subnormal */,
                                      2.2250738585072014e-308,
                                      std::numeric_limits<double>::max(),
                                      1e21,
                                      1e22,
                                      123456789012345678.0,
                                      9007199254740993.0,
                                      -1.5,
                                      0.0,
                                      -0.0,
                                      299792458.0,
                                      6.02214076e23,
                                      -273.15,
                                      1e300 /* the zone's +infinity */};
  for (double x : values) {
    const std::string text = format_double(x);
    const double back = std::strtod(text.c_str(), nullptr);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(back), std::bit_cast<std::uint64_t>(x))
        << text << " from " << x;
  }
}

TEST(FormatDouble, IsShortest) {
  EXPECT_EQ(format_double(0.1), "0.1");
  EXPECT_EQ(format_double(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(format_double(3.0), "3");
  EXPECT_EQ(format_double(-2.5), "-2.5");
  EXPECT_EQ(format_double(0.0), "0");
  EXPECT_EQ(format_double(-0.0), "-0");  // sign kept; reads back as -0.0
  EXPECT_EQ(format_double(1e-300), "1e-300");
  EXPECT_EQ(format_double(2000000.0), "2e+06");  // to_chars: the shorter of fixed and scientific
  EXPECT_EQ(format_double(20000.0), "20000");    // equally short: fixed
  EXPECT_EQ(format_double(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(format_double(-std::numeric_limits<double>::infinity()), "-inf");
  std::string s = "n=";
  append_integer(s, -9007199254740993LL);
  EXPECT_EQ(s, "n=-9007199254740993");
}

RunInputs two_axle_inputs() {
  RunInputs in;
  in.name = "out-test";
  in.vehicle.axles.resize(2);
  in.vehicle.axles[0].wheel.radius = 0.4;
  in.vehicle.axles[1].wheel.radius = 0.5;
  in.bank.water_level = 0.5;
  return in;
}

RunResult sample_result() {
  RunResult r;
  r.outcome = Outcome::stuck;
  r.reason = "mean speed below 0.05 m/s for 3 s";
  r.egressed = false;
  r.egress_time = 12.0;  // not valid: must not be written
  r.end_time = 20.5;
  r.final_x = 1.25;
  r.max_pitch = std::numbers::pi / 6;
  r.min_pitch = -std::numbers::pi / 36;
  r.max_slip = 0.8;
  r.max_sinkage = 0.12;
  r.max_engine_speed = 2.0 * std::numbers::pi * 50.0;  // 3000 rpm
  r.first_contact_time = -1.0;
  r.goal_x = 7.0;
  r.gear_changes = 3;
  r.steps = 12345;
  r.rejected_steps = 12;
  r.derivative_evaluations = 80000;
  r.wall_time = 0.25;

  HistoryRow h;
  h.t = 0.1;
  h.x = -7.5;
  h.z = 0.3;
  h.pitch = std::numbers::pi / 18;  // 10 deg
  h.u = 1.2;
  h.w = -0.05;
  h.pitch_rate = std::numbers::pi / 180;  // 1 deg/s
  h.wheel_speed = 4.0;
  h.gear = 2;
  h.engine_speed = 2.0 * std::numbers::pi * 40.0;  // 2400 rpm
  h.wheel_torque = 1500.0;
  h.body_buoyancy = 9000.0;
  h.axles.resize(2);
  h.axles[0] = {-6.4, 0.7, 0.45, 0.02, 0.3, 4000.0, 900.0, 1.5, 600.0};
  h.axles[1] = {-8.6, 0.9, 0.5, 0.0, 0.1, 5000.0, 1000.0, 2.5, 700.0};
  r.history.push_back(h);

  r.bank.x0 = -2.0;
  r.bank.dx = 0.5;
  r.bank.original = {1.5, 1.0, 0.5};
  r.bank.current = {1.5, 1.1, 0.5};
  return r;
}

TEST(SummaryJson, KeysInOrderAndConvertedUnits) {
  const nlohmann::ordered_json s = summary_json(sample_result(), two_axle_inputs());
  std::vector<std::string> keys;
  for (auto it = s.begin(); it != s.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"name",
                                            "outcome",
                                            "reason",
                                            "egress_time_s",
                                            "end_time_s",
                                            "final_x_m",
                                            "max_pitch_deg",
                                            "min_pitch_deg",
                                            "max_slip",
                                            "max_sinkage_m",
                                            "max_engine_rpm",
                                            "gear_changes",
                                            "steps",
                                            "rejected_steps",
                                            "derivative_evaluations",
                                            "goal_x_m",
                                            "first_contact_time_s",
                                            "min_gear",
                                            "max_gear",
                                            "min_climb_speed_m_s"}));
  EXPECT_EQ(s["name"], "out-test");
  EXPECT_EQ(s["outcome"], to_string(Outcome::stuck));
  EXPECT_TRUE(s["egress_time_s"].is_null());         // not egressed
  EXPECT_TRUE(s["first_contact_time_s"].is_null());  // -1: no contact
  EXPECT_NEAR(s["max_pitch_deg"].get<double>(), 30.0, 1e-12);
  EXPECT_NEAR(s["min_pitch_deg"].get<double>(), -5.0, 1e-12);
  EXPECT_NEAR(s["max_engine_rpm"].get<double>(), 3000.0, 1e-9);
  EXPECT_TRUE(s["steps"].is_number_integer());
  EXPECT_EQ(s["steps"], 12345);
  EXPECT_EQ(s["gear_changes"], 3);
  EXPECT_EQ(s["goal_x_m"], 7.0);
}

TEST(SummaryJson, EgressTimeAndFirstContactWhenPresent) {
  RunResult r = sample_result();
  r.outcome = Outcome::egressed;
  r.egressed = true;
  r.first_contact_time = 2.5;
  const nlohmann::ordered_json s = summary_json(r, two_axle_inputs());
  EXPECT_EQ(s["egress_time_s"], 12.0);
  EXPECT_EQ(s["first_contact_time_s"], 2.5);
}

TEST(HistoryCsv, HeaderAndConvertedRow) {
  std::ostringstream out;
  write_history_csv(out, sample_result(), two_axle_inputs());
  const std::vector<std::string> lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 2u);
  std::string header =
      "t_s,x_m,elevation_m,pitch_deg,surge_speed_m_s,heave_speed_m_s,pitch_rate_deg_s,"
      "wheel_speed_rad_s,wheel_rim_speed_m_s,gear,engine_rpm,wheel_torque_N_m,body_buoyancy_N";
  for (int i = 1; i <= 2; ++i) {
    const std::string a = ",axle" + std::to_string(i);
    header += a + "_x_m" + a + "_elevation_m" + a + "_suspension_m" + a + "_sinkage_m" + a +
              "_slip" + a + "_normal_force_N" + a + "_thrust_N" + a + "_spin_drag_N_m" + a +
              "_buoyancy_N";
  }
  EXPECT_EQ(lines[0], header);

  const std::vector<std::string> h = split(lines[0], ',');
  const std::vector<std::string> c = split(lines[1], ',');
  ASSERT_EQ(c.size(), h.size());
  auto value = [&](const std::string& column) {
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (h[i] == column) return std::strtod(c[i].c_str(), nullptr);
    }
    ADD_FAILURE() << "no column " << column;
    return 0.0;
  };
  EXPECT_EQ(c[0], "0.1");
  EXPECT_DOUBLE_EQ(value("elevation_m"), 0.5 - 0.3);  // water level - z'
  EXPECT_NEAR(value("pitch_deg"), 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(value("heave_speed_m_s"), -0.05);
  EXPECT_NEAR(value("pitch_rate_deg_s"), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(value("wheel_rim_speed_m_s"), 4.0 * 0.4);  // radius of axle 1
  EXPECT_EQ(c[9], "2");                                       // gear as an integer
  EXPECT_NEAR(value("engine_rpm"), 2400.0, 1e-9);
  EXPECT_DOUBLE_EQ(value("axle1_elevation_m"), 0.5 - 0.7);
  EXPECT_DOUBLE_EQ(value("axle2_elevation_m"), 0.5 - 0.9);
  EXPECT_DOUBLE_EQ(value("axle1_suspension_m"), 0.45);  // z_i as is (drop below the CG)
  EXPECT_DOUBLE_EQ(value("axle2_x_m"), -8.6);
  EXPECT_DOUBLE_EQ(value("axle2_thrust_N"), 1000.0);
  EXPECT_DOUBLE_EQ(value("axle2_buoyancy_N"), 700.0);
}

TEST(BankCsv, ElevationsOfTheFinalBank) {
  std::ostringstream out;
  write_bank_csv(out, sample_result(), two_axle_inputs());
  EXPECT_EQ(out.str(),
            "x_m,original_elevation_m,current_elevation_m\n"
            "-2,-1,-1\n"
            "-1.5,-0.5,-0.6000000000000001\n"
            "-1,0,0\n");
}

/// A 40 m bank on a 1 cm grid with every kind of stretch bank.csv thins or keeps: a level bed,
/// a 20 deg ramp with kinks at its toe and crest, a circular hump, a level top, a rut across the
/// toe, and a bend so gentle (second difference 1e-11 m per grid step, below the straightness
/// test's 0.5e-9) that only the chord test keeps the file within its tolerance (dropping it
/// whole would miss by 1e-11 * 1000^2 / 8 = 1.25e-5 m).
RunResult every_kind_of_bank() {
  RunResult r;
  r.bank.x0 = -10.0;
  r.bank.dx = 0.01;
  const double water = two_axle_inputs().bank.water_level;
  const double slope = std::tan(20.0 * std::numbers::pi / 180.0);
  for (int k = 0; k <= 4000; ++k) {
    const double x = r.bank.x0 + r.bank.dx * k;
    double e = -1.0 + slope * std::clamp(x, 0.0, 5.0);
    if (x > 8.0 && x < 9.0) e += 0.1 * std::sqrt(0.25 - (x - 8.5) * (x - 8.5));
    if (x > 20.0) e += 0.5e-11 * std::pow((x - 20.0) / r.bank.dx, 2);
    r.bank.original.push_back(water - e);
    const double rut = x > -2.0 && x < 1.0 ? 0.03 * std::sin((x + 2.0) * std::numbers::pi / 3) : 0;
    r.bank.current.push_back(water - e + rut);
  }
  return r;
}

std::string bank_text(const RunResult& r, BankGrid grid) {
  std::ostringstream out;
  write_bank_csv(out, r, two_axle_inputs(), grid);
  return out.str();
}

TEST(BankCsv, FullGridWritesEveryGridPoint) {
  const RunResult r = every_kind_of_bank();
  const test::BankRows full = test::parse_bank_csv(bank_text(r, BankGrid::full));
  ASSERT_EQ(full.x.size(), r.bank.original.size());
  const double water = two_axle_inputs().bank.water_level;
  for (std::size_t k = 0; k < full.x.size(); ++k) {
    EXPECT_EQ(full.x[k], r.bank.x0 + r.bank.dx * static_cast<double>(k)) << k;
    EXPECT_EQ(full.original[k], water - r.bank.original[k]) << k;
    EXPECT_EQ(full.current[k], water - r.bank.current[k]) << k;
  }
}

// The thinned file's promise (docs/formats.md, "bank.csv"): interpolating it linearly gives
// every grid point's original and current elevation to kBankCsvTolerance; its rows are grid
// points as the full file writes them; the ends and every rutted point are there; and it is
// thinner: straight stretches shrink to their ends.
TEST(BankCsv, ThinnedFileInterpolatesToEveryGridPoint) {
  const RunResult r = every_kind_of_bank();
  const test::BankRows full = test::parse_bank_csv(bank_text(r, BankGrid::full));
  const std::string text = bank_text(r, BankGrid::thinned);
  EXPECT_EQ(text, bank_text(r, BankGrid{})) << "thinned is the default";
  const test::BankRows thin = test::parse_bank_csv(text);
  EXPECT_LE(test::bank_interpolation_error(thin, full), kBankCsvTolerance);
  EXPECT_TRUE(test::rows_are_a_subset(thin, full));
  ASSERT_FALSE(thin.lines.empty());
  EXPECT_EQ(thin.lines.front(), full.lines.front());
  EXPECT_EQ(thin.lines.back(), full.lines.back());
  std::size_t rutted = 0;
  for (std::size_t k = 0; k < full.x.size(); ++k) {
    if (full.original[k] == full.current[k]) continue;
    ++rutted;
    EXPECT_TRUE(std::find(thin.lines.begin(), thin.lines.end(), full.lines[k]) != thin.lines.end())
        << "rutted row " << full.lines[k];
  }
  EXPECT_GT(rutted, 290u);  // x in (-2, 1), 1 cm apart: the rut stretch is kept whole
  const auto rows_in = [&](double a, double b) {
    return std::count_if(thin.x.begin(), thin.x.end(), [&](double x) { return x > a && x < b; });
  };
  // Level bed and top, the ramp: their ends only (the rut's and kinks' neighbours).
  EXPECT_LE(rows_in(-9.995, -2.005), 1);
  EXPECT_LE(rows_in(1.005, 4.995), 1);
  EXPECT_LE(rows_in(9.005, 19.995), 1);
  // The hump: curved, kept in full (its 99 interior points, the two ends and their neighbours).
  EXPECT_GE(rows_in(7.995, 9.005), 99);
  // The gentle bend: more than its ends (the chord test), far fewer than its 1000 points.
  EXPECT_GT(rows_in(20.0, 30.0), 2);
  EXPECT_LT(rows_in(20.0, 30.0), 200);
}

TEST(BankCsv, ShortAndEmptyBanks) {
  RunResult r;
  r.bank.dx = 1.0;
  EXPECT_EQ(bank_text(r, BankGrid::thinned), "x_m,original_elevation_m,current_elevation_m\n");
  r.bank.original = {0.5};
  r.bank.current = {0.5};
  EXPECT_EQ(bank_text(r, BankGrid::thinned), bank_text(r, BankGrid::full));
  r.bank.original = {0.5, 0.5, 0.5};
  r.bank.current = {0.5, 0.5, 0.5};
  EXPECT_EQ(bank_text(r, BankGrid::thinned),
            "x_m,original_elevation_m,current_elevation_m\n0,0,0\n2,0,0\n");
}

TEST(BankCsv, GridNames) {
  EXPECT_EQ(bank_grid_from("thinned"), BankGrid::thinned);
  EXPECT_EQ(bank_grid_from("full"), BankGrid::full);
  EXPECT_FALSE(bank_grid_from("Full").has_value());
  EXPECT_FALSE(bank_grid_from("").has_value());
}

TEST(RunOutputs, WritesTheFourFiles) {
  const fs::path dir = fs::path(testing::TempDir()) / "egress_io_test_outputs" / "run";
  fs::remove_all(dir.parent_path());
  const nlohmann::json doc = {{"name", "out-test"}, {"vehicle", {{"name", "v"}}}};
  write_run_outputs(dir, sample_result(), two_axle_inputs(), doc);
  for (const char* f : {"summary.json", "timing.json", "history.csv", "bank.csv", "inputs.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  }
  std::ifstream summary(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(summary);
  EXPECT_EQ(s["name"], "out-test");
  EXPECT_FALSE(s.contains("wall_time_s")) << "the wall time belongs in timing.json";
  std::ifstream timing(dir / "timing.json");
  const nlohmann::json t = nlohmann::json::parse(timing);
  ASSERT_TRUE(t.contains("wall_time_s"));
  EXPECT_TRUE(t["wall_time_s"].is_number());
  std::ifstream inputs(dir / "inputs.json");
  EXPECT_EQ(nlohmann::json::parse(inputs), doc);
  std::ifstream text(dir / "summary.json");
  std::string first, second;
  std::getline(text, first);
  std::getline(text, second);
  EXPECT_EQ(first, "{");
  EXPECT_EQ(second, "  \"name\": \"out-test\",");  // 2-space indent, name first
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace egress::io
