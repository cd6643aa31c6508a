// The study runner, in-process: determinism across threads, resume, shards and merge, failing
// runs as rows, go/no-go maps as a recount of summary.csv, refusals; and its CSV pieces.
//
// Fixtures: tests/study/runner_data/design.json (4 slopes x 2 upshift points x 2 entry speeds =
// 16 runs of 2.5 s simulated, ~20 ms each; 8 egress, 8 time out), design_failing.json (a run
// with max_steps 1). Each test writes into its own temporary folder.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/design.hpp"
#include "egress/study/runner.hpp"
#include "io/number.hpp"
#include "study/csv.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::test;  // tests/support/test_support.hpp
using namespace egress::study;
using nlohmann::json;

const fs::path kData = fs::path(EGRESS_SOURCE_DIR) / "tests/study/runner_data";

/// A fresh temporary folder per test.
class RunnerTest : public ::testing::Test {
 protected:
  void SetUp() override { tmp_ = egress::test::fresh_test_dir("egress_runner_"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(tmp_);
  }

  /// Runs the study (not --quiet: the tests read what it reports); returns the exit code and
  /// keeps the log.
  StudyStatus run(const Design& d, const fs::path& out, StudyOptions o = {}) {
    o.out = out;
    o.quiet = false;
    std::ostringstream log;
    const StudyStatus status = run_study(d, o, log);
    log_ = log.str();
    return status;
  }

  fs::path tmp_;
  std::string log_;
};

const Design& small_design() {
  static const Design d = load_design(kData / "design.json");
  return d;
}

/// The reference: the uninterrupted study on one thread (computed once).
const std::string& reference_summary() {
  static const std::string text = [] {
    // One folder per process: ctest runs each test in its own process, in parallel.
    const fs::path out =
        fs::temp_directory_path() / ("egress_runner_reference_" + std::to_string(::getpid()));
    fs::remove_all(out);
    StudyOptions o;
    o.out = out;
    o.quiet = true;
    o.threads = 1;
    std::ostringstream log;
    EXPECT_EQ(run_study(small_design(), o, log), StudyStatus::complete) << log.str();
    std::string s = read_text(out / "summary.csv");
    fs::remove_all(out);
    return s;
  }();
  return text;
}

// ---------------------------------------------------------------------------------------------

TEST(RunnerCsv, QuotesOnlyWhenNeededAndReadsBack) {
  const std::vector<std::string> fields = {"plain", "a,b", "say \"hi\"", "two\nlines", "", "cr\r"};
  std::string text;
  append_record(text, fields);
  EXPECT_EQ(text, "plain,\"a,b\",\"say \"\"hi\"\"\",\"two\nlines\",,\"cr\r\"\n");
  std::istringstream in(text + "x,y\n");
  CsvReader reader(in);
  std::vector<std::string> f;
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f, fields);
  ASSERT_TRUE(reader.next(f));
  EXPECT_EQ(f, (std::vector<std::string>{"x", "y"}));
  EXPECT_FALSE(reader.next(f));
  EXPECT_FALSE(reader.torn());
  EXPECT_EQ(reader.complete_end(), text.size() + 4);
}

TEST(RunnerCsv, TornLastRecordIsNotReturned) {
  for (const std::string torn : {"3,abc", "3,\"open quote\n"}) {
    const std::string good = "1,2\n";
    std::istringstream in(good + torn);
    CsvReader reader(in);
    std::vector<std::string> f;
    ASSERT_TRUE(reader.next(f));
    EXPECT_FALSE(reader.next(f));
    EXPECT_TRUE(reader.torn());
    EXPECT_EQ(reader.complete_end(), good.size());
  }
}

TEST(RunnerFormatValue, NumbersStringsObjects) {
  EXPECT_EQ(value_text(json(0.1)), "0.1");
  EXPECT_EQ(value_text(json(20)), "20");
  EXPECT_EQ(value_text(json(20.0)), "20");
  EXPECT_EQ(value_text(json(1.0 / 3.0)), egress::io::format_double(1.0 / 3.0));
  EXPECT_EQ(value_text(json("dry_sand")), "dry_sand");
  EXPECT_EQ(value_text(json(nullptr)), "");
  EXPECT_EQ(value_text(json(true)), "true");
  EXPECT_EQ(value_text(json{{"name", "Dry sand"}, {"n", 1.1}}), "Dry sand");
  EXPECT_EQ(value_text(json{{"n", 1.1}}), "{\"n\":1.1}");
}

TEST(RunnerParseShard, AcceptsKOverN) {
  int k = 0, n = 0;
  EXPECT_TRUE(parse_shard("2/3", k, n));
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 3);
  for (const char* bad : {"0/2", "3/2", "2", "a/b", "1/0", "1/2x", ""}) {
    EXPECT_FALSE(parse_shard(bad, k, n)) << bad;
  }
}

// ---------------------------------------------------------------------------------------------

TEST_F(RunnerTest, OneAndTwoThreadsGiveByteIdenticalSummary) {
  StudyOptions two;
  two.threads = 2;
  ASSERT_EQ(run(small_design(), tmp_ / "j2", two), StudyStatus::complete) << log_;
  const std::string j2 = read_text(tmp_ / "j2/summary.csv");
  EXPECT_EQ(j2, reference_summary());
  const auto rows = read_csv(tmp_ / "j2/summary.csv");
  ASSERT_EQ(rows.size(), 17u);
  EXPECT_EQ(rows[0], summary_header(small_design()));
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(rows[i][0], std::to_string(i - 1));
  // Both outcomes occur: the fixture straddles the go/no-go edge.
  std::set<std::string> outcomes;
  for (std::size_t i = 1; i < rows.size(); ++i) outcomes.insert(rows[i][4]);
  EXPECT_EQ(outcomes, (std::set<std::string>{"egressed", "timeout"}));
  // Timings and manifest.
  EXPECT_EQ(read_csv(tmp_ / "j2/timings.csv").size(), 17u);
  const json m = json::parse(read_text(tmp_ / "j2/manifest.json"));
  EXPECT_EQ(m["threads"], 2);
  EXPECT_EQ(m["runs_done"], 16);
  EXPECT_EQ(m["complete"], true);
  EXPECT_EQ(m["design_hash"], small_design().design_hash);
  EXPECT_EQ(m["expanded_hash"], expanded_hash(small_design()));
  EXPECT_EQ(m["counts_by_outcome"]["egressed"].get<long>() +
                m["counts_by_outcome"]["timeout"].get<long>(),
            16);
  EXPECT_NE(log_.find("16 runs"), std::string::npos) << log_;
  EXPECT_NE(log_.find("Results: " + (tmp_ / "j2").generic_string() + "/"), std::string::npos)
      << log_;
}

TEST_F(RunnerTest, HistoriesDoNotChangeTheSummary) {
  StudyOptions o;
  o.threads = 2;
  o.histories = Histories::failed;
  ASSERT_EQ(run(small_design(), tmp_ / "failed", o), StudyStatus::complete) << log_;
  EXPECT_EQ(read_text(tmp_ / "failed/summary.csv"), reference_summary());
  const auto rows = read_csv(tmp_ / "failed/summary.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const fs::path d = tmp_ / "failed/runs" / rows[i][0];
    EXPECT_EQ(fs::exists(d / "history.csv"), rows[i][4] != "egressed") << d;
  }
  o.histories = Histories::all;
  ASSERT_EQ(run(small_design(), tmp_ / "all", o), StudyStatus::complete) << log_;
  EXPECT_EQ(read_text(tmp_ / "all/summary.csv"), reference_summary());
  for (int id = 0; id < 16; ++id) {
    const fs::path d = tmp_ / "all/runs" / std::to_string(id);
    EXPECT_TRUE(fs::exists(d / "summary.json") && fs::exists(d / "history.csv") &&
                fs::exists(d / "inputs.json"))
        << d;
  }
}

TEST_F(RunnerTest, InterruptedThenResumedEqualsUninterrupted) {
  const fs::path out = tmp_ / "study";
  StudyOptions o;
  o.threads = 2;
  o.stop_after = 5;  // the SIGINT path: the stop flag set after 5 finished runs
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::interrupted) << log_;
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
  const auto partial = read_csv(out / "summary.partial.csv");
  const auto journal_rows = read_csv(out / "journal.csv").size() - 1;  // the header
  EXPECT_GE(journal_rows, 5u);
  EXPECT_LT(journal_rows, 16u);
  EXPECT_EQ(partial.size(), journal_rows + 1);
  EXPECT_EQ(json::parse(read_text(out / "manifest.json"))["complete"], false);
  EXPECT_NE(log_.find("--resume"), std::string::npos) << log_;

  // A kill -9 in the middle of a write leaves a torn last record: it is dropped.
  {
    std::ofstream j(out / "journal.csv", std::ios::binary | std::ios::app);
    j << "15,40,3800,2,timeo";
  }
  o.stop_after = 0;
  o.resume = true;
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::complete) << log_;
  EXPECT_NE(log_.find("torn"), std::string::npos) << log_;
  EXPECT_EQ(read_text(out / "summary.csv"), reference_summary());
  EXPECT_FALSE(fs::exists(out / "summary.partial.csv"));
  EXPECT_EQ(read_csv(out / "journal.csv").size(), 17u);  // header, 16 runs
  EXPECT_EQ(read_csv(out / "timings.csv").size(), 17u);
  EXPECT_EQ(json::parse(read_text(out / "manifest.json"))["runs_resumed"].get<std::size_t>(),
            journal_rows);

  // Resuming a complete study runs nothing and rewrites the same summary.
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::complete) << log_;
  EXPECT_EQ(read_text(out / "summary.csv"), reference_summary());
  EXPECT_EQ(read_csv(out / "journal.csv").size(), 17u);
}

TEST_F(RunnerTest, ResumeRefusesAChangedDesignOrShard) {
  // Designs outside the fixture folder name the base run by its absolute path.
  const std::string base = (kData / "run_short.json").generic_string();
  const auto design_with = [&](const std::string& slopes) {
    return "{\"name\": \"changed\", \"base\": \"" + base +
           "\", \"factors\": [{\"path\": \"/bank/parametric/slope_deg\", \"name\": \"slope_deg\", "
           "\"values\": " +
           slopes + "}]}";
  };
  write_text(tmp_ / "a.json", design_with("[10, 20, 30]"));
  write_text(tmp_ / "b.json", design_with("[10, 20, 35]"));
  const Design a = load_design(tmp_ / "a.json");
  const Design b = load_design(tmp_ / "b.json");
  const fs::path out = tmp_ / "study";
  StudyOptions o;
  o.threads = 1;
  o.stop_after = 1;
  ASSERT_EQ(run(a, out, o), StudyStatus::interrupted) << log_;
  const std::string journal = read_text(out / "journal.csv");

  o.stop_after = 0;
  o.resume = true;
  EXPECT_EQ(run(b, out, o), StudyStatus::refused);
  EXPECT_NE(log_.find("refusing to resume"), std::string::npos) << log_;
  EXPECT_NE(log_.find("design_hash"), std::string::npos) << log_;
  EXPECT_EQ(read_text(out / "journal.csv"), journal);  // untouched

  o.shard_count = 2;
  EXPECT_EQ(run(a, out, o), StudyStatus::refused);
  EXPECT_NE(log_.find("shard: journal 1/1, now 1/2"), std::string::npos) << log_;
  EXPECT_EQ(read_text(out / "journal.csv"), journal);

  o.shard_count = 1;
  ASSERT_EQ(run(a, out, o), StudyStatus::complete) << log_;
  EXPECT_EQ(read_csv(out / "summary.csv").size(), 4u);
}

// journal.csv is plain CSV (pandas.read_csv without options): its first line is the summary
// header plus wall_time_s; the study's identity is in journal.key beside it. A journal of the
// former layout (that identity as a "# " first line) still resumes; one without any key is
// refused, since nothing then says which study it belongs to.
TEST_F(RunnerTest, JournalIsPlainCsvWithItsKeyBeside) {
  const fs::path out = tmp_ / "study";
  StudyOptions o;
  o.threads = 1;
  o.stop_after = 3;
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::interrupted) << log_;
  const std::string journal = read_text(out / "journal.csv");
  const std::string header = journal.substr(0, journal.find('\n'));
  const std::string summary_header =
      read_text(out / "summary.partial.csv")
          .substr(0, read_text(out / "summary.partial.csv").find('\n'));
  EXPECT_EQ(header, summary_header + ",wall_time_s");
  const std::string key = read_text(out / "journal.key");
  EXPECT_EQ(key.rfind("egress-study journal v1 design_hash=", 0), 0u) << key;

  // The former layout: the key as the journal's first line, no journal.key.
  write_text(out / "journal.csv", "# " + key + journal);
  fs::remove(out / "journal.key");
  o.stop_after = 0;
  o.resume = true;
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::complete) << log_;
  EXPECT_EQ(read_text(out / "summary.csv"), reference_summary());

  // No key anywhere: refused, the journal untouched.
  o.resume = false;
  o.stop_after = 2;
  ASSERT_EQ(run(small_design(), out, o), StudyStatus::interrupted) << log_;
  fs::remove(out / "journal.key");
  const std::string keyless = read_text(out / "journal.csv");
  o.resume = true;
  o.stop_after = 0;
  EXPECT_EQ(run(small_design(), out, o), StudyStatus::refused);
  EXPECT_NE(log_.find("journal.key"), std::string::npos) << log_;
  EXPECT_EQ(read_text(out / "journal.csv"), keyless);
}

TEST_F(RunnerTest, ShardsMergedEqualTheUnshardedRun) {
  StudyOptions o;
  o.threads = 2;
  o.shard_count = 2;
  std::vector<fs::path> shards;
  for (int k = 1; k <= 2; ++k) {
    o.shard_index = k;
    shards.push_back(tmp_ / ("shard" + std::to_string(k)));
    ASSERT_EQ(run(small_design(), shards.back(), o), StudyStatus::complete) << log_;
    const auto rows = read_csv(shards.back() / "summary.csv");
    ASSERT_EQ(rows.size(), 9u);
    for (std::size_t i = 1; i < rows.size(); ++i) {
      EXPECT_EQ(std::stol(rows[i][0]) % 2, k - 1);
    }
  }
  std::ostringstream log;
  ASSERT_EQ(merge_shards(shards, tmp_ / "merged", log), StudyStatus::complete) << log.str();
  EXPECT_EQ(read_text(tmp_ / "merged/summary.csv"), reference_summary());
  EXPECT_EQ(read_csv(tmp_ / "merged/timings.csv").size(), 17u);
  EXPECT_TRUE(fs::exists(tmp_ / "merged/maps/slope_deg__upshift_rpm.csv"));
  const json m = json::parse(read_text(tmp_ / "merged/manifest.json"));
  EXPECT_EQ(m["runs_done"], 16);
  EXPECT_EQ(m["shards"].size(), 2u);

  // The maps of the merged study equal those of the unsharded one.
  ASSERT_EQ(run(small_design(), tmp_ / "whole", StudyOptions{}), StudyStatus::complete) << log_;
  for (const char* f : {"maps/slope_deg__upshift_rpm.csv",
                        "maps/slope_deg__upshift_rpm.median_egress_time_s.csv"}) {
    EXPECT_EQ(read_text(tmp_ / "merged" / f), read_text(tmp_ / "whole" / f)) << f;
  }

  // Refusals: a missing shard, a shard given twice, a shard of another design.
  std::ostringstream l1, l2, l3;
  EXPECT_EQ(merge_shards({shards[0]}, tmp_ / "m1", l1), StudyStatus::refused);
  EXPECT_NE(l1.str().find("run 1 is missing"), std::string::npos) << l1.str();
  EXPECT_EQ(merge_shards({shards[0], shards[1], shards[1]}, tmp_ / "m2", l2), StudyStatus::refused);
  EXPECT_NE(l2.str().find("more than once"), std::string::npos) << l2.str();
  const Design failing = load_design(kData / "design_failing.json");
  ASSERT_EQ(run(failing, tmp_ / "other", StudyOptions{}), StudyStatus::complete) << log_;
  EXPECT_EQ(merge_shards({shards[0], tmp_ / "other"}, tmp_ / "m3", l3), StudyStatus::refused);
  EXPECT_NE(l3.str().find("another design"), std::string::npos) << l3.str();
  EXPECT_FALSE(fs::exists(tmp_ / "m1/summary.csv"));
}

TEST_F(RunnerTest, RowsEqualEgressSimSummariesOfTheSameRuns) {
  ASSERT_EQ(run(small_design(), tmp_ / "study", StudyOptions{}), StudyStatus::complete) << log_;
  const auto rows = read_csv(tmp_ / "study/summary.csv");
  const std::size_t first = 1 + small_design().factors.size();
  for (long id = 0; id < 16; ++id) {
    // What egress-sim does with the same resolved run (default SimulateOptions).
    const egress::RunInputs in = egress::io::parse_run(expand_run(small_design(), id));
    const auto summary = egress::io::summary_json(egress::simulate(in), in);
    const auto& row = rows.at(static_cast<std::size_t>(id) + 1);
    for (std::size_t c = 0; c < kResultColumns.size(); ++c) {
      const auto& v = summary.at(kResultColumns[c]);
      const std::string want = v.is_null()           ? ""
                               : v.is_string()       ? v.get<std::string>()
                               : v.is_number_float() ? egress::io::format_double(v.get<double>())
                                                     : v.dump();
      EXPECT_EQ(row[first + c], want) << "run " << id << " " << kResultColumns[c];
    }
    EXPECT_EQ(row.back(), "");  // no error
  }
}

TEST_F(RunnerTest, FailingRunIsARowNotAnAbort) {
  const Design d = load_design(kData / "design_failing.json");  // max_steps 1, then 2000000
  ASSERT_EQ(run(d, tmp_ / "study", StudyOptions{}), StudyStatus::complete) << log_;
  const auto rows = read_csv(tmp_ / "study/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  const std::size_t outcome = 2, reason = 3;
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_EQ(rows[1][outcome], "numerical_failure");
  EXPECT_NE(rows[1][reason].find("maximum number of steps"), std::string::npos) << rows[1][reason];
  EXPECT_EQ(rows[2][outcome], "egressed");
  const json m = json::parse(read_text(tmp_ / "study/manifest.json"));
  EXPECT_EQ(m["counts_by_outcome"]["numerical_failure"], 1);
}

TEST_F(RunnerTest, MapValuesEqualARecountFromSummary) {
  ASSERT_EQ(run(small_design(), tmp_ / "study", StudyOptions{}), StudyStatus::complete) << log_;
  const auto rows = read_csv(tmp_ / "study/summary.csv");
  const auto& h = rows[0];
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
  };
  const std::size_t a = col("slope_deg"), b = col("upshift_rpm"), outcome = col("outcome"),
                    time = col("egress_time_s");
  std::map<std::pair<std::string, std::string>, std::vector<double>> times;
  std::map<std::pair<std::string, std::string>, int> runs;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto key = std::make_pair(rows[i][a], rows[i][b]);
    ++runs[key];
    if (rows[i][outcome] == "egressed") times[key].push_back(std::stod(rows[i][time]));
  }
  const auto fraction = read_csv(tmp_ / "study/maps/slope_deg__upshift_rpm.csv");
  const auto median = read_csv(tmp_ / "study/maps/slope_deg__upshift_rpm.median_egress_time_s.csv");
  ASSERT_EQ(fraction.size(), 5u);  // header + 4 slopes
  EXPECT_EQ(fraction[0], (std::vector<std::string>{"slope_deg\\upshift_rpm", "2800", "3800"}));
  EXPECT_EQ(median[0], fraction[0]);
  const auto counts = read_csv(tmp_ / "study/maps/slope_deg__upshift_rpm.runs.csv");
  ASSERT_EQ(counts.size(), fraction.size());
  EXPECT_EQ(counts[0], fraction[0]);
  int cells = 0;
  for (std::size_t r = 1; r < fraction.size(); ++r) {
    for (std::size_t c = 1; c < fraction[0].size(); ++c) {
      const auto key = std::make_pair(fraction[r][0], fraction[0][c]);
      ASSERT_EQ(runs[key], 2) << key.first << "," << key.second;  // the two speeds pooled
      EXPECT_EQ(counts[r][0], fraction[r][0]);
      EXPECT_EQ(counts[r][c], std::to_string(runs[key])) << key.first << "," << key.second;
      std::vector<double> t = times[key];
      EXPECT_EQ(fraction[r][c], egress::io::format_double(double(t.size()) / runs[key]));
      std::sort(t.begin(), t.end());
      const std::string m =
          t.empty()      ? ""
          : t.size() % 2 ? egress::io::format_double(t[t.size() / 2])
                         : egress::io::format_double(0.5 * (t[t.size() / 2 - 1] + t[t.size() / 2]));
      EXPECT_EQ(median[r][c], m);
      ++cells;
    }
  }
  EXPECT_EQ(cells, 8);
  EXPECT_NE(log_.find("egress fraction by slope_deg"), std::string::npos) << log_;
}

TEST_F(RunnerTest, InvalidRunsAreAllReportedBeforeAnyRuns) {
  const std::string base = (kData / "run_short.json").generic_string();
  write_text(tmp_ / "gears.json",
             "{\"name\": \"gears\", \"base\": \"" + base +
                 "\", \"factors\": [{\"path\": \"/driver/lowest_gear\", \"values\": [1, 3]},"
                 " {\"path\": \"/driver/highest_gear\", \"values\": [2, 4]}]}");
  const Design d = load_design(tmp_ / "gears.json");  // run 2 = (3, 2) is invalid
  StudyOptions o;
  EXPECT_EQ(run(d, tmp_ / "study", o), StudyStatus::refused);
  EXPECT_NE(log_.find("2 of 4 runs are invalid"), std::string::npos) << log_;
  EXPECT_NE(log_.find("run 2: "), std::string::npos) << log_;
  EXPECT_NE(log_.find("run 3: "), std::string::npos) << log_;  // lowest 3 > start gear 1
  EXPECT_EQ(log_.find("run 0: "), std::string::npos) << log_;
  EXPECT_FALSE(fs::exists(tmp_ / "study/journal.csv"));
}

TEST_F(RunnerTest, RefusesMoreThanMaxRunsUnlessForced) {
  StudyOptions o;
  o.max_runs = 10;
  EXPECT_EQ(run(small_design(), tmp_ / "study", o), StudyStatus::refused);
  EXPECT_NE(log_.find("16 runs"), std::string::npos) << log_;
  EXPECT_NE(log_.find("--force"), std::string::npos) << log_;
  EXPECT_FALSE(fs::exists(tmp_ / "study"));
  o.force = true;
  EXPECT_EQ(run(small_design(), tmp_ / "study", o), StudyStatus::complete) << log_;
}

}  // namespace
