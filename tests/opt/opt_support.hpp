// Shared by the optimiser's tests: scenario sets on the default run, a driver-search file,
// a fixture that runs egress-optimize in-process into its own temporary folder.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"
#include "study/support.hpp"
#include "test_support.hpp"

namespace egress::opt::test {

namespace fs = std::filesystem;
using nlohmann::json;

inline const fs::path kStudies = fs::path(EGRESS_SOURCE_DIR) / "studies";

/// Column index by name in a CSV header.
inline std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

/// Scenarios: the default run on Michigan sandy loam at these slopes, water at the toe.
inline json scenarios(const std::vector<double>& slopes) {
  return {{"base", (kStudies / "run.json").string()},
          {"factors",
           {{{"name", "slope_deg"}, {"path", "/bank/parametric/slope_deg"}, {"values", slopes}}}}};
}

/// A driver-search file: one gear combination (1-4), upshift and downshift searched,
/// dwell fixed at 0, baseline the default run's driver.
inline json search_file(const std::vector<double>& slopes, long budget) {
  return {{"name", "t"},
          {"scenarios", scenarios(slopes)},
          {"baseline", (kStudies / "drivers/hysteresis.json").string()},
          {"variables",
           {{"lowest_gear", 1},
            {"highest_gear", 4},
            {"upshift_rpm", {{"min", 3000}, {"max", 5000}}},
            {"downshift_rpm", {{"min", 1000}, {"max", 2200}}},
            {"start_gear", 1},
            {"min_time_in_gear_s", 0}}},
          {"constraints", {{"min_shift_gap_rpm", 300}, {"no_hunting", true}}},
          {"algorithm", {{"max_evaluations", budget}}}};
}

class OptimizeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = egress::test::fresh_test_dir("egress_opt_");
    egress::study::clear_stop_request();  // a stopped search earlier in this process
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  fs::path write_file(const json& doc, const std::string& name = "driver.json") {
    const fs::path p = dir_ / name;
    std::ofstream(p) << doc.dump(2);
    return p;
  }

  /// Runs the optimiser quietly; returns how the search ended.
  OptimizeStatus run(const Problem& p, const fs::path& out, int threads = 2, long stop_after = 0,
                     bool resume = false) {
    OptimizeOptions o;
    o.out = out;
    o.threads = threads;
    o.quiet = true;
    o.stop_after = stop_after;
    o.resume = resume;
    std::ostringstream log;
    const OptimizeStatus status = optimize(p, o, log);
    log_ = log.str();
    return status;
  }

  fs::path dir_;
  std::string log_;
};

/// A 1-4 strategy from gear 1 with one pair of shift points.
inline Strategy strategy(double up, double down, double dwell = 0.0) {
  Strategy s;
  s.gears = {1, 4, 1, 0};
  s.upshift_rpm.assign(4, up);
  s.downshift_rpm.assign(4, down);
  s.min_time_in_gear_s = dwell;
  return s;
}

inline json block(const Problem& p, const Strategy& s) {
  return json::parse(driver_block(p, s).dump());
}

}  // namespace egress::opt::test
