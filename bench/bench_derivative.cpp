// Cost of one derivative evaluation, VehicleModel::derivatives, for the M151 of studies/run.json.
//
// The model and the bank are built as egress::simulate builds them (src/sim/simulate.cpp); the
// pose is the static equilibrium found by egress::settle at the chosen x, then the vehicle is
// given u = 2 m/s and a wheel speed of 10 % forward slip (q_w = 1.1 u / r). Three places:
//   OnBed    x = -6 m (the run's start): both axles on the flat stream bed, in contact.
//   OnRamp   x = +1 m: both axles on the 15 deg ramp, in contact.
//   NoContact  the bed pose lifted 0.3 m: every wheel clear of the ground, body in the water.
//            The M151 does not float (its buoyant volume is about half its weight), so no
//            afloat equilibrium exists; this is the free-fall state the integrator meets when a
//            wheel leaves the ground, which costs the buoyancy and drag terms without soil.
//   Rutted   the default run itself at t = 3 s (studies/run.json: climbing the ramp, x ~ 0 m),
//            its bank as the run has rutted it: both wheels roll on soil their own passage or the
//            front wheel's has lowered, the contact search meets the current (rutted) profile.
//            The state is the run's at that instant (its axle heave rates taken as 0, the rows
//            do not carry them); what the run's evaluations cost, unlike the untouched banks.
// Each benchmark checks the contact state it claims and reports an error otherwise.
// Evaluations are timed without diagnostics (diag = nullptr), as the integrator makes six of
// its seven stage evaluations; OnRampWithDiagnostics times the seventh kind.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "egress/io/load.hpp"
#include "egress/sim/simulate.hpp"
#include "model/bank.hpp"
#include "model/dynamics.hpp"
#include "sim/equilibrium.hpp"

namespace {

enum class Place { bed, ramp, no_contact, rutted };

/// Everything one derivative evaluation needs, set up once per benchmark.
struct Setup {
  egress::RunInputs inputs;
  std::unique_ptr<egress::BankState> bank;
  std::unique_ptr<egress::VehicleModel> model;
  egress::DiscreteState discrete;
  std::vector<double> y, dy;
  egress::Diagnostics diag;
  std::string error;  ///< non-empty if the state could not be prepared as claimed
};

/// The default run up to t = 3 s: its state and rutted bank there, into `s` (Place::rutted).
void prepare_rutted(Setup* s) {
  egress::RunInputs in = s->inputs;
  in.numerics.time_limit = 3.0;
  const egress::RunResult r = egress::simulate(in);
  const egress::StateLayout& L = s->model->layout();
  if (r.history.empty() || r.bank.current.size() != s->bank->current.size()) {
    s->error = "the run to t = 3 s gave no history or no bank";
    return;
  }
  const egress::HistoryRow& h = r.history.back();
  s->y[egress::StateLayout::u] = h.u;
  s->y[egress::StateLayout::w] = h.w;
  s->y[egress::StateLayout::q] = h.pitch_rate;
  s->y[egress::StateLayout::qw] = h.wheel_speed;
  s->y[egress::StateLayout::x] = h.x;
  s->y[egress::StateLayout::z] = h.z;
  s->y[egress::StateLayout::theta] = h.pitch;
  for (int i = 0; i < L.n_axles; ++i) s->y[L.zi(i)] = h.axles[i].suspension_z;
  s->discrete.gear = h.gear;
  egress::BankState& b = *s->bank;
  b.current = r.bank.current;
  b.current_blocks.update(b.current);
  const egress::BankModel& m = s->model->bank();
  for (std::size_t k = 0; k < b.current.size(); ++k) {
    if (b.current[k] == r.bank.original[k]) continue;
    b.rut_lo = std::min(b.rut_lo, m.x0() + m.dx() * static_cast<double>(k));
    b.rut_hi = std::max(b.rut_hi, m.x0() + m.dx() * static_cast<double>(k));
  }
}

std::unique_ptr<Setup> prepare(Place place) {
  auto s = std::make_unique<Setup>();
  const std::filesystem::path run = std::filesystem::path(EGRESS_SOURCE_DIR) / "studies/run.json";
  s->inputs = egress::io::load_run(run);
  if (place == Place::ramp) s->inputs.initial.x = 1.0;  // settle reads initial.x

  s->model = std::make_unique<egress::VehicleModel>(s->inputs);
  s->bank = std::make_unique<egress::BankState>(s->model->bank());
  const egress::StateLayout& L = s->model->layout();
  const int na = L.n_axles;
  s->y.assign(L.size(), 0.0);
  s->dy.assign(L.size(), 0.0);
  s->diag.axles.resize(na);
  s->discrete.gear = s->inputs.driver.start_gear;
  s->discrete.held_direction.assign(na, 0.0);  // moving forward along the ground

  if (place == Place::rutted) {
    prepare_rutted(s.get());
    if (!s->error.empty()) return s;
  } else {
    s->y[egress::StateLayout::x] = s->inputs.initial.x;
    const egress::EquilibriumResult eq = egress::settle(*s->model, *s->bank, s->discrete, s->y);
    if (!eq.converged) {
      s->error = "settle failed: " + eq.message;
      return s;
    }
    if (place == Place::no_contact) s->y[egress::StateLayout::z] -= 0.3;  // z' down: lift 0.3 m
    const double u = 2.0;
    s->y[egress::StateLayout::u] = u;
    s->y[egress::StateLayout::qw] = 1.1 * u / s->inputs.vehicle.axles[0].wheel.radius;
  }

  // Check the contact state claimed.
  s->model->derivatives(*s->bank, s->discrete, s->y.data(), s->dy.data(), &s->diag);
  for (double d : s->dy) {
    if (!std::isfinite(d)) s->error = "non-finite derivative";
  }
  for (int i = 0; i < na; ++i) {
    const bool contact = s->diag.axles[i].soil.contact;
    if (place == Place::no_contact && contact)
      s->error = "axle " + std::to_string(i + 1) + " in contact";
    if (place != Place::no_contact && !contact)
      s->error = "axle " + std::to_string(i + 1) + " not in contact";
    if (place == Place::ramp && !(s->diag.axles[i].soil.ground_slope() > 0.2)) {
      s->error = "axle " + std::to_string(i + 1) + " not on the ramp";
    }
    if (place == Place::bed && std::abs(s->diag.axles[i].soil.ground_slope()) > 1e-6) {
      s->error = "axle " + std::to_string(i + 1) + " not on the flat bed";
    }
    if (place == Place::rutted &&
        !(s->diag.axles[i].x > s->bank->rut_lo && s->diag.axles[i].x < s->bank->rut_hi)) {
      s->error = "axle " + std::to_string(i + 1) + " not over the rutted stretch";
    }
  }
  return s;
}

void run_derivatives(benchmark::State& state, Place place, bool with_diagnostics) {
  const std::unique_ptr<Setup> s = prepare(place);
  if (!s->error.empty()) {
    state.SkipWithError(s->error.c_str());
    return;
  }
  egress::Diagnostics* diag = with_diagnostics ? &s->diag : nullptr;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s->y.data());
    s->model->derivatives(*s->bank, s->discrete, s->y.data(), s->dy.data(), diag);
    benchmark::DoNotOptimize(s->dy.data());
    benchmark::ClobberMemory();
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Derivative_OnBed(benchmark::State& state) { run_derivatives(state, Place::bed, false); }
void BM_Derivative_OnRamp(benchmark::State& state) { run_derivatives(state, Place::ramp, false); }
void BM_Derivative_NoContact(benchmark::State& state) {
  run_derivatives(state, Place::no_contact, false);
}
void BM_Derivative_OnRampWithDiagnostics(benchmark::State& state) {
  run_derivatives(state, Place::ramp, true);
}
void BM_Derivative_Rutted(benchmark::State& state) { run_derivatives(state, Place::rutted, false); }

}  // namespace

BENCHMARK(BM_Derivative_OnBed)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Derivative_OnRamp)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Derivative_NoContact)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Derivative_OnRampWithDiagnostics)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_Derivative_Rutted)->Unit(benchmark::kNanosecond);
