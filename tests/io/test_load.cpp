// Loading runs: file references, conversion to engine structs, and the documented errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "egress/io/load.hpp"

namespace egress::io {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(EGRESS_SOURCE_DIR) / "tests/io/data";

/// The label problems use for a fixture file.
std::string label(const std::string& relative) {
  return (kData / relative).lexically_normal().generic_string();
}

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;
constexpr double kDeg = std::numbers::pi / 180.0;

/// The problems of an InputError thrown by f (fails the test if none is thrown).
template <typename F>
std::vector<InputProblem> problems_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

/// The problem at json_path, or a failure.
const InputProblem* at(const std::vector<InputProblem>& problems, const std::string& path) {
  for (const InputProblem& p : problems) {
    if (p.json_path == path) return &p;
  }
  std::string all;
  for (const InputProblem& p : problems) all += format_problem(p) + "\n";
  ADD_FAILURE() << "no problem at " << path << "; problems:\n" << all;
  return nullptr;
}

/// Loads run_files.json with its vehicle (or driver) replaced by a bad fixture file.
std::vector<InputProblem> with_file(const std::string& pointer, const std::string& relative) {
  return problems_of(
      [&] { load_run(kData / "run_files.json", {pointer + "=" + label(relative)}); });
}

TEST(LoadRun, InlineRunParsesToSiValues) {
  const RunInputs in = load_run(kData / "run_inline.json");
  EXPECT_EQ(in.name, "io-test-inline");

  const Vehicle& v = in.vehicle;
  EXPECT_EQ(v.name, "inline jeep");
  EXPECT_DOUBLE_EQ(v.body_mass, 1100.5);
  EXPECT_DOUBLE_EQ(v.body_pitch_inertia, 1500.0);
  ASSERT_EQ(v.boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(v.boxes[0].x_front, 1.7);
  EXPECT_DOUBLE_EQ(v.boxes[0].x_rear, -1.6);
  EXPECT_DOUBLE_EQ(v.boxes[0].z_top, -0.8);     // top 0.8 above the CG: z = -0.8 (z down)
  EXPECT_DOUBLE_EQ(v.boxes[0].z_bottom, 0.45);  // bottom 0.45 below the CG
  EXPECT_DOUBLE_EQ(v.boxes[0].width, 1.5);
  ASSERT_EQ(v.axles.size(), 1u);
  const Axle& a = v.axles[0];
  EXPECT_DOUBLE_EQ(a.x, 1.2);
  EXPECT_EQ(a.wheel.count, 2);                           // default
  EXPECT_DOUBLE_EQ(a.wheel.spin_drag_coefficient, 0.0);  // default
  EXPECT_DOUBLE_EQ(a.wheel.spin_drag_exponent, 2.0);     // default
  EXPECT_DOUBLE_EQ(a.wheel.rim_radius, 0.19);
  EXPECT_DOUBLE_EQ(a.suspension.free_position, 0.5);  // drops: no sign flip
  EXPECT_DOUBLE_EQ(a.suspension.bump_stop_position, 0.38);
  EXPECT_DOUBLE_EQ(a.suspension.rebound_stop_position, 0.58);
  EXPECT_DOUBLE_EQ(a.suspension.blowoff_compression, 1e300);  // default
  const Drivetrain& d = v.drivetrain;
  ASSERT_EQ(d.map_speed.size(), 3u);
  EXPECT_DOUBLE_EQ(d.map_speed[1], 2500 * kRpm);
  EXPECT_NEAR(d.map_speed[1], 261.79938779914943, 1e-12);
  EXPECT_DOUBLE_EQ(d.map_torque[2], 110.0);
  EXPECT_NEAR(d.governor_band, 20.943951023931955, 1e-12);  // default 200 rpm
  EXPECT_EQ(d.gear_ratios, (std::vector<double>{3.9, 2.2, 1.0}));
  EXPECT_DOUBLE_EQ(d.final_drive_ratio, 4.9);
  EXPECT_DOUBLE_EQ(d.gear_efficiency, 1.0);
  EXPECT_DOUBLE_EQ(v.hull_drag.drag_coefficient, 0.0);

  const Bank& b = in.bank;
  EXPECT_TRUE(b.parametric);
  EXPECT_DOUBLE_EQ(b.shape.bed_depth, 0.9);
  EXPECT_NEAR(b.shape.slope, 0.43633231299858238, 1e-15);  // 25 deg
  EXPECT_DOUBLE_EQ(b.shape.crest_radius, 0.5);
  EXPECT_DOUBLE_EQ(b.water_level, 0.5);
  ASSERT_EQ(b.zones.size(), 1u);
  EXPECT_EQ(b.zones[0].end_x, 1e300);  // the last zone extends to +infinity
  EXPECT_EQ(b.zones[0].soil.name, "inline loam");
  EXPECT_NEAR(b.zones[0].soil.friction_angle, 0.52359877559829882, 1e-15);  // 30 deg

  const Driver& dr = in.driver;
  EXPECT_EQ(dr.lowest_gear, 1);
  EXPECT_EQ(dr.highest_gear, 3);
  EXPECT_EQ(dr.start_gear, 1);                                     // default: lowest_gear
  EXPECT_NEAR(dr.upshift_speed_in(1), 366.51914291880917, 1e-12);  // 3500 rpm
  EXPECT_DOUBLE_EQ(dr.downshift_speed_in(1), 1500 * kRpm);
  EXPECT_EQ(dr.logic, ShiftLogic::hysteresis);

  EXPECT_DOUBLE_EQ(in.initial.x, -6.5);
  EXPECT_DOUBLE_EQ(in.initial.speed, 0.5);
  EXPECT_FALSE(in.initial.settle);
  EXPECT_NEAR(in.initial.z_cg, 0.3, 1e-15);  // z' = water level 0.5 - elevation 0.2
  EXPECT_NEAR(in.initial.pitch, 0.087266462599716474, 1e-15);  // 5 deg, nose up

  const Numerics& n = in.numerics;
  EXPECT_DOUBLE_EQ(n.time_limit, 30.0);
  EXPECT_DOUBLE_EQ(n.min_step, 1e-8);
  EXPECT_DOUBLE_EQ(n.max_step, 0.005);
  EXPECT_EQ(n.max_steps, 3000000);  // 3e6 is an integer
  EXPECT_EQ(n.soil_quadrature_points, 16);
  EXPECT_DOUBLE_EQ(n.rut_recovery, 0.1);
  EXPECT_DOUBLE_EQ(n.gravity, 9.81);
  EXPECT_DOUBLE_EQ(n.water_density, 998.0);

  EXPECT_DOUBLE_EQ(in.outcome.goal_x, 9.5);
  EXPECT_NEAR(in.outcome.pitch_limit, std::numbers::pi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(in.outcome.body_clearance, 0.03);
}

TEST(LoadRun, FileReferencesAreInlinedWithOrigins) {
  const ResolvedRun run = resolve_run_file(kData / "run_files.json");
  EXPECT_TRUE(run.doc["vehicle"].is_object());
  EXPECT_TRUE(run.doc["bank"]["soil_zones"][1]["soil"].is_object());
  const auto has = [&](const std::string& prefix, const std::string& file) {
    for (const auto& o : run.origins) {
      if (o.first == prefix) return o.second == file;
    }
    return false;
  };
  EXPECT_TRUE(has("", label("run_files.json")));
  EXPECT_TRUE(has("/vehicle", label("vehicles/test_jeep.json")));
  EXPECT_TRUE(has("/bank", label("banks/test_profile_bank.json")));
  // The bank names its soils relative to its own folder.
  EXPECT_TRUE(has("/bank/soil_zones/0/soil", label("soils/test_clay.json")));
  EXPECT_TRUE(has("/bank/soil_zones/1/soil", label("soils/test_sand.json")));
  EXPECT_TRUE(has("/driver", label("drivers/test_driver.json")));

  const RunInputs in = parse_run(run);
  EXPECT_EQ(in.vehicle.name, "test jeep");
  ASSERT_EQ(in.vehicle.axles.size(), 2u);
  EXPECT_EQ(in.vehicle.axles[1].wheel.count, 4);
  EXPECT_DOUBLE_EQ(in.vehicle.axles[1].wheel.spin_drag_exponent, 1.5);
  EXPECT_DOUBLE_EQ(in.vehicle.axles[1].suspension.blowoff_rebound, 25000.0);
  ASSERT_EQ(in.vehicle.boxes.size(), 2u);
  EXPECT_DOUBLE_EQ(in.vehicle.boxes[1].z_top, -0.3);
  EXPECT_DOUBLE_EQ(in.vehicle.boxes[1].z_bottom, 0.2);
  EXPECT_NEAR(in.vehicle.drivetrain.governor_band, 31.415926535897931, 1e-12);  // 300 rpm
  EXPECT_DOUBLE_EQ(in.vehicle.drivetrain.map_speed[0], 800 * kRpm);
  EXPECT_DOUBLE_EQ(in.vehicle.drivetrain.final_drive_efficiency, 0.9);
  EXPECT_DOUBLE_EQ(in.vehicle.hull_drag.frontal_area, 1.8);

  const Bank& b = in.bank;
  EXPECT_FALSE(b.parametric);
  EXPECT_EQ(b.points_x, (std::vector<double>{-20, -3, 0, 3, 4, 15}));
  EXPECT_EQ(b.points_elevation, (std::vector<double>{-1.2, -1.2, 0, 1.1, 1.3, 1.3}));  // as given
  EXPECT_DOUBLE_EQ(b.water_level, 0.1);
  ASSERT_EQ(b.zones.size(), 2u);
  EXPECT_DOUBLE_EQ(b.zones[0].end_x, 1.5);
  EXPECT_EQ(b.zones[1].end_x, 1e300);
  EXPECT_EQ(b.zones[0].soil.name, "test clay");
  EXPECT_DOUBLE_EQ(b.zones[0].soil.n, 0.5);
  EXPECT_DOUBLE_EQ(b.zones[0].soil.friction_angle, 13 * kDeg);
  EXPECT_DOUBLE_EQ(b.zones[1].soil.kphi, 1528430.0);

  EXPECT_EQ(in.driver.start_gear, 2);
  EXPECT_EQ(in.driver.logic, ShiftLogic::report_rule);
  EXPECT_DOUBLE_EQ(in.driver.downshift_speed_in(1), 1800 * kRpm);
  EXPECT_NEAR(in.driver.upshift_speed_in(1), 376.99111843077515, 1e-12);
  EXPECT_DOUBLE_EQ(in.driver.min_time_in_gear, 1.5);
}

TEST(LoadRun, AbsentSectionsTakeTheDocumentedDefaults) {
  const RunInputs in = load_run(kData / "run_files.json");
  EXPECT_DOUBLE_EQ(in.initial.x, -8.0);
  EXPECT_DOUBLE_EQ(in.initial.speed, 1.0);
  EXPECT_TRUE(in.initial.settle);
  const Numerics n = in.numerics;
  EXPECT_EQ(n.integrator, Integrator::bs3);
  EXPECT_DOUBLE_EQ(n.time_limit, 60.0);
  EXPECT_DOUBLE_EQ(n.output_interval, 0.05);
  EXPECT_DOUBLE_EQ(n.rel_tol, 1e-4);
  EXPECT_DOUBLE_EQ(n.abs_tol, 1e-6);
  EXPECT_DOUBLE_EQ(n.min_step, 1e-9);
  EXPECT_DOUBLE_EQ(n.max_step, 0.02);
  EXPECT_EQ(n.max_steps, 2000000);
  EXPECT_DOUBLE_EQ(n.bank_grid_spacing, 0.01);
  EXPECT_EQ(n.soil_quadrature_points, 6);
  EXPECT_DOUBLE_EQ(n.slip_speed_floor, 0.05);
  EXPECT_DOUBLE_EQ(n.loading_arc_speed, 0.2);
  EXPECT_DOUBLE_EQ(n.rut_recovery, 0.0);
  EXPECT_DOUBLE_EQ(n.rest_speed, 0.002);
  EXPECT_DOUBLE_EQ(n.rest_max_step, 0.1);
  EXPECT_DOUBLE_EQ(n.gravity, 9.80665);
  EXPECT_DOUBLE_EQ(n.water_density, 1000.0);
  EXPECT_TRUE(std::isnan(in.outcome.goal_x));  // the engine uses the bank's crest
  EXPECT_DOUBLE_EQ(in.outcome.stuck_speed, 0.05);
  EXPECT_DOUBLE_EQ(in.outcome.stuck_window, 3.0);
  EXPECT_DOUBLE_EQ(in.outcome.slide_back_distance, 0.5);
  EXPECT_NEAR(in.outcome.pitch_limit, std::numbers::pi / 3, 1e-15);
  EXPECT_DOUBLE_EQ(in.outcome.body_clearance, 0.02);
}

TEST(LoadRunErrors, MissingRunFile) {
  const auto p = problems_of([] { resolve_run_file(kData / "no_such_run.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("no_such_run.json"));
  EXPECT_EQ(p[0].rule, "file not found");
}

TEST(LoadRunErrors, MissingReferencedFilesAreAllReported) {
  const auto p = problems_of([] { resolve_run_file(kData / "bad/run_missing_files.json"); });
  ASSERT_EQ(p.size(), 2u);
  for (const char* path : {"/vehicle", "/driver"}) {
    const InputProblem* q = at(p, path);
    ASSERT_NE(q, nullptr);
    EXPECT_EQ(q->file, label("bad/run_missing_files.json"));  // the file that names it
    EXPECT_NE(q->rule.find("file not found"), std::string::npos) << q->rule;
  }
  EXPECT_EQ(at(p, "/vehicle")->value, "\"../vehicles/no_such_vehicle.json\"");
  EXPECT_NE(at(p, "/vehicle")->rule.find(label("vehicles/no_such_vehicle.json")),
            std::string::npos);
}

TEST(LoadRunErrors, MalformedRunFileGivesLineAndColumn) {
  const auto p = problems_of([] { resolve_run_file(kData / "bad/run_malformed.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/run_malformed.json"));
  EXPECT_NE(p[0].rule.find("malformed JSON at line 5, column 10"), std::string::npos) << p[0].rule;
}

TEST(LoadRunErrors, MalformedReferencedFileIsNamed) {
  const auto p = problems_of([] { load_run(kData / "bad/run_malformed_ref.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/malformed_driver.json"));
  EXPECT_NE(p[0].rule.find("line 3"), std::string::npos) << p[0].rule;
}

TEST(LoadRunErrors, WrongType) {
  const auto p = with_file("/vehicle", "bad/vehicle_wrong_type.json");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/vehicle_wrong_type.json"));
  EXPECT_EQ(p[0].json_path, "/body/mass_kg");
  EXPECT_EQ(p[0].value, "\"900\"");
  EXPECT_EQ(p[0].rule, "must be a number (is string)");
}

TEST(LoadRunErrors, NegativeMass) {
  const auto p = with_file("/vehicle", "bad/vehicle_negative_mass.json");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(format_problem(p[0]),
            label("bad/vehicle_negative_mass.json") + ": /body/mass_kg: value -900: must be > 0");
}

TEST(LoadRunErrors, SoilExponentOutsideOpenInterval) {
  // run -> bank file -> soil file: the problem names the soil file.
  const auto p = problems_of([] { load_run(kData / "bad/run_bad_soil.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/soil_bad_n.json"));
  EXPECT_EQ(p[0].json_path, "/n");
  EXPECT_EQ(p[0].value, "2.5");
  EXPECT_EQ(p[0].rule, "must be in (0, 2)");
}

TEST(LoadRunErrors, NoGears) {
  const auto p = with_file("/vehicle", "bad/vehicle_no_gears.json");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/vehicle_no_gears.json"));
  EXPECT_EQ(p[0].json_path, "/drivetrain/gear_ratios");
  EXPECT_EQ(p[0].rule, "must have at least 1 element");
}

TEST(LoadRunErrors, DownshiftNotBelowUpshift) {
  const auto p = with_file("/driver", "bad/driver_downshift.json");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/driver_downshift.json"));
  EXPECT_EQ(p[0].json_path, "/downshift_rpm");
  EXPECT_EQ(p[0].value, "3600");
  EXPECT_EQ(p[0].rule, "must be < upshift_rpm (3000)");
}

TEST(LoadRunErrors, HighestGearBeyondTheVehiclesGears) {
  const auto p = problems_of([] { load_run(kData / "bad/run_too_many_gears.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, label("bad/driver_highest_gear.json"));
  EXPECT_EQ(p[0].json_path, "/highest_gear");
  EXPECT_EQ(p[0].rule, "must be <= the number of gears of the vehicle (4)");
}

TEST(LoadRunErrors, UnknownKeySuggestsTheNearest) {
  const auto p = with_file("/vehicle", "bad/vehicle_unknown_key.json");
  ASSERT_EQ(p.size(), 2u);  // the misspelt key, and the required key it should have been
  const InputProblem* unknown = at(p, "/axles/1/suspension/sprng_rate_N_per_m");
  ASSERT_NE(unknown, nullptr);
  EXPECT_EQ(unknown->file, label("bad/vehicle_unknown_key.json"));
  EXPECT_EQ(unknown->rule, "unknown key; did you mean \"spring_rate_N_per_m\"?");
  const InputProblem* missing = at(p, "/axles/1/suspension/spring_rate_N_per_m");
  ASSERT_NE(missing, nullptr);
  EXPECT_EQ(missing->rule, "required key missing");
}

TEST(LoadRunErrors, AllProblemsOfOneFileAreReportedAtOnce) {
  try {
    load_run(kData / "bad/run_many_problems.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::vector<InputProblem>& p = e.problems();
    const std::vector<std::pair<std::string, std::string>> expected = {
        {"/name", "required key missing"},
        {"/initial/speed_m_s", "must be >= 0"},
        {"/initial/settle", "must be a boolean (is string)"},
        {"/simulation/soil_quadrature_points", "must be an integer"},
        {"/simulation/max_steps", "must be an integer >= 1"},
        {"/simulation/rel_tol", "must be > 0"},
        {"/outcome/pitch_limit_deg", "must be in (0, 90]"},
        {"/simulaton", "unknown key; did you mean \"simulation\"?"},
    };
    ASSERT_EQ(p.size(), expected.size()) << e.what();
    for (const auto& [path, rule] : expected) {
      const InputProblem* q = at(p, path);
      ASSERT_NE(q, nullptr);
      EXPECT_EQ(q->file, label("bad/run_many_problems.json"));
      EXPECT_EQ(q->rule, rule) << path;
    }
    // what(): one line per problem.
    const std::string what = e.what();
    EXPECT_EQ(static_cast<std::size_t>(std::count(what.begin(), what.end(), '\n')), p.size() - 1);
  }
}

TEST(LoadRunErrors, InMemoryEditsAreReportedAgainstTheFileAndFullPointer) {
  ResolvedRun run = resolve_run_file(kData / "run_inline.json");
  run.doc["vehicle"]["axles"][0]["suspension"]["spring_rate_N_per_m"] = -3;
  const auto p = problems_of([&] { parse_run(run); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(format_problem(p[0]),
            label("run_inline.json") +
                ": /vehicle/axles/0/suspension/spring_rate_N_per_m: value -3: must be > 0");
}

TEST(LoadRunErrors, CrossKeyRules) {
  ResolvedRun run = resolve_run_file(kData / "run_inline.json");
  nlohmann::json& v = run.doc["vehicle"];
  v["body"]["boxes"][0]["x_rear_m"] = 1.7;                    // not < x_front_m
  v["axles"][0]["wheel"]["rim_radius_m"] = 0.35;              // not < radius_m
  v["axles"][0]["suspension"]["rebound_stop_drop_m"] = 0.38;  // not > bump_stop_drop_m
  v["drivetrain"]["engine_map"]["rpm"] = {1000, 1000, 4000};  // not increasing
  v["drivetrain"]["engine_map"]["torque_N_m"] = {90, 160};    // length differs
  run.doc["bank"]["profile"] = {{"points", {{0, 0}, {1, 1}, {2, 2}, {3, 3}}}};  // both shapes
  run.doc["bank"]["soil_zones"][0]["end_x_m"] = 5;  // last zone has none
  run.doc["bank"]["soil_zones"][0]["soil"]["kc_N_per_m_n1"] = 0;
  run.doc["bank"]["soil_zones"][0]["soil"]["kphi_N_per_m_n2"] = 0;
  run.doc["initial"].erase("elevation_m");     // required when settle is false
  run.doc["simulation"]["max_step_s"] = 1e-9;  // below min_step_s
  run.doc["driver"]["start_gear"] = 4;         // beyond highest_gear
  run.doc["driver"]["logic"] = "clever";
  run.doc["simulation"]["integrator"] = "rk4";
  run.doc["description"] = 7;
  const auto p = problems_of([&] { parse_run(run); });
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"/vehicle/body/boxes/0/x_rear_m", "must be < x_front_m (1.7)"},
      {"/vehicle/axles/0/wheel/rim_radius_m", "must be < radius_m (0.35)"},
      {"/vehicle/axles/0/suspension/rebound_stop_drop_m", "must be > bump_stop_drop_m (0.38)"},
      {"/vehicle/drivetrain/engine_map/rpm/1", "rpm must be strictly increasing (previous 1000)"},
      {"/vehicle/drivetrain/engine_map/torque_N_m", "must have as many entries as rpm (3)"},
      {"/bank", "must have exactly one of \"profile\" and \"parametric\""},
      {"/bank/soil_zones/0/end_x_m",
       "must not be given for the last zone (it extends to +infinity)"},
      {"/bank/soil_zones/0/soil/kphi_N_per_m_n2", "kc_N_per_m_n1 + kphi_N_per_m_n2 must be > 0"},
      {"/initial/elevation_m", "required key missing"},
      {"/simulation/max_step_s", "must be >= min_step_s (1e-08)"},
      {"/driver/start_gear", "must be in [lowest_gear, highest_gear] = [1, 3]"},
      {"/driver/logic", "must be one of \"hysteresis\", \"report_rule\""},
      {"/simulation/integrator", "must be one of \"bs3\", \"dopri5\""},
      {"/description", "must be a string (is number)"},
  };
  EXPECT_EQ(p.size(), expected.size());
  for (const auto& [path, rule] : expected) {
    const InputProblem* q = at(p, path);
    if (q != nullptr) {
      EXPECT_EQ(q->rule, rule) << path;
    }
  }
}

TEST(LoadRunErrors, ProfileAndZoneOrderRules) {
  ResolvedRun run = resolve_run_file(kData / "run_files.json");
  nlohmann::json& bank = run.doc["bank"];
  bank["profile"]["points"][3][0] = -3;  // not increasing
  bank["profile"]["points"][4] = 7;      // not a point
  bank["soil_zones"].insert(bank["soil_zones"].begin() + 1,
                            bank["soil_zones"][0]);  // end 1.5 twice
  const auto p = problems_of([&] { parse_run(run); });
  ASSERT_EQ(p.size(), 3u);
  const std::string bank_file = label("banks/test_profile_bank.json");
  const InputProblem* x = at(p, "/profile/points/3/0");
  ASSERT_NE(x, nullptr);
  EXPECT_EQ(x->file, bank_file);
  EXPECT_EQ(x->rule, "x must be strictly increasing (previous 0)");
  ASSERT_NE(at(p, "/profile/points/4"), nullptr);
  EXPECT_EQ(at(p, "/profile/points/4")->rule, "must be a point [x_m, elevation_m]");
  // end_x_m of a zone is the bank file's (only the zone's soil came from a soil file).
  ASSERT_NE(at(p, "/soil_zones/1/end_x_m"), nullptr);
  EXPECT_EQ(at(p, "/soil_zones/1/end_x_m")->rule, "must be > end_x_m of the previous zone (1.5)");
}

}  // namespace
}  // namespace egress::io
