// The vehicle and scenario sheet of `egress-sim --check` and the plausibility warnings every
// program prints before it runs, each with the file and JSON path of the value it is about.
#pragma once

#include <string>
#include <vector>

#include "egress/io/load.hpp"

namespace egress::io {

/// One line per warning: "warning: FILE: PATH: value V: TEXT" (PATH inside FILE, as for input
/// problems). Empty if the run looks plausible.
std::vector<std::string> warning_lines(const ResolvedRun& run, const RunInputs& inputs);

/// The sheet as text (a few aligned sections: vehicle, axles, geometry against the bank,
/// water, gears), numbers to 4 significant figures, units in every label; the warnings last.
std::string sheet_text(const ResolvedRun& run, const RunInputs& inputs);

}  // namespace egress::io
