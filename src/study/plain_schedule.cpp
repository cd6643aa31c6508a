// Every run of the shard at once (run_schedule.hpp): the shard is complete when each of its
// runs is finished.
#include <ostream>
#include <string>

#include "run_schedule.hpp"

namespace egress::study::detail {

PlainSchedule::PlainSchedule(const Design& design, long total, int shard_index, int shard_count)
    : RunSchedule(Slice(total, shard_index, shard_count).size),
      design_(design),
      total_(total),
      shard_index_(shard_index),
      shard_count_(shard_count),
      slice_(total, shard_index, shard_count) {}

std::vector<long> PlainSchedule::pending_ids() const {
  std::vector<long> ids;
  for (long i = 0; i < slice_.size; ++i) {
    if (!is_done(slice_.id(i))) ids.push_back(slice_.id(i));
  }
  return ids;
}

void PlainSchedule::describe(std::ostream& info) const {
  info << total_ << " runs (" << kind_name(design_.kind) << ")";
  if (shard_count_ > 1) {
    info << "; shard " << shard_index_ << "/" << shard_count_ << ": " << slice_.size << " runs";
  }
}

std::string PlainSchedule::plan_text() const {
  return "running " + std::to_string(pending_ids().size()) + " runs";
}

bool PlainSchedule::run(const RunIds& run_ids, Progress& progress) {
  progress.set_total(slice_.size);
  run_ids(pending_ids());
  return done_count() == slice_.size;
}

long PlainSchedule::runs_total(long rows) const {
  (void)rows;  // the shard's size is known before any row
  return slice_.size;
}

std::string PlainSchedule::done_text() const {
  return std::to_string(done_count()) + " runs done of " + std::to_string(slice_.size);
}

}  // namespace egress::study::detail
