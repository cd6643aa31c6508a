// What every run schedule shares (run_schedule.hpp): the done flags by position, and the one
// place that picks a design's schedule.
#include "run_schedule.hpp"

namespace egress::study::detail {

void RunSchedule::record(long run_id, const std::string& outcome) {
  (void)outcome;  // a plain schedule's next runs do not depend on outcomes
  const long pos = position(run_id);
  if (pos < 0) return;
  if (done_.empty()) done_.assign(static_cast<std::size_t>(slots_), 0);
  if (done_[static_cast<std::size_t>(pos)] != 0) return;
  done_[static_cast<std::size_t>(pos)] = 1;
  ++done_count_;
}

bool RunSchedule::is_done(long run_id) const {
  const long pos = position(run_id);
  return pos >= 0 && !done_.empty() && done_[static_cast<std::size_t>(pos)] != 0;
}

std::unique_ptr<RunSchedule> make_schedule(const Design& design, long total, int shard_index,
                                           int shard_count) {
  if (is_limit_search(design))
    return std::make_unique<LimitSchedule>(design, total, shard_index, shard_count);
  return std::make_unique<PlainSchedule>(design, total, shard_index, shard_count);
}

}  // namespace egress::study::detail
