// Per-struct readers: JSON (file coordinates, file units) -> engine structs (params.hpp).
//
// Each reader validates its object by the rules of docs/input-spec.md, records every
// problem in `problems` (pointers are `pointer` + the key path) and returns the struct with
// whatever could be read; the result is meaningful only if no problem was recorded.
// Conversions made here and nowhere else: degrees -> radians, rpm -> rad/s (x 2 pi / 60),
// heights above the CG -> vehicle z (z = -height), CG elevation -> z' = water_level - elevation.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "egress/model/params.hpp"
#include "io/validate.hpp"

namespace egress::io {

/// Vehicle file: name, body (boxes), axles (wheel, suspension), drivetrain, hull_drag.
Vehicle read_vehicle(const nlohmann::json& node, const std::string& pointer, Problems& problems);

/// Soil file: Bekker and Janosi-Hanamoto values.
Soil read_soil(const nlohmann::json& node, const std::string& pointer, Problems& problems);

/// Bank file: profile or parametric shape, water level, soil zones (soils already inlined).
Bank read_bank(const nlohmann::json& node, const std::string& pointer, Problems& problems);

/// Driver file. With vehicle_gear_count, also the cross-file rule
/// highest_gear <= number of gears of the vehicle. The driver's approach_speed_m_s, if given,
/// goes to *approach_speed (when not null): it is the run's initial speed, not a Driver field.
Driver read_driver(const nlohmann::json& node, const std::string& pointer, Problems& problems,
                   std::optional<std::size_t> vehicle_gear_count = std::nullopt,
                   std::optional<double>* approach_speed = nullptr);

/// Run file `initial` object; water_level_m of the bank converts the CG elevation to z'.
InitialState read_initial(const nlohmann::json& node, const std::string& pointer,
                          Problems& problems, double water_level);

/// Run file `simulation` object.
Numerics read_numerics(const nlohmann::json& node, const std::string& pointer, Problems& problems);

/// Run file `outcome` object.
OutcomeRules read_outcome_rules(const nlohmann::json& node, const std::string& pointer,
                                Problems& problems);

/// Upper bounds checked when a run is read (a problem naming the key, not an allocation
/// failure): rows of history.csv (time_limit_s / output_interval_s + 2) and points of the bank
/// grid (bank length / bank_grid_spacing_m + 1).
inline constexpr long long kMaxHistoryRows = 1000000;
inline constexpr long long kMaxBankGridPoints = 1000000;

/// A whole resolved run document (vehicle, bank, driver as objects), with cross-file rules.
RunInputs read_run(const nlohmann::json& doc, Problems& problems);

}  // namespace egress::io
