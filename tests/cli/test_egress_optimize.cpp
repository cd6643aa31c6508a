// egress-optimize, the program: exit codes, messages, --help, and SIGINT.
//
// Contract (docs/optimize.md): exit 0 when the search is done, 2 for an invalid driver file or
// arguments (stderr names the file and the JSON path), 130 when interrupted by SIGINT/SIGTERM
// (best so far written), 1 for internal errors; the last line on stderr names the output
// folder. Each test runs the built executable (EGRESS_OPTIMIZE_EXE) in its own temporary folder.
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
#include <string>
#include <thread>

#include "egress/version.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp
using nlohmann::json;

const fs::path kStudies = fs::path(EGRESS_SOURCE_DIR) / "studies";
const std::string kExe = EGRESS_OPTIMIZE_EXE;

/// Two scenarios (28 and 30 deg), gears 1-4, upshift and downshift searched.
json driver_file(long budget) {
  return {
      {"name", "cli"},
      {"scenarios",
       {{"base", (kStudies / "run.json").string()},
        {"factors",
         {{{"name", "slope_deg"}, {"path", "/bank/parametric/slope_deg"}, {"values", {28, 30}}}}}}},
      {"variables",
       {{"highest_gear", 4},
        {"upshift_rpm", {{"min", 3000}, {"max", 5000}}},
        {"downshift_rpm", {{"min", 1000}, {"max", 2000}}}}},
      {"algorithm", {{"max_evaluations", budget}}}};
}

class EgressOptimizeCli : public ::testing::Test {
 protected:
  void SetUp() override { tmp_ = egress::test::fresh_test_dir("egress_opt_cli_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(tmp_);
  }

  std::string write(const json& doc) {
    const fs::path p = tmp_ / "driver.json";
    std::ofstream(p) << doc.dump(2);
    return p.string();
  }

  int run(const std::string& args) {
    const std::string cmd = quote(kExe) + " " + args + " >" + quote((tmp_ / "out.txt").string()) +
                            " 2>" + quote((tmp_ / "err.txt").string());
    const int status = std::system(cmd.c_str());
    err_ = read_text(tmp_ / "err.txt");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path tmp_;
  std::string err_;
};

TEST_F(EgressOptimizeCli, HelpAndVersionExit0) {
  EXPECT_EQ(run("--help"), 0);
  EXPECT_NE(read_text(tmp_ / "out.txt").find("DRIVER"), std::string::npos);
  EXPECT_EQ(run("--version"), 0);
  EXPECT_NE(read_text(tmp_ / "out.txt").find("egress-optimize"), std::string::npos);
}

TEST_F(EgressOptimizeCli, AStudyDesignIsNamedAsSuch) {
  EXPECT_EQ(
      run(quote((kStudies / "grid.json").string()) + " --out " + quote((tmp_ / "out").string())),
      2);
  EXPECT_NE(err_.find("this is a study design"), std::string::npos) << err_;
  EXPECT_NE(err_.find("use " + (fs::path(kExe).parent_path() / "egress-study").string() + " "),
            std::string::npos)
      << err_;
  EXPECT_EQ(err_.find("unknown key"), std::string::npos) << err_;
  EXPECT_FALSE(fs::exists(tmp_ / "out"));
}

TEST_F(EgressOptimizeCli, SmallSearchWritesOutputsAndNamesTheFolder) {
  const fs::path out = tmp_ / "out";
  ASSERT_EQ(run(quote(write(driver_file(8))) + " --out " + quote(out.string())), 0) << err_;
  for (const char* f :
       {"best.json", "best_driver.json", "evaluations.csv", "comparison.csv", "manifest.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_NE(last_line(err_).find(out.generic_string() + "/"), std::string::npos) << err_;
  const json m = json::parse(read_text(out / "manifest.json"));
  // Provenance: the command line as given, the version and commit.
  ASSERT_TRUE(m["command_line"].is_array()) << m.dump(1);
  ASSERT_EQ(m["command_line"].size(), 4u) << m["command_line"];
  EXPECT_EQ(m["command_line"][0], std::string(EGRESS_OPTIMIZE_EXE));
  EXPECT_EQ(m["command_line"][2], "--out");
  EXPECT_EQ(m["command_line"][3], out.string());
  EXPECT_EQ(m["version"], egress::kVersion);
  EXPECT_EQ(m["git_commit"], egress::kGitCommit);
  // The budget counts the search's simulated evaluations; cached and collapsed points are
  // free; the baseline, validation and probe runs come on top and are counted apart.
  long searched = 0, simulated = 0;
  const auto rows = egress::test::read_csv(out / "evaluations.csv");
  ASSERT_FALSE(rows.empty());
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(rows[0].begin(), rows[0].end(), name) -
                                    rows[0].begin());
  };
  const std::size_t phase = column("phase"), status = column("status");
  ASSERT_LT(status, rows[0].size());
  for (std::size_t r = 1; r < rows.size(); ++r) {
    if (rows[r][status] != "simulated") continue;
    ++simulated;
    if (rows[r][phase] == "global" || rows[r][phase] == "local") ++searched;
  }
  EXPECT_EQ(searched, 8);
  const json& e = m["evaluations"];
  EXPECT_EQ(e["simulated"].get<long>(), simulated);
  EXPECT_EQ(e["search_simulated"].get<long>(), searched);
  EXPECT_EQ(simulated, 1 + searched + e["validation_simulated"].get<long>() +
                           e["probe_simulated"].get<long>());
  EXPECT_TRUE(m["complete"].get<bool>());
}

TEST_F(EgressOptimizeCli, ContradictoryBoundsExit2NamingFileAndPath) {
  json doc = driver_file(8);
  doc["variables"]["upshift_rpm"] = {{"min", 5000}, {"max", 3000}};
  const std::string file = write(doc);
  EXPECT_EQ(run(quote(file)), 2);
  EXPECT_NE(
      err_.find(fs::path(file).lexically_normal().generic_string() + ": /variables/upshift_rpm"),
      std::string::npos)
      << err_;
  EXPECT_NE(err_.find("contradictory bounds"), std::string::npos) << err_;
}

TEST_F(EgressOptimizeCli, BudgetBelowTwoPerCombinationExits2) {
  EXPECT_EQ(run(quote(write(driver_file(1)))), 2);
  EXPECT_NE(err_.find("/algorithm/max_evaluations"), std::string::npos) << err_;
}

TEST_F(EgressOptimizeCli, MissingFileAndBadArgumentsExit2) {
  EXPECT_EQ(run(quote((tmp_ / "nope.json").string())), 2);
  EXPECT_NE(err_.find("nope.json"), std::string::npos) << err_;
  EXPECT_EQ(run(quote(write(driver_file(8))) + " -j -3"), 2);
}

TEST_F(EgressOptimizeCli, SigintWritesBestSoFarAndExits130) {
  const fs::path out = tmp_ / "slow";
  const std::string file = write(driver_file(400));
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = open((tmp_ / "err.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 2);
    dup2(fd, 1);
    execl(kExe.c_str(), kExe.c_str(), file.c_str(), "--out", out.c_str(), "-j", "1",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the baseline and a few evaluations (header + 4 rows), then interrupt.
  const fs::path evals = out / "evaluations.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const auto lines = [&] {
    const std::string t = read_text(evals);
    return static_cast<long>(std::count(t.begin(), t.end(), '\n'));
  };
  while (std::chrono::steady_clock::now() < deadline && (!fs::exists(evals) || lines() < 5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  err_ = read_text(tmp_ / "err.txt");
  ASSERT_TRUE(WIFEXITED(status)) << err_;
  EXPECT_EQ(WEXITSTATUS(status), 130) << err_;
  const json best = json::parse(read_text(out / "best.json"));
  EXPECT_FALSE(best["complete"].get<bool>());
  EXPECT_LT(lines(), 402);
  EXPECT_NE(err_.find("interrupted"), std::string::npos) << err_;
  EXPECT_NE(last_line(err_).find(out.generic_string() + "/"), std::string::npos) << err_;
}

}  // namespace
