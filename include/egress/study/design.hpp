// A design of experiments: a base run and factors, expanded run by run on demand.
//
// File format: docs/study.md and docs/schemas/design.schema.json. Expansion is a pure function
// of (design, run_id): the study never holds the expanded design in memory, and any shard or
// resumed study computes the same runs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "egress/io/load.hpp"

namespace egress::study {

/// A distribution of an uncertain factor. Normal and lognormal are given by the mean and the
/// standard deviation of the variable itself (for lognormal: of X, not of log X), optionally
/// truncated to [lower, upper]; uniform by [lower, upper].
struct Distribution {
  enum class Type { uniform, normal, lognormal };
  Type type = Type::uniform;
  double mean = 0.0, sd = 0.0;      ///< normal, lognormal
  double lower = 0.0, upper = 0.0;  ///< uniform bounds, or the truncation
  bool truncated = false;           ///< normal, lognormal: lower/upper apply
  /// The value at probability u in [0, 1): the inverse CDF (of the truncated distribution:
  /// u is mapped to [F(lower), F(upper)) first).
  double quantile(double u) const;
  /// Probability mass kept by the truncation (1 if none), for validation: must be > 0.
  double kept_mass() const;
  /// "" if the parameters are valid, else the rule broken.
  std::string check() const;
  static const char* type_name(Type t);
};

/// One factor: a parameter of the resolved run (JSON Pointer, RFC 6901) and its levels.
struct Factor {
  std::string pointer;                 ///< e.g. "/bank/parametric/slope_deg"
  std::string column;                  ///< summary.csv column (default: the pointer)
  std::vector<nlohmann::json> levels;  ///< explicit levels (values, range, linspace; objects
                                       ///< and file references already inlined)
  bool continuous = false;             ///< sampled: uniformly in [lower, upper], or from
                                       ///< `distribution` if uncertain
  double lower = 0.0, upper = 0.0;
  bool uncertain = false;  ///< has a distribution (inverse CDF sampling)
  Distribution distribution;
};

/// How an uncertain design draws its samples: a scrambled Sobol' net, a Latin hypercube, or
/// independent uniform draws (plain Monte Carlo).
enum class UncertainSampler { sobol, lhs, random };

enum class DesignKind { full_factorial, list, lhs, sobol, uncertain, sensitivity, limit };

/// "full_factorial", "list", "lhs", "sobol", "uncertain", "sensitivity", "limit".
const char* kind_name(DesignKind k);

/// A limit search (docs/study.md, "Limit search"): the limit factor is the last of
/// Design::factors; the others form a full factorial of combinations. Per combination the run
/// ids are c * grid_points + q, q in [0, grid_points), the limit value from + (to - from) * q /
/// (grid_points - 1); the scan is every q that is a multiple of 2^bisections.
struct LimitSpec {
  double from = 0.0, to = 0.0;
  int scan_count = 0;      ///< coarse scan levels, both ends included
  double tolerance = 0.0;  ///< largest final bracket width
  int bisections = 0;      ///< per bracket: ceil(log2(scan spacing / tolerance))
  long grid_points = 0;    ///< (scan_count - 1) * 2^bisections + 1
  std::vector<std::string> success{"egressed"};  ///< outcomes that count as success
  bool success_to_failure = true;                ///< the critical transition's direction, ascending
};

/// A sensitivity design: N base samples, N (k + 2) runs, run id j (k + 2) + m (m = 0: A,
/// 1: B, 2 + i: AB_i), every factor uncertain or bounded.
///
/// Output "limit": the critical value of a limit search (Design::limit) per Saltelli point. The
/// limit factor is then the last of Design::factors (the k Saltelli factors before it), the N (k
/// + 2) Saltelli points are the limit search's combinations, and run id = point x grid_points +
/// grid index, point = j (k + 2) + m.
struct SensitivitySpec {
  std::string output = "egressed";  ///< egressed, egress_time_s, final_x_m, max_slip, limit
  int bootstrap = 1000;
  double confidence = 0.95;
  double time_limit_s = 0.0;  ///< censoring of egress_time_s (the base run's limit)
};

/// Options of a map pair beyond its two axes (docs/study.md, "Maps").
struct MapOptions {
  int facet = -1;                                               ///< factor index, or -1
  std::vector<std::pair<int, std::vector<std::string>>> where;  ///< factor, level texts kept
  int bins = 0;                                                 ///< quantile bins of sampled axes
};

struct Design {
  std::string name;            ///< default output folder results/<name>/
  std::filesystem::path file;  ///< the design file
  io::ResolvedRun base;        ///< the base run, references resolved
  std::vector<Factor> factors;
  /// Factors that vary together level by level (indices into factors); every factor not in a
  /// group is a group of its own. Full factorial: the product over groups, the LAST group
  /// varying fastest.
  std::vector<std::vector<int>> groups;
  DesignKind kind = DesignKind::full_factorial;
  std::vector<std::vector<nlohmann::json>> rows;  ///< list design: one value per factor per row
  long samples = 0;                               ///< lhs / sobol: number of runs; sensitivity: N
  std::uint64_t seed = 0;                         ///< lhs / sobol / uncertain / sensitivity
  long replicates = 0;                            ///< uncertain: samples per combination
  UncertainSampler sampler = UncertainSampler::sobol;  ///< uncertain: how the samples are drawn
  /// uncertain, sobol or lhs: independent randomisations of the point set (replicates /
  /// scramblings points each), whose spread gives the interval (docs/study.md)
  long scramblings = 1;
  LimitSpec limit;
  SensitivitySpec sensitivity;
  std::vector<std::pair<int, int>> maps;  ///< go/no-go map pairs (factor indices)
  std::vector<MapOptions> map_options;    ///< one per map pair
  std::string design_hash;                ///< FNV-1a 64 of the design file bytes, hex
};

/// Reads and validates a design file: the base run (path relative to the design file, or
/// inline), the factors (every factor path must exist in the resolved base run; a level may
/// be a whole object or a file reference, resolved relative to the design file), zip groups,
/// the design kind, maps. Every problem at once: io::InputError (file, JSON path, value, rule).
Design load_design(const std::filesystem::path& file);

/// As load_design for a design held in memory, e.g. the `scenarios` of an egress-optimize
/// file: paths are relative to `file`'s folder, problems are reported against `file` at
/// pointer_prefix + their pointer, and design_hash is the FNV-1a of doc.dump().
Design load_design(const nlohmann::json& doc, const std::filesystem::path& file,
                   const std::string& pointer_prefix);

/// Number of runs of the design (of a limit search: the run id space, what a plain scan at
/// the tolerance would run).
long run_count(const Design& d);

/// Combinations of the ordinary (level) factors: uncertain and limit designs (else 1); of a
/// sensitivity design whose output is a critical value: its N (k + 2) Saltelli points, each
/// searched as a limit search's combination.
long combination_count(const Design& d);

/// Whether the study runs as a limit search (in rounds, run ids combination x grid_points +
/// grid index, the limit factor last): a limit design, or a sensitivity design whose output is
/// the critical value of a limit search.
bool is_limit_search(const Design& d);

/// The factors of a sensitivity design's Saltelli points (k): every factor but a critical-value
/// output's limit factor.
int saltelli_factor_count(const Design& d);

/// Whether factor j is sampled (a coordinate of the unit cube) rather than given by levels.
bool is_sampled(const Design& d, std::size_t j);

/// The spec of what the study computes from its rows (analysis.hpp): limit, probability or
/// sensitivity; null for the other kinds.
nlohmann::ordered_json analysis_spec(const Design& d);

/// The unit-interval coordinate of sample `sample` (in [0, replicates)) in `dimension` (the
/// uncertain factors' order) of an uncertain design. Sobol': scrambling s = sample / m (m =
/// replicates / scramblings) is point sample % m of the sequence with a digital shift of its own
/// (with one scrambling, point `sample` with the seed's shift, point 0 skipped for seed 0: the
/// former single set); lhs: scrambling s is a Latin hypercube of m points of its own; random:
/// independent uniform draws, a hash of (seed, dimension, sample).
double sample_coordinate(const Design& d, int dimension, long sample);

/// What was studied, for the manifest and the report's design table: the design kind, the run
/// count, the seed, the base run's vehicle and driver (their names) and every factor with its
/// levels (up to 12, then the count), its bounds or its distribution, and a limit search's
/// range and tolerance; the sampling of an uncertain design.
nlohmann::ordered_json design_summary(const Design& d);

/// The factor values of run `run_id` in [0, run_count): one JSON value per factor.
std::vector<nlohmann::json> run_levels(const Design& d, long run_id);

/// The resolved run of run `run_id`: the base with every factor's value set at its pointer
/// (io::apply_value). Its name is "<design name>/<run_id>". The origin of each factor's value
/// is "<design file>: factor <pointer>", so problems and warnings about it name the factor
/// (not "--set", the origin of a command-line value).
io::ResolvedRun expand_run(const Design& d, long run_id);

/// Hash of the expanded design (FNV-1a 64 over every run's factor values in order), hex.
/// Same design, same hash; any change of a level or of the order changes it.
std::string expanded_hash(const Design& d);

/// FNV-1a 64 of a byte string, as 16 lowercase hex digits.
std::string fnv1a_hex(std::string_view bytes);

}  // namespace egress::study
