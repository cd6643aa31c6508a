// Cost of whole runs: egress::simulate on the default run (studies/run.json), as egress-sim
// makes it (history and final bank recorded; files not written), and the same run at two
// tolerances.
//
// Counters (per run; the run is deterministic, so they are the same every iteration):
//   sim_time_s      simulated time (end_time of the result) [s]
//   wall_time_s     mean wall time of one simulate() call, measured here [s]
//   sim_per_wall    simulated time / wall time (target >= 2000 on one core)
//   cpu_time_s, sim_per_cpu   the same with the process CPU time (std::clock), which a busy
//                   machine disturbs less than the wall time
//   steps, rejected_steps, derivative_evaluations   from the result
//   ns_per_eval     wall time / derivative evaluations (everything included) [ns]
// The outcome is printed in the label.
//
// DefaultRun: the inputs as loaded. Tolerance/6 and Tolerance/8: rel_tol = 1e-6 or 1e-8 with
// abs_tol = rel_tol / 100 (the default ratio, 1e-6 and 1e-8); Tolerance/6 is the default run.
//
// BankCsv/0 and BankCsv/1: the default run's bank.csv text as egress-sim writes it, thinned
// (the default) and full (--bank-grid full); counter rows = rows written, bytes = the text's.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <string>

#include "egress/io/load.hpp"
#include "egress/io/output.hpp"
#include "egress/sim/simulate.hpp"

namespace {

egress::RunInputs default_inputs() {
  return egress::io::load_run(std::filesystem::path(EGRESS_SOURCE_DIR) / "studies/run.json");
}

void time_runs(benchmark::State& state, const egress::RunInputs& inputs) {
  egress::RunResult last;
  double wall = 0.0, cpu = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    last = egress::simulate(inputs);
    cpu += static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The whole result, not a double member: with GCC, DoNotOptimize(double&) ("+m,r") can
    // corrupt the value (google/benchmark issue 903; last.final_x read back as 0).
    benchmark::DoNotOptimize(last);
  }
  const double n = static_cast<double>(state.iterations());
  const double per_run = wall / n, cpu_per_run = cpu / n;
  state.counters["sim_time_s"] = last.end_time;
  state.counters["wall_time_s"] = per_run;
  state.counters["sim_per_wall"] = per_run > 0.0 ? last.end_time / per_run : 0.0;
  state.counters["cpu_time_s"] = cpu_per_run;
  state.counters["sim_per_cpu"] = cpu_per_run > 0.0 ? last.end_time / cpu_per_run : 0.0;
  state.counters["steps"] = static_cast<double>(last.steps);
  state.counters["rejected_steps"] = static_cast<double>(last.rejected_steps);
  state.counters["derivative_evaluations"] = static_cast<double>(last.derivative_evaluations);
  state.counters["ns_per_eval"] =
      last.derivative_evaluations > 0
          ? 1e9 * per_run / static_cast<double>(last.derivative_evaluations)
          : 0.0;
  state.SetLabel(std::string(egress::to_string(last.outcome)) +
                 " at x = " + std::to_string(last.final_x) + " m");
}

void BM_DefaultRun(benchmark::State& state) {
  const egress::RunInputs inputs = default_inputs();
  time_runs(state, inputs);
}

/// state.range(0) = k: rel_tol = 10^-k, abs_tol = 10^-(k+2).
void BM_Tolerance(benchmark::State& state) {
  egress::RunInputs inputs = default_inputs();
  const int k = static_cast<int>(state.range(0));
  inputs.numerics.rel_tol = std::pow(10.0, -k);
  inputs.numerics.abs_tol = std::pow(10.0, -(k + 2));
  time_runs(state, inputs);
}

/// state.range(0): 0 thinned, 1 full.
void BM_BankCsv(benchmark::State& state) {
  const egress::RunInputs inputs = default_inputs();
  const egress::RunResult result = egress::simulate(inputs);
  const auto grid =
      state.range(0) == 0 ? egress::io::BankGrid::thinned : egress::io::BankGrid::full;
  std::string text;
  for (auto _ : state) {
    std::ostringstream out;
    egress::io::write_bank_csv(out, result, inputs, grid);
    text = std::move(out).str();
    benchmark::DoNotOptimize(text);
  }
  state.counters["rows"] = static_cast<double>(std::count(text.begin(), text.end(), '\n') - 1);
  state.counters["bytes"] = static_cast<double>(text.size());
}

}  // namespace

BENCHMARK(BM_BankCsv)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DefaultRun)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Tolerance)
    ->Arg(6)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// One main for both files.
BENCHMARK_MAIN();
