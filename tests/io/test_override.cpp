// --set PATH=VALUE: numbers, strings, preset files, and the errors of a bad pointer.
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "io/validate.hpp"

namespace egress::io {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(EGRESS_SOURCE_DIR) / "tests/io/data";

constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;

ResolvedRun base_run() { return resolve_run_file(kData / "run_files.json"); }

/// The file an origin prefix maps to ("" if none).
std::string origin(const ResolvedRun& run, const std::string& prefix) {
  for (const auto& o : run.origins) {
    if (o.first == prefix) return o.second;
  }
  return "";
}

/// Changes the current directory for the life of the object.
class InDirectory {
 public:
  explicit InDirectory(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
  ~InDirectory() { fs::current_path(old_); }
  InDirectory(const InDirectory&) = delete;
  InDirectory& operator=(const InDirectory&) = delete;

 private:
  fs::path old_;
};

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

TEST(Override, SetsANumber) {
  ResolvedRun run = base_run();
  apply_override(run, "/driver/upshift_rpm=4000");
  EXPECT_EQ(run.doc["driver"]["upshift_rpm"], 4000);
  EXPECT_EQ(origin(run, "/driver/upshift_rpm"), kOverrideOrigin);
  EXPECT_DOUBLE_EQ(parse_run(run).driver.upshift_speed_in(1), 4000 * kRpm);
}

TEST(Override, ValueThatIsNotJsonIsAString) {
  ResolvedRun run = base_run();
  apply_override(run, "/name=river crossing 7");
  EXPECT_EQ(parse_run(run).name, "river crossing 7");
  apply_override(run, "/name=\"quoted\"");
  EXPECT_EQ(parse_run(run).name, "quoted");
}

TEST(Override, AddsAMissingLastKeyButNotAMissingParent) {
  ResolvedRun run = base_run();  // has no "initial" object
  const auto p = problems_of([&] { apply_override(run, "/initial/x_m=-5"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, kOverrideOrigin);
  EXPECT_EQ(p[0].json_path, "/initial/x_m");
  EXPECT_NE(p[0].rule.find("parent /initial does not exist"), std::string::npos) << p[0].rule;

  apply_override(run, "/initial={}");
  apply_override(run, "/initial/x_m=-5");
  apply_override(run, "/bank/soil_zones/0/soil/description=\"set on the command line\"");
  EXPECT_DOUBLE_EQ(parse_run(run).initial.x, -5.0);
}

TEST(Override, BadPointersAreErrorsNamingThePointer) {
  ResolvedRun run = base_run();
  const nlohmann::json before = run.doc;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/bank/profil/points=[]", "parent /bank/profil does not exist; did you mean \"profile\"?"},
      {"/vehicle/axles/7/x_m=1", "parent /vehicle/axles/7 does not exist"},
      {"/vehicle/axles/01/x_m=1", "parent /vehicle/axles/01 does not exist"},
      {"/name/first=1", "/name is a string, not an object or array"},
      {"/vehicle/drivetrain/gear_ratios/9=1", "array index 9 out of range"},
      {"/a~2b=1", "bad escape"},
      {"bank/x=1", "must be a JSON Pointer (\"/bank/parametric/slope_deg\") or a dotted path"},
      {"bank..x=1", "dotted path has an empty part"},
  };
  for (const auto& c : cases) {
    const std::string& assignment = c.first;
    const std::string& rule = c.second;
    const auto p = problems_of([&] { apply_override(run, assignment); });
    ASSERT_EQ(p.size(), 1u) << assignment;
    EXPECT_EQ(p[0].file, kOverrideOrigin);
    EXPECT_EQ(p[0].json_path, assignment.substr(0, assignment.find('='))) << assignment;
    EXPECT_NE(p[0].rule.find(rule), std::string::npos) << assignment << ": " << p[0].rule;
  }
  const auto p = problems_of([&] { apply_override(run, "/name"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].rule, "must be PATH=VALUE");
  EXPECT_EQ(run.doc, before);
}

TEST(Override, DottedPathIsTheSameAsTheJsonPointer) {
  // The form design factors accept: "a.b.c" is "/a/b/c"; a key with a dot needs the pointer.
  ResolvedRun dotted = base_run(), pointer = base_run();
  apply_override(dotted, "bank.water_level_m=0.25");
  apply_override(pointer, "/bank/water_level_m=0.25");
  EXPECT_EQ(dotted.doc, pointer.doc);
  EXPECT_EQ(dotted.doc["bank"]["water_level_m"], 0.25);
  EXPECT_EQ(override_pointer("name"), "/name");
  EXPECT_EQ(override_pointer("/a.b"), "/a.b");
  EXPECT_EQ(override_pointer("soil_zones.0.soil"), "/soil_zones/0/soil");
}

TEST(Override, SetsAPresetFileRelativeToTheCurrentDirectory) {
  ResolvedRun run = base_run();
  {
    const InDirectory in(kData);
    apply_override(run, "/driver=drivers/test_driver_low.json");
    // A bank file names its soils relative to its own folder.
    apply_override(run, "/bank=banks/test_parametric_bank.json");
  }
  EXPECT_EQ(origin(run, "/driver"), "drivers/test_driver_low.json");
  EXPECT_EQ(origin(run, "/bank"), "banks/test_parametric_bank.json");
  EXPECT_EQ(origin(run, "/bank/soil_zones/0/soil"), "soils/test_sand.json");
  EXPECT_EQ(origin(run, "/bank/soil_zones/1/soil"), "");  // the old bank's origins are gone
  const RunInputs in = parse_run(run);
  EXPECT_EQ(in.driver.name, "test driver, low gears");
  EXPECT_EQ(in.driver.highest_gear, 2);
  EXPECT_TRUE(in.bank.parametric);
  EXPECT_DOUBLE_EQ(in.bank.shape.slope, std::numbers::pi / 6);
  ASSERT_EQ(in.bank.zones.size(), 1u);
  EXPECT_EQ(in.bank.zones[0].soil.name, "test sand");
}

TEST(Override, SetsASoilFile) {
  ResolvedRun run = base_run();
  const std::string sand = (kData / "soils/test_sand.json").lexically_normal().generic_string();
  apply_override(run, "/bank/soil_zones/0/soil=" + sand);
  EXPECT_EQ(origin(run, "/bank/soil_zones/0/soil"), sand);
  EXPECT_EQ(parse_run(run).bank.zones[0].soil.name, "test sand");
}

TEST(Override, MissingPresetFileLeavesTheRunUnchanged) {
  ResolvedRun run = base_run();
  const nlohmann::json before = run.doc;
  const auto origins_before = run.origins;
  const auto p = problems_of([&] { apply_override(run, "/vehicle=no/such/vehicle.json"); });
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].file, kOverrideOrigin);
  EXPECT_EQ(p[0].json_path, "/vehicle");
  EXPECT_EQ(p[0].value, "\"no/such/vehicle.json\"");
  EXPECT_EQ(p[0].rule, "file not found: no/such/vehicle.json");
  EXPECT_EQ(run.doc, before);
  EXPECT_EQ(run.origins, origins_before);
}

TEST(Override, OverriddenValuesAreValidatedAndReportedAgainstSet) {
  ResolvedRun run = base_run();
  apply_override(run, "/driver/upshift_rpm=-5");
  apply_override(run, "/driver/upshft_rpm=3000");
  apply_override(run, "/vehicle/body/mass_kg=heavy");
  const auto p = problems_of([&] { parse_run(run); });
  ASSERT_EQ(p.size(), 3u);
  for (const InputProblem& q : p) EXPECT_EQ(q.file, kOverrideOrigin);
  EXPECT_EQ(format_problem(p[0]),
            "--set: /vehicle/body/mass_kg: value \"heavy\": must be a number (is string)");
  EXPECT_EQ(format_problem(p[1]), "--set: /driver/upshift_rpm: value -5: must be > 0");
  EXPECT_EQ(format_problem(p[2]),
            "--set: /driver/upshft_rpm: value 3000: unknown key; did you mean \"upshift_rpm\"?");
}

TEST(Override, AppendsToAnArray) {
  ResolvedRun run = base_run();
  apply_override(run, "/vehicle/drivetrain/gear_ratios/-=0.8");
  EXPECT_EQ(origin(run, "/vehicle/drivetrain/gear_ratios/4"), kOverrideOrigin);
  EXPECT_EQ(parse_run(run).vehicle.drivetrain.gear_ratios.size(), 5u);
}

TEST(Override, LoadRunAppliesOverridesInOrderAndReportsAllTheirErrors) {
  const RunInputs in =
      load_run(kData / "run_files.json", {"/initial={}", "/initial/x_m=-3", "/initial/x_m=-4"});
  EXPECT_DOUBLE_EQ(in.initial.x, -4.0);
  const auto p = problems_of([] {
    load_run(kData / "run_files.json", {"/nothing/here=1", "/driver=no_such_driver.json"});
  });
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].json_path, "/nothing/here");
  EXPECT_EQ(p[1].json_path, "/driver");
}

}  // namespace
}  // namespace egress::io
