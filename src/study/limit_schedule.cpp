// The rounds of a limit search (run_schedule.hpp; docs/study.md, "Limit search").
//
// Per combination of the other factors the limit factor lives on a grid of grid_points values;
// the coarse scan is every 2^bisections-th point (both ends included). A round asks, for every
// pair of neighbouring evaluated points of one combination whose outcomes fall in different
// classes (success / failure), for the grid point midway between them, until every such pair
// is adjacent on the grid: a bisection inside every transition at once, so that a combination
// with several transitions has each of them bracketed to the tolerance. The next round is a
// function of the outcomes so far only, so the runs (and run ids) are the same whatever the
// thread count, the order runs finish in, and --resume.
#include <algorithm>
#include <iterator>
#include <ostream>
#include <string>

#include "analysis.hpp"
#include "run_schedule.hpp"
#include "study/support.hpp"

namespace egress::study::detail {

LimitSchedule::LimitSchedule(const Design& design, long total, int shard_index, int shard_count)
    : RunSchedule(total),
      design_(design),
      total_(total),
      shard_index_(shard_index),
      shard_count_(shard_count) {}

long LimitSchedule::position(long run_id) const {
  if (run_id < 0 || run_id >= total_) return -1;
  const long c = run_id / design_.limit.grid_points;
  return c % shard_count_ == shard_index_ - 1 ? run_id : -1;
}

void LimitSchedule::describe(std::ostream& info) const {
  const std::string& column = design_.factors.back().column;
  if (design_.kind == DesignKind::sensitivity) {
    info << "sensitivity of the critical " << column << ": " << combination_count(design_)
         << " Saltelli points (N = " << design_.samples << "), a limit search each, at most "
         << total_ << " runs (a plain scan at the tolerance)";
  } else {
    info << "limit search over " << column << ", " << combination_count(design_)
         << " combinations, at most " << total_ << " runs (a plain scan at the tolerance)";
  }
  if (shard_count_ > 1) info << "; shard " << shard_index_ << "/" << shard_count_;
}

std::string LimitSchedule::done_text() const {
  return std::to_string(done_count()) + " runs done";  // the rounds to come are not known
}

void LimitSchedule::record(long run_id, const std::string& outcome) {
  success_[run_id] = is_success(design_.limit.success, outcome);
  RunSchedule::record(run_id, outcome);
}

std::vector<long> LimitSchedule::round(bool first) const {
  const LimitSpec& l = design_.limit;
  const long combos = combination_count(design_);
  const long stride = long{1} << l.bisections;
  std::vector<long> ids;
  for (long c = shard_index_ - 1; c < combos; c += shard_count_) {
    const long base = c * l.grid_points;
    if (first) {
      for (long q = 0; q < l.grid_points; q += stride) ids.push_back(base + q);
      continue;
    }
    // Neighbouring evaluated points of this combination with different classes.
    auto it = success_.lower_bound(base);
    const auto end = success_.lower_bound(base + l.grid_points);
    if (it == end) continue;
    for (auto next = std::next(it); next != end; it = next, ++next) {
      if (it->second != next->second && next->first - it->first > 1) {
        ids.push_back((it->first + next->first) / 2);
      }
    }
  }
  return ids;
}

bool LimitSchedule::run(const RunIds& run_ids, Progress& progress) {
  // Round 0 is the scan; every later round halves every open bracket. On --resume the rounds
  // are replayed from the journal's outcomes, running only the runs it lacks.
  bool first = true;
  const long rounds_left_at_start = design_.limit.bisections + 1;
  for (long r = 0;; ++r) {
    std::vector<long> ids = round(first);
    first = false;
    if (ids.empty()) return true;
    std::vector<long> todo;
    for (long id : ids) {
      if (!is_done(id)) todo.push_back(id);
    }
    // ETA: what is done, this round, and as many runs per remaining round as this one.
    const long remaining_rounds = std::max(0L, rounds_left_at_start - r - 1);
    progress.set_total(done_count() + static_cast<long>(todo.size()) +
                       remaining_rounds *
                           (r == 0 ? static_cast<long>(ids.size()) / design_.limit.scan_count
                                   : static_cast<long>(ids.size())));
    run_ids(todo);
    if (stop_requested()) {
      for (long id : todo) {
        if (!is_done(id)) return false;
      }
    }
  }
}

}  // namespace egress::study::detail
