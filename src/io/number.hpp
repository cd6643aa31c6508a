// Number text for output files: the shortest text that reads back to the same double.
#pragma once

#include <string>

namespace egress::io {

/// Shortest round-trip text of x (std::to_chars): 0.1 -> "0.1", -0.0 -> "-0", 1e21 -> "1e+21",
/// NaN -> "nan", infinities -> "inf" / "-inf". Reading it back with strtod or from_chars gives
/// x bit for bit (NaN aside).
std::string format_double(double x);

/// Appends format_double(x) to out without a temporary (for CSV writers).
void append_double(std::string& out, double x);

/// Appends the decimal text of an integer.
void append_integer(std::string& out, long long i);

}  // namespace egress::io
