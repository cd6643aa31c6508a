// Summary metrics of a run, accumulated from the start (the t = 0 row) and the accepted step
// ends.
#pragma once

#include <limits>

#include "egress/sim/result.hpp"
#include "model/dynamics.hpp"

namespace egress {

class RunMetrics {
 public:
  /// Starts from the initial state y0 and its diagnostics d0 (the t = 0 row): the pitch, slip,
  /// sinkage and engine-speed bounds include it, and so do the first bank contact and the lowest
  /// climb speed (a start on the bank).
  RunMetrics(const double* y0, const Diagnostics& d0);
  /// Accepted step end: time t, state y, its diagnostics (the FSAL evaluation).
  void update(double t, const double* y, const Diagnostics& diag);
  /// Surge speed u at an accepted step end (after update()) or at the egress instant: counted
  /// from the first bank contact on, for the lowest climb speed.
  void climb_speed(double u) {
    if (first_contact_time_ >= 0.0 && !(u >= min_climb_speed_)) min_climb_speed_ = u;
  }
  /// Writes max/min pitch, max slip, sinkage, engine speed, first bank contact and the lowest
  /// climb speed.
  void write(RunResult& result) const;
  /// Writes the bounds of the t = 0 row alone (a run that ends before it starts).
  static void write_start(const double* y0, const Diagnostics& d0, RunResult& result) {
    RunMetrics(y0, d0).write(result);
  }

  /// "First bank contact": the first wheel contact whose ground chord is steeper than this,
  /// i.e. on the bank rather than the stream bed [rad] (2 deg).
  static constexpr double kBankContactSlope = 0.035;

 private:
  void bounds(const Diagnostics& diag);             ///< slip, sinkage and engine speed of one row
  void contact(double t, const Diagnostics& diag);  ///< first bank contact at t, if it is one
  double max_pitch_, min_pitch_;
  double max_slip_ = 0.0, max_sinkage_ = 0.0, max_engine_speed_ = 0.0;
  double first_contact_time_ = -1.0;
  double min_climb_speed_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace egress
