// Summary metrics of a run, accumulated from the accepted step ends.
#pragma once

#include "egress/sim/result.hpp"
#include "model/dynamics.hpp"

namespace egress {

class RunMetrics {
 public:
  /// Starts from the initial state y0.
  explicit RunMetrics(const double* y0);
  /// Accepted step end: time t, state y, its diagnostics (the FSAL evaluation).
  void update(double t, const double* y, const Diagnostics& diag);
  /// Writes max/min pitch, max slip, sinkage, engine speed and first bank contact.
  void write(RunResult& result) const;

  /// "First bank contact": the first wheel contact whose ground chord is steeper than this,
  /// i.e. on the bank rather than the stream bed [rad] (2 deg).
  static constexpr double kBankContactSlope = 0.035;

 private:
  double max_pitch_, min_pitch_;
  double max_slip_ = 0.0, max_sinkage_ = 0.0, max_engine_speed_ = 0.0;
  double first_contact_time_ = -1.0;
};

}  // namespace egress
