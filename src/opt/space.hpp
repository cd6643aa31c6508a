// Internal to the optimiser library: the search space shared by the search, the evaluation
// and the outputs (the public part is in egress/opt/search.hpp: gear_combinations,
// minimum_budget, infeasibility, driver_block, strategy_of).
//
// Parametrisation (docs/optimize.md, "The search"): within a gear combination NLopt sees a box.
// The upshift points are searched in rpm; each downshift point as a fraction t in [0, 1] of the
// span [downshift min, D_max] that the constraints leave it, D_max = min(downshift max,
// upshift - gap, upshift x ratio step - hunting margin), so that the shift-gap and no-hunting
// constraints hold by construction wherever that span exists.
#pragma once

#include <string>
#include <vector>

#include "egress/opt/search.hpp"

namespace egress::opt::detail {

/// One coordinate of a combination's box: a continuous variable (Continuous), for per-gear
/// shift points the gear it belongs to (1-based; 0 otherwise), its bounds.
struct Coord {
  int var = 0;
  int gear = 0;
  double lo = 0.0, hi = 0.0;
};

/// The box NLopt searches for one gear combination.
struct ComboSpace {
  GearCombination gears;
  std::vector<Coord> coords;
};

ComboSpace combo_space(const Problem& p, const GearCombination& g);

/// The strategy at x (one value per coordinate; unsearched variables at their fixed value).
Strategy decode(const Problem& p, const ComboSpace& space, const std::vector<double>& x);

/// The middle of the box, and the corner most likely to be feasible (highest upshift, lowest
/// downshift, every other coordinate at its low end).
std::vector<double> box_center(const ComboSpace& space);
std::vector<double> feasible_corner(const ComboSpace& space);

/// Amount by which a strategy breaks the constraints [rpm], 0 if feasible; `rule` (if not
/// null) receives the rule broken by the largest amount.
double violation(const Problem& p, const Strategy& s, std::string* rule);

/// "1-4 start 1" (and " hold 2" with a position rule).
std::string gears_text(const GearCombination& g);

/// Column names of a strategy's values in evaluations.csv (and their values, same order;
/// empty text where the strategy does not use the value).
std::vector<std::string> value_columns(const Problem& p);
std::vector<std::string> value_cells(const Problem& p, const Strategy& s);

/// A key equal for two strategies exactly when their driver blocks are (bit for bit).
std::string strategy_key(const Problem& p, const Strategy& s);

/// Whether any continuous coordinate is searched in some combination.
bool any_searched(const Problem& p);

}  // namespace egress::opt::detail
