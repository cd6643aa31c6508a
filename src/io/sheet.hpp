// Printing the vehicle and scenario sheet (egress-sim --check) and the plausibility warnings
// (every program, before it runs) with the file and JSON path of the value each is about.
// The numbers come from model/vehicle_sheet.hpp; this file only formats them.
#pragma once

#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "model/vehicle_sheet.hpp"

namespace egress::io {

/// One line per warning: "warning: FILE: PATH: value V: TEXT" (PATH inside FILE, as for input
/// problems). Empty if the run looks plausible.
std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs);
/// The same from a sheet already computed (egress-sim --check's, with the body sweep: its
/// interference warnings are only there).
std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs,
                                       const VehicleSheet& sheet);

/// The sheet as text (a few aligned sections: vehicle, axles, geometry against the bank,
/// water, gears), numbers to 4 significant figures, units in every label; the warnings last.
std::string sheet_text(const ResolvedRun& run, const RunInputs& inputs);

}  // namespace egress::io
