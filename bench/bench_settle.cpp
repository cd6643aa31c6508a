// Cost of the start, egress::settle, over studies/scenario_sample.json (1150 scenarios over every
// bundled soil): how much of a study's time goes into finding the static equilibrium the runs
// start from (BM_SettleBySoil). Every run of the design is set up as egress::simulate sets it up
// (model, bank, the start's discrete state) and settled `kRepeats` times, its fastest process-CPU
// time kept; then the whole run (egress::simulate as the study runs it, no history) likewise.
//
// Counters:
//   settle_share            summed settle time / summed whole-run time (the settle is part of
//                           the run); target <= 0.10
//   settle_us_mean          mean settle time per run [us]
//   run_us_mean             mean whole-run time per run [us]
//   settle_us_max           the dearest settle [us]
//   worst_soil_us           the mean settle time of the dearest soil [us]; target <= 200
// and per soil s (its preset's name): s_us, the mean settle time of its runs [us].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bench_support.hpp"
#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "egress/study/design.hpp"
#include "model/bank.hpp"
#include "model/dynamics.hpp"
#include "sim/equilibrium.hpp"

namespace {

constexpr int kRepeats = 3;

double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// One settle of run `in` as simulate.cpp's Run::start makes it (the start's discrete state:
// gear, loading direction held forward, the wheels standing for a start from rest).
double settle_once(const egress::RunInputs& in) {
  const egress::VehicleModel model(in);
  const egress::BankState bank(model.bank());
  const egress::StateLayout& L = model.layout();
  egress::DiscreteState disc;
  disc.gear = in.driver.start_gear;
  disc.held_direction.assign(L.n_axles, 0.0);
  disc.standing.assign(L.n_axles, in.initial.speed == 0.0 ? 1 : 0);
  std::vector<double> y(L.size(), 0.0);
  y[egress::StateLayout::x] = in.initial.x;
  y[egress::StateLayout::u] = in.initial.speed;
  y[egress::StateLayout::qw] = in.initial.speed / in.vehicle.axles[0].wheel.radius;
  const double c0 = cpu_now();
  const egress::EquilibriumResult eq = egress::settle(model, bank, disc, y);
  const double t = cpu_now() - c0;
  benchmark::DoNotOptimize(eq);
  benchmark::DoNotOptimize(y.data());
  return t;
}

void BM_SettleBySoil(benchmark::State& state) {
  const std::vector<egress::RunInputs> runs =
      egress::bench::design_runs("studies/scenario_sample.json");
  egress::SimulateOptions options;
  options.record_history = false;
  options.record_bank = false;
  struct Soil {
    double settle = 0.0;
    int runs = 0;
  };
  std::map<std::string, Soil> by_soil;
  double settle_total = 0.0, run_total = 0.0, settle_max = 0.0;
  for (auto _ : state) {
    by_soil.clear();
    settle_total = run_total = settle_max = 0.0;
    for (const egress::RunInputs& in : runs) {
      double settle = 1e300, run = 1e300;
      for (int k = 0; k < kRepeats; ++k) settle = std::min(settle, settle_once(in));
      if (in.initial.settle) {
        for (int k = 0; k < kRepeats; ++k) {
          const double c0 = cpu_now();
          const egress::RunResult r = egress::simulate(in, options);
          run = std::min(run, cpu_now() - c0);
          benchmark::DoNotOptimize(r);
        }
      }
      Soil& s = by_soil[in.bank.zones.front().soil.name];
      s.settle += settle;
      ++s.runs;
      settle_total += settle;
      run_total += run;
      settle_max = std::max(settle_max, settle);
    }
  }
  double worst = 0.0;
  for (const auto& [name, s] : by_soil) {
    const double us = 1e6 * s.settle / s.runs;
    state.counters[name + "_us"] = us;
    worst = std::max(worst, us);
  }
  state.counters["settle_share"] = run_total > 0.0 ? settle_total / run_total : 0.0;
  state.counters["settle_us_mean"] = 1e6 * settle_total / static_cast<double>(runs.size());
  state.counters["run_us_mean"] = 1e6 * run_total / static_cast<double>(runs.size());
  state.counters["settle_us_max"] = 1e6 * settle_max;
  state.counters["worst_soil_us"] = worst;
}

}  // namespace

BENCHMARK(BM_SettleBySoil)->Unit(benchmark::kSecond)->Iterations(1);
