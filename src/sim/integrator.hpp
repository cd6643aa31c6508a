// Embedded explicit Runge-Kutta pairs with FSAL and a PI step-size controller:
//   bs3     Bogacki-Shampine 3(2): 3 evaluations per step, cubic Hermite dense output
//           (P. Bogacki, L. F. Shampine, "A 3(2) pair of Runge-Kutta formulas", Appl. Math.
//           Lett. 2 (1989) 321-325; MATLAB's ode23). The default: see below.
//   dopri5  Dormand-Prince 5(4): 6 evaluations per step, DOPRI5's 4th-order dense output
//           (E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential Equations I",
//           2nd ed., Springer 1993: the tableau of Table 5.2, p. 178, dense output II.6).
// Both: the error norm of Hairer eq. (4.11) (p. 168) and the PI controller of section IV.2
// (beta = 0.04, as in DOPRI5), local extrapolation (the higher-order solution propagates).
//
// Why bs3 by default: egress runs at engineering tolerances take steps bounded by the
// stability of the fast soil-heave modes (~20 ms), not by accuracy; a 3-stage FSAL pair pays 3
// evaluations for such a step where Dormand-Prince pays 6, and at rel_tol 1e-4 it lands as
// close to a 100x tighter run. At tight tolerances (rel_tol 1e-8) Dormand-Prince is the cheaper.
// The measurements are in docs/model.md, "Integrator".
//
// Written here rather than taken from boost.odeint because the egress loop must act between
// accepted steps (rut the bank, change gear, decide the outcome) and reuse the last stage's
// diagnostics, and because the engine avoids a Boost dependency; the tests check orders, dense
// output and error control against closed forms.
#pragma once

#include <algorithm>
#include <functional>
#include <vector>

namespace egress {

enum class RkMethod { bs3, dopri5 };

struct StepControl {
  RkMethod method = RkMethod::bs3;
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  double min_step = 1e-9;
  double max_step = 0.01;
  /// Per-component multipliers of abs_tol (empty: 1 for every component). The error of
  /// component i is measured against abs_tol * abs_scale[i] + rel_tol * |y_i|, so that
  /// components in different units (m and m/s) can be held to comparable accuracy.
  std::vector<double> abs_scale;
};

class ExplicitRk {
 public:
  /// f(y, dydt, last): derivative at y; `last` is true for the stage evaluated at the
  /// candidate end point (reused as stage 1 of the next step when accepted: FSAL).
  using Rhs = std::function<void(const double* y, double* dydt, bool last)>;

  ExplicitRk(int n, StepControl control);

  /// Initialises at y0 (evaluates f once).
  void start(const Rhs& f, const double* y0);
  /// Tries one step of size h from the current point. On acceptance advances y, the FSAL
  /// derivative and returns true; otherwise leaves the point unchanged. `error` gets the
  /// scaled error norm (<= 1 accepted; non-finite if f returned non-finite values).
  bool try_step(const Rhs& f, double h, double& error);
  /// Size of the last accepted step.
  double last_step() const { return h_last_; }
  /// Step size proposed for the next attempt after the last try_step.
  double proposed_step() const { return h_next_; }
  /// Restarts the FSAL derivative after a discrete change (gear shift): evaluates f at y.
  void refresh(const Rhs& f);
  /// Replaces the current state after a discrete change of the state itself (a vehicle
  /// coming to rest) and restarts FSAL at it. The last step's dense output is lost.
  void reset(const Rhs& f, const double* y);
  /// Caps the step size from now on (the proposal is clipped at once).
  void set_max_step(double h_max);
  /// After an accepted step shortened to land on a boundary (a sample instant): the next
  /// proposal is at least h, the controller's own proposal before the shortening (capped by
  /// max_step), so that boundaries do not shrink the steps after them.
  void propose_at_least(double h) { h_next_ = std::max(h_next_, std::min(h, ctl_.max_step)); }
  /// Replaces the per-component abs_tol multipliers (StepControl::abs_scale; the same size):
  /// the next step's error is measured with them.
  void set_abs_scale(const std::vector<double>& scale);
  double max_step() const { return ctl_.max_step; }

  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& dydt() const { return k1_; }
  /// State and derivative at the start of the last accepted step (for dense output).
  const std::vector<double>& y_previous() const { return y_prev_; }
  const std::vector<double>& dydt_previous() const { return k1_prev_; }
  /// Dense output inside the last accepted step of length h at fraction theta in [0, 1]:
  /// bs3 the cubic Hermite interpolant of the step's end values and derivatives (order 3,
  /// the method's own); dopri5 its continuous extension of order 4 (Hairer, Norsett, Wanner,
  /// II.6, p. 192, coefficients of DOPRI5's CONTD5). Exact at both ends. Valid until the next
  /// try_step, refresh or reset.
  void interpolate(double h, double theta, double* out) const;
  /// Component i of the dense output only (for event location: egress instant, rut path).
  double interpolate_component(double h, double theta, int i) const;
  /// The n components idx[0..n) at the m fractions theta[0..m) into out[j n + c] (component
  /// idx[c] at theta[j]), all at once: a rut path's samples (bs3: the weights once per fraction).
  void interpolate_path(double h, const double* theta, int m, const int* idx, int n,
                        double* out) const;

  long evaluations() const { return evaluations_; }
  RkMethod method() const { return ctl_.method; }

 private:
  /// The stages of one step of size h: the candidate into ynew_, its derivative (the FSAL
  /// stage) into k7_, the embedded error estimate into ytmp_.
  void stages_bs3(const Rhs& f, double h);
  void stages_dopri5(const Rhs& f, double h);
  /// Accepts or rejects the candidate in ynew_ / k7_ with scaled error `error`, order of the
  /// error estimate `q` (the controller's exponent 1 / (q + 1)).
  bool control_step(double h, double error, int q);

  int n_;
  StepControl ctl_;
  std::vector<double> y_, y_prev_, k1_, k1_prev_, k2_, k3_, k4_, k5_, k6_, k7_, ytmp_, ynew_;
  std::vector<double> scale_;  ///< per-component abs_tol multipliers (may be empty)
  double h_next_ = 0.0;
  double h_last_ = 0.0;
  double err_prev_ = 1e-4;
  long evaluations_ = 0;
};

}  // namespace egress
