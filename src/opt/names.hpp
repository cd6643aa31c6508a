// Internal to the optimiser library: the optimiser's states as enums, and their names in files
// (evaluations.csv, manifest.json, the driver-search file). Each enum has one table of names
// (names.cpp); text becomes an enum where it is read and a name where it is written, so that
// the search compares enums, never text.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "egress/opt/problem.hpp"

namespace egress::opt::detail {

/// What an objective call was for (evaluations.csv's phase).
enum class Phase { baseline, single, global, local, scan, validation, probe };
/// How a call was answered (evaluations.csv's status).
enum class EvalStatus { simulated, cached, infeasible, interrupted };
/// The scenario sample an evaluation ran on (evaluations.csv's sample).
enum class Sample { training, validation };
/// How a gear combination's global or local phase ended (manifest.json's gear_combinations):
/// NLopt's results by NLopt's names, and the search's own endings.
enum class SearchEnd {
  none,    ///< the phase did not run
  single,  ///< one point: nothing to search
  scan,    ///< --scan finished its grid
  success,
  stopval_reached,
  ftol_reached,
  xtol_reached,
  maxeval_reached,
  maxtime_reached,
  failure,
  invalid_args,
  out_of_memory,
  roundoff_limited,
  forced_stop,
};

/// A phase's ending, with what went wrong for a failure ("FAILURE: <message>").
struct PhaseResult {
  SearchEnd end = SearchEnd::none;
  std::string message;
  /// The name written to manifest.json.
  std::string text() const;
};

const char* to_string(Phase v);
const char* to_string(EvalStatus v);
const char* to_string(Sample v);
const char* to_string(SearchEnd v);

/// The enumerator named `text`; std::invalid_argument naming the valid names for other text.
/// Defined for Phase, EvalStatus, Sample, SearchEnd, GlobalMethod and LocalMethod.
template <class E>
E from_string(std::string_view text);

/// Every name of the enum, in the order of its enumerators.
template <class E>
std::vector<std::string> names_of();

}  // namespace egress::opt::detail
