// History rows of a run: one per output interval, taken from the integrator's dense output
// inside each accepted step (with the bank and discrete state as they stood during the step).
#pragma once

#include <functional>
#include <vector>

#include "egress/sim/result.hpp"
#include "model/dynamics.hpp"

namespace egress {

/// One history row of state y at time t with its diagnostics.
HistoryRow make_history_row(double t, const double* y, const DiscreteState& discrete,
                            const Diagnostics& diag, const Vehicle& vehicle,
                            const StateLayout& layout);

class HistoryRecorder {
 public:
  /// Evaluates the diagnostics of a state (the model's derivative at the current bank).
  using Probe = std::function<void(const double* y, Diagnostics& diag)>;
  /// Interpolates the state at a fraction of the last accepted step.
  using Dense = std::function<void(double theta, double* y)>;

  HistoryRecorder(const VehicleModel& model, double output_interval, double time_limit,
                  std::vector<HistoryRow>& rows);

  /// The row at t = 0.
  void start(const double* y0, const DiscreteState& discrete, const Probe& probe);
  /// Rows at the output times in (t0, t1] of the accepted step [t0, t1].
  void step(double t0, double t1, const DiscreteState& discrete, const Dense& dense,
            const Probe& probe);
  /// The final row at t unless a row is already there.
  void finish(double t, const double* y, const DiscreteState& discrete, const Probe& probe);

 private:
  const VehicleModel& model_;
  double dt_;
  long next_ = 0;
  std::vector<HistoryRow>& rows_;
  std::vector<double> y_;
  Diagnostics diag_;
};

}  // namespace egress
