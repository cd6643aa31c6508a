// A program written against the installed egress library: loads a run file, simulates it and
// checks the result against the contract of egress/sim/result.hpp and against the summary the
// installed egress-sim wrote for the same run file. Usage:
//   egress_downstream RUN_FILE SUMMARY_JSON
// Exit 0 when every check holds; 1 with the failed checks on stderr otherwise.
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/version.hpp"

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    std::cerr << "egress_downstream: check failed: " << what << "\n";
    ++failures;
  }
}

bool finite_row(const egress::HistoryRow& row) {
  bool ok = std::isfinite(row.t) && std::isfinite(row.x) && std::isfinite(row.z) &&
            std::isfinite(row.pitch) && std::isfinite(row.u) && std::isfinite(row.w) &&
            std::isfinite(row.pitch_rate) && std::isfinite(row.wheel_speed) &&
            std::isfinite(row.engine_speed) && std::isfinite(row.wheel_torque);
  for (const egress::AxleSample& a : row.axles) {
    ok = ok && std::isfinite(a.x) && std::isfinite(a.z) && std::isfinite(a.suspension_z) &&
         std::isfinite(a.sinkage) && std::isfinite(a.normal_force) && std::isfinite(a.thrust);
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: egress_downstream RUN_FILE SUMMARY_JSON\n";
    return 2;
  }
  check(std::strcmp(egress::kVersion, EGRESS_PACKAGE_VERSION) == 0,
        std::string("egress/version.hpp says ") + egress::kVersion + ", the package " +
            EGRESS_PACKAGE_VERSION);
  try {
    const egress::RunInputs inputs = egress::io::load_run(argv[1]);
    const egress::RunResult r = egress::simulate(inputs);
    const std::string outcome = egress::to_string(r.outcome);
    std::cout << "egress " << egress::kVersion << ": " << inputs.name << " " << outcome
              << " at t = " << r.end_time << " s (" << r.reason << ")\n";

    // The contract of RunResult.
    check(r.outcome != egress::Outcome::numerical_failure,
          "the bundled default run ends without numerical failure: " + r.reason);
    check(!r.reason.empty(), "the outcome has a reason");
    check(std::isfinite(r.end_time) && r.end_time > 0.0, "end time > 0 and finite");
    check(r.end_time <= inputs.numerics.time_limit, "end time within the time limit");
    check(r.egressed == (r.outcome == egress::Outcome::egressed), "egressed iff outcome egressed");
    if (r.egressed)
      check(r.egress_time > 0.0 && r.egress_time <= r.end_time, "0 < egress time <= end");
    check(std::isfinite(r.final_x) && std::isfinite(r.max_pitch) && std::isfinite(r.min_pitch) &&
              std::isfinite(r.max_sinkage) && std::isfinite(r.max_engine_speed),
          "final state and extremes finite");
    check(r.min_pitch <= r.max_pitch, "min pitch <= max pitch");
    check(r.steps > 0 && r.derivative_evaluations >= r.steps, "steps taken, each evaluated");
    check(!r.history.empty(), "history recorded");
    double previous_t = -1.0;
    for (const egress::HistoryRow& row : r.history) {
      check(finite_row(row), "history row at t = " + std::to_string(row.t) + " finite");
      check(row.t >= previous_t, "history time nondecreasing at t = " + std::to_string(row.t));
      check(row.axles.size() == inputs.vehicle.axles.size(), "one sample per axle");
      previous_t = row.t;
    }
    if (!r.history.empty()) check(r.history.back().t <= r.end_time, "history ends by the end time");

    // The installed program and the installed library give the same bits for the same run.
    std::ifstream in(argv[2]);
    const nlohmann::json summary = nlohmann::json::parse(in);
    check(summary.at("outcome").get<std::string>() == outcome, "egress-sim's outcome is the same");
    check(summary.at("end_time_s").get<double>() == r.end_time,
          "egress-sim's end time is the same");
    check(summary.at("final_x_m").get<double>() == r.final_x, "egress-sim's final x is the same");
  } catch (const std::exception& e) {
    std::cerr << "egress_downstream: " << e.what() << "\n";
    return 1;
  }
  if (failures > 0) return 1;
  std::cout << "egress_downstream: all checks hold\n";
  return 0;
}
