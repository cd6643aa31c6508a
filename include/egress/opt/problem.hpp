// The driver-strategy problem of egress-optimize: scenarios, variables, constraints,
// objective, algorithm and baseline, read from a driver file (docs/optimize.md,
// docs/schemas/driver-search.schema.json).
//
// Units: the file speaks rpm and seconds (as driver files do); this struct keeps rpm for the
// shift points because they are written back to driver blocks unchanged. The engine only ever
// sees rad/s, through io's driver reader.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/model/params.hpp"
#include "egress/study/design.hpp"

namespace egress::opt {

/// An integer variable: the values lo..hi (lo == hi: fixed).
struct IntegerVariable {
  int lo = 1, hi = 1;
};

/// A continuous variable in [lo, hi] (lo == hi: fixed, not searched).
struct ContinuousVariable {
  std::string name;  ///< driver-file key, e.g. "upshift_rpm"
  double lo = 0.0, hi = 0.0;
  bool searched() const { return hi > lo; }
};

/// Names of the continuous variables, in the order of a point's coordinates.
inline const std::vector<std::string> kContinuousNames = {"upshift_rpm", "downshift_rpm",
                                                          "min_time_in_gear_s"};

struct Variables {
  IntegerVariable lowest_gear, highest_gear;
  /// start_gear: a range, or (start_is_lowest) always the combination's lowest gear.
  IntegerVariable start_gear;
  bool start_is_lowest = true;
  /// upshift_rpm, downshift_rpm, min_time_in_gear_s (kContinuousNames order).
  std::vector<ContinuousVariable> continuous;
};

struct Constraints {
  double min_shift_gap_rpm = 0.0;  ///< downshift_rpm + gap <= upshift_rpm (and always <)
  bool no_hunting = true;          ///< after any upshift in the range, rpm >= downshift + margin
  double hunting_margin_rpm = 0.0;
};

struct Objective {
  /// epsilon in J = F + epsilon S (docs/optimize.md): below the smallest scenario weight
  /// fraction, so one more success always outweighs any change of the secondary term.
  double secondary_weight = 0.0;
};

struct Algorithm {
  std::string global = "GN_DIRECT_L";  ///< NLopt global method (GN_*)
  std::string local = "LN_SBPLX";      ///< NLopt local method (LN_*) or "none"
  long max_evaluations = 200;          ///< objective calls over all gear combinations
  double global_fraction = 0.6;        ///< share of a combination's budget for the global phase
  double xtol_rel = 1e-3;              ///< local phase stops when steps are this small (relative)
  unsigned seed = 1;                   ///< for stochastic methods (nlopt srand per combination)
};

/// One scenario: a run of the scenario design, parsed once.
struct Scenario {
  long id = 0;                         ///< run id in the scenario design
  std::vector<nlohmann::json> levels;  ///< factor values (comparison.csv)
  RunInputs inputs;                    ///< with the scenario's own driver (replaced per evaluation)
  double weight = 1.0;
};

struct Problem {
  std::string name;  ///< default output folder results/<name>/
  std::filesystem::path file;
  std::string file_hash;          ///< FNV-1a 64 of the driver file bytes, hex
  study::Design scenario_design;  ///< the scenarios as a study design
  std::vector<Scenario> scenarios;
  nlohmann::json driver_template;  ///< fixed driver keys (logic, name, ...), no variables
  Variables variables;
  Constraints constraints;
  Objective objective;
  Algorithm algorithm;
  nlohmann::json baseline;     ///< driver block (file references inlined)
  std::string baseline_label;  ///< where it came from ("default: report rule ...")
  /// Overall ratio G_i G_F of each gear, per scenario vehicle (identical vehicles once).
  std::vector<std::vector<double>> overall_ratios;
};

/// Reads and validates a driver file: every problem at once (io::InputError with file, JSON
/// path, value, rule), including contradictory bounds, variable ranges outside the gears of
/// a scenario's vehicle, a feasible set that is empty, and a baseline that is not a valid
/// driver for every scenario.
Problem load_problem(const std::filesystem::path& file);

}  // namespace egress::opt
