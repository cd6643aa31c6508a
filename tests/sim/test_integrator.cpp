// The embedded Runge-Kutta pairs with PI step control, Bogacki-Shampine 3(2) and Dormand-Prince
// 5(4): error control, convergence with the tolerance, the order at fixed steps, the dense
// output, and non-finite derivatives. Test problems with closed-form solutions: y' = -y and the
// harmonic oscillator x'' = -x.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "sim/integrator.hpp"

namespace egress {
namespace {

// A linear test problem: the right-hand side and its exact flow over a time h.
struct Problem {
  int n;
  ExplicitRk::Rhs rhs;
  std::function<void(const double* y0, double h, double* out)> flow;
  std::vector<double> y0;
};

Problem decay() {
  Problem p;
  p.n = 1;
  p.rhs = [](const double* y, double* dy, bool) { dy[0] = -y[0]; };
  p.flow = [](const double* y, double h, double* out) { out[0] = y[0] * std::exp(-h); };
  p.y0 = {1.0};
  return p;
}

Problem oscillator() {
  Problem p;
  p.n = 2;
  p.rhs = [](const double* y, double* dy, bool) {
    dy[0] = y[1];
    dy[1] = -y[0];
  };
  p.flow = [](const double* y, double h, double* out) {
    const double c = std::cos(h), s = std::sin(h);
    out[0] = c * y[0] + s * y[1];
    out[1] = -s * y[0] + c * y[1];
  };
  p.y0 = {1.0, 0.0};
  return p;
}

// The integrator's error norm (Hairer eq. 4.11) applied to a given error vector.
double scaled_norm(const std::vector<double>& e, const std::vector<double>& ya,
                   const std::vector<double>& yb, const StepControl& c) {
  double sum = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double scale = c.abs_tol + c.rel_tol * std::max(std::abs(ya[i]), std::abs(yb[i]));
    sum += (e[i] / scale) * (e[i] / scale);
  }
  return std::sqrt(sum / static_cast<double>(e.size()));
}

struct AdaptiveRun {
  std::vector<double> y;      // at t_end
  double global_error = 0.0;  // max-norm error against the exact solution at t_end
  double worst_local = 0.0;   // largest scaled TRUE local error of an accepted step
  long accepted = 0, rejected = 0;
};

// Integrates to t_end with the integrator's own step proposals (the last step cut to land on
// t_end). For each accepted step, the true local error (against the exact flow from the
// step's start) is measured in the integrator's own scaled norm.
AdaptiveRun run_adaptive(const Problem& p, StepControl ctl, double t_end) {
  ExplicitRk ode(p.n, ctl);
  ode.start(p.rhs, p.y0.data());
  AdaptiveRun r;
  double t = 0.0;
  std::vector<double> exact_step(p.n), local(p.n);
  while (t < t_end) {
    const double h = std::min(ode.proposed_step(), t_end - t);
    double err = 0.0;
    if (!ode.try_step(p.rhs, h, err)) {
      ++r.rejected;
      if (r.rejected > 100000) break;
      continue;
    }
    ++r.accepted;
    t = (t_end - t - h <= 0.0) ? t_end : t + h;
    p.flow(ode.y_previous().data(), h, exact_step.data());
    for (int i = 0; i < p.n; ++i) local[i] = ode.y()[i] - exact_step[i];
    r.worst_local = std::max(r.worst_local, scaled_norm(local, ode.y_previous(), ode.y(), ctl));
  }
  r.y = ode.y();
  std::vector<double> exact(p.n);
  p.flow(p.y0.data(), t_end, exact.data());
  for (int i = 0; i < p.n; ++i)
    r.global_error = std::max(r.global_error, std::abs(r.y[i] - exact[i]));
  return r;
}

constexpr RkMethod kMethods[] = {RkMethod::bs3, RkMethod::dopri5};
const char* name(RkMethod m) { return m == RkMethod::bs3 ? "bs3" : "dopri5"; }

StepControl control(double tol, RkMethod method) {
  StepControl c;
  c.method = method;
  c.rel_tol = tol;
  c.abs_tol = tol;
  c.min_step = 1e-12;
  c.max_step = 10.0;  // let the controller choose
  return c;
}

// Accepted steps keep the true local error of the propagated (higher-order) solution within
// the tolerance: the controller accepts when the embedded estimate (the lower-order solution's
// error, which overestimates the propagated one: local extrapolation) is <= 1 in the scaled
// norm. So the true scaled local error of every accepted step must be <= 1 (seen: <= 0.15
// for Dormand-Prince, at the loosest tolerance); a controller bug (wrong norm, wrong error
// weights, accepting on the wrong side) gives errors of several tolerances.
// Where the estimate overestimates: for y' = lambda y, z = h lambda, Bogacki-Shampine's
// estimate is -(z^3 + z^4) y / 48 and its true error z^4 y / 24 + O(z^5), larger than the
// estimate once |z| > ~0.5. The decay problem reaches that only once y has fallen below abs_tol
// (then the step grows towards the stability limit, |z| ~ 2.5, and the true error was measured
// at 1.6 tolerances at t ~ 10): for bs3 the decay runs to t = 4 (y = 0.018, above every
// abs_tol here), the oscillator (|y| ~ 1) to t = 10 as for Dormand-Prince.
TEST(ExplicitRk, AcceptedStepsRespectTheTolerance) {
  for (RkMethod m : kMethods) {
    for (const Problem& p : {decay(), oscillator()}) {
      const double t_end = m == RkMethod::bs3 && p.n == 1 ? 4.0 : 10.0;
      for (double tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
        SCOPED_TRACE(::testing::Message() << name(m) << ", n " << p.n << ", tol " << tol);
        const AdaptiveRun r = run_adaptive(p, control(tol, m), t_end);
        EXPECT_LE(r.worst_local, 1.0);
        EXPECT_GT(r.accepted, 3);
      }
    }
  }
}

// The global error falls as the tolerance falls: monotonically over four decades, and by at
// least 100x over three (an error-per-step controller of a pair of order p gives about
// tol^(p/p) = tol per decade of tolerance up to a slowly varying factor; 100x over 1000x is
// the brief's floor, far from a controller that ignored the tolerance).
TEST(ExplicitRk, GlobalErrorFallsWithTheTolerance) {
  for (RkMethod m : kMethods)
    for (const Problem& p : {decay(), oscillator()}) {
      SCOPED_TRACE(::testing::Message() << name(m) << ", n " << p.n);
      std::vector<double> errors;
      for (double tol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9})
        errors.push_back(run_adaptive(p, control(tol, m), 10.0).global_error);
      for (std::size_t k = 1; k < errors.size(); ++k) EXPECT_LT(errors[k], errors[k - 1]) << k;
      EXPECT_LE(errors[3], errors[0] / 100.0);
      // The error stays of the order of the tolerance times the length of the run (10 time
      // constants): no more than 100x the tolerance at any setting.
      const double tols[] = {1e-5, 1e-6, 1e-7, 1e-8, 1e-9};
      for (std::size_t k = 0; k < errors.size(); ++k) EXPECT_LT(errors[k], 100.0 * tols[k]) << k;
    }
}

// Fixed steps (tolerances so loose that every step is accepted): the largest error at t = 2
// after 10, 20, 40 and 80 steps.
std::vector<double> fixed_step_errors(const Problem& p, RkMethod method) {
  StepControl loose;
  loose.method = method;
  loose.rel_tol = 1e30;
  loose.abs_tol = 1e30;
  loose.max_step = 10.0;
  const double t_end = 2.0;
  std::vector<double> exact(p.n);
  p.flow(p.y0.data(), t_end, exact.data());
  std::vector<double> errors;
  for (int steps : {10, 20, 40, 80}) {
    ExplicitRk ode(p.n, loose);
    ode.start(p.rhs, p.y0.data());
    const double h = t_end / steps;
    for (int k = 0; k < steps; ++k) {
      double err = 0.0;
      EXPECT_TRUE(ode.try_step(p.rhs, h, err));
    }
    const long per_step = method == RkMethod::bs3 ? 3 : 6;  // FSAL
    EXPECT_EQ(ode.evaluations(), 1 + per_step * steps);
    double e = 0.0;
    for (int i = 0; i < p.n; ++i) e = std::max(e, std::abs(ode.y()[i] - exact[i]));
    errors.push_back(e);
  }
  return errors;
}

// The dense output inside one step of y' = -y from y = 1, h = 0.2, 0.1, 0.05, 0.025: the largest
// error at theta = 0.25, 0.5, 0.75. At the ends the interpolant must be the step itself.
std::vector<double> interpolant_errors(RkMethod method) {
  const Problem p = decay();
  StepControl loose;
  loose.method = method;
  loose.rel_tol = 1e30;
  loose.abs_tol = 1e30;
  loose.max_step = 10.0;
  std::vector<double> errors;
  for (double h : {0.2, 0.1, 0.05, 0.025}) {
    ExplicitRk ode(1, loose);
    ode.start(p.rhs, p.y0.data());
    double err = 0.0;
    EXPECT_TRUE(ode.try_step(p.rhs, h, err));
    double e = 0.0;
    for (double th : {0.25, 0.5, 0.75}) {
      double out = 0.0;
      ode.interpolate(h, th, &out);
      e = std::max(e, std::abs(out - std::exp(-th * h)));
    }
    double a = 0.0, b = 0.0;
    ode.interpolate(h, 0.0, &a);
    ode.interpolate(h, 1.0, &b);
    EXPECT_EQ(a, 1.0);
    EXPECT_EQ(b, ode.y()[0]);
    errors.push_back(e);
  }
  return errors;
}

// Each halving divides the error by a factor in (lo, hi).
void expect_halving_ratios(const std::vector<double>& errors, double lo, double hi) {
  for (std::size_t k = 1; k < errors.size(); ++k) {
    const double ratio = errors[k - 1] / errors[k];
    EXPECT_GT(ratio, lo) << "halving " << k;
    EXPECT_LT(ratio, hi) << "halving " << k;
  }
}

// Fixed steps (every step accepted: tolerances so loose that the scaled error is ~0): the
// 5th-order solution converges as h^5, so halving h divides the error by 2^5 = 32. Accepted
// range 20..45 is order 5 +- 0.5 (2^4.3 = 19.7, 2^5.5 = 45.3), allowing for the pre-asymptotic
// first halving (h = 0.2 to 0.1). The finest error (~1e-12) stays far above round-off (~1e-15).
TEST(Dopri5, FixedStepIsFifthOrder) {
  for (const Problem& p : {decay(), oscillator()}) {
    SCOPED_TRACE(::testing::Message() << "n " << p.n);
    expect_halving_ratios(fixed_step_errors(p, RkMethod::dopri5), 20.0, 45.0);
  }
}

// A cubic y(t) = t^3 - t^2 + t + 2 as the solution of an autonomous system (y_0 = t). A pair of
// order p integrates right-hand sides polynomial in t of degree < p exactly (the quadrature order
// of its weights), here degree 2 < 3 <= p, so the step's end values and derivatives are exact and
// the dense output, cubic Hermite (bs3) or of fourth order (dopri5), must reproduce the cubic
// exactly (round-off: values O(4), 1e-13).
TEST(ExplicitRk, InterpolantReproducesACubic) {
  for (RkMethod m : kMethods) {
    SCOPED_TRACE(name(m));
    const ExplicitRk::Rhs rhs = [](const double* y, double* dy, bool) {
      dy[0] = 1.0;
      dy[1] = 3 * y[0] * y[0] - 2 * y[0] + 1;
    };
    auto exact = [](double t) { return t * t * t - t * t + t + 2.0; };
    StepControl loose;
    loose.method = m;
    loose.rel_tol = 1e30;
    loose.abs_tol = 1e30;
    ExplicitRk ode(2, loose);
    const double t0 = 0.3, h = 0.7;
    const double y0[2] = {t0, exact(t0)};
    ode.start(rhs, y0);
    double err = 0.0;
    ASSERT_TRUE(ode.try_step(rhs, h, err));
    ASSERT_NEAR(ode.y()[1], exact(t0 + h), 1e-13);
    for (double th = 0.0; th <= 1.0 + 1e-12; th += 0.05) {
      double out[2];
      ode.interpolate(h, th, out);
      EXPECT_NEAR(out[0], t0 + th * h, 1e-13) << th;
      EXPECT_NEAR(out[1], exact(t0 + th * h), 1e-13) << th;
      // The same from interpolate_path: one component, then both in reverse order, at this
      // fraction and the next, laid out by fraction then component.
      const int one[1] = {1}, both[2] = {1, 0};
      const double fractions[2] = {th, std::min(1.0, th + 0.05)};
      double part[4] = {NAN, NAN, NAN, NAN};
      ode.interpolate_path(h, fractions, 1, one, 1, part);
      EXPECT_NEAR(part[0], exact(t0 + th * h), 1e-13) << th;
      EXPECT_TRUE(std::isnan(part[1]));  // only the values asked for are written
      ode.interpolate_path(h, fractions, 2, both, 2, part);
      EXPECT_EQ(part[0], ode.interpolate_component(h, th, 1)) << th;
      EXPECT_EQ(part[1], ode.interpolate_component(h, th, 0)) << th;
      EXPECT_EQ(part[2], ode.interpolate_component(h, fractions[1], 1)) << th;
      EXPECT_EQ(part[3], ode.interpolate_component(h, fractions[1], 0)) << th;
      EXPECT_NEAR(part[1], t0 + th * h, 1e-13) << th;
    }
  }
}

// Fourth-order dense output (Dormand-Prince's continuous extension): the error inside a step is
// O(h^5), so halving h divides it by 32; accepted 2^4.7..2^5.3 = 26..39.4 (order 5 +- 0.3).
// The step's own end-point error is O(h^6) and does not disturb this.
TEST(Dopri5, InterpolantIsFourthOrder) {
  expect_halving_ratios(interpolant_errors(RkMethod::dopri5), 26.0, 39.4);
}

// Bogacki-Shampine at fixed steps (every step accepted, 3 evaluations each): the 3rd-order
// solution converges as h^3, halving h divides the error by 8; accepted 5.66..11.3 (order 3 +-
// 0.5, 2^2.5 and 2^3.5), as for Dormand-Prince's test above. Finest error ~1e-7, far above
// round-off.
TEST(Bs3, FixedStepIsThirdOrder) {
  for (const Problem& p : {decay(), oscillator()}) {
    SCOPED_TRACE(::testing::Message() << "n " << p.n);
    expect_halving_ratios(fixed_step_errors(p, RkMethod::bs3), 5.66, 11.3);
  }
}

// The cubic Hermite dense output of Bogacki-Shampine: inside one step its error is O(h^4)
// (the interpolation error, h^4 max|y^(4)| / 384, plus the step's own O(h^4) end-point error),
// so halving h divides it by 16; accepted 2^3.7..2^4.3 = 13..19.7 (order 4 +- 0.3, the band of
// the Dormand-Prince test above). At the ends the interpolant is the step itself.
TEST(Bs3, InterpolantIsThirdOrder) {
  expect_halving_ratios(interpolant_errors(RkMethod::bs3), 13.0, 19.7);
}

// Non-finite derivatives (here: the model is undefined beyond a barrier y > 1, as a model can
// be beyond its valid range) reject the step, leave the state unchanged, and shrink the step
// proposal, so that retrying converges to a step that stays inside.
TEST(ExplicitRk, NonFiniteDerivativeIsRejectedAndTheStepShrinks) {
  for (RkMethod m : kMethods) {
    SCOPED_TRACE(name(m));
    const ExplicitRk::Rhs rhs = [](const double* y, double* dy, bool) {
      dy[0] = y[0] > 1.0 ? std::nan("") : 1.0;
    };
    StepControl ctl = control(1e-8, m);
    ExplicitRk ode(1, ctl);
    const double y0 = 0.9;
    ode.start(rhs, &y0);
    double h = 1.0;  // stage 2 is at y = 0.9 + c2 h = 1.1 (dopri5) or 1.4 (bs3): non-finite
    double err = 0.0;
    EXPECT_FALSE(ode.try_step(rhs, h, err));
    EXPECT_FALSE(std::isfinite(err));
    EXPECT_EQ(ode.y()[0], y0);
    EXPECT_LT(ode.proposed_step(), h);
    // Retrying with the proposals: every rejection shrinks the step; the first accepted step keeps
    // all stages (at y0 + c_i h, c_i <= 1) inside the barrier, so h <= 0.1.
    int tries = 0;
    bool accepted = false;
    while (!accepted && tries < 100) {
      const double next = ode.proposed_step();
      EXPECT_LT(next, h);
      h = next;
      accepted = ode.try_step(rhs, h, err);
      ++tries;
    }
    ASSERT_TRUE(accepted);
    EXPECT_LE(h, 0.1);
    EXPECT_NEAR(ode.y()[0], y0 + h, 1e-15);  // y' = 1 is integrated exactly
  }
}

}  // namespace
}  // namespace egress
