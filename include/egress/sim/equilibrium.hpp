// Initial state: the vehicle settled into static equilibrium at a given x'.
#pragma once

#include <string>
#include <vector>

#include "egress/model/bank.hpp"
#include "egress/model/dynamics.hpp"

namespace egress {

struct EquilibriumResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  ///< scaled residual norm at the end [-]
  std::string message;
};

/// Finds (z'_CG, theta, z_i) with the CG at x'_CG = y[x] such that body heave, pitch and every
/// axle's heave balance with all velocities zero: wheels on the bed (or afloat), suspension
/// loaded, buoyancy included. Damped Newton with a finite-difference Jacobian, started with
/// the lowest wheel touching the bank and the springs at an equal share of the weight.
/// `y` (size layout().size()) holds x'_CG on entry; on return the pose, velocities zero.
EquilibriumResult settle(const VehicleModel& model, const BankProfile& bank, std::vector<double>& y);

}  // namespace egress
