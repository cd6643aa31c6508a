// Internal to the study library: which runs of a shard a study runs, in what order, and when it
// is complete. A plain design runs every run of its shard at once (plain_schedule.cpp); a limit
// search runs rounds chosen from the outcomes so far (limit_schedule.cpp). StudyState drives
// either through this interface, so that it never asks which kind of design it runs.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "egress/study/design.hpp"
#include "rows.hpp"
#include "study/progress.hpp"

namespace egress::study::detail {

/// Runs the given run ids through the study's one batch path (journal, counters, progress).
using RunIds = std::function<void(const std::vector<long>&)>;

class RunSchedule {
 public:
  virtual ~RunSchedule() = default;
  RunSchedule(const RunSchedule&) = delete;
  RunSchedule& operator=(const RunSchedule&) = delete;

  /// The run's place in the shard (the order of summary.csv), or -1 if it is not of the shard.
  virtual long position(long run_id) const = 0;
  /// The runs checked before any is run: the first ones the schedule will ask for.
  virtual std::vector<long> validation_ids() const = 0;
  /// The design line's account of the runs, from the kind of design to the shard.
  virtual void describe(std::ostream& info) const = 0;
  /// "running 12 runs" or "running the limit search": what run() is about to do.
  virtual std::string plan_text() const = 0;
  /// Runs what is left through `run_ids`; true once the shard is complete (false: stopped).
  virtual bool run(const RunIds& run_ids, Progress& progress) = 0;
  /// The manifest's runs_total, given the rows summary.csv received.
  virtual long runs_total(long rows) const = 0;
  /// "12 runs done" with the shard's size where it is known in advance.
  virtual std::string done_text() const = 0;

  /// A finished run of the shard (journalled now or resumed): `outcome` is its outcome text.
  virtual void record(long run_id, const std::string& outcome);
  /// Whether the run (of the shard) is finished.
  bool is_done(long run_id) const;
  /// Finished runs of the shard, resumed ones included.
  long done_count() const { return done_count_; }

 protected:
  /// `slots` positions (their flags are allocated by the first record: a design refused for
  /// its size allocates nothing).
  explicit RunSchedule(long slots) : slots_(slots) {}

 private:
  long slots_;
  std::vector<char> done_;  ///< by position
  long done_count_ = 0;
};

/// Every run of the shard, all at once: the shard is the slice K, K + N, ... of the runs.
class PlainSchedule final : public RunSchedule {
 public:
  PlainSchedule(const Design& design, long total, int shard_index, int shard_count);
  long position(long run_id) const override { return slice_.position(run_id); }
  std::vector<long> validation_ids() const override { return pending_ids(); }
  void describe(std::ostream& info) const override;
  std::string plan_text() const override;
  bool run(const RunIds& run_ids, Progress& progress) override;
  long runs_total(long rows) const override;
  std::string done_text() const override;
  /// The shard's runs not finished yet, in run id order.
  std::vector<long> pending_ids() const;

 private:
  const Design& design_;
  long total_;
  int shard_index_, shard_count_;
  Slice slice_;
};

/// The rounds of a limit search over the shard's combinations (combination c belongs to shard
/// c mod N); a run's position is its run id.
class LimitSchedule final : public RunSchedule {
 public:
  LimitSchedule(const Design& design, long total, int shard_index, int shard_count);
  long position(long run_id) const override;
  std::vector<long> validation_ids() const override { return round(true); }
  void describe(std::ostream& info) const override;
  std::string plan_text() const override { return "running the limit search"; }
  bool run(const RunIds& run_ids, Progress& progress) override;
  long runs_total(long rows) const override { return rows; }
  std::string done_text() const override;
  void record(long run_id, const std::string& outcome) override;
  /// The runs of the next round: the scan (`first`), else the midpoints of the open brackets
  /// (finished or not).
  std::vector<long> round(bool first) const;

 private:
  const Design& design_;
  long total_;
  int shard_index_, shard_count_;
  std::map<long, bool> success_;  ///< run id -> its outcome counts as success
};

/// The schedule the design runs under: a limit search's rounds, or every run of the shard.
std::unique_ptr<RunSchedule> make_schedule(const Design& design, long total, int shard_index,
                                           int shard_count);

}  // namespace egress::study::detail
