// egress-sim, the program: its files, its stdout, its exit codes and its messages.
//
// Contract: egress-sim RUN.json [--out DIR] [--set PATH=VALUE]... writes DIR/summary.json,
// DIR/history.csv, DIR/bank.csv and DIR/inputs.json and prints the summary on stdout; exit 0
// when the run completed (whatever its outcome), 2 for invalid input or arguments (stderr
// names the file and the JSON path), 1 for internal errors; --help and --version exit 0.
//
// Each test runs the built executable (EGRESS_SIM_EXE) through the shell in its own temporary
// folder, with stdout and stderr captured to files. Runs are kept short (2 s of simulated
// time: tests/cli/data/run_short.json, or --set /simulation/time_limit_s=2); only the
// determinism test runs the full default run (studies/run.json, well under a second).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bank_csv.hpp"
#include "egress/io/output.hpp"
#include "egress/version.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp (its read_csv is shadowed below)

using nlohmann::json;

const fs::path kSource = fs::path(EGRESS_SOURCE_DIR);
const fs::path kData = kSource / "tests/cli/data";
const fs::path kDefaultRun = kSource / "studies/run.json";

/// A path as the loader labels it in messages.
std::string label(const fs::path& p) { return p.lexically_normal().generic_string(); }

/// Single-quoted for the shell.
json read_json(const fs::path& p) { return json::parse(read_text(p)); }

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (!line.empty() && line.back() == sep) out.emplace_back();
  return out;
}

Csv read_csv(const fs::path& p) {
  Csv csv;
  std::istringstream in(read_text(p));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (first) {
      csv.header = split(line, ',');
      first = false;
    } else {
      csv.rows.push_back(split(line, ','));
    }
  }
  return csv;
}

struct Exit {
  int code = -1;  ///< exit status; -1 if the program did not exit normally
  std::string out, err;
};

/// Each test in its own temporary folder, removed afterwards unless the test failed.
class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("egress_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (HasFailure()) {
      std::cerr << "test folder kept: " << dir_ << "\n";
    } else {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }

  /// Runs `egress-sim ARGS` (ARGS already shell-quoted) with the working directory `cwd`
  /// (default: the test folder).
  Exit run(const std::string& args, const fs::path& cwd = {}) {
    const fs::path wd = cwd.empty() ? dir_ : cwd;
    const std::string n = std::to_string(++calls_);
    const fs::path out = dir_ / ("stdout" + n + ".txt"), err = dir_ / ("stderr" + n + ".txt");
    const std::string cmd = "cd " + quote(wd) + " && " + quote(std::string(EGRESS_SIM_EXE)) + " " +
                            args + " >" + quote(out) + " 2>" + quote(err) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Exit e;
    e.code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
    e.out = read_text(out);
    e.err = read_text(err);
    return e;
  }

  /// A run that must complete: exit 0 and the four files in `out`.
  Exit run_ok(const std::string& args, const fs::path& out) {
    Exit e = run(args);
    EXPECT_EQ(e.code, 0) << "egress-sim " << args << "\nstderr:\n" << e.err;
    for (const char* f :
         {"summary.json", "timing.json", "history.csv", "bank.csv", "inputs.json"}) {
      EXPECT_TRUE(fs::is_regular_file(out / f)) << (out / f);
    }
    return e;
  }

  /// A run that must be refused as invalid: exit 2, nothing on stdout, no output folder.
  Exit run_invalid(const std::string& args) {
    const fs::path out = dir_ / "out";
    Exit e = run(args + " --out " + quote(out));
    EXPECT_EQ(e.code, 2) << "egress-sim " << args << "\nstderr:\n" << e.err;
    EXPECT_EQ(e.out, "") << "stdout of a refused run";
    EXPECT_FALSE(fs::exists(out)) << "a refused run wrote its output folder";
    EXPECT_NE(e.err, "") << "a refused run must say why on stderr";
    return e;
  }

  fs::path dir_;
  int calls_ = 0;
};

const std::vector<std::string> kSummaryKeys = {
    "outcome",        "egress_time_s", "end_time_s", "final_x_m",
    "max_pitch_deg",  "min_pitch_deg", "max_slip",   "max_sinkage_m",
    "max_engine_rpm", "gear_changes",  "steps",      "derivative_evaluations",
    "reason"};

const std::set<std::string> kOutcomes = {"egressed",     "stuck",   "slid_back",        "capsized",
                                         "high_centred", "timeout", "numerical_failure"};

/// True if `needles` appear in `hay` in this order (other items may come between).
bool in_order(const std::vector<std::string>& hay, const std::vector<std::string>& needles,
              std::string& missing) {
  std::size_t k = 0;
  for (const std::string& h : hay) {
    if (k < needles.size() && h == needles[k]) ++k;
  }
  if (k < needles.size()) missing = needles[k];
  return k == needles.size();
}

// ---------------------------------------------------------------------------------------------
// A valid run: the four files, their contents and stdout.

TEST_F(Cli, ShortRunWritesTheFourFilesAndPrintsTheSummary) {
  const fs::path out = dir_ / "out";
  const Exit e = run_ok(quote(kData / "run_short.json") + " --out " + quote(out), out);
  ASSERT_EQ(e.code, 0);

  // summary.json: every key of the contract, types, and stdout is the same JSON.
  const json summary = read_json(out / "summary.json");
  ASSERT_TRUE(summary.is_object());
  for (const std::string& k : kSummaryKeys)
    EXPECT_TRUE(summary.contains(k)) << "summary lacks " << k;
  ASSERT_TRUE(summary["outcome"].is_string());
  EXPECT_TRUE(kOutcomes.count(summary["outcome"].get<std::string>())) << summary["outcome"];
  EXPECT_TRUE(summary["reason"].is_string());
  EXPECT_NE(summary["reason"].get<std::string>(), "");
  if (summary["outcome"] == "egressed") {
    EXPECT_TRUE(summary["egress_time_s"].is_number());
  } else {
    EXPECT_TRUE(summary["egress_time_s"].is_null()) << summary["egress_time_s"];
  }
  for (const char* k : {"end_time_s", "final_x_m", "max_pitch_deg", "min_pitch_deg", "max_slip",
                        "max_sinkage_m", "max_engine_rpm"}) {
    EXPECT_TRUE(summary[k].is_number()) << k << " = " << summary[k];
  }
  EXPECT_FALSE(summary.contains("wall_time_s")) << "the wall time belongs in timing.json";
  EXPECT_TRUE(read_json(out / "timing.json")["wall_time_s"].is_number());
  for (const char* k : {"gear_changes", "steps", "derivative_evaluations"}) {
    EXPECT_TRUE(summary[k].is_number_integer()) << k << " = " << summary[k];
  }
  EXPECT_LE(summary["end_time_s"].get<double>(), 2.0 + 1e-12);
  EXPECT_GT(summary["steps"].get<long>(), 0);
  EXPECT_GT(summary["derivative_evaluations"].get<long>(), summary["steps"].get<long>());
  EXPECT_LE(summary["min_pitch_deg"].get<double>(), summary["max_pitch_deg"].get<double>());

  json printed;
  ASSERT_NO_THROW(printed = json::parse(e.out)) << "stdout is not JSON:\n" << e.out;
  EXPECT_EQ(printed, summary) << "stdout and summary.json differ";

  // inputs.json: the resolved run (file references inlined).
  const json inputs = read_json(out / "inputs.json");
  ASSERT_TRUE(inputs.is_object());
  EXPECT_EQ(inputs["name"], "cli_short");
  ASSERT_TRUE(inputs["vehicle"].is_object());
  ASSERT_TRUE(inputs["bank"].is_object());
  ASSERT_TRUE(inputs["driver"].is_object());
  EXPECT_TRUE(inputs["bank"]["soil_zones"][0]["soil"].is_object());
  ASSERT_TRUE(inputs["vehicle"]["axles"].is_array());
  const std::size_t n_axles = inputs["vehicle"]["axles"].size();
  ASSERT_EQ(n_axles, 2u);

  // history.csv: header, one row per 0.05 s, every row as wide as the header.
  const Csv h = read_csv(out / "history.csv");
  std::vector<std::string> wanted = {"t_s",
                                     "x_m",
                                     "elevation_m",
                                     "pitch_deg",
                                     "surge_speed_m_s",
                                     "wheel_speed_rad_s",
                                     "gear",
                                     "engine_rpm",
                                     "wheel_torque_N_m",
                                     "body_buoyancy_N"};
  for (std::size_t i = 1; i <= n_axles; ++i) {
    const std::string a = "axle" + std::to_string(i) + "_";
    for (const char* c : {"sinkage_m", "slip", "normal_force_N", "thrust_N"})
      wanted.push_back(a + c);
  }
  std::string missing;
  EXPECT_TRUE(in_order(h.header, wanted, missing))
      << "history.csv header lacks (or misorders) " << missing;
  ASSERT_FALSE(h.header.empty());
  EXPECT_EQ(h.header[0], "t_s");
  const std::set<std::string> unique(h.header.begin(), h.header.end());
  EXPECT_EQ(unique.size(), h.header.size()) << "duplicate column names";

  // Rows at 0, 0.05, ... up to the end time, and the final state if it falls between.
  ASSERT_GE(h.rows.size(), 3u);
  std::vector<double> t;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    ASSERT_EQ(h.rows[r].size(), h.header.size()) << "row " << r + 1 << " of history.csv";
    for (std::size_t c = 0; c < h.rows[r].size(); ++c) {
      EXPECT_NE(h.rows[r][c], "") << "empty cell, row " << r + 1 << " column " << h.header[c];
    }
    t.push_back(std::stod(h.rows[r][0]));
  }
  EXPECT_EQ(t.front(), 0.0);
  for (std::size_t r = 1; r + 1 < t.size(); ++r) {
    EXPECT_NEAR(t[r] - t[r - 1], 0.05, 1e-9) << "rows " << r << " and " << r + 1;
  }
  EXPECT_GT(t.back(), t[t.size() - 2]);
  EXPECT_LE(t.back() - t[t.size() - 2], 0.05 + 1e-9) << "rows missing before the final state";
  EXPECT_NEAR(t.back(), summary["end_time_s"].get<double>(), 1e-12)
      << "the last row is the final state";
  if (summary["outcome"] == "timeout") {
    EXPECT_NEAR(t.back(), 2.0, 1e-9);
    EXPECT_EQ(h.rows.size(), 41u) << "0, 0.05, ..., 2 s";
  }

  // bank.csv: the final bank.
  const Csv b = read_csv(out / "bank.csv");
  EXPECT_EQ(b.header,
            (std::vector<std::string>{"x_m", "original_elevation_m", "current_elevation_m"}));
  ASSERT_GT(b.rows.size(), 100u);
  for (std::size_t r = 0; r < b.rows.size(); ++r)
    ASSERT_EQ(b.rows[r].size(), 3u) << "row " << r + 1;

  // stderr: a one-line note with the outcome.
  EXPECT_NE(e.err.find(summary["outcome"].get<std::string>()), std::string::npos) << e.err;
}

TEST_F(Cli, InlineRunIsValid) {
  // run_inline.json, the base of the bad/*.json fixtures (each breaks one rule of it), must
  // itself be valid; it is a copy of the presets as they were when it was written, so it is
  // not compared with them.
  const fs::path out = dir_ / "out";
  run_ok(quote(kData / "run_inline.json") + " --out " + quote(out), out);
  EXPECT_EQ(read_json(out / "inputs.json")["name"], "cli_inline");
}

TEST_F(Cli, OutFolderIsCreatedWithItsParents) {
  const fs::path out = dir_ / "deep" / "er" / "out";
  run_ok(quote(kData / "run_short.json") + " --out " + quote(out), out);
}

// ---------------------------------------------------------------------------------------------
// Determinism (issue test 9).

TEST_F(Cli, SameRunTwiceGivesIdenticalFiles) {
  // The full default run (about 0.6 s in Release when written).
  const fs::path a = dir_ / "a", b = dir_ / "b";
  run_ok(quote(kDefaultRun) + " --out " + quote(a), a);
  run_ok(quote(kDefaultRun) + " --out " + quote(b), b);
  EXPECT_TRUE(read_text(a / "history.csv") == read_text(b / "history.csv"))
      << "history.csv differs";
  EXPECT_TRUE(read_text(a / "bank.csv") == read_text(b / "bank.csv")) << "bank.csv differs";
  json ia = read_json(a / "inputs.json"), ib = read_json(b / "inputs.json");
  ASSERT_TRUE(ia.contains("provenance"));  // differs: the --out on the command line, the date
  ia.erase("provenance");
  ib.erase("provenance");
  EXPECT_EQ(ia, ib);
  // The wall time is in timing.json: summary.json is byte-identical.
  EXPECT_EQ(read_text(a / "summary.json"), read_text(b / "summary.json"));
  EXPECT_EQ(read_text(a / "summary.json").find("wall_time"), std::string::npos);
  EXPECT_TRUE(read_json(a / "timing.json")["wall_time_s"].is_number());
}

// The printed next step runs as printed from where the user stands: the report program's path
// as egress-sim was invoked (./build/egress-report), the folder quoted for the shell.
TEST_F(Cli, NextStepNamesTheReportProgramAsInvoked) {
  const fs::path exe = fs::path(EGRESS_SIM_EXE);
  const fs::path from = exe.parent_path().parent_path();
  const std::string invoked = "./" + exe.parent_path().filename().string() + "/egress-sim";
  const fs::path out = dir_ / "a b";
  const std::string cmd = "cd " + quote(from) + " && " + invoked + " " +
                          quote(kData / "run_short.json") + " --out " + quote(out) + " 2>" +
                          quote(dir_ / "err.txt") + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string err = read_text(dir_ / "err.txt");
  const std::string want = "Report: ./" + exe.parent_path().filename().string() +
                           "/egress-report '" + out.generic_string() + "/'";
  EXPECT_NE(err.find(want), std::string::npos) << err;
}

// A file for another program is named as such, with the program to use.
TEST_F(Cli, AFileForAnotherProgramIsNamedAsSuch) {
  Exit e = run_invalid(quote(kSource / "studies/grid.json"));
  EXPECT_NE(e.err.find("this is a study design"), std::string::npos) << e.err;
  EXPECT_NE(
      e.err.find("use " + (fs::path(EGRESS_SIM_EXE).parent_path() / "egress-study").string() + " "),
      std::string::npos)
      << e.err;
  EXPECT_EQ(e.err.find("unknown key"), std::string::npos) << e.err;
  e = run_invalid(quote(kSource / "studies/driver.json"));
  EXPECT_NE(e.err.find("this is a driver search file"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("use " +
                       (fs::path(EGRESS_SIM_EXE).parent_path() / "egress-optimize").string() + " "),
            std::string::npos)
      << e.err;
}

// --set without --out does not silently replace a run made from other inputs in the default
// folder results/<name>/: refused (exit 3, nothing written) with how to proceed; the same run
// again replaces it; --force replaces it.
TEST_F(Cli, DefaultFolderHoldingARunOfOtherInputsIsNotReplaced) {
  const std::string run_file = quote(kData / "run_short.json");
  const fs::path dir = dir_ / "results" / "cli_short";
  ASSERT_EQ(run(run_file).code, 0);
  ASSERT_EQ(run(run_file).code, 0) << "the same run again replaces its own outputs";
  const std::string summary = read_text(dir / "summary.json");
  const std::string inputs = read_text(dir / "inputs.json");
  const Exit refused = run(run_file + " --set /bank/parametric/slope_deg=25");
  EXPECT_EQ(refused.code, 3) << refused.err;
  EXPECT_EQ(refused.out, "");
  for (const char* part :
       {"results/cli_short/ holds a run made from other inputs",
        "/bank/parametric/slope_deg: 15 there, 25 now", "--out DIR", "--force"}) {
    EXPECT_NE(refused.err.find(part), std::string::npos) << part << "\n" << refused.err;
  }
  EXPECT_EQ(read_text(dir / "summary.json"), summary) << "the refused run wrote summary.json";
  EXPECT_EQ(read_text(dir / "inputs.json"), inputs);
  const Exit forced = run(run_file + " --set /bank/parametric/slope_deg=25 --force");
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_EQ(read_json(dir / "inputs.json")["bank"]["parametric"]["slope_deg"], 25);
  // An explicit --out is the user's choice: no check.
  ASSERT_EQ(run(run_file + " --out " + quote(dir)).code, 0);
  EXPECT_EQ(read_json(dir / "inputs.json")["bank"]["parametric"]["slope_deg"], 15);
}

// inputs.json records how it was made: the command line, the overrides, the version, the
// commit and the date; it runs again as a run file (the record is not an input) to the same
// results.
TEST_F(Cli, InputsJsonRecordsProvenanceAndRunsAgain) {
  const fs::path a = dir_ / "a", b = dir_ / "b";
  const std::string args = quote(kData / "run_short.json") +
                           " --set /bank/parametric/slope_deg=25 --set simulation.time_limit_s=1" +
                           " --out " + quote(a);
  run_ok(args, a);
  const json p = read_json(a / "inputs.json")["provenance"];
  ASSERT_TRUE(p.is_object()) << read_text(a / "inputs.json");
  EXPECT_EQ(p["program"], "egress-sim");
  EXPECT_EQ(p["version"], egress::kVersion);
  EXPECT_EQ(p["git_commit"], egress::kGitCommit);
  EXPECT_NE(p["git_commit"].get<std::string>(), "");
  ASSERT_TRUE(p["command_line"].is_array());
  ASSERT_EQ(p["command_line"].size(), 8u) << p["command_line"];
  EXPECT_EQ(p["command_line"][0], std::string(EGRESS_SIM_EXE));
  EXPECT_EQ(p["command_line"][2], "--set");
  EXPECT_EQ(p["command_line"][7], a.string());
  EXPECT_EQ(p["overrides"],
            json::array({"/bank/parametric/slope_deg=25", "simulation.time_limit_s=1"}));
  EXPECT_EQ(p["run_file"], (kData / "run_short.json").string());
  const std::string date = p["date_utc"].get<std::string>();
  ASSERT_EQ(date.size(), 20u) << date;  // 2026-01-31T12:00:00Z
  EXPECT_EQ(date[4], '-');
  EXPECT_EQ(date[10], 'T');
  EXPECT_EQ(date[19], 'Z');
  // Run again from the recorded inputs: the same summary, a new record without overrides.
  run_ok(quote(a / "inputs.json") + " --out " + quote(b), b);
  EXPECT_EQ(read_text(a / "summary.json"), read_text(b / "summary.json"));
  EXPECT_EQ(read_json(b / "inputs.json")["provenance"]["overrides"], json::array());
  EXPECT_EQ(read_json(b / "inputs.json")["bank"]["parametric"]["slope_deg"], 25);
}

// ---------------------------------------------------------------------------------------------
// Default output folder.

TEST_F(Cli, DefaultOutputFolderIsResultsRunName) {
  const Exit e = run(quote(kDefaultRun) + " --set /simulation/time_limit_s=2");
  ASSERT_EQ(e.code, 0) << e.err;
  const std::string name = read_json(kDefaultRun)["name"].get<std::string>();
  const fs::path out = dir_ / "results" / name;
  for (const char* f : {"summary.json", "history.csv", "bank.csv", "inputs.json"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << (out / f);
  }
  EXPECT_EQ(read_json(out / "summary.json"), json::parse(e.out));
}

// ---------------------------------------------------------------------------------------------
// --set.

TEST_F(Cli, SetChangesTheRunAndIsRecordedInInputs) {
  const fs::path base = dir_ / "base", steep = dir_ / "steep";
  run_ok(quote(kData / "run_short.json") + " --out " + quote(base), base);
  run_ok(quote(kData / "run_short.json") + " --set /bank/parametric/slope_deg=25 --out " +
             quote(steep),
         steep);
  const json inputs = read_json(steep / "inputs.json");
  EXPECT_EQ(inputs["bank"]["parametric"]["slope_deg"], 25);
  EXPECT_EQ(read_json(base / "inputs.json")["bank"]["parametric"]["slope_deg"], 15);
  EXPECT_NE(read_text(base / "bank.csv"), read_text(steep / "bank.csv"))
      << "the bank did not change";
  EXPECT_NE(read_text(base / "history.csv"), read_text(steep / "history.csv"))
      << "the run did not change";
}

TEST_F(Cli, RepeatedSetAppliesEveryAssignment) {
  const fs::path out = dir_ / "out";
  run_ok(quote(kData / "run_short.json") + " --set /simulation/time_limit_s=1" +
             " --set /bank/parametric/slope_deg=25 --out " + quote(out),
         out);
  const json inputs = read_json(out / "inputs.json");
  EXPECT_EQ(inputs["simulation"]["time_limit_s"], 1);
  EXPECT_EQ(inputs["bank"]["parametric"]["slope_deg"], 25);
  EXPECT_LE(read_json(out / "summary.json")["end_time_s"].get<double>(), 1.0 + 1e-12);
}

TEST_F(Cli, SetBeforeTheRunFileIsAccepted) {
  // `egress-sim --help` shows "Usage: egress-sim [OPTIONS] run": options may come first.
  const fs::path out = dir_ / "out";
  run_ok("--set /simulation/time_limit_s=1 " + quote(kData / "run_short.json") + " --out " +
             quote(out),
         out);
  if (fs::exists(out / "inputs.json")) {
    EXPECT_EQ(read_json(out / "inputs.json")["simulation"]["time_limit_s"], 1);
  }
}

TEST_F(Cli, SetWithABadPointerExits2NamingThePointer) {
  {
    const Exit e =
        run_invalid(quote(kData / "run_short.json") + " --set /bank/parametrik/slope_deg=25");
    EXPECT_NE(e.err.find("/bank/parametrik/slope_deg"), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("--set"), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("parametric"), std::string::npos) << "no suggestion: " << e.err;
  }
  {
    const Exit e =
        run_invalid(quote(kData / "run_short.json") + " --set bank/parametric/slope_deg=25");
    EXPECT_NE(e.err.find("bank/parametric/slope_deg"), std::string::npos) << e.err;
  }
  {
    // A value that breaks a rule of the resolved run.
    const Exit e =
        run_invalid(quote(kData / "run_short.json") + " --set /bank/parametric/slope_deg=95");
    EXPECT_NE(e.err.find("/bank/parametric/slope_deg"), std::string::npos) << e.err;
    EXPECT_NE(e.err.find("95"), std::string::npos) << e.err;
  }
  {
    const Exit e =
        run_invalid(quote(kData / "run_short.json") + " --set /bank/parametric/slope_deg");
    EXPECT_NE(e.err.find("PATH=VALUE"), std::string::npos) << e.err;
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input (issue test 10): exit 2, stderr names the file and the JSON path.

class CliBadInput : public Cli {
 protected:
  void refused(const std::string& fixture, const std::vector<std::string>& fragments,
               const std::string& problem_file = "") {
    const fs::path run_file = kData / "bad" / fixture;
    const Exit e = run_invalid(quote(run_file));
    const std::string file = label(problem_file.empty() ? run_file : kData / "bad" / problem_file);
    EXPECT_NE(e.err.find(file), std::string::npos) << "file " << file << " not named:\n" << e.err;
    for (const std::string& f : fragments) {
      EXPECT_NE(e.err.find(f), std::string::npos) << "\"" << f << "\" not in:\n" << e.err;
    }
  }
};

TEST_F(CliBadInput, MissingRunFile) {
  const fs::path missing = dir_ / "no_such_run.json";
  const Exit e = run_invalid(quote(missing));
  EXPECT_NE(e.err.find(label(missing)), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("not found"), std::string::npos) << e.err;
}

TEST_F(CliBadInput, MalformedJsonNamesTheFileAndLine) {
  // No comma after "name" on line 3; the parser stops at the next string, line 4.
  refused("malformed.json", {"malformed JSON", "line 4"});
}

TEST_F(CliBadInput, WrongType) {
  refused("mass_string.json", {"/vehicle/body/mass_kg", "\"939\"", "must be a number"});
}

TEST_F(CliBadInput, NegativeMass) {
  refused("mass_negative.json", {"/vehicle/body/mass_kg", "-939", "> 0"});
}

TEST_F(CliBadInput, SoilExponentOutsideZeroTwo) {
  refused("soil_n.json", {"/bank/soil_zones/0/soil/n", "2.5", "(0, 2)"});
}

TEST_F(CliBadInput, SoilExponentInAReferencedFileNamesThatFile) {
  // The problem is reported against the soil file, at the pointer inside it.
  refused("soil_file.json", {"soil_n_2_5.json: /n:", "2.5", "(0, 2)"}, "soil_n_2_5.json");
}

TEST_F(CliBadInput, EmptyGearRatios) {
  refused("empty_gears.json", {"/vehicle/drivetrain/gear_ratios", "at least 1"});
}

TEST_F(CliBadInput, DownshiftNotBelowUpshift) {
  refused("downshift.json", {"/driver/downshift_rpm", "3800", "upshift_rpm"});
}

TEST_F(CliBadInput, UnknownKeyNamesItAndSuggestsTheNearest) {
  refused("mass_typo.json", {"/vehicle/body/mass_kgg", "unknown key", "did you mean \"mass_kg\""});
}

// ---------------------------------------------------------------------------------------------
// bank.csv's rows (--bank-grid; docs/formats.md, "bank.csv"), on the default run's rutted bank.

TEST_F(Cli, BankGridFullHasEveryPointAndThinnedInterpolatesToIt) {
  const fs::path full_dir = dir_ / "full", thin_dir = dir_ / "thin", plain_dir = dir_ / "plain";
  run_ok(quote(kDefaultRun) + " --bank-grid full --out " + quote(full_dir), full_dir);
  run_ok(quote(kDefaultRun) + " --bank-grid thinned --out " + quote(thin_dir), thin_dir);
  run_ok(quote(kDefaultRun) + " --out " + quote(plain_dir), plain_dir);
  EXPECT_TRUE(read_text(plain_dir / "bank.csv") == read_text(thin_dir / "bank.csv"))
      << "thinned is the default";
  const BankRows full = parse_bank_csv(read_text(full_dir / "bank.csv"));
  const BankRows thin = parse_bank_csv(read_text(thin_dir / "bank.csv"));
  // Full: a row per grid point of the run's spacing, from the bank's first point to its last.
  const double dx =
      read_json(full_dir / "inputs.json")["simulation"].value("bank_grid_spacing_m", 0.01);
  ASSERT_GT(full.x.size(), 1000u);
  for (std::size_t k = 0; k < full.x.size(); ++k)
    ASSERT_NEAR(full.x[k], full.x[0] + dx * static_cast<double>(k), 1e-9) << "row " << k + 1;
  // Thinned: every grid point back to the tolerance, from rows of the full file, the rut whole.
  EXPECT_LE(bank_interpolation_error(thin, full), egress::io::kBankCsvTolerance);
  EXPECT_TRUE(rows_are_a_subset(thin, full));
  std::size_t rutted = 0, rutted_kept = 0;
  for (std::size_t k = 0; k < full.x.size(); ++k) {
    if (full.original[k] == full.current[k]) continue;
    ++rutted;
    rutted_kept += std::count(thin.lines.begin(), thin.lines.end(), full.lines[k]);
  }
  EXPECT_GT(rutted, 100u) << "the default run ruts the bank";
  EXPECT_EQ(rutted_kept, rutted);
  EXPECT_LT(thin.x.size(), full.x.size() - 1000) << "the straight stretches are thinned";
}

TEST_F(Cli, BankGridUnknownValueExits2) {
  const Exit e = run_invalid(quote(kData / "run_short.json") + " --bank-grid all");
  EXPECT_NE(e.err.find("--bank-grid"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("thinned"), std::string::npos) << e.err;
}

// ---------------------------------------------------------------------------------------------
// Command line.

TEST_F(Cli, UnknownOptionExits2) {
  const Exit e = run_invalid(quote(kData / "run_short.json") + " --frobnicate");
  EXPECT_NE(e.err.find("--frobnicate"), std::string::npos) << e.err;
}

TEST_F(Cli, MissingRunArgumentExits2) {
  const Exit e = run("");
  EXPECT_EQ(e.code, 2) << e.err;
  EXPECT_NE(e.err, "");
}

TEST_F(Cli, TwoRunFilesExit2) {
  const Exit e =
      run_invalid(quote(kData / "run_short.json") + " " + quote(kData / "run_short.json"));
  (void)e;
}

TEST_F(Cli, HelpExits0) {
  const Exit e = run("--help");
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("egress"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("--set"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("--out"), std::string::npos) << e.out;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(Cli, VersionExits0) {
  const Exit e = run("--version");
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("egress"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("0."), std::string::npos) << "no version number: " << e.out;
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

TEST_F(Cli, UnwritableOutputFolderIsAnErrorNotASuccess) {
  // --out under a regular file cannot be created: the run must not report success.
  std::ofstream(dir_ / "a_file") << "x";
  const Exit e = run(quote(kData / "run_short.json") + " --out " + quote(dir_ / "a_file" / "out"));
  EXPECT_EQ(e.code, 3) << "documented code for an output that cannot be written\n" << e.err;
  EXPECT_NE(e.err.find("a_file"), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("--out"), std::string::npos) << "no hint: " << e.err;
  EXPECT_EQ(e.err.find("internal error"), std::string::npos) << e.err;
}

// ---------------------------------------------------------------------------------------------
// --check, plausibility warnings, the dotted --set form.

TEST_F(Cli, CheckPrintsTheSheetAndWritesNothing) {
  const Exit e = run(quote(kDefaultRun) + " --check --out " + quote(dir_ / "out"));
  EXPECT_EQ(e.code, 0) << e.err;
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "--check must not simulate or write";
  EXPECT_FALSE(fs::exists(dir_ / "results"));
  for (const char* part :
       {"axle", "load [N]", "bump stop", "CG height", "approach angle [deg]",
        "departure angle [deg]", "break-over angle [deg]", "buoyancy / weight",
        "water depth at the start [m]", "effort [N]", "weight x sin(slope)", "Warnings: none"}) {
    EXPECT_NE(e.out.find(part), std::string::npos) << "\"" << part << "\" not in the sheet:\n"
                                                   << e.out;
  }
  // One row per gear of the vehicle (the default M151 has 4).
  const json vehicle = read_json(kSource / "studies/vehicles/m151.json");
  const std::size_t gears = vehicle["drivetrain"]["gear_ratios"].size();
  for (std::size_t g = 1; g <= gears; ++g) {
    EXPECT_NE(e.out.find("\n  " + std::to_string(g) + " "), std::string::npos)
        << "gear " << g << ":\n"
        << e.out;
  }
}

TEST_F(Cli, CheckSheetShowsTheDriversLevers) {
  // Without levers: the report's driver (one pair of shift points, no hold rule, full throttle,
  // instantaneous shifts, the run's initial speed).
  const Exit plain = run(quote(kDefaultRun) + " --check");
  ASSERT_EQ(plain.code, 0) << plain.err;
  for (const char* part : {"Driver 'Hysteresis, gears 1-4' (hysteresis logic)",
                           "gears used                                  1 to 4, start in 1",
                           "hold gear on bank                           none",
                           "slip limit                                  none",
                           "approach speed [m/s]                        1 (initial.speed_m_s)",
                           "throttle [-]                                1 (full: the engine map)",
                           "shift time [s]                              0 (instantaneous"}) {
    EXPECT_NE(plain.out.find(part), std::string::npos) << "\"" << part << "\" not in:\n"
                                                       << plain.out;
  }
  // With every lever: each value shown (per gear for the shift points).
  const Exit levers = run(quote(kDefaultRun) +
                          " --check --set '/driver/upshift_rpm=[3400,3600,3800,4000]'"
                          " --set '/driver/downshift_rpm=[1100,1200,1300,1400]'"
                          " --set '/driver/hold_gear_on_bank={\"gear\":2,\"from_toe_m\":2.5}'"
                          " --set /driver/approach_speed_m_s=1.75 --set /driver/throttle=0.6"
                          " --set /vehicle/drivetrain/closed_throttle_drag_N_m=25"
                          " --set /vehicle/drivetrain/shift_time_s=0.35"
                          " --set '/driver/slip_limit={\"target\":0.4,\"min_throttle\":0.2}'");
  ASSERT_EQ(levers.code, 0) << levers.err;
  for (const char* part :
       {"\n  1     3400           1100\n", "\n  2     3600           1200\n",
        "\n  3     3800           1300\n", "\n  4     4000           1400\n",
        "at most gear 2 from CG x >= ", "(2.5 m before the toe at x = ",
        "1.75 (the driver's approach_speed_m_s)", "0.6 (closed-throttle drag 25 N m)",
        "0.35 (no engine torque after each gear change)",
        "throttle down by 0.1 (to 0.2) at slip > 0.4, back up at or below it; every 0.05 s"}) {
    EXPECT_NE(levers.out.find(part), std::string::npos) << "\"" << part << "\" not in:\n"
                                                        << levers.out;
  }
}

TEST_F(Cli, ImplausibleInputsAreWarnedAboutWithTheirPathAndDoNotChangeTheResult) {
  // Slope typed in radians, water over the bank top, soil moduli in kN units: each warned with
  // its file and JSON path; --no-warnings silences them; the summary is the same bytes either way.
  const std::string args = quote(kData / "run_short.json") +
                           " --set bank.parametric.slope_deg=0.35 --set /bank/water_level_m=3 "
                           "--set /simulation/time_limit_s=0.5";
  const Exit warned = run(args + " --out " + quote(dir_ / "a"));
  ASSERT_EQ(warned.code, 0) << warned.err;
  for (const char* part :
       {"warning: --set: /bank/parametric/slope_deg: value 0.35", "radians", "below 1 deg",
        "warning: --set: /bank/water_level_m: value 3", "above the bank top"}) {
    EXPECT_NE(warned.err.find(part), std::string::npos) << "\"" << part << "\" not in:\n"
                                                        << warned.err;
  }
  const Exit quiet = run(args + " --no-warnings --out " + quote(dir_ / "b"));
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("warning"), std::string::npos) << quiet.err;
  json a = json::parse(warned.out), b = json::parse(quiet.out);
  EXPECT_EQ(a, b) << "warnings changed the printed summary";
  EXPECT_EQ(read_text(dir_ / "a" / "history.csv"), read_text(dir_ / "b" / "history.csv"));

  const Exit kn = run(quote(kData / "run_short.json") +
                      " --set /bank/soil_zones/0/soil/kphi_N_per_m_n2=1515.04 --set "
                      "/bank/soil_zones/0/soil/cohesion_Pa=1.72 --check");
  EXPECT_EQ(kn.code, 0) << kn.err;
  EXPECT_NE(kn.out.find("/bank/soil_zones/0/soil/kphi_N_per_m_n2: value 1515.04"),
            std::string::npos)
      << kn.out;
  EXPECT_NE(kn.out.find("kN"), std::string::npos) << kn.out;
  EXPECT_NE(kn.out.find("/bank/soil_zones/0/soil/cohesion_Pa: value 1.72"), std::string::npos)
      << kn.out;

  const Exit ahead = run(quote(kData / "run_short.json") + " --set initial.x_m=0 --check");
  EXPECT_NE(ahead.out.find("/initial/x_m: value 0"), std::string::npos) << ahead.out;
  EXPECT_NE(ahead.out.find("past the toe"), std::string::npos) << ahead.out;
}

TEST_F(Cli, DefaultRunHasNoWarnings) {
  const Exit e = run(quote(kDefaultRun) + " --check");
  EXPECT_NE(e.out.find("Warnings: none"), std::string::npos) << e.out;
}

TEST_F(Cli, CheckWarnsWhenTheStartIsAfloat) {
  // The amphibian over its 1 m deep stream floats from 0.77 m of water (issue 22, point 3); the
  // default run's M151 never floats (its boxes and tyres displace 74 % of its mass): no warning.
  const Exit e = run(quote(kSource / "studies/amphibian_run.json") + " --check");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_NE(e.out.find("the vehicle floats at the start: the water there is 1 m deep"),
            std::string::npos)
      << e.out;
  const Exit d = run(quote(kDefaultRun) + " --check");
  EXPECT_EQ(d.out.find("floats at the start"), std::string::npos) << d.out;
}

TEST_F(Cli, DottedSetEqualsThePointerForm) {
  const std::string base = quote(kData / "run_short.json") + " --set /simulation/time_limit_s=0.5";
  run_ok(base + " --set bank.parametric.slope_deg=25 --out " + quote(dir_ / "dotted"),
         dir_ / "dotted");
  run_ok(base + " --set /bank/parametric/slope_deg=25 --out " + quote(dir_ / "pointer"),
         dir_ / "pointer");
  // The same resolved run; the provenance records each command line as given.
  json dotted = read_json(dir_ / "dotted" / "inputs.json");
  json pointer = read_json(dir_ / "pointer" / "inputs.json");
  EXPECT_EQ(dotted["provenance"]["overrides"][1], "bank.parametric.slope_deg=25");
  EXPECT_EQ(pointer["provenance"]["overrides"][1], "/bank/parametric/slope_deg=25");
  dotted.erase("provenance");
  pointer.erase("provenance");
  EXPECT_EQ(dotted, pointer);
  EXPECT_EQ(dotted["bank"]["parametric"]["slope_deg"], 25);
  EXPECT_EQ(read_text(dir_ / "dotted" / "summary.json"),
            read_text(dir_ / "pointer" / "summary.json"));
}

}  // namespace
