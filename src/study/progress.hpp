// Progress of a study on the log stream: runs done / total, runs per second, ETA, counts by
// outcome. Live single line (carriage return) on a terminal, else a plain line every ~5 s.
// Only reads counters it is given; it never influences a result.
#pragma once

#include <array>
#include <chrono>
#include <iosfwd>
#include <string>

namespace egress::study {

/// Outcome names in summary order (egress::to_string of every Outcome).
inline constexpr int kOutcomeCount = 8;
const std::array<std::string, kOutcomeCount>& outcome_names();
/// Index of an outcome name in outcome_names(), or -1.
int outcome_index(const std::string& name);

using OutcomeCounts = std::array<long, kOutcomeCount>;

/// "egressed 12, stuck 3" (non-zero counts only; "none" if all zero).
std::string format_counts(const OutcomeCounts& counts);

class Progress {
 public:
  enum class Mode { quiet, live, periodic };
  /// `done` runs (resumed) of `total` are already finished.
  Progress(std::ostream& log, Mode mode, long total, long done);

  /// One more run finished; counts are the totals so far (resumed ones included).
  void update(const OutcomeCounts& counts);
  /// The total changed (a limit search learns its size round by round: done so far plus
  /// the runs of this round plus an estimate of the rounds to come).
  void set_total(long total) { total_ = total; }
  /// Final line (always, unless quiet).
  void finish(const OutcomeCounts& counts);

 private:
  std::string line(const OutcomeCounts& counts) const;
  std::ostream& log_;
  Mode mode_;
  long total_, resumed_, done_;
  std::chrono::steady_clock::time_point start_, last_print_;
  std::size_t last_width_ = 0;
};

}  // namespace egress::study
