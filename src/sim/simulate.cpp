// The run loop (report IV): adaptive steps; after each accepted step, and only there, the
// outcome rules are tested and the discrete state changes (between_steps): the bank is rutted,
// the vehicle may come to rest or break away, the driver may change gear.
#include "egress/sim/simulate.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "format.hpp"
#include "model/bank.hpp"
#include "model/drivetrain.hpp"
#include "model/dynamics.hpp"
#include "model/rut.hpp"
#include "model/small_angle.hpp"
#include "model/soil_wheel.hpp"
#include "sim/equilibrium.hpp"
#include "sim/history_recorder.hpp"
#include "sim/integrator.hpp"
#include "sim/outcome_monitor.hpp"
#include "sim/rest.hpp"
#include "sim/run_metrics.hpp"

namespace egress {

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::egressed:
      return "egressed";
    case Outcome::stuck:
      return "stuck";
    case Outcome::slid_back:
      return "slid_back";
    case Outcome::capsized:
      return "capsized";
    case Outcome::high_centred:
      return "high_centred";
    case Outcome::flooded:
      return "flooded";
    case Outcome::timeout:
      return "timeout";
    case Outcome::numerical_failure:
      return "numerical_failure";
  }
  return "numerical_failure";
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Error scale of the integrator per component: positions and angles against abs_tol; rates
// against abs_tol / kRateTime, so that a rate error held for kRateTime moves a position by at
// most abs_tol. Without it the axle heave rates, fast and of no consequence for the egress,
// dominate the error norm and cause most rejected steps. kRateTime is a fixed time rather than
// 1 / max_step_s: tied to the step limit the rates' scale loosened with it and steps were
// rejected more often (docs/model.md, "Integrator", has the measurements).
constexpr double kRateTime = 0.01;  // [s]

// While a wheel centre moves slower than the loading-arc speed and the vehicle is not at rest
// (the rocking of a stalling vehicle), the axle heave rates are held to kSlowHeaveFactor times
// their scale: there they dominate the error norm in most steps (each reversal of a rocking
// wheel turns its loading arc and jolts its unsprung mass), of no consequence for the outcome.
// 10: against a converged reference the factors 3 to 10 give the same outcomes and egress times
// on studies/grid.json, and the place of a stall is not known to better than the centimetres of
// its rocking anyway (docs/model.md, "Integrator").
constexpr double kSlowHeaveFactor = 10.0;

std::vector<double> abs_scale(const StateLayout& L, double heave_factor = 1.0) {
  std::vector<double> s(L.size(), 1.0);
  const double rate = 1.0 / kRateTime;
  s[StateLayout::u] = s[StateLayout::w] = s[StateLayout::q] = s[StateLayout::qw] = rate;
  for (int i = 0; i < L.n_axles; ++i) s[L.zdi(i)] = rate * heave_factor;
  return s;
}

// Wheel centre of axle i of state y in the bank frame (eq. 29).
void wheel_centre(const Vehicle& v, const StateLayout& L, const double* y, int i, double& x,
                  double& z) {
  const BodyPose pose = BodyPose::of(y);
  x = pose.bank_x(v.axles[i].x, y[L.zi(i)]);
  z = pose.bank_z(v.axles[i].x, y[L.zi(i)]);
}

class Run {
 public:
  Run(const RunInputs& in, const SimulateOptions& options, RunResult& res)
      : in_(in),
        opt_(options),
        res_(res),
        model_(in),
        L_(model_.layout()),
        bank_(model_.bank()),
        y_(L_.size(), 0.0),
        scratch_(L_.size(), 0.0),
        scale_rolling_(abs_scale(L_)),
        scale_slow_(abs_scale(L_, kSlowHeaveFactor)),
        ode_(L_.size(), StepControl{in.numerics.integrator == Integrator::dopri5 ? RkMethod::dopri5
                                                                                 : RkMethod::bs3,
                                    in.numerics.rel_tol, in.numerics.abs_tol, in.numerics.min_step,
                                    in.numerics.max_step, scale_rolling_}),
        monitor_(in, L_,
                 std::isnan(in.outcome.goal_x) ? model_.bank().crest_x() : in.outcome.goal_x,
                 in.initial.x),
        recorder_(model_, in.numerics.output_interval, in.numerics.time_limit, res.history) {
    y_end_.assign(L_.size(), 0.0);
    disc_.gear = in.driver.start_gear;
    const HoldGearOnBank& hold = in.driver.hold_gear_on_bank;
    hold_from_x_ = hold.enabled() ? bank_.toe_x() - hold.from_toe : 1e300;
    if (in.initial.x >= hold_from_x_) {  // engaged from the start
      disc_.holding = true;
      disc_.gear = std::min(disc_.gear, hold.gear);
    }
    res_.min_gear = res_.max_gear = disc_.gear;
    slip_limit_on_ = in.driver.slip_limit.enabled();
    disc_.held_direction.assign(L_.n_axles, 0.0);  // the vehicle starts forward along the bed
    // A start from rest stands on its whole rim (MODEL-NOTES 2.25): settled on it, and rolling
    // off it as the wheels reach the loading-arc speed. A rolling start settles on the loading
    // arc, as the wheels it starts with roll.
    disc_.standing.assign(L_.n_axles, in.initial.speed == 0.0 ? 1 : 0);
    diag_.axles.resize(L_.n_axles);
    diag0_.axles.resize(L_.n_axles);
    probe_rest_.axles.resize(L_.n_axles);
    rhs_ = [this](const double* yy, double* dy, bool last) {
      model_.derivatives(bank_state_, disc_, yy, dy, last ? &diag_ : nullptr);
    };
    probe_ = [this](const double* yy, Diagnostics& d) {
      model_.diagnostics(bank_state_, disc_, yy, d);
    };
    // The rows' diagnostics: at rest, the soil forces are the reaction that holds the vehicle
    // (rest.hpp, MODEL-NOTES 2.26), not the rolling law's at zero speed.
    row_probe_ = [this](const double* yy, Diagnostics& d) {
      model_.diagnostics(bank_state_, disc_, yy, d);
      if (disc_.resting) hold_reaction(model_, yy, d);
    };
    res_.goal_x = monitor_.goal_x();
  }

  // Initial state; false (with the outcome set) if the run ends before it starts.
  bool start() {
    const Vehicle& veh = in_.vehicle;
    y_[StateLayout::x] = in_.initial.x;
    y_[StateLayout::u] = in_.initial.speed;
    y_[StateLayout::qw] = in_.initial.speed / veh.axles[0].wheel.radius;
    if (in_.initial.settle) {
      const EquilibriumResult eq = settle(model_, bank_state_, disc_, y_);
      if (started_flooded()) return false;  // before any other verdict on the start
      if (eq.at_jump)  // said in the reason, since the t = 0 row is not in balance
        start_note_ =
            fmt("; started at a jump of the soil force, out of balance by %.2g of the "
                "weight",
                eq.residual);
      if (eq.unstable)  // said in the reason: the run starts where the vehicle tips away from
        start_note_ +=
            fmt("; started at a balance unstable in pitch (residual %.2g of the weight): "
                "the only one found",
                eq.residual);
      if (!eq.converged) {
        // No equilibrium on the wheels. If the body reaches the bank first (a vehicle sinking
        // to its belly, or tipping onto its nose under water), it rests on its body:
        // high-centred from the start. Otherwise there is no start: a numerical failure that
        // says so, with the residual.
        double pen_x = 0.0;
        int box = 0;
        const double pen = body_penetration(veh, bank_, bank_state(), y_.data(), pen_x, box);
        if (eq.tipped || pen > in_.outcome.body_clearance) {
          // Appended piece by piece (GCC 12 warns, wrongly, on a chain of string + string here).
          std::string why =
              fmt("started high-centred: no static equilibrium on the wheels (residual %.2g of the "
                  "weight); ",
                  eq.residual);
          if (eq.tipped && !eq.lowered_onto_body) why += "the pitch moment tips the vehicle until ";
          why += fmt("body box %.0f reaches the bank at x = %.2f m", box + 1.0, pen_x);
          why += fmt(" (pitch %.1f deg)", y_[StateLayout::theta] * 57.29577951308232);
          return end_before_start(Outcome::high_centred, std::move(why));
        }
        return end_before_start(Outcome::numerical_failure, eq.message);
      }
    } else {
      y_[StateLayout::z] = in_.initial.z_cg;
      y_[StateLayout::theta] = in_.initial.pitch;
      for (int i = 0; i < L_.n_axles; ++i) {
        const Suspension& s = veh.axles[i].suspension;
        const double zi =
            s.free_position - veh.body_mass * in_.numerics.gravity / L_.n_axles / s.spring_rate;
        y_[L_.zi(i)] = std::clamp(zi, s.bump_stop_position, s.rebound_stop_position);
      }
      if (started_flooded()) return false;
    }
    ode_.start(rhs_, y_.data());
    y_end_ = y_;
    probe_(y_.data(), diag0_);  // the t = 0 row's diagnostics, for the summary's bounds
    metrics_.emplace(y_.data(), diag0_);
    if (opt_.record_history) recorder_.start(y_.data(), disc_, row_probe_);
    double pen_x = 0.0;
    int box = 0;
    const double pen = body_penetration(veh, bank_, bank_state(), y_.data(), pen_x, box,
                                        in_.outcome.body_clearance);
    if (pen > in_.outcome.body_clearance) {
      finish(Outcome::high_centred, fmt("started high-centred: at the settled start body box %.0f "
                                        "is %.3f m into the bank at x = %.2f m",
                                        box + 1.0, pen, pen_x));
      return false;
    }
    for (int i = 0; i < L_.n_axles; ++i) {  // the start position's rims are part of the ruts
      double xc, zc;
      wheel_centre(veh, L_, y_.data(), i, xc, zc);
      sweep_rim(bank_, bank_state_, veh.axles[i].wheel.radius, xc, zc);
    }
    return true;
  }

  void loop() {
    const Numerics& num = in_.numerics;
    while (true) {
      if (res_.steps >= num.max_steps) {
        finish(
            Outcome::numerical_failure,
            fmt("maximum number of steps (%.0f) reached at t = %.3f s", double(num.max_steps), t_));
        return;
      }
      double h = std::min(ode_.proposed_step(), ode_.max_step());
      if (t_ + h > num.time_limit) h = num.time_limit - t_;
      // The end of a shift's torque cut is a step boundary: no jump of the torque inside a step.
      bool to_cut_end = disc_.torque_cut && t_ + h >= disc_.torque_cut_until;
      if (to_cut_end) h = disc_.torque_cut_until - t_;
      // So is each sample of the slip limiter, the only instants its throttle changes.
      const double h_free = h;
      const bool to_sample = slip_limit_on_ && t_ + h >= next_sample_t();
      if (to_sample) {
        const double hs = next_sample_t() - t_;
        if (hs < h) {
          h = hs;
          to_cut_end = false;
        }
      }
      double err = 0.0;
      const bool resting = disc_.resting;
      if (resting) ++res_.rest_steps;
      if (!ode_.try_step(rhs_, h, err)) {
        ++res_.rejected_steps;
        if (ode_.proposed_step() < num.min_step) {
          finish(Outcome::numerical_failure,
                 std::isfinite(err)
                     ? fmt("step size fell below min_step_s (%g s) at t = %.4f s", num.min_step, t_)
                     : fmt("non-finite derivatives at t = %.4f s", t_));
          return;
        }
        continue;
      }
      const double t0 = t_;
      ++res_.steps;
      for (int i = 0; i < L_.size(); ++i) {
        if (!std::isfinite(ode_.y()[i])) {
          t_ = t0 + h;
          finish(Outcome::numerical_failure, fmt("non-finite state at t = %.4f s", t_));
          return;
        }
      }
      // A gear shift ends the step at the instant the driver's rule first calls for it, found on
      // the dense output: the shift time does not depend on where the step happened to end.
      theta_end_ = shift_fraction(h);
      // The water reaching the fording depth ends the step (and the run) at that instant.
      theta_end_ = std::min(theta_end_, flood_fraction(h, theta_end_));
      // A stalled vehicle whose surge speed passes through zero ends the step there, where it
      // may stick with (nearly) nothing to zero (MODEL-NOTES 2.26).
      theta_end_ = std::min(theta_end_, stop_fraction(h, theta_end_));
      if (theta_end_ < 1.0) {
        ode_.interpolate(h, theta_end_, y_end_.data());
        probe_(y_end_.data(), diag_);
      } else {
        y_end_ = ode_.y();
      }
      t_ = t0 + theta_end_ * h;
      if (resting) res_.rest_time += t_ - t0;
      const double* yn = y_end_.data();
      if (opt_.record_history)
        recorder_.step(
            t0, t_, disc_,
            [this, h](double th, double* out) { ode_.interpolate(h, th * theta_end_, out); },
            row_probe_);
      metrics_->update(t_, yn, diag_);
      const OutcomeMonitor::Verdict v = monitor_.check(t_, yn, bank_, bank_state_);
      if (v.done) {
        if (v.outcome == Outcome::egressed) {
          res_.egressed = true;
          res_.egress_time = egress_instant(t0, h);
          // The climb speed up to the egress instant, not to the step's end past it.
          metrics_->climb_speed(ode_.interpolate_component(
              h, std::min(theta_end_, (res_.egress_time - t0) / h), StateLayout::u));
          finish(v.outcome, fmt("the whole vehicle passed the goal x = %.2f m at t = %.2f s",
                                monitor_.goal_x(), res_.egress_time));
        } else {
          metrics_->climb_speed(yn[StateLayout::u]);
          finish(v.outcome, v.reason);
        }
        return;
      }
      metrics_->climb_speed(yn[StateLayout::u]);
      const bool sampled = to_sample && theta_end_ == 1.0;
      if (sampled && h < h_free) ode_.propose_at_least(h_free);
      between_steps(h, to_cut_end && theta_end_ == 1.0, sampled);
    }
  }

  // Fraction of the accepted step h at which the driver's rule first changes the gear (1 if it
  // does not within the step), by bisection on the dense output of the wheel speed (and of the
  // CG x', for the hold-gear-on-bank rule) to 1e-12. For the hysteresis driver's own shifts
  // only: the report's memoryless rule chatters at its shift points (MODEL-NOTES 2.10), and
  // cutting steps at each of its shifts would follow that chatter with ever shorter steps; it
  // shifts at step ends, as in the report. The hold rule's forced downshift, a position rule
  // that engages once, is found inside the step for either logic.
  double shift_fraction(double h) const {
    const bool hysteresis = in_.driver.logic == ShiftLogic::hysteresis;
    const bool may_engage = !disc_.holding && in_.driver.hold_gear_on_bank.enabled();
    if (!hysteresis && !may_engage) return 1.0;
    const int hold_gear = in_.driver.hold_gear_on_bank.gear;
    auto shifts = [&](double th) {
      int cap = disc_.holding ? hold_gear : kNoGearCap;
      if (may_engage) {
        const double x = th == 1.0 ? ode_.y()[StateLayout::x]
                                   : ode_.interpolate_component(h, th, StateLayout::x);
        if (x >= hold_from_x_) cap = hold_gear;
      }
      if (!hysteresis) return disc_.gear > cap;
      const double qw = th == 1.0 ? ode_.y()[StateLayout::qw]
                                  : ode_.interpolate_component(h, th, StateLayout::qw);
      return choose_gear(in_.driver, in_.vehicle.drivetrain, disc_.gear,
                         disc_.time_in_gear + th * h, qw, cap) != disc_.gear;
    };
    if (!shifts(1.0)) return 1.0;
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 40 && hi - lo > 1e-12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shifts(mid) ? hi : lo) = mid;
    }
    // At least kMinShiftInterval between shifts, should a driver file's shift points make the
    // gears hunt (an upshift landing below the downshift speed): time must advance.
    return std::max(hi, std::min(1.0, kMinShiftInterval / h));
  }
  static constexpr double kMinShiftInterval = 1e-4;  // [s]

  // Fraction of the accepted step h, within its first `upto`, at which the water under a wheel
  // centre first reaches the fording depth (water_under_wheels), by bisection on the dense
  // output to 1e-12; 1 if it does not. Nothing is evaluated without a fording depth. The step's
  // start was below it (the run would have ended there); should the water rise past the depth
  // and fall back within one step (a wheel over a hole narrower than a step's travel) the
  // bisection still ends where it is at or above the depth, or the step is not cut.
  double flood_fraction(double h, double upto) {
    const double ford = in_.vehicle.fording_depth;
    if (!std::isfinite(ford)) return 1.0;
    int axle = 0;
    double at_x = 0.0;
    // The state as the step's end will be taken (loop(): the step's end values at 1, else the
    // whole dense output), so that the monitor finds at the cut what the bisection found.
    auto flooded = [&](double th) {
      const double* y = ode_.y().data();
      if (th != 1.0) {
        ode_.interpolate(h, th, scratch_.data());
        y = scratch_.data();
      }
      return water_under_wheels(in_.vehicle, L_, bank_, y, axle, at_x) >= ford;
    };
    if (!flooded(upto)) return 1.0;
    double lo = 0.0, hi = upto;
    for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (flooded(mid) ? hi : lo) = mid;
    }
    return hi;
  }

  // Fraction of the accepted step h, within its first `upto`, at which the rolling vehicle's
  // surge speed passes through zero, by bisection on the dense output to 1e-12; 1 if it does not
  // (and stopped_ says whether it does). There the wheels stand (between_steps), and a stalled
  // vehicle may stick with (nearly) nothing to zero: only the small heave and pitch rates, where
  // a speed threshold alone zeroed up to m rest_speed_m_s without an impulse.
  double stop_fraction(double h, double upto) {
    stopped_ = false;
    if (disc_.resting) return 1.0;
    const double u0 = ode_.y_previous()[StateLayout::u];
    auto u_at = [&](double th) {
      return th == 1.0 ? ode_.y()[StateLayout::u]
                       : ode_.interpolate_component(h, th, StateLayout::u);
    };
    if (!(u0 != 0.0 && u0 * u_at(upto) <= 0.0)) return 1.0;
    double lo = 0.0, hi = upto;
    for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
      const double mid = 0.5 * (lo + hi);
      (u0 * u_at(mid) <= 0.0 ? hi : lo) = mid;
    }
    stopped_ = true;
    stop_theta_ = hi;
    return hi;
  }
  bool stopped_ = false;     ///< the surge speed passed zero in the last accepted step, at
  double stop_theta_ = 1.0;  ///< this fraction of it

  void wrap_up() {
    if (metrics_) {  // the run started
      res_.end_time = t_;
      const double* yf = y_end_.data();
      res_.final_x = yf[StateLayout::x];
      metrics_->write(res_);
      if (opt_.record_history) recorder_.finish(t_, yf, disc_, row_probe_);
      res_.reason += start_note_;
    }
    // The integration's own evaluations: the same whether or not history rows are recorded.
    res_.derivative_evaluations = ode_.evaluations();
    if (opt_.record_bank) {
      res_.bank.x0 = bank_.x0();
      res_.bank.dx = bank_.dx();
      res_.bank.original = bank_.original();
      res_.bank.current = bank_state_.current;
    }
  }

 private:
  const BankState& bank_state() const { return bank_state_; }

  // The water under a wheel centre at the start pose y_ (settled or given) at or above the
  // fording depth: the run ends at t = 0 as flooded. A drowned engine precedes every other
  // verdict on the start (a start that does not settle, or rests on its body, under that much
  // water is flooded all the same).
  bool started_flooded() {
    const double ford = in_.vehicle.fording_depth;
    if (!std::isfinite(ford)) return false;
    int axle = 0;
    double at_x = 0.0;
    const double water = water_under_wheels(in_.vehicle, L_, bank_, y_.data(), axle, at_x);
    if (!(water >= ford)) return false;
    end_before_start(Outcome::flooded,
                     "started flooded: " + flooded_reason(ford, water, axle, at_x));
    return true;
  }

  // The run ends at t = 0 at the pose in y_ (recorded as the history's only row; the summary's
  // bounds are that row's).
  bool end_before_start(Outcome o, std::string why) {
    if (opt_.record_history) recorder_.start(y_.data(), disc_, row_probe_);
    probe_(y_.data(), diag0_);
    RunMetrics::write_start(y_.data(), diag0_, res_);  // the bounds are those of the t = 0 row
    res_.outcome = o;
    res_.reason = std::move(why);
    res_.final_x = in_.initial.x;
    res_.end_time = 0.0;
    return false;
  }
  void finish(Outcome o, std::string why) {
    res_.outcome = o;
    res_.reason = std::move(why);
  }

  // The instant inside the step [t0, t0 + h] at which the rearmost point passes the goal, from
  // the dense output (Illinois on the step fraction, to 1e-9 s).
  double egress_instant(double t0, double h) {
    auto f = [&](double th) {
      ode_.interpolate(h, th, scratch_.data());
      return rearmost_x(in_.vehicle, L_, scratch_.data()) - monitor_.goal_x();
    };
    double lo = 0.0, hi = theta_end_, flo = f(lo), fhi = f(hi);
    if (!(flo <= 0.0 && fhi > 0.0)) return t0 + h;
    int side = 0;
    for (int it = 0; it < 100 && (hi - lo) * h > 1e-9; ++it) {
      double th = (lo * fhi - hi * flo) / (fhi - flo);
      if (!(th > lo && th < hi)) th = 0.5 * (lo + hi);
      const double ft = f(th);
      if (ft > 0.0) {
        hi = th;
        fhi = ft;
        if (side == 1) flo *= 0.5;
        side = 1;
      } else {
        lo = th;
        flo = ft;
        if (side == -1) fhi *= 0.5;
        side = -1;
      }
    }
    return t0 + hi * h;
  }

  // Every change of the discrete state and of the bank, in one place, between accepted steps.
  // cut_ended: the step ended at the end of a shift's torque cut; sampled: at a sample of the
  // slip limiter.
  void between_steps(double h, bool cut_ended, bool sampled) {
    const Vehicle& veh = in_.vehicle;
    const bool truncated = theta_end_ < 1.0;
    if (!disc_.resting) rut(h);
    // The held loading direction becomes the one used at this step's end (soil_wheel.hpp;
    // diag_ holds the step end's diagnostics): below the loading-arc speed it follows the
    // velocity's direction step by step.
    for (int i = 0; i < L_.n_axles; ++i) disc_.held_direction[i] = diag_.axles[i].direction;
    // A standing wheel rolls from the step end at which its centre reaches the loading-arc
    // speed: its standing weights are 0 there, so the derivative does not change.
    if (!disc_.resting)
      for (int i = 0; i < L_.n_axles; ++i)
        if (disc_.standing[i] &&
            std::hypot(diag_.axles[i].vx, diag_.axles[i].vz) >= in_.numerics.loading_arc_speed)
          disc_.standing[i] = 0;
    bool restart = false;
    // The surge speed passed through zero at this step's end (stop_fraction): the wheel centres
    // are (nearly) at rest, so the wheels stand (MODEL-NOTES 2.25). On the loading arc held from
    // the motion before, a wheel that reverses went on loading the arc of its former direction,
    // and the soil pushed it along its new one: the energy rose while a stopped vehicle rocked.
    if (stopped_ && theta_end_ == stop_theta_) {
      std::fill(disc_.standing.begin(), disc_.standing.end(), 1);
      restart = true;
    }
    const bool all_standing =
        std::count(disc_.standing.begin(), disc_.standing.end(), 1) == L_.n_axles;
    restart |= apply(rest_.decide(t_, y_end_[StateLayout::x], y_end_[StateLayout::u], disc_.resting,
                                  all_standing, [this]() -> const Diagnostics& {
                                    rest_forces();
                                    return probe_rest_;
                                  }));
    if (cut_ended) {  // the clutch closes: the drive torque is back
      disc_.torque_cut = false;
      restart = true;
    }
    if (sampled) {  // the slip limiter's throttle for the next sample period
      ++sample_;
      double slip = -1e300;  // the largest slip of the wheels in contact (none: not above)
      for (int i = 0; i < L_.n_axles; ++i)
        if (diag_.axles[i].soil.contact) slip = std::max(slip, diag_.axles[i].soil.slip);
      const double limit = slip_limited_throttle(in_.driver.slip_limit, in_.driver.throttle,
                                                 disc_.throttle_limit, slip);
      if (limit != disc_.throttle_limit) {
        disc_.throttle_limit = limit;
        restart = true;
      }
    }
    disc_.time_in_gear += theta_end_ * h;
    if (!disc_.holding && y_end_[StateLayout::x] >= hold_from_x_) disc_.holding = true;
    const int gear = choose_gear(in_.driver, veh.drivetrain, disc_.gear, disc_.time_in_gear,
                                 y_end_[StateLayout::qw],
                                 disc_.holding ? in_.driver.hold_gear_on_bank.gear : kNoGearCap);
    if (gear != disc_.gear) {
      disc_.gear = gear;
      disc_.time_in_gear = 0.0;
      ++res_.gear_changes;
      res_.min_gear = std::min(res_.min_gear, gear);
      res_.max_gear = std::max(res_.max_gear, gear);
      if (veh.drivetrain.shift_time > 0.0) {  // the clutch opens (DiscreteState::torque_cut)
        disc_.torque_cut = true;
        disc_.torque_cut_until = t_ + veh.drivetrain.shift_time;
      }
      restart = true;
    }
    // The error scale: the slow-rocking one while a wheel centre is slower than the
    // loading-arc speed and the vehicle is not at rest (kSlowHeaveFactor).
    bool slow = false;
    for (int i = 0; i < L_.n_axles; ++i)
      slow =
          slow || std::hypot(diag_.axles[i].vx, diag_.axles[i].vz) < in_.numerics.loading_arc_speed;
    slow = slow && !disc_.resting;
    if (slow != slow_scale_) {
      ode_.set_abs_scale(slow ? scale_slow_ : scale_rolling_);
      slow_scale_ = slow;
    }
    // The derivative jumps (or the step was cut at a shift, or the state changed): restart
    // the integrator at the step's effective end.
    if (truncated || restart) ode_.reset(rhs_, y_end_.data());
  }

  // What the rest switch decided, applied to the run; true where the integrator must restart.
  bool apply(RestSwitch::Change change) {
    switch (change) {
      case RestSwitch::Change::release:  // breaks away: rolls on from rest
        disc_.resting = false;
        ode_.set_max_step(in_.numerics.max_step);
        return true;
      case RestSwitch::Change::stick:
        disc_.resting = true;  // sticks: the body's velocities vanish, the wheels spin on
        std::fill(disc_.standing.begin(), disc_.standing.end(), 1);  // on their whole rims
        zero_body_velocities(y_end_.data());
        ode_.set_max_step(in_.numerics.rest_max_step);
        ++res_.rests;
        return true;
      case RestSwitch::Change::stand:
        std::fill(disc_.standing.begin(), disc_.standing.end(), 1);
        return true;
      case RestSwitch::Change::none:
        break;
    }
    return false;
  }

  // Ruts: each wheel's path over the step sampled from the dense output (rut.hpp), then the
  // soil the wheels have left lowered to the envelope.
  void rut(double h) {
    const Vehicle& veh = in_.vehicle;
    const double* y1 = y_end_.data();
    const double* y0 = ode_.y_previous().data();
    // The pitch along the path from its start's sine and cosine and the small change since.
    const double th0 = y0[StateLayout::theta], s0 = std::sin(th0), c0 = std::cos(th0);
    for (int i = 0; i < L_.n_axles; ++i) {
      const double r = veh.axles[i].wheel.radius;
      double x0, z0, x1, z1;
      wheel_centre(veh, L_, y0, i, x0, z0);
      wheel_centre(veh, L_, y1, i, x1, z1);
      const int m = path_samples(x1 - x0, z1 - z0, bank_.dx());
      // The path's m - 1 inner samples at once from the dense output, then the step's end.
      constexpr int kParts = 4;  // x', z', theta, z_i
      const int parts[kParts] = {StateLayout::x, StateLayout::z, StateLayout::theta, L_.zi(i)};
      for (int j = 1; j < m; ++j) path_t_[j - 1] = theta_end_ * j / m;
      ode_.interpolate_path(h, path_t_.data(), m - 1, parts, kParts, path_y_.data());
      for (int j = 0; j + 1 < m; ++j) {
        const double* p = &path_y_[kParts * j];
        const double d = p[2] - th0;
        double sd, cd;
        if (std::abs(d) <= kTinyAngle) {
          sincos_tiny(d, sd, cd);
        } else {
          sincos_small(d, sd, cd);
        }
        const BodyPose pose{p[0], p[1], s0 * cd + c0 * sd, c0 * cd - s0 * sd};
        path_x_[j] = pose.bank_x(veh.axles[i].x, p[3]);
        path_z_[j] = pose.bank_z(veh.axles[i].x, p[3]);
      }
      path_x_[m - 1] = x1;
      path_z_[m - 1] = z1;
      double wa, wb;
      cutting_window(r, diag_.axles[i].direction, bank_.dx(), wa, wb);
      sweep_path(bank_, bank_state_, r, path_x_.data(), path_z_.data(), m, wa, wb);
      rut_bank(bank_, bank_state_, r, x1, diag_.axles[i].direction, in_.numerics.rut_recovery);
    }
  }

  // The forces at the pose y_end_ with zero velocities, the wheels spinning as they are
  // (rest.hpp), into probe_rest_.
  void rest_forces() {
    scratch_ = y_end_;
    zero_body_velocities(scratch_.data());
    rolling_ = disc_;  // assignment into a member: no allocation between steps
    rolling_.resting = false;
    // At rest every wheel stands on its whole interference arc (MODEL-NOTES 2.25).
    std::fill(rolling_.standing.begin(), rolling_.standing.end(), 1);
    model_.diagnostics(bank_state_, rolling_, scratch_.data(), probe_rest_);
  }

  // The body's velocities and the axles' heave rates set to zero (at rest only the wheels spin).
  void zero_body_velocities(double* y) const {
    for (int k : {StateLayout::u, StateLayout::w, StateLayout::q}) y[k] = 0.0;
    for (int i = 0; i < L_.n_axles; ++i) y[L_.zdi(i)] = 0.0;
  }

  const RunInputs& in_;
  const SimulateOptions& opt_;
  RunResult& res_;
  const VehicleModel model_;
  const StateLayout& L_;
  const BankModel& bank_;
  BankState bank_state_{model_.bank()};
  DiscreteState disc_;
  DiscreteState rolling_;  ///< disc_ rolling (not resting), for the forces at rest
  Diagnostics diag_, probe_rest_;
  Diagnostics diag0_;  ///< the t = 0 row's diagnostics
  std::vector<double> y_, scratch_;
  std::vector<double> scale_rolling_, scale_slow_;  ///< error scales (abs_scale)
  bool slow_scale_ = false;                         ///< scale_slow_ in use
  ExplicitRk ode_;
  ExplicitRk::Rhs rhs_;
  HistoryRecorder::Probe probe_;
  HistoryRecorder::Probe row_probe_;  ///< probe_ for the history rows (hold_reaction at rest)
  OutcomeMonitor monitor_;
  HistoryRecorder recorder_;
  std::optional<RunMetrics> metrics_;
  double t_ = 0.0;
  std::string start_note_;      ///< appended to the reason: a start settled at a jump
  RestSwitch rest_{in_};        ///< the stick/slip switch (rest.hpp)
  double theta_end_ = 1.0;      ///< fraction of the last accepted step actually taken
  double hold_from_x_ = 1e300;  ///< CG x' from which the hold-gear-on-bank rule applies [m]
  bool slip_limit_on_ = false;  ///< Driver::slip_limit enabled
  long sample_ = 0;             ///< samples of the slip limiter taken (the first at t = interval)
  /// The next sample instant, k interval (a product, not a running sum: no drift) [s].
  double next_sample_t() const {
    return static_cast<double>(sample_ + 1) * in_.driver.slip_limit.interval;
  }
  std::vector<double> y_end_;  ///< state at the effective end of the last step
  /// A rut path's fractions, dense-output values (4 per sample) and rim centres (path_samples'
  /// most, 256).
  std::array<double, 256> path_t_{}, path_x_{}, path_z_{};
  std::array<double, 4 * 256> path_y_{};
};

}  // namespace

RunResult simulate(const RunInputs& in, const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Vehicle& veh = in.vehicle;
  if (veh.axles.empty() || veh.drivetrain.gear_ratios.empty() ||
      veh.drivetrain.map_speed.size() < 2)
    throw std::invalid_argument("simulate: inputs not validated (axles, gears, engine map)");
  RunResult res;
  {
    Run run(in, options, res);
    if (run.start()) run.loop();
    run.wrap_up();
  }
  res.wall_time = seconds_since(wall_start);
  return res;
}

}  // namespace egress
