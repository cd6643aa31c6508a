// Printing the vehicle and scenario sheet (egress-sim --check) and the plausibility warnings
// (every program, before it runs) with the file and JSON path of the value each is about.
// The numbers come from model/vehicle_sheet.hpp; this file only formats them.
#pragma once

#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/io/sheet.hpp"  // warning_lines, sheet_text (public)
#include "model/vehicle_sheet.hpp"

namespace egress::io {

/// warning_lines (egress/io/sheet.hpp) from a sheet already computed (egress-sim --check's,
/// with the body sweep: its interference warnings are only there).
std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs,
                                       const VehicleSheet& sheet);

}  // namespace egress::io
