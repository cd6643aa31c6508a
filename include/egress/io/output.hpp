// Run outputs: summary.json, history.csv, bank.csv and inputs.json of one run.
//
// Files use people's coordinates (elevation up, degrees, rpm); the engine's (z' down,
// radians, rad/s) are converted here. Numbers are the shortest round-trip text
// (io/number.hpp), integers as integers.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

#include "egress/model/params.hpp"
#include "egress/sim/result.hpp"

namespace egress::io {

/// The current UTC time, ISO 8601 to the second ("2026-01-31T12:00:00Z"), for provenance.
std::string utc_now();

/// Summary, keys in this order: name, outcome, reason, egress_time_s (null unless egressed),
/// end_time_s, final_x_m, max_pitch_deg, min_pitch_deg, max_slip, max_sinkage_m,
/// max_engine_rpm, gear_changes, steps, rejected_steps, derivative_evaluations, goal_x_m,
/// first_contact_time_s (null if none), min_gear, max_gear, min_climb_speed_m_s. Non-finite
/// numbers are written as null. No wall time (timing_json): identical runs give identical
/// summaries.
nlohmann::ordered_json summary_json(const RunResult& result, const RunInputs& inputs);

/// timing.json: {"wall_time_s": the wall-clock time of the simulation}, the one output of a run
/// that differs between identical runs.
nlohmann::ordered_json timing_json(const RunResult& result);

/// One row per history sample. Columns: t_s, x_m, elevation_m (CG, water_level - z'),
/// pitch_deg, surge_speed_m_s, heave_speed_m_s (vehicle z, down positive, as in the engine),
/// pitch_rate_deg_s, wheel_speed_rad_s, wheel_rim_speed_m_s (wheel speed x radius of axle 1),
/// gear, engine_rpm, wheel_torque_N_m, body_buoyancy_N, then per axle i = 1..n: axle<i>_x_m,
/// axle<i>_elevation_m (wheel centre), axle<i>_suspension_m (z_i, wheel-centre drop below the
/// CG), axle<i>_sinkage_m, axle<i>_slip, axle<i>_normal_force_N, axle<i>_thrust_N,
/// axle<i>_spin_drag_N_m, axle<i>_buoyancy_N.
void write_history_csv(std::ostream& out, const RunResult& result, const RunInputs& inputs);

/// Which bank-grid points bank.csv holds (egress-sim --bank-grid; docs/formats.md, "bank.csv").
enum class BankGrid {
  thinned,  ///< the points linear interpolation needs (kBankCsvTolerance): the default
  full,     ///< every grid point
};

/// The --bank-grid value of `name` ("thinned", "full"); nothing for any other text.
std::optional<BankGrid> bank_grid_from(std::string_view name);

/// How far [m] linear interpolation of a thinned bank.csv may be from any grid point's original
/// or current elevation: 1 nm. Far above the round-off of a straight bank's grid points (~1e-15
/// m for elevations of metres), so a straight stretch thins to its two ends; far below anything
/// the model resolves (the integrator's abs_tol 1e-6, ruts of millimetres, a 1 cm grid).
inline constexpr double kBankCsvTolerance = 1e-9;

/// Output settings of a run (egress-sim's options).
struct OutputOptions {
  BankGrid bank_grid = BankGrid::thinned;
};

/// The final bank: x_m, original_elevation_m, current_elevation_m (elevation = water_level - z'),
/// rows in increasing x. BankGrid::full: a row per grid point. BankGrid::thinned: the first and
/// last grid points, every rutted point (current != original) and every point where either
/// profile is not collinear with its grid neighbours (to kBankCsvTolerance / 2) are kept; of the
/// straight, unrutted points between them only those are kept that linear interpolation between
/// the rows written needs to give back every grid point's original and current elevation to
/// kBankCsvTolerance (the writer holds half of it; the other half is for the reader's rounding).
/// The spacing of x is then not uniform.
void write_bank_csv(std::ostream& out, const RunResult& result, const RunInputs& inputs,
                    BankGrid grid = BankGrid::thinned);

/// Creates `dir` and writes summary.json (2-space indent), timing.json, history.csv and bank.csv.
/// Each file is written as NAME.tmp and renamed when complete. Throws OutputError (path and
/// reason) if the folder cannot be created or a file cannot be written.
void write_run_outputs(const std::filesystem::path& dir, const RunResult& result,
                       const RunInputs& inputs, const OutputOptions& options = {});

/// As above, and inputs.json: the resolved run document (ResolvedRun::doc), for provenance.
void write_run_outputs(const std::filesystem::path& dir, const RunResult& result,
                       const RunInputs& inputs, const nlohmann::json& resolved_doc,
                       const OutputOptions& options = {});

}  // namespace egress::io
