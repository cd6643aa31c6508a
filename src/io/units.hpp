// Unit conversions at the file boundary (files: degrees and rpm; engine: radians and rad/s).
#pragma once

#include <numbers>

namespace egress::io {

constexpr double degrees_to_radians(double deg) { return deg * (std::numbers::pi / 180.0); }
constexpr double radians_to_degrees(double rad) { return rad * (180.0 / std::numbers::pi); }
/// rpm * 2 pi / 60
constexpr double rpm_to_rad_per_s(double rpm) { return rpm * (2.0 * std::numbers::pi / 60.0); }
constexpr double rad_per_s_to_rpm(double w) { return w * (60.0 / (2.0 * std::numbers::pi)); }

}  // namespace egress::io
