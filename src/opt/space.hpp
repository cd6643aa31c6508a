// Internal to the optimiser library: the search space shared by the search, the evaluation
// and the outputs (the public part is in egress/opt/search.hpp: gear_combinations,
// minimum_budget, infeasibility, driver_block).
#pragma once

#include <string>
#include <vector>

#include "egress/opt/search.hpp"

namespace egress::opt::detail {

/// True if at least one continuous variable is searched (min < max).
bool any_searched(const Problem& p);

/// The point with every variable at the end of its range most likely to be feasible: the
/// highest upshift, the lowest downshift (widest hysteresis), the shortest dwell.
std::vector<double> corner_values(const Problem& p);

/// Amount by which a strategy breaks the constraints [rpm], 0 if feasible; `rule` (if not
/// null) receives the rule broken by the largest amount.
double violation(const Problem& p, const Strategy& s, std::string* rule);

/// "1-4 start 1".
std::string gears_text(const GearCombination& g);

}  // namespace egress::opt::detail
