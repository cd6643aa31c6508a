// The run loop: adaptive steps; after each accepted step, and only there, the bank is rutted,
// the driver may change gear and the outcome rules are tested (report IV, OUTPUT).
#include "egress/sim/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "egress/model/bank.hpp"
#include "egress/model/drivetrain.hpp"
#include "egress/model/dynamics.hpp"
#include "egress/model/soil_wheel.hpp"
#include "egress/sim/equilibrium.hpp"
#include "egress/sim/integrator.hpp"

namespace egress {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::egressed: return "egressed";
    case Outcome::stuck: return "stuck";
    case Outcome::slid_back: return "slid_back";
    case Outcome::capsized: return "capsized";
    case Outcome::high_centred: return "high_centred";
    case Outcome::timeout: return "timeout";
    case Outcome::numerical_failure: return "numerical_failure";
  }
  return "numerical_failure";
}

namespace {

constexpr double kRadToDeg = 57.29577951308232;
// "First bank contact": the first wheel contact whose ground chord is steeper than this, i.e.
// on the bank rather than the stream bed [rad] (2 deg).
constexpr double kBankContactSlope = 0.035;

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// Bank-frame corners of a body box (eq. 29).
void box_corners(const BodyBox& b, double xcg, double zcg, double th, double* cx, double* cz) {
  const double s = std::sin(th), c = std::cos(th);
  const double px[4] = {b.x_front, b.x_rear, b.x_rear, b.x_front};
  const double pz[4] = {b.z_bottom, b.z_bottom, b.z_top, b.z_top};
  for (int j = 0; j < 4; ++j) {
    cx[j] = xcg + px[j] * c + pz[j] * s;
    cz[j] = zcg - px[j] * s + pz[j] * c;
  }
}

// Deepest penetration of the body boxes into the current bank (MODEL-NOTES 2.9: the report
// ignores body-bank contact; here it is detected). Sampled every ~5 cm and at the corners.
double body_penetration(const Vehicle& v, const BankProfile& bank, const double* y, double& at_x,
                        int& box_index) {
  double worst = -1e300;
  const int stride = std::max(1, static_cast<int>(std::lround(0.05 / bank.dx())));
  for (std::size_t b = 0; b < v.boxes.size(); ++b) {
    double cx[4], cz[4];
    box_corners(v.boxes[b], y[StateLayout::x], y[StateLayout::z], y[StateLayout::theta], cx, cz);
    auto probe = [&](double x, double bank_z) {
      double low = -1e300;  // lowest box point (largest z') on the vertical through x
      for (int j = 0; j < 4; ++j) {
        const int k = (j + 1) % 4;
        const double x0 = std::min(cx[j], cx[k]), x1 = std::max(cx[j], cx[k]);
        if (x < x0 || x > x1) continue;
        const double zz = x1 > x0 ? cz[j] + (cz[k] - cz[j]) * (x - cx[j]) / (cx[k] - cx[j])
                                  : std::max(cz[j], cz[k]);
        low = std::max(low, zz);
      }
      if (low < -1e299) return;
      const double pen = low - bank_z;
      if (pen > worst) { worst = pen; at_x = x; box_index = static_cast<int>(b); }
    };
    for (int j = 0; j < 4; ++j) probe(cx[j], bank.current_z(cx[j]));
    const double xa = *std::min_element(cx, cx + 4), xb = *std::max_element(cx, cx + 4);
    int lo = 0, hi = -1;
    bank.index_range(xa, xb, lo, hi);
    for (int k = lo; k <= hi; k += stride) probe(bank.x_at(k), bank.current()[k]);
  }
  return worst;
}

// Rearmost point of the vehicle (wheels and boxes) in x'.
double rearmost_x(const Vehicle& v, const Diagnostics& d, const double* y) {
  double x = 1e300;
  for (std::size_t i = 0; i < v.axles.size(); ++i) x = std::min(x, d.axles[i].x - v.axles[i].wheel.radius);
  for (const BodyBox& b : v.boxes) {
    double cx[4], cz[4];
    box_corners(b, y[StateLayout::x], y[StateLayout::z], y[StateLayout::theta], cx, cz);
    x = std::min(x, *std::min_element(cx, cx + 4));
  }
  return x;
}

HistoryRow make_row(double t, const double* y, const DiscreteState& disc, const Diagnostics& d,
                    const Vehicle& v, const StateLayout& L) {
  HistoryRow row;
  row.t = t;
  row.x = y[StateLayout::x];
  row.z = y[StateLayout::z];
  row.pitch = y[StateLayout::theta];
  row.u = y[StateLayout::u];
  row.w = y[StateLayout::w];
  row.pitch_rate = y[StateLayout::q];
  row.wheel_speed = y[StateLayout::qw];
  row.gear = disc.gear;
  row.engine_speed = d.engine_speed;
  row.wheel_torque = d.wheel_torque;
  row.body_buoyancy = d.body_buoyancy;
  row.axles.resize(v.axles.size());
  for (std::size_t i = 0; i < v.axles.size(); ++i) {
    const AxleForces& a = d.axles[i];
    AxleSample& s = row.axles[i];
    const double n = v.axles[i].wheel.count;
    s.x = a.x;
    s.z = a.z;
    s.suspension_z = y[L.zi(static_cast<int>(i))];
    s.sinkage = a.soil.contact ? a.soil.sinkage : 0.0;
    s.slip = a.soil.contact ? a.soil.slip : 0.0;
    s.normal_force = n * a.soil.normal_force;
    s.thrust = n * a.soil.thrust;
    s.spin_drag = a.spin_drag;
    s.buoyancy = a.buoyancy;
  }
  return row;
}

}  // namespace

RunResult simulate(const RunInputs& in, const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Vehicle& veh = in.vehicle;
  if (veh.axles.empty() || veh.drivetrain.gear_ratios.empty() || veh.drivetrain.map_speed.size() < 2)
    throw std::invalid_argument("simulate: inputs not validated (axles, gears, engine map)");

  RunResult res;
  BankProfile bank(in.bank, in.numerics.bank_grid_spacing);
  const VehicleModel model(in);
  const StateLayout& L = model.layout();
  const int n = L.size();
  const int na = L.n_axles;
  res.goal_x = std::isnan(in.outcome.goal_x) ? bank.crest_x() : in.outcome.goal_x;

  // Initial state.
  std::vector<double> y(n, 0.0);
  if (in.initial.settle) {
    const EquilibriumResult eq = settle(model, bank, y);
    if (!eq.converged) {
      res.outcome = Outcome::numerical_failure;
      res.reason = eq.message;
      res.final_x = in.initial.x;
      res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
      return res;
    }
  } else {
    y[StateLayout::x] = in.initial.x;
    y[StateLayout::z] = in.initial.z_cg;
    y[StateLayout::theta] = in.initial.pitch;
    for (int i = 0; i < na; ++i) {
      const Suspension& s = veh.axles[i].suspension;
      const double zi = s.free_position - veh.body_mass * in.numerics.gravity / na / s.spring_rate;
      y[L.zi(i)] = std::clamp(zi, s.bump_stop_position, s.rebound_stop_position);
    }
  }
  y[StateLayout::u] = in.initial.speed;
  y[StateLayout::qw] = in.initial.speed / veh.axles[0].wheel.radius;

  DiscreteState disc;
  disc.gear = in.driver.start_gear;
  disc.held_direction.assign(na, 0.0);  // the vehicle starts forward along the bed
  const double arc_speed = in.numerics.loading_arc_speed;
  Diagnostics diag_last, diag_out;
  diag_last.axles.resize(na);
  diag_out.axles.resize(na);

  const Dopri5::Rhs rhs = [&](const double* yy, double* dy, bool last) {
    model.derivatives(bank, disc, yy, dy, last ? &diag_last : nullptr);
  };
  StepControl ctl{in.numerics.rel_tol, in.numerics.abs_tol, in.numerics.min_step, in.numerics.max_step};
  Dopri5 ode(n, ctl);
  ode.start(rhs, y.data());
  std::vector<double> centre_x(na), centre_z(na);  // wheel centres at the last accepted point
  for (int i = 0; i < na; ++i) { centre_x[i] = diag_last.axles[i].x; centre_z[i] = diag_last.axles[i].z; }

  const double dt_out = in.numerics.output_interval;
  long next_row = 0;
  auto record = [&](double t, const double* yy) {
    model.derivatives(bank, disc, yy, nullptr, &diag_out);
    res.history.push_back(make_row(t, yy, disc, diag_out, veh, L));
  };
  if (options.record_history) {
    res.history.reserve(static_cast<std::size_t>(in.numerics.time_limit / dt_out) + 2);
    record(0.0, y.data());
    next_row = 1;
  }

  // Stuck detection: x' sampled every window/32.
  const int kStuckSamples = 32;
  const double sample_dt = in.outcome.stuck_window / kStuckSamples;
  std::vector<double> x_samples;
  x_samples.reserve(static_cast<std::size_t>(in.numerics.time_limit / sample_dt) + 2);
  x_samples.push_back(y[StateLayout::x]);

  double t = 0.0;
  double max_x = y[StateLayout::x];
  res.max_pitch = res.min_pitch = y[StateLayout::theta];
  bool done = false;
  auto finish = [&](Outcome o, std::string why) {
    res.outcome = o;
    res.reason = std::move(why);
    done = true;
  };

  while (!done) {
    if (res.steps >= in.numerics.max_steps) {
      finish(Outcome::numerical_failure,
             fmt("maximum number of steps (%.0f) reached at t = %.3f s", double(in.numerics.max_steps), t));
      break;
    }
    double h = std::min(ode.proposed_step(), in.numerics.max_step);
    if (t + h > in.numerics.time_limit) h = in.numerics.time_limit - t;
    double err = 0.0;
    const bool accepted = ode.try_step(rhs, h, err);
    if (!accepted) {
      ++res.rejected_steps;
      if (ode.proposed_step() < in.numerics.min_step) {
        finish(Outcome::numerical_failure,
               std::isfinite(err) ? fmt("step size fell below min_step_s (%g s) at t = %.4f s", in.numerics.min_step, t)
                                  : fmt("non-finite derivatives at t = %.4f s", t));
      }
      continue;
    }
    const double t_prev = t;
    t += h;
    ++res.steps;
    const double* yn = ode.y().data();

    // Output rows inside the step (dense output; the bank as it stood during the step).
    if (options.record_history) {
      std::vector<double>& yi = y;  // reuse as scratch
      while (next_row * dt_out <= t + 1e-12 * dt_out) {
        const double tr = next_row * dt_out;
        ode.interpolate(h, std::clamp((tr - t_prev) / h, 0.0, 1.0), yi.data());
        record(tr, yi.data());
        ++next_row;
      }
    }

    bool finite = true;
    for (int i = 0; i < n; ++i) finite &= std::isfinite(yn[i]);
    if (!finite) {
      finish(Outcome::numerical_failure, fmt("non-finite state at t = %.4f s", t));
      break;
    }

    // Metrics from the accepted end point (diag_last is its FSAL evaluation).
    const double th = yn[StateLayout::theta];
    res.max_pitch = std::max(res.max_pitch, th);
    res.min_pitch = std::min(res.min_pitch, th);
    res.max_engine_speed = std::max(res.max_engine_speed, diag_last.engine_speed);
    for (int i = 0; i < na; ++i) {
      const WheelSoil& s = diag_last.axles[i].soil;
      if (!s.contact) continue;
      res.max_slip = std::max(res.max_slip, std::abs(s.slip));
      res.max_sinkage = std::max(res.max_sinkage, s.sinkage);
      if (res.first_contact_time < 0.0 && s.ground_slope > kBankContactSlope) res.first_contact_time = t;
    }
    const double x = yn[StateLayout::x];
    max_x = std::max(max_x, x);

    // Outcome rules, in order of precedence.
    double pen_x = 0.0;
    int pen_box = 0;
    if (std::abs(th) > in.outcome.pitch_limit) {
      finish(Outcome::capsized, fmt("pitch %.1f deg beyond the %.0f deg limit at t = %.2f s",
                                    th * kRadToDeg, in.outcome.pitch_limit * kRadToDeg, t));
    } else if (rearmost_x(veh, diag_last, yn) > res.goal_x) {
      res.egressed = true;
      res.egress_time = t;
      finish(Outcome::egressed, fmt("the whole vehicle passed the goal x = %.2f m at t = %.2f s", res.goal_x, t));
    } else if (const double pen = body_penetration(veh, bank, yn, pen_x, pen_box); pen > in.outcome.body_clearance) {
      finish(Outcome::high_centred, fmt("body box %.0f is %.3f m into the bank at x = %.2f m", pen_box + 1.0, pen, pen_x) +
                                        fmt(" at t = %.2f s", t));
    } else if (max_x - x > in.outcome.slide_back_distance) {
      finish(Outcome::slid_back, fmt("slid back %.2f m from the farthest x = %.2f m at t = %.2f s", max_x - x, max_x, t));
    } else {
      while ((static_cast<double>(x_samples.size())) * sample_dt <= t) x_samples.push_back(x);
      const std::size_t k = x_samples.size();
      if (k > static_cast<std::size_t>(kStuckSamples)) {
        const double progress = x_samples[k - 1] - x_samples[k - 1 - kStuckSamples];
        if (progress < in.outcome.stuck_speed * in.outcome.stuck_window)
          finish(Outcome::stuck, fmt("moved %.3f m in the last %.1f s (stuck below %.3f m/s)", progress,
                                     in.outcome.stuck_window, in.outcome.stuck_speed) +
                                     fmt(" at x = %.2f m, t = %.2f s", x, t));
      }
      if (!done && t >= in.numerics.time_limit * (1.0 - 1e-12))
        finish(Outcome::timeout, fmt("time limit %.1f s reached at x = %.2f m", in.numerics.time_limit, x));
    }
    if (done) break;

    // Between steps: rut the bank (soil the wheels have left), then the driver's gear.
    for (int i = 0; i < na; ++i) {
      const AxleForces& a = diag_last.axles[i];
      trace_wheel(bank, veh.axles[i].wheel, centre_x[i], centre_z[i], a.x, a.z);
      centre_x[i] = a.x;
      centre_z[i] = a.z;
      rut_bank(bank, veh.axles[i].wheel, a.x, a.z, a.direction, in.numerics.rut_recovery);
      disc.held_direction[i] = loading_direction(a.vx, a.vz, arc_speed, disc.held_direction[i]);
    }
    disc.time_in_gear += h;
    const int gear = choose_gear(in.driver, veh.drivetrain, disc.gear, disc.time_in_gear, yn[StateLayout::qw]);
    if (gear != disc.gear) {
      disc.gear = gear;
      disc.time_in_gear = 0.0;
      ++res.gear_changes;
      ode.refresh(rhs);  // the derivative jumps with the gear: restart FSAL
    }
  }

  res.end_time = t;
  const double* yf = ode.y().data();
  res.final_x = yf[StateLayout::x];
  if (options.record_history && (res.history.empty() || res.history.back().t < t)) record(t, yf);
  // The integration's own evaluations: the same whether or not history rows are recorded
  // (each row's diagnostics cost one more evaluation, not counted here).
  res.derivative_evaluations = ode.evaluations();
  if (options.record_bank) {
    res.bank.x0 = bank.x0();
    res.bank.dx = bank.dx();
    res.bank.original = bank.original();
    res.bank.current = bank.current();
  }
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return res;
}

}  // namespace egress
