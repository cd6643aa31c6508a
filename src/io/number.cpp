#include "io/number.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <system_error>

namespace egress::io {

void append_double(std::string& out, double x) {
  if (std::isnan(x)) {
    out += "nan";
    return;
  }
  // 32 characters hold any shortest double ("-2.2250738585072014e-308" is 24).
  std::array<char, 32> buf;
  const std::to_chars_result r = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  out.append(buf.data(), r.ptr);
}

void append_integer(std::string& out, long long i) {
  std::array<char, 24> buf;
  const std::to_chars_result r = std::to_chars(buf.data(), buf.data() + buf.size(), i);
  out.append(buf.data(), r.ptr);
}

std::string format_double(double x) {
  std::string s;
  append_double(s, x);
  return s;
}

}  // namespace egress::io
