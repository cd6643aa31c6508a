// The optimiser's unit of work and its whole searches (BM_OptimizeEvaluation, BM_OptimizeSearch):
// one evaluation of the baseline driver over the training scenarios of studies/driver.json
// (16 runs) and of studies/driver_robust.json (48 runs), and the whole default search of each
// (validation and probes included), on `threads` threads.
//
// Counters:
//   runs_per_s         scenario runs per second of wall time
//   evaluations        simulated search evaluations of the whole search (BM_OptimizeSearch)
//   scenario_runs      scenario runs of the whole search
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "egress/opt/problem.hpp"
#include "egress/opt/search.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kStudies = fs::path(EGRESS_SOURCE_DIR) / "studies";

void BM_OptimizeEvaluation(benchmark::State& state, const char* file) {
  const egress::opt::Problem p = egress::opt::load_problem(kStudies / file);
  const int threads = static_cast<int>(state.range(0));
  long runs = 0;
  for (auto _ : state) {
    const egress::opt::Evaluation e = egress::opt::evaluate(p, p.baseline, threads);
    benchmark::DoNotOptimize(e.objective);
    runs += static_cast<long>(e.scenarios.size());
  }
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
}

void BM_OptimizeSearch(benchmark::State& state, const char* file) {
  const egress::opt::Problem p = egress::opt::load_problem(kStudies / file);
  const fs::path out = fs::temp_directory_path() / ("egress_bench_opt_" + p.name);
  egress::opt::OptimizeOptions o;
  o.out = out;
  o.quiet = true;
  o.threads = static_cast<int>(state.range(0));
  double runs = 0.0, evaluations = 0.0;
  for (auto _ : state) {
    std::ostringstream log;
    benchmark::DoNotOptimize(egress::opt::optimize(p, o, log));
    std::ifstream in(out / "manifest.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    runs = m["scenario_runs"].get<double>();
    evaluations = m["evaluations"]["search_simulated"].get<double>();
  }
  fs::remove_all(out);
  state.counters["evaluations"] = evaluations;
  state.counters["scenario_runs"] = runs;
  state.counters["runs_per_s"] = benchmark::Counter(runs * static_cast<double>(state.iterations()),
                                                    benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_OptimizeEvaluation, driver, "driver.json")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OptimizeEvaluation, driver_robust, "driver_robust.json")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_OptimizeSearch, driver, "driver.json")
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeSearch, driver_robust, "driver_robust.json")
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
