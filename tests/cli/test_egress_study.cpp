// egress-study, the program: exit codes, messages, --help, merge, and SIGINT.
//
// Contract (docs/study.md, "Running"): exit 0 when the study is complete, 2 for an invalid
// design file or arguments (stderr names the file), 130 when interrupted by SIGINT/SIGTERM
// (finished runs kept in DIR/journal.csv), 1 for internal errors; the last line on stderr
// names the output folder. Each test runs the built executable (EGRESS_STUDY_EXE) in its own
// temporary folder; designs are those of tests/study/runner_data (runs of ~20 ms).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "egress/version.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp
using nlohmann::json;

const fs::path kSource = fs::path(EGRESS_SOURCE_DIR);
const fs::path kStudyData = kSource / "tests/study/runner_data";
const std::string kExe = EGRESS_STUDY_EXE;

class EgressStudyCli : public ::testing::Test {
 protected:
  void SetUp() override { tmp_ = egress::test::fresh_test_dir("egress_study_cli_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(tmp_);
  }

  /// Runs egress-study with `args` (already shell-quoted); returns the exit code.
  int run(const std::string& args) {
    const std::string cmd = quote(kExe) + " " + args + " >" + quote((tmp_ / "out.txt").string()) +
                            " 2>" + quote((tmp_ / "err.txt").string());
    const int status = std::system(cmd.c_str());
    out_ = read_text(tmp_ / "out.txt");
    err_ = read_text(tmp_ / "err.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path tmp_;
  std::string out_, err_;
};

TEST_F(EgressStudyCli, HelpAndVersion) {
  EXPECT_EQ(run("--help"), 0);
  for (const char* s : {"DESIGN", "--out", "--threads", "--resume", "--force", "--quiet",
                        "--histories", "--shard", "merge"}) {
    EXPECT_NE(out_.find(s), std::string::npos) << s << "\n" << out_;
  }
  EXPECT_EQ(run("merge --help"), 0);
  EXPECT_NE(out_.find("--out"), std::string::npos) << out_;
  EXPECT_EQ(run("--version"), 0);
  EXPECT_NE(out_.find("egress-study "), std::string::npos) << out_;
}

TEST_F(EgressStudyCli, CompleteStudyExitsZeroAndNamesTheResults) {
  const fs::path out = tmp_ / "study";
  ASSERT_EQ(
      run(quote((kStudyData / "design.json").string()) + " --out " + quote(out.string()) + " -j 2"),
      0)
      << err_;
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  EXPECT_EQ(count_lines(out / "summary.csv"), 17);
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  // Provenance: the command line as given, the version, the commit and the date.
  const json m = json::parse(read_text(out / "manifest.json"));
  const json cl = m["command_line"];
  ASSERT_TRUE(cl.is_array()) << m.dump(1);
  ASSERT_EQ(cl.size(), 6u) << cl;
  EXPECT_EQ(cl[0], std::string(EGRESS_STUDY_EXE));
  EXPECT_EQ(cl[1], (kStudyData / "design.json").string());
  EXPECT_EQ(cl[2], "--out");
  EXPECT_EQ(cl[3], out.string());
  EXPECT_EQ(cl[4], "-j");
  EXPECT_EQ(m["invocations"].back()["command_line"], cl);
  EXPECT_EQ(m["version"], egress::kVersion);
  EXPECT_EQ(m["git_commit"], egress::kGitCommit);
  EXPECT_NE(m["git_commit"].get<std::string>(), "");
  EXPECT_EQ(m["start_time_utc"].get<std::string>().size(), 20u) << m["start_time_utc"];
  EXPECT_NE(err_.find("16 runs"), std::string::npos) << err_;
  EXPECT_NE(last_line(err_).find(out.generic_string() + "/"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, BadDesignFilesExitTwoNamingThePath) {
  const fs::path missing = tmp_ / "no_such_design.json";
  EXPECT_EQ(run(quote(missing.string())), 2);
  EXPECT_NE(err_.find(missing.lexically_normal().generic_string()), std::string::npos) << err_;

  const fs::path bad = kStudyData / "design_bad.json";  // a factor path that does not exist
  EXPECT_EQ(run(quote(bad.string()) + " --out " + quote((tmp_ / "bad").string())), 2);
  EXPECT_NE(err_.find(bad.lexically_normal().generic_string()), std::string::npos) << err_;
  EXPECT_NE(err_.find("no_such_key_deg"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(tmp_ / "bad/journal.csv"));
}

TEST_F(EgressStudyCli, WarningsArePrintedOncePerPathWithTheirRunCountAndChangeNoResult) {
  // Two of the four runs have a slope typed in radians: one warning line naming the path, the
  // run count and the first such run; --no-warnings silences it; summary.csv is the same bytes.
  const std::string design = R"({"name": "warned", "base": ")" +
                             (kSource / "studies/run.json").generic_string() +
                             R"(", "factors": [
      {"name": "slope_deg", "path": "/bank/parametric/slope_deg", "values": [20, 0.35]},
      {"name": "gear", "path": "/driver/highest_gear", "values": [2, 3]}],
    "maps": []})";
  egress::test::write_text(tmp_ / "design.json", design);
  const std::string d = quote((tmp_ / "design.json").string());
  ASSERT_EQ(run(d + " -j 1 --out " + quote((tmp_ / "a").string())), 0) << err_;
  // (The nearly flat bank also puts the start past its toe: a second, separate warning.)
  std::size_t lines = 0;
  for (std::size_t p = err_.find("/slope_deg: value"); p != std::string::npos;
       p = err_.find("/slope_deg: value", p + 1))
    ++lines;
  EXPECT_EQ(lines, 1u) << err_;
  EXPECT_NE(err_.find("/bank/parametric/slope_deg"), std::string::npos) << err_;
  EXPECT_NE(err_.find("radians"), std::string::npos) << err_;
  EXPECT_NE(err_.find("2 of 4 runs"), std::string::npos) << err_;
  // The value came from the design: the warning names the design file and the factor, not
  // "--set" (the origin of a command-line value).
  EXPECT_NE(err_.find("warning: " + (tmp_ / "design.json").generic_string() +
                      ": factor /bank/parametric/slope_deg: value 0.35"),
            std::string::npos)
      << err_;
  EXPECT_EQ(err_.find("--set"), std::string::npos) << err_;
  ASSERT_EQ(run(d + " --quiet -j 1 --no-warnings --out " + quote((tmp_ / "b").string())), 0)
      << err_;
  EXPECT_EQ(err_.find("warning:"), std::string::npos) << err_;
  // --quiet alone prints nothing but errors: no warnings either.
  ASSERT_EQ(run(d + " --quiet -j 1 --out " + quote((tmp_ / "c").string())), 0) << err_;
  EXPECT_EQ(err_, "") << "--quiet printed on stderr";
  EXPECT_EQ(read_text(tmp_ / "a" / "summary.csv"), read_text(tmp_ / "b" / "summary.csv"));
}

TEST_F(EgressStudyCli, LimitSearchWarningsCountTheScanRunsNotTheWholeGrid) {
  // Water 3 m (above the bank top) in one of two combinations: a scan of 3 slopes per
  // combination, one bisection (grid of 5 per combination, 10 in all). The warning counts
  // the 3 of the 6 scan runs, the runs that run whatever the outcomes, not 5 of the 10 grid
  // points most of which never run.
  const std::string design = R"({"name": "limit_warned", "base": ")" +
                             (kSource / "studies/run.json").generic_string() +
                             R"(", "factors": [
      {"name": "water_level_m", "path": "/bank/water_level_m", "values": [0, 3]}],
    "design": {"type": "limit", "factor": {"name": "slope_deg",
               "path": "/bank/parametric/slope_deg", "from": 10, "to": 40},
               "scan_count": 3, "tolerance": 10}})";
  egress::test::write_text(tmp_ / "limit.json", design);
  ASSERT_EQ(run(quote((tmp_ / "limit.json").string()) + " -j 2 --out " +
                quote((tmp_ / "limit").string())),
            0)
      << err_;
  EXPECT_NE(err_.find("above the bank top"), std::string::npos) << err_;
  EXPECT_NE(err_.find("(run 5; 3 of 6 scan runs)"), std::string::npos) << err_;
  EXPECT_EQ(err_.find("of 10 runs"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, QuietPrintsNothingButErrorsAndWarnings) {
  const fs::path out = tmp_ / "quiet";
  const std::string d = quote((kStudyData / "design.json").string());
  ASSERT_EQ(run(d + " --out " + quote(out.string()) + " -j 1"), 0) << err_;
  EXPECT_NE(err_.find("Results:"), std::string::npos) << err_;  // without --quiet: the results
  ASSERT_EQ(run(d + " --quiet --no-warnings --out " + quote(out.string()) + " -j 1"), 0) << err_;
  EXPECT_EQ(err_, "") << "--quiet printed on stderr";
  EXPECT_EQ(out_, "") << "--quiet printed on stdout";
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  // An error is still printed.
  EXPECT_EQ(run(quote((tmp_ / "missing.json").string()) + " --quiet"), 2);
  EXPECT_NE(err_.find("missing.json"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, NextStepNamesTheReportProgramAsInvokedAndQuotesTheFolder) {
  const fs::path out = tmp_ / "with space";
  ASSERT_EQ(
      run(quote((kStudyData / "design.json").string()) + " --out " + quote(out.string()) + " -j 1"),
      0)
      << err_;
  const std::string report = (fs::path(kExe).parent_path() / "egress-report").string();
  EXPECT_EQ(last_line(err_), "Report: " + report + " '" + out.generic_string() + "/'") << err_;
}

TEST_F(EgressStudyCli, ThreadsAboveTheCoresWarn) {
  const unsigned cores = std::thread::hardware_concurrency();
  ASSERT_GT(cores, 0u);
  // A missing design: refused after the argument checks, so no 4096 threads are started.
  EXPECT_EQ(run(quote((tmp_ / "missing.json").string()) + " -j 4096"), 2);
  EXPECT_NE(err_.find("warning: -j 4096 is more than the " + std::to_string(cores) + " cores"),
            std::string::npos)
      << err_;
  EXPECT_EQ(run(quote((tmp_ / "missing.json").string()) + " -j " + std::to_string(cores)), 2);
  EXPECT_EQ(err_.find("cores"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, AFileForAnotherProgramIsNamedAsSuch) {
  EXPECT_EQ(run(quote((kSource / "studies/driver.json").string())), 2);
  EXPECT_NE(err_.find("this is a driver search file"), std::string::npos) << err_;
  EXPECT_NE(err_.find("use " + (fs::path(kExe).parent_path() / "egress-optimize").string() + " "),
            std::string::npos)
      << err_;
  EXPECT_EQ(err_.find("unknown key"), std::string::npos) << err_;
  EXPECT_EQ(run(quote((kSource / "studies/run.json").string())), 2);
  EXPECT_NE(err_.find("this is a run file"), std::string::npos) << err_;
  EXPECT_NE(err_.find("use " + (fs::path(kExe).parent_path() / "egress-sim").string() + " "),
            std::string::npos)
      << err_;
}

TEST_F(EgressStudyCli, ARerunRemovesWhatTheEarlierStudyWroteAndSaysSo) {
  // An earlier study with maps and histories, and its report; then a changed study (no maps,
  // no histories) into the same folder: none of the earlier maps, runs, figures or report stay.
  const fs::path out = tmp_ / "study";
  const std::string design = R"({"name": "rerun", "base": ")" +
                             (kStudyData / "run_short.json").generic_string() +
                             R"(", "factors": [
      {"name": "slope_deg", "path": "/bank/parametric/slope_deg", "values": [10, 30]},
      {"name": "upshift_rpm", "path": "/driver/upshift_rpm", "values": [2800, 3800]}]MAPS})";
  std::string with_maps = design;
  with_maps.replace(with_maps.find("MAPS"), 4, R"(, "maps": [["slope_deg", "upshift_rpm"]])");
  std::string without = design;
  without.replace(without.find("MAPS"), 4, R"(, "maps": [])");
  egress::test::write_text(tmp_ / "a.json", with_maps);
  egress::test::write_text(tmp_ / "b.json", without);
  ASSERT_EQ(
      run(quote((tmp_ / "a.json").string()) + " --histories all -j 1 --out " + quote(out.string())),
      0)
      << err_;
  ASSERT_TRUE(fs::exists(out / "maps"));
  ASSERT_TRUE(fs::exists(out / "runs"));
  egress::test::write_text(out / "report.html", "<html>the earlier study</html>");
  fs::create_directories(out / "figures");
  egress::test::write_text(out / "figures" / "outcomes.svg", "<svg/>");
  egress::test::write_text(out / "notes.txt", "mine");  // not an output: kept
  ASSERT_EQ(run(quote((tmp_ / "b.json").string()) + " -j 1 --out " + quote(out.string())), 0)
      << err_;
  for (const char* gone : {"maps", "runs", "figures", "report.html"})
    EXPECT_FALSE(fs::exists(out / gone)) << gone;
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  EXPECT_NE(err_.find("removed the outputs of the earlier study in " + out.generic_string() +
                      "/: maps/ (3 entries), runs/ (4 entries), figures/ (1 entry), report.html"),
            std::string::npos)
      << err_;
  // --resume keeps what is there.
  egress::test::write_text(out / "report.html", "<html>kept</html>");
  ASSERT_EQ(run(quote((tmp_ / "b.json").string()) + " --resume -j 1 --out " + quote(out.string())),
            0)
      << err_;
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST_F(EgressStudyCli, WarningsInsideAFactorsValueNameTheFactorAndThePathInIt) {
  // A soil level (a file, inlined when the design is read) with moduli typed in kN units: the
  // warning names the design file, the soil factor and the path inside the soil; the design's
  // other soil (the base run's) gives none.
  std::string soil = read_text(kSource / "studies/soils/dry_sand.json");
  const std::string key = "\"kphi_N_per_m_n2\": 1528430";
  ASSERT_NE(soil.find(key), std::string::npos);
  soil.replace(soil.find(key), key.size(), "\"kphi_N_per_m_n2\": 1528.43");
  egress::test::write_text(tmp_ / "soil_kN.json", soil);
  egress::test::write_text(tmp_ / "design.json",
                           R"({"name": "soils", "base": ")" +
                               (kSource / "studies/run.json").generic_string() +
                               R"(", "factors": [
      {"name": "soil", "path": "/bank/soil_zones/0/soil",
       "values": [")" + (kSource / "studies/soils/dry_sand.json").generic_string() +
                               R"(", "soil_kN.json"]},
      {"name": "water", "path": "/bank/water_level_m", "values": [0, 3]},
      {"name": "time", "path": "/simulation/time_limit_s", "values": [0.2]}],
    "maps": []})");
  ASSERT_EQ(
      run(quote((tmp_ / "design.json").string()) + " -j 1 --out " + quote((tmp_ / "a").string())),
      0)
      << err_;
  EXPECT_NE(err_.find("warning: " + (tmp_ / "design.json").generic_string() +
                      ": factor /bank/soil_zones/0/soil: /kphi_N_per_m_n2: value 1528.43"),
            std::string::npos)
      << err_;
  EXPECT_NE(err_.find("looks like kN"), std::string::npos) << err_;
  EXPECT_NE(err_.find("(run 2; 2 of 4 runs)"), std::string::npos) << err_;
  // Water 3 m up (runs 1 and 3) gives two warnings of one factor value, above the bank top and
  // over the vehicle: each printed with its own 2 runs.
  const std::string water =
      (tmp_ / "design.json").generic_string() + ": factor /bank/water_level_m: value 3: ";
  for (const char* what : {"above the bank top", "over the vehicle"}) {
    std::vector<std::string> lines;
    std::istringstream in(err_);
    for (std::string l; std::getline(in, l);) {
      if (l.find(water) != std::string::npos && l.find(what) != std::string::npos)
        lines.push_back(l);
    }
    ASSERT_EQ(lines.size(), 1u) << what << "\n" << err_;
    EXPECT_NE(lines[0].find("(run 1; 2 of 4 runs)"), std::string::npos) << lines[0];
  }
  EXPECT_EQ(err_.find("--set"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, BadArgumentsExitTwo) {
  const std::string design = quote((kStudyData / "design.json").string());
  EXPECT_EQ(run(design + " --shard 3/2"), 2);
  EXPECT_NE(err_.find("--shard"), std::string::npos) << err_;
  EXPECT_EQ(run(design + " --histories some"), 2);
  EXPECT_EQ(run(""), 2);
  EXPECT_EQ(run("merge " + quote(tmp_.string())), 2);  // --out is required
}

TEST_F(EgressStudyCli, ShardsAndMerge) {
  const std::string design = quote((kStudyData / "design.json").string());
  const std::string s1 = quote((tmp_ / "s1").string()), s2 = quote((tmp_ / "s2").string());
  ASSERT_EQ(run(design + " --quiet --shard 1/2 --out " + s1), 0) << err_;
  ASSERT_EQ(run(design + " --quiet --shard 2/2 --out " + s2), 0) << err_;
  ASSERT_EQ(run("merge " + s1 + " " + s2 + " --out " + quote((tmp_ / "merged").string())), 0)
      << err_;
  EXPECT_NE(last_line(err_).find((tmp_ / "merged").generic_string() + "/"), std::string::npos)
      << err_;
  ASSERT_EQ(run(design + " --quiet -j 1 --out " + quote((tmp_ / "whole").string())), 0) << err_;
  EXPECT_EQ(read_text(tmp_ / "merged/summary.csv"), read_text(tmp_ / "whole/summary.csv"));
  EXPECT_EQ(run("merge " + s1 + " --out " + quote((tmp_ / "m1").string())), 2);
  EXPECT_NE(err_.find("missing"), std::string::npos) << err_;
}

TEST_F(EgressStudyCli, SigintStopsWithExit130AndKeepsTheJournal) {
  const fs::path out = tmp_ / "slow";
  const fs::path journal = out / "journal.csv";
  const std::string design = (kStudyData / "design_slow.json").string();  // 400 runs, ~6 s
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = open((tmp_ / "err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    dup2(fd, 1);
    execl(kExe.c_str(), kExe.c_str(), design.c_str(), "--out", out.c_str(), "-j", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for a few finished runs in the journal (header + 3 rows), then interrupt.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline &&
         (!fs::exists(journal) || count_lines(journal) < 4)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  err_ = read_text(tmp_ / "err.txt");
  ASSERT_TRUE(WIFEXITED(status)) << err_;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err_;
  const long rows = count_lines(journal) - 1;  // the header
  EXPECT_GE(rows, 3);
  EXPECT_LT(rows, 400);
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
  EXPECT_EQ(count_lines(out / "summary.partial.csv"), rows + 1);
  EXPECT_NE(err_.find("--resume"), std::string::npos) << err_;
  EXPECT_NE(last_line(err_).find(out.generic_string() + "/"), std::string::npos) << err_;
}

}  // namespace
