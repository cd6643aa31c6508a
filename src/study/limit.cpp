// The rounds of a limit search (docs/study.md, "Limit search").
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

#include "study/support.hpp"
#include "study_state.hpp"

namespace egress::study::detail {

std::vector<long> StudyState::limit_round(bool first) const {
  const LimitSpec& l = design.limit;
  const long combos = combination_count(design);
  const long stride = long{1} << l.bisections;
  std::vector<long> ids;
  for (long c = shard_index - 1; c < combos; c += shard_count) {
    const long base = c * l.grid_points;
    if (first) {
      for (long q = 0; q < l.grid_points; q += stride) ids.push_back(base + q);
      continue;
    }
    // Neighbouring evaluated points of this combination with different classes.
    auto it = success.lower_bound(base);
    const auto end = success.lower_bound(base + l.grid_points);
    if (it == end) continue;
    for (auto next = std::next(it); next != end; it = next, ++next) {
      if (it->second != next->second && next->first - it->first > 1) {
        ids.push_back((it->first + next->first) / 2);
      }
    }
  }
  return ids;
}

bool StudyState::run_limit_search() {
  // Round 0 is the scan; every later round halves every open bracket. On --resume the rounds
  // are replayed from the journal's outcomes, running only the runs it lacks.
  bool first = true;
  const long rounds_left_at_start = design.limit.bisections + 1;
  for (long round = 0;; ++round) {
    std::vector<long> ids = limit_round(first);
    first = false;
    if (ids.empty()) return true;
    std::vector<long> todo;
    for (long id : ids) {
      if (done[static_cast<std::size_t>(id)] == 0) todo.push_back(id);
    }
    // ETA: what is done, this round, and as many runs per remaining round as this one.
    const long remaining_rounds = std::max(0L, rounds_left_at_start - round - 1);
    progress->set_total(resumed + session_done + static_cast<long>(todo.size()) +
                        remaining_rounds *
                            (round == 0 ? static_cast<long>(ids.size()) / design.limit.scan_count
                                        : static_cast<long>(ids.size())));
    run_ids(todo);
    if (stop_requested()) {
      for (long id : todo) {
        if (done[static_cast<std::size_t>(id)] == 0) return false;
      }
    }
  }
}

}  // namespace egress::study::detail
