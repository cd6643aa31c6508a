// printf-style formatting of the short reasons a run gives for its outcome.
#pragma once

#include <cstdio>
#include <string>

namespace egress {

inline std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace egress
