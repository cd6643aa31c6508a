// Cost per simulated second by outcome over studies/grid.json (the README's main job;
// BM_GridCostByOutcome) and over studies/scenario_sample.json (1150 scenarios over every bundled
// soil, slopes, water levels, bed depths, speeds and gears; BM_SampleCostByOutcome): is a
// stuck run dearer than an egressed one? Every run of the design is simulated on one thread
// (egress::simulate as the study runs it: no history kept), `kRepeats` times each, and its
// fastest process-CPU time kept (the least disturbed by a shared machine); the times and the
// simulated times are summed per outcome.
//
// Counters (per outcome o in egressed, stuck, slid_back, high_centred, ...):
//   <o>_runs                 runs with that outcome
//   <o>_us_per_sim_s         summed CPU time / summed simulated time [us per simulated second]
//   <o>_evals_per_sim_s      derivative evaluations per simulated second
//   stuck_over_egressed      stuck_us_per_sim_s / egressed_us_per_sim_s (target <= 1)
//   stuck_over_egressed_evals  the same in evaluations
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/design.hpp"

namespace {

constexpr int kRepeats = 3;

struct Totals {
  double cpu = 0.0, sim = 0.0, evals = 0.0;
  int runs = 0;
};

void cost_by_outcome(benchmark::State& state, const char* design_file) {
  const std::vector<egress::RunInputs> runs = egress::bench::design_runs(design_file);
  egress::SimulateOptions options;
  options.record_history = false;  // as the study runs a run whose history is not kept
  options.record_bank = false;
  std::map<std::string, Totals> by_outcome;
  for (auto _ : state) {
    by_outcome.clear();
    for (const egress::RunInputs& in : runs) {
      double best = 1e300;
      egress::RunResult r;
      for (int k = 0; k < kRepeats; ++k) {
        const std::clock_t c0 = std::clock();
        r = egress::simulate(in, options);
        best = std::min(best, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
        benchmark::DoNotOptimize(r);
      }
      Totals& t = by_outcome[egress::to_string(r.outcome)];
      t.cpu += best;
      t.sim += r.end_time;
      t.evals += static_cast<double>(r.derivative_evaluations);
      ++t.runs;
    }
  }
  for (const auto& [name, t] : by_outcome) {
    state.counters[name + "_runs"] = t.runs;
    state.counters[name + "_us_per_sim_s"] = t.sim > 0.0 ? 1e6 * t.cpu / t.sim : 0.0;
    state.counters[name + "_evals_per_sim_s"] = t.sim > 0.0 ? t.evals / t.sim : 0.0;
  }
  const auto s = by_outcome.find("stuck"), e = by_outcome.find("egressed");
  if (s != by_outcome.end() && e != by_outcome.end() && e->second.cpu > 0.0) {
    state.counters["stuck_over_egressed"] =
        (s->second.cpu / s->second.sim) / (e->second.cpu / e->second.sim);
    state.counters["stuck_over_egressed_evals"] =
        (s->second.evals / s->second.sim) / (e->second.evals / e->second.sim);
  }
}

void BM_GridCostByOutcome(benchmark::State& state) { cost_by_outcome(state, "studies/grid.json"); }
void BM_SampleCostByOutcome(benchmark::State& state) {
  cost_by_outcome(state, "studies/scenario_sample.json");
}

}  // namespace

BENCHMARK(BM_GridCostByOutcome)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_SampleCostByOutcome)->Unit(benchmark::kSecond)->Iterations(1);
