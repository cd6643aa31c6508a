// bank.csv as a reader sees it (docs/formats.md, "bank.csv"): its rows, and how far linear
// interpolation of a thinned file is from every row of the full one. Shared by the writer's
// test (tests/io/test_output.cpp) and egress-sim's (tests/cli/test_egress_sim.cpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace egress::test {

/// The rows of a bank.csv text: each line as written and its three numbers.
struct BankRows {
  std::vector<std::string> lines;  ///< without the header and the '\n'
  std::vector<double> x, original, current;
};

/// Parses a bank.csv text (the header checked); a malformed row fails the calling test.
inline BankRows parse_bank_csv(const std::string& text) {
  BankRows b;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "x_m,original_elevation_m,current_elevation_m");
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    char* end = nullptr;
    double v[3];
    for (double& value : v) {
      value = std::strtod(p, &end);
      EXPECT_NE(end, p) << "row " << b.lines.size() + 1 << ": " << line;
      p = *end == ',' ? end + 1 : end;
    }
    EXPECT_EQ(*end, '\0') << "row " << b.lines.size() + 1 << ": " << line;
    b.lines.push_back(line);
    b.x.push_back(v[0]);
    b.original.push_back(v[1]);
    b.current.push_back(v[2]);
  }
  return b;
}

/// The largest difference, over every row of `full` and both elevation columns, between the
/// row's elevation and the linear interpolation in x of `thinned` there; +inf when a row of
/// `full` lies outside `thinned`'s x range or `thinned`'s x does not increase.
inline double bank_interpolation_error(const BankRows& thinned, const BankRows& full) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < thinned.x.size(); ++i) {
    if (!(thinned.x[i] > thinned.x[i - 1])) return kInf;
  }
  double worst = 0.0;
  std::size_t i = 0;  // the thinned segment [i, i + 1] that holds full.x[k]
  for (std::size_t k = 0; k < full.x.size(); ++k) {
    const double x = full.x[k];
    if (thinned.x.empty() || x < thinned.x.front() || x > thinned.x.back()) return kInf;
    while (i + 1 < thinned.x.size() && thinned.x[i + 1] < x) ++i;
    const auto at = [&](const std::vector<double>& y) {
      if (x == thinned.x[i] || i + 1 == thinned.x.size()) return y[i];
      const double t = (x - thinned.x[i]) / (thinned.x[i + 1] - thinned.x[i]);
      return y[i] + (y[i + 1] - y[i]) * t;
    };
    worst = std::max({worst, std::abs(at(thinned.original) - full.original[k]),
                      std::abs(at(thinned.current) - full.current[k])});
  }
  return worst;
}

/// Whether every line of `thinned` is a line of `full`, in the same order (the thinned file's
/// rows are grid points, written as the full file writes them).
inline bool rows_are_a_subset(const BankRows& thinned, const BankRows& full) {
  std::size_t k = 0;
  for (const std::string& line : thinned.lines) {
    while (k < full.lines.size() && full.lines[k] != line) ++k;
    if (k == full.lines.size()) return false;
    ++k;
  }
  return true;
}

}  // namespace egress::test
