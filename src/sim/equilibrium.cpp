#include "sim/equilibrium.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "model/dynamics.hpp"
#include "sim/outcome_monitor.hpp"

namespace egress {
namespace {

// A first guess of a root and how far from it the root is expected (decreasing_root).
struct WarmStart {
  double guess = 0.0;
  double width = 0.0;  ///< <= 0: no guess
};

// Root of a decreasing function f on a bracket grown from [lo, hi] geometrically (the step
// doubles) until f(lo) > 0 > f(hi), at most `grow` times on each side; then the Illinois
// variant of regula falsi to |hi - lo| <= tol. Returns the nearer end if no sign change is
// found (the function has no root in reach: e.g. an axle hanging on its stop).
//
// With a warm start the bracket is first [guess - width, guess + width], its sides moved
// outward by doubling steps towards lo and hi while f keeps its sign, then grown beyond them as
// above: the same root to `tol` (the same bracketing rules, a root is found wherever it was
// without the guess), but from a guess near it in a few evaluations instead of the twenty or so
// from the whole range (the nested solves of the settle re-solve from a neighbouring pose).
double decreasing_root(const std::function<double(double)>& f, double lo, double hi, double tol,
                       int grow = 40, WarmStart warm = {}) {
  double flo = 0.0, fhi = 0.0;
  if (warm.width > 0.0 && std::isfinite(warm.guess)) {
    double w = warm.width, a = warm.guess - w, b = warm.guess + w;
    double fa = f(a), fb = f(b);
    while (fa < 0.0 && a > lo) {  // the root is below a
      b = a;
      fb = fa;
      w *= 2.0;
      a = std::max(lo, a - w);
      fa = f(a);
    }
    while (fb > 0.0 && b < hi) {  // the root is above b
      a = b;
      fa = fb;
      w *= 2.0;
      b = std::min(hi, b + w);
      fb = f(b);
    }
    lo = a;
    hi = b;
    flo = fa;
    fhi = fb;
  } else {
    flo = f(lo);
    fhi = f(hi);
  }
  double step = std::max(hi - lo, 0.05);
  for (int k = 0; k < grow && flo < 0.0; ++k) {
    hi = lo;
    fhi = flo;
    lo -= step;
    step *= 2.0;
    flo = f(lo);
  }
  step = std::max(hi - lo, 0.05);
  for (int k = 0; k < grow && fhi > 0.0; ++k) {
    lo = hi;
    flo = fhi;
    hi += step;
    step *= 2.0;
    fhi = f(hi);
  }
  if (flo < 0.0) return lo;
  if (fhi > 0.0) return hi;
  int side = 0;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    x = (lo * fhi - hi * flo) / (fhi - flo);
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    const double fx = f(x);
    if (fx == 0.0) return x;
    if (fx > 0.0) {
      lo = x;
      flo = fx;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = x;
      fhi = fx;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (lo + hi);
}

class Settler {
 public:
  Settler(const VehicleModel& model, const BankState& bank, const DiscreteState& start,
          std::vector<double>& y)
      : model_(model),
        bank_(bank),
        start_(start),
        y_(y),
        L_(model.layout()),
        full_(2 + model.layout().n_axles),
        axle_moved_(model.layout().n_axles, 0.0) {
    const Vehicle& veh = model.inputs().vehicle;
    double mass = veh.body_mass;
    for (const Axle& a : veh.axles) {
      mass += a.unsprung_mass;
      span_ = std::max(span_, std::abs(a.x));
      reach_ = std::max(reach_, std::hypot(std::abs(a.x) + a.wheel.radius,
                                           std::max(std::abs(a.suspension.bump_stop_position),
                                                    std::abs(a.suspension.rebound_stop_position)) +
                                               a.wheel.radius));
    }
    for (const BodyBox& b : veh.boxes)
      for (double bx : {b.x_front, b.x_rear})
        for (double bz : {b.z_top, b.z_bottom}) reach_ = std::max(reach_, std::hypot(bx, bz));
    weight_ = mass * model.inputs().numerics.gravity;
    // Heave bracket: clear of the water and of the bank under the vehicle's reach; the deep
    // end starts at the lowest bank point there and grows until the soil carries the weight.
    const BankModel& m = model.bank();
    const double x = y_[StateLayout::x];
    int lo = 0, hi = -1;
    m.index_range(x - reach_, x + reach_, lo, hi);
    double top = std::min(0.0, m.original_z(x)), bottom = m.original_z(x);
    for (int k = lo; k <= hi; ++k) {
      top = std::min(top, bank.current[k]);
      bottom = std::max(bottom, bank.current[k]);
    }
    z_clear_ = top - reach_ - 0.05;
    z_deep_ = bottom + 0.5;
  }

  // Each axle settles alone for the body pose in y_: its residual decreases with z_i.
  void settle_axles(double tol) {
    const Vehicle& veh = model_.inputs().vehicle;
    for (int i = 0; i < L_.n_axles; ++i) {
      const Suspension& s = veh.axles[i].suspension;
      double& zi = y_[L_.zi(i)];
      const double before = zi;
      // Warm: from the axle's last balance, within twice its last move (the body has moved
      // by about as much since), at least 10 tolerances.
      const WarmStart warm{zi,
                           axle_moved_[i] > 0.0 ? std::max(2.0 * axle_moved_[i], 10.0 * tol) : 0.0};
      zi = decreasing_root(
          [&](double z) {
            zi = z;
            return model_.axle_static_residual(bank_, start_, y_.data(), i);
          },
          s.bump_stop_position - 0.05, s.rebound_stop_position + 0.05, tol, 40, warm);
      axle_moved_[i] = std::min(std::max(std::abs(zi - before), tol), kWarmWidthMax);
    }
  }

  // Scaled residuals of all unknowns at the pose in y_.
  void residuals(double* r) {
    model_.static_residuals(bank_, start_, y_.data(), full_.data());
    r[0] = full_[0] / weight_;
    r[1] = full_[1] / (weight_ * span_);
    for (int i = 0; i < L_.n_axles; ++i) r[2 + i] = full_[2 + i] / weight_;
  }
  // Body heave residual at (z, th) with the axles settled (tol > 0) or as they are (tol <= 0).
  double body_heave(double z, double th, double tol) {
    y_[StateLayout::z] = z;
    y_[StateLayout::theta] = th;
    if (tol > 0.0) settle_axles(tol);
    model_.static_residuals(bank_, start_, y_.data(), full_.data());
    return full_[0];
  }
  // The root of the body heave at pitch th. Warm from `first` if given, else (once a heave root
  // has been found) from the last one, within twice its last move.
  double heave_root(double th, double tol, WarmStart first = {}) {
    const double at = axle_tol(tol);
    const double before = y_[StateLayout::z];
    const WarmStart warm =
        first.width > 0.0
            ? first
            : WarmStart{before,
                        heave_moved_ > 0.0 ? std::max(2.0 * heave_moved_, 10.0 * tol) : 0.0};
    const double z = decreasing_root([&](double zz) { return body_heave(zz, th, at); }, z_clear_,
                                     z_deep_, tol, 40, warm);
    heave_moved_ = std::min(std::max(std::abs(z - before), tol), kWarmWidthMax);
    return z;
  }
  // The heave at which the vehicle at pitch th, its axles as in y_, lowered from above, first
  // meets the current profile: the least over the wheels of the heave that puts the rim's lowest
  // point on the ground under its centre. The balance lies below it by the wheels' sinkage.
  double touch_heave(double th) const {
    const Vehicle& veh = model_.inputs().vehicle;
    const BankModel& m = model_.bank();
    // The pose with the CG at depth 0: bank_z is then the wheel centre's depth below the CG.
    const BodyPose pose{y_[StateLayout::x], 0.0, std::sin(th), std::cos(th)};
    double z = std::numeric_limits<double>::infinity();
    for (int i = 0; i < L_.n_axles; ++i) {
      const double xi = veh.axles[i].x, zi = y_[L_.zi(i)];
      const double xc = pose.bank_x(xi, zi), zc_rel = pose.bank_z(xi, zi);
      z = std::min(z, bank_.current_z(m, xc) - veh.axles[i].wheel.radius - zc_rel);
    }
    return z;
  }
  // Axles at their static spring deflection under an equal share of the sprung weight.
  void axles_at_static_deflection() {
    const Vehicle& veh = model_.inputs().vehicle;
    for (int i = 0; i < L_.n_axles; ++i) {
      const Suspension& s = veh.axles[i].suspension;
      const double zi = s.free_position - veh.body_mass * model_.inputs().numerics.gravity /
                                              L_.n_axles / s.spring_rate;
      y_[L_.zi(i)] = std::clamp(zi, s.bump_stop_position, s.rebound_stop_position);
    }
  }
  // Pitch moment with heave and axles settled at pitch th (decreasing in th).
  double pitch_moment(double th, double tol) {
    if (balance_at_pitch(th, tol)) return full_[1];
    const double z = heave_root(th, tol);
    body_heave(z, th, axle_tol(tol));
    return full_[1];
  }

  // The heave and the axles balanced at pitch th by Newton on (z, z_i) from the pose in y_
  // (the balance at a neighbouring pitch, where the march and its root solve call it): a few
  // iterations where the nested roots take a hundred single-axle evaluations. The same root:
  // at a fixed pitch each axle's residual decreases with its z_i and the heave's (axles
  // balanced) with z, so the balance is unique; Newton stops when its step is below `tol`, as
  // the nested roots do at that bracket width. It gives up, restoring y_, where it does not
  // converge in kIterations or a step does not lower the residual (a wheel's contact
  // beginning or a jump of the soil force between the poses: the nested roots, bracketed,
  // take over). Forward differences over 1e-7 m, far from both the pose's round-off and the
  // millimetres over which the soil force's stiffness changes.
  bool balance_at_pitch(double th, double tol) {
    constexpr int kIterations = 8, kBacktracks = 4;
    constexpr double kStepMax = 0.05;  // [m] per iteration: a neighbouring balance
    const int n = 1 + L_.n_axles;
    auto var = [&](int k) -> double& { return k == 0 ? y_[StateLayout::z] : y_[L_.zi(k - 1)]; };
    auto sub = [&](Eigen::VectorXd& out) {
      model_.static_residuals(bank_, start_, y_.data(), full_.data());
      out[0] = full_[0] / weight_;
      for (int i = 0; i < L_.n_axles; ++i) out[1 + i] = full_[2 + i] / weight_;
    };
    Eigen::VectorXd v(n), r(n), r2(n), dv(n);
    Eigen::MatrixXd J(n, n);
    for (int k = 0; k < n; ++k) v[k] = var(k);
    const double th_before = y_[StateLayout::theta];
    y_[StateLayout::theta] = th;
    auto give_up = [&]() {
      for (int k = 0; k < n; ++k) var(k) = v[k];
      y_[StateLayout::theta] = th_before;
      return false;
    };
    sub(r);
    double nrm = r.norm();
    Eigen::VectorXd v_it(n);
    for (int it = 0; it < kIterations; ++it) {
      for (int k = 0; k < n; ++k) v_it[k] = var(k);
      for (int k = 0; k < n; ++k) {
        constexpr double h = 1e-7;
        const double vk = var(k);
        var(k) = vk + h;
        sub(r2);
        J.col(k) = (r2 - r) / h;
        var(k) = vk;
      }
      dv = J.partialPivLu().solve(-r);
      if (!dv.allFinite()) return give_up();
      const double big = dv.cwiseAbs().maxCoeff();
      if (big > kStepMax) return give_up();
      // Backtracked on the residual norm: far from the balance (the march's pitch steps move it
      // by centimetres) the soil's stiffening overshoots a full step.
      double n2 = nrm;
      for (int ls = 0; ls < kBacktracks; ++ls) {
        for (int k = 0; k < n; ++k) var(k) = v_it[k] + dv[k];
        sub(r2);
        n2 = r2.norm();
        if (n2 < nrm || big <= tol) break;
        dv *= 0.5;
      }
      if (!(n2 < nrm) && big > tol) return give_up();
      r = r2;
      nrm = n2;
      if (big <= tol) {
        heave_moved_ = std::min(std::max(std::abs(var(0) - v[0]), tol), kWarmWidthMax);
        for (int i = 0; i < L_.n_axles; ++i)
          axle_moved_[i] = std::min(std::max(std::abs(var(1 + i) - v[1 + i]), tol), kWarmWidthMax);
        return true;
      }
    }
    return give_up();
  }

  double norm() {
    Eigen::VectorXd r(2 + L_.n_axles);
    residuals(r.data());
    return r.norm();
  }

  // State index of unknown k of the pose: z'_CG, theta, then each axle's z_i.
  int unknown(int k) const {
    return k == 0 ? StateLayout::z : k == 1 ? StateLayout::theta : L_.zi(k - 2);
  }

  // Newton on (z, theta, z_i) from the pose in y_. Returns the final scaled norm. It stops
  // where it stalls: when kStallIterations iterations have not halved the norm (near a root the
  // secant Jacobian halves it in one or two; a stall is a start without a smooth root on the
  // wheels, which the march settles, and cost up to 100 iterations of line searches before).
  double newton(int& iterations, double tol) {
    constexpr int kStallIterations = 5;
    constexpr double kFineNorm = 1e-5;
    const int n = 2 + L_.n_axles;
    Eigen::VectorXd r(n), r2(n), v(n), dv(n);
    Eigen::MatrixXd J(n, n);
    residuals(r.data());
    double nrm = r.norm();
    double history[kStallIterations];  // the norm at the start of the last iterations
    for (int it = 0; it < 100 && nrm > tol; ++it) {
      if (it >= kStallIterations && !(nrm <= 0.5 * history[it % kStallIterations])) break;
      history[it % kStallIterations] = nrm;
      iterations = it + 1;
      for (int k = 0; k < n; ++k) v[k] = y_[unknown(k)];
      // Forward differences over 1 mm (or 1 mrad): a secant slope wide enough to see across the
      // kink where a lightly loaded wheel's contact begins (the soil force starts from zero with
      // a finite stiffness); with 1e-7 steps Newton stalled at 1e-2 of the weight on the
      // default run's start, whose rear wheels carry 1 % of the weight in the water. Near the
      // root (norm below kFineNorm) over 1e-7: the secant over 1 mm converges only linearly
      // (about one digit an iteration), the local slope quadratically.
      const double h = nrm < kFineNorm ? 1e-7 : 1e-3;
      for (int k = 0; k < n; ++k) {
        y_[unknown(k)] = v[k] + h;
        residuals(r2.data());
        J.col(k) = (r2 - r) / h;
        y_[unknown(k)] = v[k];
      }
      // The Newton step first; if no step along it lowers the residual (a nearly singular
      // Jacobian: a wheel that barely touches carries a load that hardly changes with the
      // pose), Levenberg-Marquardt steps (J'J + lambda diag(J'J)) dv = -J'r with growing lambda.
      const Eigen::MatrixXd JtJ = J.transpose() * J;
      const Eigen::VectorXd Jtr = J.transpose() * r;
      bool improved = false;
      for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
        if (attempt == 0) {
          dv = J.colPivHouseholderQr().solve(-r);
        } else {
          Eigen::MatrixXd A = JtJ;
          const double lambda = std::pow(10.0, attempt - 5);  // 1e-4 .. 1e2
          for (int k = 0; k < n; ++k) A(k, k) += lambda * std::max(JtJ(k, k), 1e-300);
          dv = A.ldlt().solve(-Jtr);
        }
        if (!dv.allFinite()) continue;
        // At most 5 cm or 0.05 rad a step, and inside the brackets.
        const double big = dv.cwiseAbs().maxCoeff();
        if (big > 0.05) dv *= 0.05 / big;
        for (int ls = 0; ls < (attempt == 0 ? 30 : 4); ++ls) {
          for (int k = 0; k < n; ++k) y_[unknown(k)] = v[k] + dv[k];
          y_[StateLayout::z] = std::clamp(y_[StateLayout::z], z_clear_, z_deep_ + 10.0);
          y_[StateLayout::theta] =
              std::clamp(y_[StateLayout::theta], th0_ - kPitchRange, th0_ + kPitchRange);
          residuals(r2.data());
          const double n2 = r2.norm();
          if (std::isfinite(n2) && n2 < nrm) {
            r = r2;
            nrm = n2;
            improved = true;
            break;
          }
          dv *= 0.5;
        }
      }
      if (!improved) {
        for (int k = 0; k < n; ++k) y_[unknown(k)] = v[k];
        return nrm;
      }
    }
    return nrm;
  }

  // The unknowns (z'_CG, theta, z_i) of the pose.
  std::vector<double> pose() const {
    std::vector<double> p(full_.size());
    for (int k = 0; k < static_cast<int>(p.size()); ++k) p[k] = y_[unknown(k)];
    return p;
  }
  void set_pose(const std::vector<double>& p) {
    for (int k = 0; k < static_cast<int>(p.size()); ++k) y_[unknown(k)] = p[k];
  }

  // Whether the pose sits at a jump of the residuals: every scaled residual above `accept`
  // changes sign within kJumpReach of its own unknown, the others held (its values at
  // v - reach, v and v + reach not all of one sign), by more than 10 x `accept`, and by about
  // as much (at least half) as within 100 x that reach: a jump does not shrink with the step,
  // a slope does. A continuous residual would need a slope of 5000 weights per m (or per rad)
  // to pass; the axle residuals' slopes on the bundled soils are 5-90 weights per m. The
  // nested solve (the march's bracketed root) ends within 1e-11 of a jump it meets. Held fixed,
  // the other unknowns do not make the pitch moment decrease with the pitch, as the nested
  // solve's re-settled one does: either sign of change counts.
  bool at_a_jump(double accept) {
    constexpr double kJumpReach = 1e-9;  // [m or rad]
    const int n = static_cast<int>(full_.size());
    Eigen::VectorXd r(n), rp(n);
    residuals(r.data());
    for (int k = 0; k < n; ++k) {
      if (std::abs(r[k]) <= accept) continue;
      double& v = y_[unknown(k)];
      const double v0 = v;
      auto spread = [&](double reach, bool& sign_change) {
        double lo = r[k], hi = r[k];
        for (double d : {-reach, reach}) {
          v = v0 + d;
          residuals(rp.data());
          lo = std::min(lo, rp[k]);
          hi = std::max(hi, rp[k]);
        }
        v = v0;
        sign_change = lo < 0.0 && hi > 0.0;
        return hi - lo;
      };
      bool sign_change = false, unused = false;
      const double near = spread(kJumpReach, sign_change);
      const double wide = spread(100.0 * kJumpReach, unused);
      if (!(sign_change && near > 10.0 * accept && near >= 0.5 * wide)) return false;
    }
    return true;
  }

  // Whether the balanced pose in y_ is stable in pitch: the pitch moment, with the heave and
  // the axles re-balanced, falls as the pitch rises. That reduced slope is the Schur complement
  // of the pitch in the Jacobian of the scaled residuals, 1 / (J^-1)_theta,theta (central
  // differences over 1e-6 m or rad: the pose is balanced, so the kinks Newton's 1 mm secant
  // spans are not near unless a wheel's contact begins right there, where either sign may be
  // taken). The pose in y_ is left as it was, bit for bit.
  bool stable_in_pitch() {
    const int n = static_cast<int>(full_.size());
    const std::vector<double> p = pose();
    Eigen::MatrixXd J(n, n);
    Eigen::VectorXd rp(n), rm(n);
    for (int k = 0; k < n; ++k) {
      constexpr double h = 1e-6;
      y_[unknown(k)] = p[k] + h;
      residuals(rp.data());
      y_[unknown(k)] = p[k] - h;
      residuals(rm.data());
      y_[unknown(k)] = p[k];
      J.col(k) = (rp - rm) / (2.0 * h);
    }
    set_pose(p);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[1] = 1.0;
    const double inv = J.colPivHouseholderQr().solve(e)[1];  // (J^-1)_theta,theta
    return !(inv > 0.0);  // the reduced slope 1 / inv < 0; a singular J (inv inf or nan) passes
  }

  // Where the vehicle goes when it is lowered onto the bank at the bank's pitch th0_ and let go
  // (MODEL-NOTES 2.24, 2.27): the pitch moment, the heave and the axles balanced at each pitch,
  // turns it towards one side; it turns until that moment changes sign (a stable balance: the
  // moment falls through zero as the pitch rises) or its body reaches the bank, whichever comes
  // first, or to the edge of the search (the capsize limit, or kPitchRange from th0_ if that is
  // farther). The pitch is marched from th0_ in kMarchStep steps in
  // the direction the moment turns it; a sign change is then bracketed and solved there, the
  // heave and axles nested, to 1e-3 of `tol` in pitch; a touch is bisected to 1e-6 rad.
  enum class Flow { balanced, body, body_where_lowered, edge };
  Flow march(double tol, double& bracket_lo, double& bracket_hi) {
    constexpr double kMarchStep = 0.02;  // [rad], 1.15 deg
    const Vehicle& veh = model_.inputs().vehicle;
    auto touches = [&]() {
      double at_x = 0.0;
      int box = 0;
      return body_penetration(veh, model_.bank(), bank_, y_.data(), at_x, box) >= 0.0;
    };
    // The march's steps and the touch's bisection need only the moment's sign and whether the
    // body reaches the bank: the heave to kCoarseTol (the axles to a tenth of it). A moment
    // within kSignGuard of weight x span of zero, where that error could turn its sign (soil
    // stiffness up to 1e8 N/m per axle, so a force error up to 10 N, times the span), is taken
    // again to `tol`; the bracket found is then the one the full tolerance finds, and the root
    // in it is solved to `tol`.
    constexpr double kCoarseTol = 1e-7;  // [m]
    constexpr double kSignGuard = 1e-2;
    auto step_moment = [&](double t) {
      const double mc = pitch_moment(t, std::max(tol, kCoarseTol));
      return std::abs(mc) > kSignGuard * weight_ * span_ ? mc : pitch_moment(t, tol);
    };
    double th = th0_;
    double m = step_moment(th);
    if (touches()) return Flow::body_where_lowered;  // on its body at the bank's pitch
    const double dir = m >= 0.0 ? 1.0 : -1.0;
    // To the capsize limit (OutcomeRules::pitch_limit) the way it turns, at least kPitchRange.
    const double limit = model_.inputs().outcome.pitch_limit;
    const double range = std::max(kPitchRange, limit - dir * th0_);
    const int steps = static_cast<int>(std::ceil(range / kMarchStep));
    for (int k = 1; k <= steps; ++k) {
      const double prev = th;
      th = th0_ + dir * std::min(range, k * kMarchStep);
      m = step_moment(th);
      if (touches()) {  // the body reaches the bank between prev and th
        double clear = prev, touch = th;
        while (std::abs(touch - clear) > 1e-6) {
          const double mid = 0.5 * (clear + touch);
          pitch_moment(mid, std::max(tol, kCoarseTol));
          (touches() ? touch : clear) = mid;
        }
        pitch_moment(touch, tol);  // the pose at the touch
        return Flow::body;
      }
      if ((m >= 0.0 ? 1.0 : -1.0) != dir) {  // the moment changed sign: a stable balance
        bracket_lo = std::min(prev, th);
        bracket_hi = std::max(prev, th);
        auto moment = [&](double t) {
          return pitch_moment(std::clamp(t, bracket_lo, bracket_hi), tol);
        };
        const double root = decreasing_root(moment, bracket_lo, bracket_hi, 1e-3 * tol, 0);
        const double z = heave_root(root, tol);
        body_heave(z, root, axle_tol(tol));
        return Flow::balanced;
      }
    }
    return Flow::edge;
  }

  static double axle_tol(double tol) { return std::max(1e-12, 0.1 * tol); }
  // Newton's pitch is kept within kPitchRange of the bank's slope under the axles; the march
  // goes on to the capsize limit if that is farther.
  static constexpr double kPitchRange = 0.5;  // [rad]
  void set_bank_pitch(double th0) { th0_ = th0; }

 private:
  const VehicleModel& model_;
  const BankState& bank_;
  const DiscreteState& start_;
  std::vector<double>& y_;
  const StateLayout& L_;
  std::vector<double> full_;
  double span_ = 1.0, reach_ = 0.0, weight_ = 1.0;
  double z_clear_ = 0.0, z_deep_ = 0.0;
  double th0_ = 0.0;
  // The warm starts of the nested roots: how far the last heave root and each axle's last
  // root moved from their guesses (0: not solved yet, no guess), capped at kWarmWidthMax.
  static constexpr double kWarmWidthMax = 0.05;  // [m]: the cold bracket's own first step
  double heave_moved_ = 0.0;
  std::vector<double> axle_moved_;
};

}  // namespace

EquilibriumResult settle(const VehicleModel& model, const BankState& bank,
                         const DiscreteState& start, std::vector<double>& y) {
  const Vehicle& veh = model.inputs().vehicle;
  Settler s(model, bank, start, y);
  // Start: pitch along the bank under the axles, the axles at their static deflection, the
  // heave bracketed at that pitch (the whole vehicle moves as one), then each axle settled.
  const double x_cg = y[StateLayout::x];
  double xa = x_cg, xb = x_cg;
  for (const Axle& a : veh.axles) {
    xa = std::min(xa, x_cg + a.x);
    xb = std::max(xb, x_cg + a.x);
  }
  const BankModel& m = model.bank();
  const double th0 =
      xb > xa ? std::atan2(-(bank.current_z(m, xb) - bank.current_z(m, xa)), xb - xa) : 0.0;
  s.set_bank_pitch(th0);
  s.axles_at_static_deflection();
  // From the heave where a wheel first touches: the soil carries the vehicle a few centimetres
  // below it (a start afloat or deep in soft soil grows the bracket from there).
  const double z0 = s.heave_root(th0, 1e-3, {s.touch_heave(th0) + 0.02, 0.05});
  s.body_heave(z0, th0, 1e-7);
  const std::vector<double> lowered_pose = s.pose();  // balanced at the bank's pitch

  constexpr double kNewtonTol = 1e-10;  // of the weight: about 1 mN for the M151
  constexpr double kAccept = 1e-6;      // accepted: 1e-6 of the weight (and of weight x span)
  EquilibriumResult out;
  out.residual = s.newton(out.iterations, kNewtonTol);
  const bool newton_balanced = out.residual <= kAccept;
  std::string why;  // for the message, if no balance is found
  // Newton's root is the start if it is stable in pitch. Otherwise (no root, or one the vehicle
  // tips away from: the M151 under deep water balanced on its front wheels, tail afloat, where
  // the tub's buoyancy turns it further nose down the more it pitches), where the vehicle goes
  // when lowered at the bank's pitch (Settler::march): a stable balance, its body on the bank,
  // or no balance within the search.
  if (!(newton_balanced && s.stable_in_pitch())) {
    out.bracketed = true;
    const std::vector<double> newton_pose = s.pose();
    const double newton_residual = out.residual;
    double lo = 0.0, hi = 0.0;
    s.set_pose(lowered_pose);  // the march starts where the vehicle was lowered, not where
                               // Newton stopped: its first balance is then a step away
    switch (s.march(1e-10, lo, hi)) {
      case Settler::Flow::balanced: {
        const std::vector<double> nested_pose = s.pose();
        const double nested_residual = s.norm();
        int more = 0;
        s.newton(more, kNewtonTol);  // polish (keeps the pose unless the norm falls) ...
        out.iterations += more;
        if (y[StateLayout::theta] < lo || y[StateLayout::theta] > hi)
          s.set_pose(nested_pose);  // ... safeguarded by the pitch bracket
        out.residual = s.norm();
        // No root: where a wheel's two contact patches merge, the ground chord (eq. 4) changes
        // at once and so does the soil force (by up to a third of the weight, seen at a bank's
        // toe with the vehicle nearly afloat). The nested solve ends at the jump; Newton's
        // polish only spreads its residual over the other unknowns. The start is that pose,
        // inside the jump.
        if (!(out.residual <= kAccept)) {
          const std::vector<double> polished = s.pose();
          s.set_pose(nested_pose);
          if (s.at_a_jump(kAccept)) {
            out.at_jump = true;
            out.residual = nested_residual;
          } else {
            s.set_pose(polished);
            why = "; the pitch moment changes sign between " + std::to_string(lo) + " and " +
                  std::to_string(hi) + " rad, with neither a root nor a jump of the soil force";
          }
        }
        break;
      }
      case Settler::Flow::body_where_lowered:
        out.lowered_onto_body = true;
        [[fallthrough]];
      case Settler::Flow::body:  // it rests on its body (the caller tests the pose for that)
        out.tipped = true;
        out.residual = s.norm();
        break;
      case Settler::Flow::edge:  // nothing stops it within the search
        s.set_pose(newton_pose);
        out.residual = newton_residual;  // Newton's unstable balance, if it found one, stands
        out.unstable = newton_balanced;
        why =
            "; lowered at the bank's pitch, the vehicle's pitch moment (heave and axles balanced "
            "at each pitch) keeps its sign to the capsize pitch limit and its body stays clear of "
            "the bank";
        break;
    }
  }
  out.converged = (out.residual <= kAccept || out.at_jump) && !out.tipped;
  if (!out.converged) {
    char residual[32];
    std::snprintf(residual, sizeof residual, "%.2g", out.residual);
    out.message = std::string("no static equilibrium at the start (residual ") + residual +
                  " of the weight after " + std::to_string(out.iterations) + " Newton iterations";
    out.message += why + ")";
  }
  return out;
}

}  // namespace egress
