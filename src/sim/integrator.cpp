#include "egress/sim/integrator.hpp"

#include <algorithm>
#include <cmath>

namespace egress {
namespace {
// Dormand-Prince 5(4) tableau (Hairer, Norsett, Wanner, Table 5.2).
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                 a54 = -212.0 / 729.0;
constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                 a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
constexpr double b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0, b4 = 125.0 / 192.0,
                 b5 = -2187.0 / 6784.0, b6 = 11.0 / 84.0;
// Error coefficients b - b_hat.
constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                 e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
// PI controller (Hairer II.4 / DOPRI5): alpha = 1/5 - 0.75 beta, beta = 0.04.
constexpr double kBeta = 0.04, kAlpha = 0.2 - 0.75 * kBeta, kSafety = 0.9;
constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
}  // namespace

Dopri5::Dopri5(int n, StepControl control)
    : n_(n), ctl_(control), y_(n), y_prev_(n), k1_(n), k1_prev_(n), k2_(n), k3_(n), k4_(n),
      k5_(n), k6_(n), k7_(n), ytmp_(n), ynew_(n) {
  h_next_ = std::min(ctl_.max_step, 1e-4);
}

void Dopri5::start(const Rhs& f, const double* y0) {
  std::copy(y0, y0 + n_, y_.begin());
  f(y_.data(), k1_.data(), true);
  ++evaluations_;
  y_prev_ = y_;
  k1_prev_ = k1_;
}

void Dopri5::refresh(const Rhs& f) {
  f(y_.data(), k1_.data(), true);
  ++evaluations_;
}

bool Dopri5::try_step(const Rhs& f, double h, double& error) {
  const int n = n_;
  const double* y = y_.data();
  double* t = ytmp_.data();
  for (int i = 0; i < n; ++i) t[i] = y[i] + h * a21 * k1_[i];
  f(t, k2_.data(), false);
  for (int i = 0; i < n; ++i) t[i] = y[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
  f(t, k3_.data(), false);
  for (int i = 0; i < n; ++i) t[i] = y[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]);
  f(t, k4_.data(), false);
  for (int i = 0; i < n; ++i)
    t[i] = y[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
  f(t, k5_.data(), false);
  for (int i = 0; i < n; ++i)
    t[i] = y[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i]);
  f(t, k6_.data(), false);
  double* yn = ynew_.data();
  for (int i = 0; i < n; ++i)
    yn[i] = y[i] + h * (b1 * k1_[i] + b3 * k3_[i] + b4 * k4_[i] + b5 * k5_[i] + b6 * k6_[i]);
  f(yn, k7_.data(), true);
  evaluations_ += 6;

  // Scaled RMS error norm (Hairer eq. 4.11).
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] +
                          e7 * k7_[i]);
    const double scale = ctl_.abs_tol + ctl_.rel_tol * std::max(std::abs(y[i]), std::abs(yn[i]));
    sum += (e / scale) * (e / scale);
  }
  error = std::sqrt(sum / n);
  if (!std::isfinite(error)) {
    h_next_ = h * kMinFactor;
    return false;
  }
  if (error <= 1.0) {
    const double e = std::max(error, 1e-10);
    double factor = kSafety * std::pow(e, -kAlpha) * std::pow(err_prev_, kBeta);
    factor = std::clamp(factor, kMinFactor, kMaxFactor);
    h_next_ = std::min(h * factor, ctl_.max_step);
    err_prev_ = std::max(error, 1e-4);
    y_prev_.swap(y_);
    k1_prev_.swap(k1_);
    y_.swap(ynew_);
    k1_.swap(k7_);
    return true;
  }
  const double factor = std::max(kMinFactor, kSafety * std::pow(error, -kAlpha));
  h_next_ = h * factor;
  return false;
}

void Dopri5::interpolate(double h, double theta, double* out) const {
  const double t2 = theta * theta, t3 = t2 * theta;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + theta;
  const double h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  for (int i = 0; i < n_; ++i)
    out[i] = h00 * y_prev_[i] + h10 * h * k1_prev_[i] + h01 * y_[i] + h11 * h * k1_[i];
}

}  // namespace egress
