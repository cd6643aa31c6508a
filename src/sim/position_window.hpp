// A position sampled at fixed instants over a sliding window: how far the vehicle moved over the
// last window, for the stall test of the rest switch (rest.hpp) and the stuck outcome
// (outcome_monitor.hpp).
#pragma once

#include <vector>

namespace egress {

class PositionWindow {
 public:
  /// Samples every `dt` [s]; the window spans `intervals` of them.
  PositionWindow(int intervals, double dt) : ring_(intervals + 1), dt_(dt) {}

  /// Records x for every sample instant k dt <= t not recorded yet (between accepted steps: the
  /// instants a step passed over get its end's position).
  void record(double t, double x) {
    const long n = static_cast<long>(ring_.size());
    while (static_cast<double>(next_) * dt_ <= t) ring_[next_++ % n] = x;
  }
  /// Whether a whole window has been recorded.
  bool full() const { return next_ >= static_cast<long>(ring_.size()); }
  /// The newest sample less the one a window before it (valid when full()).
  double progress() const {
    const long n = static_cast<long>(ring_.size());
    return ring_[(next_ - 1) % n] - ring_[next_ % n];
  }

 private:
  std::vector<double> ring_;
  double dt_;
  long next_ = 0;  ///< instants recorded
};

}  // namespace egress
