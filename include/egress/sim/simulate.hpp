// One egress run: a pure function of its inputs.
#pragma once

#include "egress/model/params.hpp"
#include "egress/sim/result.hpp"

namespace egress {

struct SimulateOptions {
  bool record_history = true;  ///< keep one HistoryRow per output interval
  bool record_bank = true;     ///< keep the final bank (original and rutted) in the result
};

/// Runs one egress. Never throws for numerical trouble: that is the outcome
/// `numerical_failure` with a reason. Throws std::invalid_argument only for inputs that
/// validation should have rejected (a programming error of the caller).
RunResult simulate(const RunInputs& inputs, const SimulateOptions& options = {});

}  // namespace egress
