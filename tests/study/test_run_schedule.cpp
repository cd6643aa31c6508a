// The run schedules (src/study/run_schedule.hpp): which runs of a shard a plain design and a
// limit search ask for, how finished runs are kept, and when the shard is complete. The designs
// are studies/grid.json (plain) and studies/limit_slope.json (8 combinations, a scan of 8
// slopes from 5 to 40 deg and 5 bisections: 225 grid points a combination).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "egress/study/design.hpp"
#include "study/run_schedule.hpp"

namespace {

namespace fs = std::filesystem;
using namespace egress::study;
using namespace egress::study::detail;

const fs::path kStudies = fs::path(EGRESS_SOURCE_DIR) / "studies";

Progress quiet_progress(std::ostringstream& sink) {
  return Progress(sink, Progress::Mode::quiet, 0, 0);
}

TEST(PlainSchedule, AsksForTheShardsRunsNotYetDone) {
  const Design d = load_design(kStudies / "grid.json");
  const long total = run_count(d);
  ASSERT_GT(total, 10);
  PlainSchedule s(d, total, 2, 3);
  const std::vector<long> all = s.pending_ids();
  ASSERT_EQ(static_cast<long>(all.size()), (total - 1 + 2) / 3);
  EXPECT_EQ(all[0], 1);
  EXPECT_EQ(all[1], 4);
  EXPECT_EQ(s.position(4), 1);
  EXPECT_EQ(s.position(5), -1);  // shard 3's
  s.record(4, "egressed");
  s.record(4, "egressed");  // a run journalled twice counts once
  EXPECT_TRUE(s.is_done(4));
  EXPECT_FALSE(s.is_done(1));
  EXPECT_EQ(s.done_count(), 1);
  EXPECT_EQ(s.pending_ids().size(), all.size() - 1);
  EXPECT_EQ(s.validation_ids(), s.pending_ids());
  EXPECT_EQ(s.plan_text(), "running " + std::to_string(all.size() - 1) + " runs");
  EXPECT_EQ(s.done_text(), "1 runs done of " + std::to_string(all.size()));
  EXPECT_EQ(s.runs_total(0), static_cast<long>(all.size()));
}

TEST(PlainSchedule, RunsThePendingRunsOnceAndIsCompleteWhenAllAreDone) {
  const Design d = load_design(kStudies / "grid.json");
  PlainSchedule s(d, run_count(d), 1, 1);
  s.record(0, "stuck");
  std::vector<std::vector<long>> calls;
  std::ostringstream sink;
  Progress progress = quiet_progress(sink);
  const bool complete = s.run(
      [&](const std::vector<long>& ids) {
        calls.push_back(ids);
        for (long id : ids) s.record(id, "egressed");
      },
      progress);
  EXPECT_TRUE(complete);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0].front(), 1);  // run 0 was done already
  EXPECT_EQ(static_cast<long>(calls[0].size()), run_count(d) - 1);
}

TEST(LimitSchedule, ScanIsEveryStrideOfTheShardsCombinations) {
  const Design d = load_design(kStudies / "limit_slope.json");
  ASSERT_EQ(d.limit.grid_points, 225);
  ASSERT_EQ(d.limit.bisections, 5);
  LimitSchedule s(d, run_count(d), 2, 3);  // combinations 1, 4 and 7
  const std::vector<long> scan = s.round(true);
  ASSERT_EQ(scan.size(), 3u * 8u);
  EXPECT_EQ(scan[0], 225);
  EXPECT_EQ(scan[1], 225 + 32);
  EXPECT_EQ(scan[7], 225 + 224);
  EXPECT_EQ(scan[8], 4 * 225);
  EXPECT_EQ(s.validation_ids(), scan);
  EXPECT_EQ(s.position(225 + 5), 225 + 5);  // a run's position is its run id
  EXPECT_EQ(s.position(5), -1);             // combination 0: shard 1's
  EXPECT_EQ(s.position(run_count(d)), -1);
  EXPECT_TRUE(s.round(false).empty());  // no outcome yet: no bracket
}

TEST(LimitSchedule, NextRoundHalvesEveryBracketBetweenSuccessAndFailure) {
  const Design d = load_design(kStudies / "limit_slope.json");
  LimitSchedule s(d, run_count(d), 1, 8);  // combination 0 only
  // Success up to grid point 64, failure from 96 on: one bracket (64, 96).
  for (long q = 0; q <= 224; q += 32) s.record(q, q <= 64 ? "egressed" : "stuck");
  EXPECT_EQ(s.round(false), std::vector<long>{80});
  s.record(80, "slid_back");  // a failure
  EXPECT_EQ(s.round(false), std::vector<long>{72});
  EXPECT_EQ(s.done_count(), 9);
  EXPECT_EQ(s.done_text(), "9 runs done");
  EXPECT_EQ(s.runs_total(42), 42);  // the rows written: the rounds decide the size
}

TEST(LimitSchedule, RunsRoundsUntilEveryBracketIsAdjacent) {
  const Design d = load_design(kStudies / "limit_slope.json");
  LimitSchedule s(d, run_count(d), 1, 8);
  std::vector<long> ran;
  std::ostringstream sink;
  Progress progress = quiet_progress(sink);
  const bool complete = s.run(
      [&](const std::vector<long>& ids) {
        for (long id : ids) {
          ran.push_back(id);
          s.record(id, id <= 70 ? "egressed" : "stuck");
        }
      },
      progress);
  EXPECT_TRUE(complete);
  // The scan (8 runs) and one run per bisection (5): the last bracket is (70, 71).
  EXPECT_EQ(ran.size(), 13u);
  EXPECT_TRUE(s.is_done(70));
  EXPECT_TRUE(s.is_done(71));
}

}  // namespace
