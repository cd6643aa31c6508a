// The driver-strategy problem of egress-optimize: scenarios (a training sample and, for
// uncertain scenario sets, a validation sample), variables, constraints, ranking, algorithm
// and baseline, read from a driver-search file (docs/optimize.md,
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
  bool searched() const { return hi > lo; }
};

/// A continuous variable in [lo, hi] (lo == hi: fixed, not searched; present == false: the
/// driver does not carry the key at all).
struct ContinuousVariable {
  std::string name;  ///< driver-file key, e.g. "upshift_rpm"
  double lo = 0.0, hi = 0.0;
  bool present = true;
  bool searched() const { return present && hi > lo; }
};

/// The continuous variables, in this order (kContinuous index).
enum Continuous : int {
  kUpshift = 0,     ///< upshift_rpm (per gear with per_gear_shift_points)
  kDownshift = 1,   ///< downshift_rpm, searched as a fraction of its feasible span
  kDwell = 2,       ///< min_time_in_gear_s
  kHoldFrom = 3,    ///< hold_gear_on_bank.from_toe_m
  kApproach = 4,    ///< approach_speed_m_s
  kThrottle = 5,    ///< throttle
  kSlipTarget = 6,  ///< slip_limit.target (the slip limiter's other keys at their defaults)
  kContinuousCount = 7
};
/// Names of the continuous variables, in Continuous order (as the variables block names them).
inline const std::vector<std::string> kContinuousNames = {
    "upshift_rpm",        "downshift_rpm", "min_time_in_gear_s", "hold_from_toe_m",
    "approach_speed_m_s", "throttle",      "slip_limit_target"};

struct Variables {
  IntegerVariable lowest_gear, highest_gear;
  /// start_gear: a range (default: every gear of the combination's range).
  IntegerVariable start_gear;
  bool start_is_lowest = false;  ///< start_gear fixed to each combination's lowest gear
  /// hold_gear_on_bank.gear: 0 = no position rule; a range lo..hi (0 allowed: "none").
  IntegerVariable hold_gear{0, 0};
  /// The continuous variables (Continuous order); kDownshift's bounds are rpm.
  std::vector<ContinuousVariable> continuous;
  /// One upshift and one downshift point per gear instead of one pair for all gears.
  bool per_gear_shift_points = false;
};

struct Constraints {
  double min_shift_gap_rpm = 0.0;  ///< downshift_rpm + gap <= upshift_rpm (and always <)
  bool no_hunting = true;          ///< after any upshift in the range, rpm >= downshift + margin
  double hunting_margin_rpm = 0.0;
};

/// How candidates are ordered (docs/optimize.md, "Ranking").
struct Ranking {
  /// Success fractions closer than this are tied (default: exactly equal weighted counts).
  double tie_tolerance = 1e-9;
  /// tie_tolerance is the default (equal weighted counts): on another sample (validation) it
  /// is half that sample's smallest weight fraction.
  bool tie_default = true;
  /// Robustness margins (mean lowest climb speed of the successes) closer than this are tied.
  double margin_tolerance_m_s = 0.05;
  /// Mean egress times of the successes closer than this are tied.
  double time_tolerance_s = 0.05;
  /// epsilon in the NLopt objective J = F + epsilon S (below the smallest weight fraction).
  double secondary_weight = 0.0;
};

/// The independent sample on which the best candidates are re-estimated (uncertain scenario
/// sets only).
struct Validation {
  bool enabled = false;  ///< the scenario set is an uncertain design
  long replicates = 0;   ///< samples per combination of the validation sample
  std::uint64_t seed = 0;
  int candidates = 5;  ///< how many of the best training candidates are validated
};

/// The NLopt global methods a driver search may use.
enum class GlobalMethod { direct_l, direct, direct_l_rand, crs2_lm, esch, isres };
/// The NLopt local methods, or none (no local polish).
enum class LocalMethod { sbplx, neldermead, bobyqa, cobyla, none };
/// NLopt's name of the method ("GN_DIRECT_L"), as the driver-search file and manifest write it.
const char* to_string(GlobalMethod m);
/// NLopt's name of the method ("LN_SBPLX"), or "none".
const char* to_string(LocalMethod m);

struct Algorithm {
  GlobalMethod global = GlobalMethod::direct_l;
  LocalMethod local = LocalMethod::sbplx;
  long max_evaluations = 200;    ///< simulated evaluations over all gear combinations
  double global_fraction = 0.6;  ///< share of a combination's budget for the global phase
  double xtol_rel = 1e-3;        ///< local phase stops when steps are this small (relative)
  unsigned seed = 1;             ///< for stochastic methods (nlopt srand per combination)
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
  std::string file_hash;  ///< FNV-1a 64 of the driver file bytes, hex
  /// FNV-1a 64 of every training and validation scenario's resolved run document (presets
  /// and file-valued factors inlined, the baseline driver in place): what the runs depend on.
  std::string inputs_hash;
  study::Design scenario_design;  ///< the training scenarios as a study design
  std::vector<Scenario> scenarios;
  /// The validation sample (validation.enabled): the same design, another seed and size.
  study::Design validation_design;
  std::vector<Scenario> validation_scenarios;
  nlohmann::json driver_template;  ///< fixed driver keys (logic, name, ...), no variables
  Variables variables;
  Constraints constraints;
  Ranking ranking;
  Validation validation;
  Algorithm algorithm;
  nlohmann::json baseline;     ///< driver block (file references inlined)
  std::string baseline_label;  ///< where it came from ("default: report rule ...")
  /// Overall ratio G_i G_F of each gear, per scenario vehicle (identical vehicles once).
  std::vector<std::vector<double>> overall_ratios;
  int max_gears = 1;  ///< the fewest gears of any scenario vehicle
};

/// Reads and validates a driver file: every problem at once (io::InputError with file, JSON
/// path, value, rule), including contradictory bounds, variable ranges outside the gears of
/// a scenario's vehicle, a feasible set that is empty, and a baseline that is not a valid
/// driver for every scenario.
Problem load_problem(const std::filesystem::path& file);
/// The same for a driver-search document in memory: `file` names it in problems and outputs
/// and its folder is where relative references resolve (the file need not exist); the hash is
/// of the document's compact JSON text.
Problem load_problem(const nlohmann::json& doc, const std::filesystem::path& file);

}  // namespace egress::opt
