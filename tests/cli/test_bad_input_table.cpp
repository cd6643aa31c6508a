// The bad-input catalogue: every case exits with its documented code (2 invalid input or
// arguments, 3 an output that cannot be written) and a message that names what a user needs to
// fix it (file, JSON path, value, rule), and none is a crash (a signal) or an internal error
// (exit 1). Each case is one row: a run file made from tests/cli/data/run_inline.json (every
// object inline, so JSON paths are in one file) with one change, or raw text, plus arguments.
//
// Rules checked on every row: the exit code; each expected message part on stderr; nothing on
// stdout; no "internal error"; no output folder left behind by a refused run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using egress::test::quote;
using egress::test::read_text;
using egress::test::write_text;
using nlohmann::json;

const fs::path kSource = EGRESS_SOURCE_DIR;
const fs::path kBin = fs::path(EGRESS_STUDY_EXE).parent_path();

enum class Program { sim, study, optimize, report };

struct Case {
  std::string name;
  Program program = Program::sim;
  /// Changes the inline run (ignored when raw is set).
  std::function<void(json&)> edit;
  std::string raw;   ///< file text instead of the edited run ("" = use edit)
  std::string args;  ///< after the input file; {DIR} is the test's folder
  int code = 2;
  std::vector<std::string> parts;  ///< each must appear on stderr
  bool no_input_file = false;      ///< args alone (the file is not passed)
  bool default_out = false;  ///< egress-sim without --out (the default folder results/<name>/)
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

json base_run() { return json::parse(read_text(kSource / "tests/cli/data/run_inline.json")); }

const std::string kDeep(100000, '[');

std::vector<Case> catalogue() {
  std::vector<Case> c;
  const auto edit = [](std::string pointer, json value) {
    return [pointer, value](json& d) { d[json::json_pointer(pointer)] = value; };
  };
  const auto erase = [](std::string parent, std::string key) {
    return [parent, key](json& d) { d[json::json_pointer(parent)].erase(key); };
  };
  // ---- malformed or hostile text
  c.push_back(
      {"empty file", Program::sim, {}, " ", "", 2, {"run.json", "malformed JSON", "line 1"}});
  c.push_back({"100000 nested arrays",
               Program::sim,
               {},
               kDeep,
               "",
               2,
               {"run.json", "nested deeper than 64"}});
  c.push_back({"nested arrays in a value",
               Program::sim,
               {},
               "{\"name\": \"x\", \"vehicle\": " + std::string(200, '[') + "}",
               "",
               2,
               {"/vehicle/0/0", "nested deeper than 64"}});
  c.push_back({"number beyond double range",
               Program::sim,
               {},
               replace_all(base_run().dump(1), "\"slope_deg\": 15", "\"slope_deg\": 1e309"),
               "",
               2,
               {"run.json", "/bank/parametric/slope_deg", "1e309", "out of the range of a double",
                "line"}});
  c.push_back({"negative number beyond range",
               Program::sim,
               {},
               replace_all(base_run().dump(1), "\"mass_kg\": 939", "\"mass_kg\": -1e400"),
               "",
               2,
               {"/vehicle/body/mass_kg", "-1e400", "out of the range"}});
  c.push_back({"NaN literal",
               Program::sim,
               {},
               replace_all(base_run().dump(1), "\"mass_kg\": 939", "\"mass_kg\": NaN"),
               "",
               2,
               {"malformed JSON", "line"}});
  c.push_back(
      {"trailing garbage", Program::sim, {}, base_run().dump() + " x", "", 2, {"malformed JSON"}});
  c.push_back({"not an object", Program::sim, {}, "42", "", 2, {"run.json", "object"}});
  c.push_back({"binary bytes",
               Program::sim,
               {},
               std::string("\x00\xff\xfe", 3),
               "",
               2,
               {"malformed JSON"}});
  // ---- structure
  c.push_back({"unknown top-level key",
               Program::sim,
               edit("/vehicel", 1),
               "",
               "",
               2,
               {"/vehicel", "unknown key", "vehicle"}});
  c.push_back(
      {"missing vehicle", Program::sim, erase("", "vehicle"), "", "", 2, {"/vehicle", "required"}});
  c.push_back(
      {"vehicle a number", Program::sim, edit("/vehicle", 3), "", "", 2, {"/vehicle", "object"}});
  c.push_back({"vehicle file missing",
               Program::sim,
               edit("/vehicle", "no_such_vehicle.json"),
               "",
               "",
               2,
               {"/vehicle", "no_such_vehicle.json", "file not found"}});
  c.push_back({"vehicle file a folder",
               Program::sim,
               edit("/vehicle", "."),
               "",
               "",
               2,
               {"/vehicle", "directory"}});
  c.push_back({"bank with profile and parametric",
               Program::sim,
               edit("/bank/profile", json::object()),
               "",
               "",
               2,
               {"/bank", "exactly one of"}});
  c.push_back({"profile of 2 points",
               Program::sim,
               [](json& d) {
                 d["bank"].erase("parametric");
                 d["bank"]["profile"] = {{"points", {{0, 0}, {1, 1}}}};
               },
               "",
               "",
               2,
               {"/bank/profile/points", "at least 4"}});
  c.push_back({"no soil zones",
               Program::sim,
               edit("/bank/soil_zones", json::array()),
               "",
               "",
               2,
               {"/bank/soil_zones", "at least 1"}});
  c.push_back({"end_x_m on the last zone",
               Program::sim,
               edit("/bank/soil_zones/0/end_x_m", 3),
               "",
               "",
               2,
               {"/bank/soil_zones/0/end_x_m", "last zone"}});
  c.push_back({"empty gear ratios",
               Program::sim,
               edit("/vehicle/drivetrain/gear_ratios", json::array()),
               "",
               "",
               2,
               {"/vehicle/drivetrain/gear_ratios", "at least 1"}});
  c.push_back({"no axles",
               Program::sim,
               edit("/vehicle/axles", json::array()),
               "",
               "",
               2,
               {"/vehicle/axles"}});
  // ---- values and rules
  c.push_back({"mass a string",
               Program::sim,
               edit("/vehicle/body/mass_kg", "939"),
               "",
               "",
               2,
               {"/vehicle/body/mass_kg", "\"939\"", "must be a number"}});
  c.push_back({"mass negative",
               Program::sim,
               edit("/vehicle/body/mass_kg", -939),
               "",
               "",
               2,
               {"/vehicle/body/mass_kg", "-939", "> 0"}});
  c.push_back({"fording depth negative",
               Program::sim,
               edit("/vehicle/fording_depth_m", -1.5),
               "",
               "",
               2,
               {"run.json", "/vehicle/fording_depth_m", "-1.5", "> 0"}});
  c.push_back({"fording depth a string",
               Program::sim,
               edit("/vehicle/fording_depth_m", "1.5 m"),
               "",
               "",
               2,
               {"run.json", "/vehicle/fording_depth_m", "\"1.5 m\"", "must be a number"}});
  c.push_back({"slope 90 deg",
               Program::sim,
               edit("/bank/parametric/slope_deg", 90),
               "",
               "",
               2,
               {"/bank/parametric/slope_deg", "90", "(0, 80)"}});
  c.push_back({"soil exponent 2.5",
               Program::sim,
               edit("/bank/soil_zones/0/soil/n", 2.5),
               "",
               "",
               2,
               {"/bank/soil_zones/0/soil/n", "2.5", "(0, 2)"}});
  c.push_back({"friction angle 70",
               Program::sim,
               edit("/bank/soil_zones/0/soil/friction_angle_deg", 70),
               "",
               "",
               2,
               {"friction_angle_deg", "70", "[0, 60]"}});
  c.push_back({"highest gear above the gearbox",
               Program::sim,
               edit("/driver/highest_gear", 7),
               "",
               "",
               2,
               {"/driver/highest_gear", "7", "number of gears"}});
  c.push_back({"start gear outside the range",
               Program::sim,
               edit("/driver/start_gear", 9),
               "",
               "",
               2,
               {"/driver/start_gear", "9"}});
  c.push_back({"downshift above upshift",
               Program::sim,
               edit("/driver/downshift_rpm", 3900),
               "",
               "",
               2,
               {"/driver/downshift_rpm", "3900", "upshift_rpm"}});
  // ---- the driver's levers (per-gear shift points, hold rule, throttle, approach speed) and
  // the drivetrain's (closed-throttle drag, shift time): each message names the entry
  c.push_back({"per-gear downshift above its gear's upshift",
               Program::sim,
               edit("/driver/downshift_rpm", json::array({1600, 1600, 3900, 1600})),
               "",
               "",
               2,
               {"/driver/downshift_rpm/2", "3900", "upshift_rpm"}});
  c.push_back({"per-gear upshift not positive",
               Program::sim,
               edit("/driver/upshift_rpm", json::array({3800, 0, 3800, 3800})),
               "",
               "",
               2,
               {"/driver/upshift_rpm/1", "must be > 0"}});
  c.push_back({"per-gear upshift of the wrong length",
               Program::sim,
               edit("/driver/upshift_rpm", json::array({3800, 3800})),
               "",
               "",
               2,
               {"/driver/upshift_rpm", "highest_gear (4)"}});
  c.push_back({"hold gear outside the range",
               Program::sim,
               edit("/driver/hold_gear_on_bank", json{{"gear", 5}, {"from_toe_m", 2}}),
               "",
               "",
               2,
               {"/driver/hold_gear_on_bank/gear", "5", "[1, 4]"}});
  c.push_back({"hold distance negative",
               Program::sim,
               edit("/driver/hold_gear_on_bank", json{{"gear", 1}, {"from_toe_m", -1}}),
               "",
               "",
               2,
               {"/driver/hold_gear_on_bank/from_toe_m", "-1", ">= 0"}});
  c.push_back({"throttle above 1",
               Program::sim,
               edit("/driver/throttle", 1.5),
               "",
               "",
               2,
               {"/driver/throttle", "1.5", "[0, 1]"}});
  c.push_back({"approach speed negative",
               Program::sim,
               edit("/driver/approach_speed_m_s", -2),
               "",
               "",
               2,
               {"/driver/approach_speed_m_s", "-2", ">= 0"}});
  c.push_back({"closed-throttle drag negative",
               Program::sim,
               edit("/vehicle/drivetrain/closed_throttle_drag_N_m", -5),
               "",
               "",
               2,
               {"/vehicle/drivetrain/closed_throttle_drag_N_m", "-5", ">= 0"}});
  c.push_back({"shift time negative",
               Program::sim,
               edit("/vehicle/drivetrain/shift_time_s", -0.1),
               "",
               "",
               2,
               {"/vehicle/drivetrain/shift_time_s", "-0.1", ">= 0"}});
  // ---- the slip limiter (driver slip_limit): each key's path, value and rule
  c.push_back({"slip limit without a target",
               Program::sim,
               edit("/driver/slip_limit", json{{"throttle_step", 0.1}}),
               "",
               "",
               2,
               {"/driver/slip_limit/target", "required"}});
  c.push_back({"slip limit target 0",
               Program::sim,
               edit("/driver/slip_limit", json{{"target", 0}}),
               "",
               "",
               2,
               {"/driver/slip_limit/target", "value 0", "(0, 1]"}});
  c.push_back({"slip limit target above 1",
               Program::sim,
               edit("/driver/slip_limit", json{{"target", 1.5}}),
               "",
               "",
               2,
               {"/driver/slip_limit/target", "1.5", "(0, 1]"}});
  c.push_back({"slip limit step 0",
               Program::sim,
               edit("/driver/slip_limit", json{{"target", 0.3}, {"throttle_step", 0}}),
               "",
               "",
               2,
               {"/driver/slip_limit/throttle_step", "value 0", "(0, 1]"}});
  c.push_back({"slip limit floor above the throttle",
               Program::sim,
               edit("/driver", json{{"name", "d"},
                                    {"highest_gear", 4},
                                    {"upshift_rpm", 3800},
                                    {"downshift_rpm", 1600},
                                    {"throttle", 0.5},
                                    {"slip_limit", {{"target", 0.3}, {"min_throttle", 0.7}}}}),
               "",
               "",
               2,
               {"/driver/slip_limit/min_throttle", "0.7", "<= throttle (0.5)"}});
  c.push_back({"slip limit interval too short",
               Program::sim,
               edit("/driver/slip_limit", json{{"target", 0.3}, {"interval_s", 1e-4}}),
               "",
               "",
               2,
               {"/driver/slip_limit/interval_s", "0.0001", ">= 0.001"}});
  c.push_back({"slip limit unknown key",
               Program::sim,
               edit("/driver/slip_limit", json{{"target", 0.3}, {"throttle_stp", 0.1}}),
               "",
               "",
               2,
               {"/driver/slip_limit/throttle_stp", "unknown key", "throttle_step"}});
  c.push_back({"slip limit not an object",
               Program::sim,
               edit("/driver/slip_limit", 0.3),
               "",
               "",
               2,
               {"/driver/slip_limit", "0.3", "object"}});
  c.push_back({"unknown shift logic",
               Program::sim,
               edit("/driver/logic", "fast"),
               "",
               "",
               2,
               {"/driver/logic", "\"fast\""}});
  c.push_back({"time limit negative",
               Program::sim,
               edit("/simulation/time_limit_s", -1),
               "",
               "",
               2,
               {"/simulation/time_limit_s", "-1", "> 0"}});
  c.push_back({"grid spacing 1e-9 m",
               Program::sim,
               edit("/simulation/bank_grid_spacing_m", 1e-9),
               "",
               "",
               2,
               {"/simulation/bank_grid_spacing_m", "1e-09", "grid points", "at most 1000000"}});
  c.push_back({"grid spacing 1e-6 m",
               Program::sim,
               edit("/simulation/bank_grid_spacing_m", 1e-6),
               "",
               "",
               2,
               {"/simulation/bank_grid_spacing_m", "grid points"}});
  c.push_back({"output interval 1e-7 s",
               Program::sim,
               edit("/simulation/output_interval_s", 1e-7),
               "",
               "",
               2,
               {"/simulation/output_interval_s", "1e-07", "history rows", "at most 1000000"}});
  c.push_back({"long run at the default interval",
               Program::sim,
               [](json& d) {
                 d["simulation"]["time_limit_s"] = 1e6;
                 d["simulation"].erase("output_interval_s");
               },
               "",
               "",
               2,
               {"/simulation/output_interval_s", "history rows", "(the default)"}});
  c.push_back({"quadrature points 1",
               Program::sim,
               edit("/simulation/soil_quadrature_points", 1),
               "",
               "",
               2,
               {"/simulation/soil_quadrature_points", "1"}});
  c.push_back({"max steps 0",
               Program::sim,
               edit("/simulation/max_steps", 0),
               "",
               "",
               2,
               {"/simulation/max_steps", "0"}});
  c.push_back({"rut recovery 0.9",
               Program::sim,
               edit("/simulation/rut_recovery_fraction", 0.9),
               "",
               "",
               2,
               {"/simulation/rut_recovery_fraction", "0.9", "[0, 0.5]"}});
  c.push_back({"pitch limit 0",
               Program::sim,
               edit("/outcome/pitch_limit_deg", 0),
               "",
               "",
               2,
               {"/outcome/pitch_limit_deg", "0"}});
  c.push_back({"name with a slash, no --out",
               Program::sim,
               edit("/name", "a/b"),
               "",
               "",
               2,
               {"/name", "\"a/b\"", "--out"},
               false,
               true});
  c.push_back({"empty name, no --out",
               Program::sim,
               edit("/name", ""),
               "",
               "",
               2,
               {"/name", "output folder"},
               false,
               true});
  // ---- the command line of egress-sim
  c.push_back({"--set without =",
               Program::sim,
               {},
               "",
               "--set /bank/parametric/slope_deg",
               2,
               {"--set", "PATH=VALUE"}});
  c.push_back({"--set neither pointer nor dotted",
               Program::sim,
               {},
               "",
               "--set bank/parametric/slope_deg=25",
               2,
               {"--set", "bank/parametric/slope_deg", "dotted"}});
  c.push_back({"--set dotted with an empty part",
               Program::sim,
               {},
               "",
               "--set bank..slope_deg=25",
               2,
               {"--set", "empty part"}});
  c.push_back({"--set bad escape", Program::sim, {}, "", "--set /bank/a~2b=1", 2, {"--set", "~"}});
  c.push_back({"--set typo in a parent",
               Program::sim,
               {},
               "",
               "--set /bank/parametrik/slope_deg=25",
               2,
               {"--set", "/bank/parametrik", "parametric"}});
  c.push_back({"--set dotted typo",
               Program::sim,
               {},
               "",
               "--set bank.parametrik.slope_deg=25",
               2,
               {"--set", "/bank/parametrik", "parametric"}});
  c.push_back({"--set value beyond range",
               Program::sim,
               {},
               "",
               "--set /bank/water_level_m=1e400",
               2,
               {"--set", "/bank/water_level_m", "1e400", "out of the range"}});
  c.push_back({"--set index out of range",
               Program::sim,
               {},
               "",
               "--set /bank/soil_zones/5/n=1",
               2,
               {"--set", "/bank/soil_zones/5"}});
  c.push_back({"--set breaks a rule",
               Program::sim,
               {},
               "",
               "--set bank.parametric.slope_deg=95",
               2,
               {"--set", "/bank/parametric/slope_deg", "95"}});
  c.push_back({"unknown option", Program::sim, {}, "", "--frobnicate", 2, {"--frobnicate"}});
  c.push_back({"missing run file",
               Program::sim,
               {},
               "",
               "{DIR}/none.json",
               2,
               {"none.json", "not found"},
               true});
  c.push_back({"output folder under a file",
               Program::sim,
               {},
               "",
               "--out {DIR}/a_file/out",
               3,
               {"cannot write", "a_file", "--out"}});
  // ---- the other programs' command lines
  c.push_back({"study -j -1",
               Program::study,
               {},
               "",
               "{SRC}/studies/grid.json -j -1",
               2,
               {"--threads", "whole number", "'-1'"},
               true});
  c.push_back({"study -j x",
               Program::study,
               {},
               "",
               "{SRC}/studies/grid.json -j x",
               2,
               {"whole number"},
               true});
  c.push_back({"study bad shard",
               Program::study,
               {},
               "",
               "{SRC}/studies/grid.json --shard 3/2",
               2,
               {"--shard", "K/N"},
               true});
  c.push_back({"study design of 100000 nested arrays",
               Program::study,
               {},
               kDeep,
               "",
               2,
               {"nested deeper than 64"}});
  c.push_back({"study design number beyond range",
               Program::study,
               {},
               "{\"name\": \"d\", \"base\": 1e400}",
               "",
               2,
               {"/base", "1e400", "out of the range"}});
  c.push_back({"study output folder under a file",
               Program::study,
               {},
               "",
               "{SRC}/studies/grid.json --out {DIR}/a_file/out",
               3,
               {"cannot write", "a_file", "--out"},
               true});
  c.push_back({"optimize -j -1",
               Program::optimize,
               {},
               "",
               "{SRC}/studies/driver.json -j -1",
               2,
               {"whole number", "'-1'"},
               true});
  c.push_back({"optimize --max-evaluations 0",
               Program::optimize,
               {},
               "",
               "{SRC}/studies/driver.json --max-evaluations 0",
               2,
               {"--max-evaluations", "whole number >= 1"},
               true});
  c.push_back({"optimize budget below the minimum",
               Program::optimize,
               {},
               "",
               "{SRC}/studies/driver.json --max-evaluations 5 --out {DIR}/out",
               2,
               {"invalid input", "--max-evaluations", "value 5", "must be >="},
               true});
  c.push_back({"optimize output folder under a file",
               Program::optimize,
               {},
               "",
               "{SRC}/studies/driver.json --out {DIR}/a_file/out",
               3,
               {"cannot write", "a_file", "--out"},
               true});
  c.push_back({"report of a file",
               Program::report,
               {},
               "",
               "{DIR}/a_file",
               2,
               {"a_file", "not a folder"},
               true});
  c.push_back({"report of an empty folder",
               Program::report,
               {},
               "",
               "{DIR}",
               2,
               {"not an output folder"},
               true});
  return c;
}

class BadInputTable : public ::testing::TestWithParam<Case> {};

std::string test_name(const ::testing::TestParamInfo<Case>& info) {
  std::string n;
  for (const char ch : info.param.name)
    n += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  return n;
}

TEST_P(BadInputTable, ExitsWithItsCodeAndNamesTheProblem) {
  const Case& k = GetParam();
  const fs::path dir = fs::temp_directory_path() /
                       ("egress_bad_" + test_name({k, 0}) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_text(dir / "a_file", "x");
  const fs::path input = dir / (k.program == Program::study ? "design.json" : "run.json");
  if (!k.raw.empty()) {
    write_text(input, k.raw);
  } else {
    json run = base_run();
    if (k.edit) k.edit(run);
    write_text(input, run.dump(1));
  }
  const char* exe = k.program == Program::sim        ? "egress-sim"
                    : k.program == Program::study    ? "egress-study"
                    : k.program == Program::optimize ? "egress-optimize"
                                                     : "egress-report";
  std::string args =
      replace_all(replace_all(k.args, "{DIR}", dir.string()), "{SRC}", kSource.string());
  const bool pass_file = !k.no_input_file;
  if (k.program == Program::sim && !k.default_out && args.find("--out") == std::string::npos) {
    args += " --out " + quote(dir / "out");
  }
  const std::string cmd = "cd " + quote(dir) + " && " + quote(kBin / exe) + " " +
                          (pass_file ? quote(input) + " " : "") + args + " >" +
                          quote(dir / "stdout") + " 2>" + quote(dir / "stderr") + " </dev/null";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(status != -1 && WIFEXITED(status)) << k.name << ": did not exit normally (signal?)\n"
                                                 << cmd;
  const std::string err = read_text(dir / "stderr"), out = read_text(dir / "stdout");
  EXPECT_EQ(WEXITSTATUS(status), k.code) << k.name << "\n" << cmd << "\nstderr:\n" << err;
  EXPECT_EQ(err.find("internal error"), std::string::npos) << err;
  for (const std::string& part : k.parts)
    EXPECT_NE(err.find(part), std::string::npos) << "\"" << part << "\" not in:\n" << err;
  if (k.program == Program::sim) {
    EXPECT_EQ(out, "") << "stdout of a refused run";
    EXPECT_FALSE(fs::exists(dir / "out") || fs::exists(dir / "results"))
        << "a refused run wrote its output folder";
  }
  if (!HasFailure()) fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputTable, ::testing::ValuesIn(catalogue()), test_name);

TEST(BadInputTableSize, AtLeastFortyCases) { EXPECT_GE(catalogue().size(), 40u); }

}  // namespace

namespace {

// The four programs' --help: the same shape. "Usage: PROGRAM [OPTIONS] ARG" with the positional
// argument in upper case, a footer of exit codes (naming 2 and 3) and the documentation, and
// --version giving "PROGRAM VERSION (COMMIT)".
TEST(ConsistentHelp, EveryProgramHasTheSameUsageShapeAndFooter) {
  const std::vector<std::pair<std::string, std::string>> programs = {{"egress-sim", "RUN"},
                                                                     {"egress-study", "DESIGN"},
                                                                     {"egress-optimize", "DRIVER"},
                                                                     {"egress-report", "DIR"}};
  const fs::path out =
      fs::temp_directory_path() / ("egress_help_" + std::to_string(::getpid()) + ".txt");
  for (const auto& [exe, arg] : programs) {
    ASSERT_EQ(std::system((quote(kBin / exe) + " --help >" + quote(out) + " 2>&1").c_str()), 0)
        << exe;
    const std::string help = read_text(out);
    EXPECT_NE(help.find("Usage: " + exe + " [OPTIONS] " + arg), std::string::npos) << help;
    EXPECT_NE(help.find("\nExit codes: 0 "), std::string::npos) << help;
    EXPECT_NE(help.find(", 2 "), std::string::npos) << help;
    EXPECT_NE(help.find(", 3 "), std::string::npos) << help;
    EXPECT_NE(help.find("1 internal error."), std::string::npos) << help;
    EXPECT_NE(help.find("\nDocumentation: docs/"), std::string::npos) << help;
    ASSERT_EQ(std::system((quote(kBin / exe) + " --version >" + quote(out) + " 2>&1").c_str()), 0)
        << exe;
    const std::string version = read_text(out);
    EXPECT_EQ(version.rfind(exe + " ", 0), 0u) << version;
    EXPECT_NE(version.find(" ("), std::string::npos) << version;
  }
  fs::remove(out);
}

}  // namespace
