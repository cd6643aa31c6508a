#include "sim/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace egress {
namespace {
// Bogacki-Shampine 3(2) tableau (c = 0, 1/2, 3/4, 1; the 4th stage is FSAL) and the error
// coefficients b - b_hat, b_hat = (7/24, 1/4, 1/3, 1/8).
constexpr double bs_a21 = 1.0 / 2.0, bs_a32 = 3.0 / 4.0;
constexpr double bs_b1 = 2.0 / 9.0, bs_b2 = 1.0 / 3.0, bs_b3 = 4.0 / 9.0;
constexpr double bs_e1 = -5.0 / 72.0, bs_e2 = 1.0 / 12.0, bs_e3 = 1.0 / 9.0, bs_e4 = -1.0 / 8.0;
// Dormand-Prince 5(4) tableau (Hairer, Norsett, Wanner, Table 5.2).
constexpr double a21 = 1.0 / 5.0;
constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                 a54 = -212.0 / 729.0;
constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                 a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
constexpr double b1 = 35.0 / 384.0, b3 = 500.0 / 1113.0, b4 = 125.0 / 192.0, b5 = -2187.0 / 6784.0,
                 b6 = 11.0 / 84.0;
// Error coefficients b - b_hat.
constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                 e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
// Dense output (DOPRI5's CONTD5 coefficients, Hairer, Norsett, Wanner II.6).
constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                 d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                 d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
// PI controller (Hairer II.4 / DOPRI5): alpha = 1 / (q + 1) - 0.75 beta for an error estimate
// of order q (4 for Dormand-Prince, 2 for Bogacki-Shampine), beta = 0.04.
// Cubic Hermite on a step's ends and slopes (bs3's dense output), y0 + theta (y1 - y0) + theta u
// ((1 - 2 theta) (y1 - y0) + u h f0 + theta h f1), u = theta - 1, grouped by its weights:
// y0 + a (y1 - y0) + b f0 + c f1 with a = theta + theta u (1 - 2 theta), b = theta u^2 h,
// c = theta^2 u h.
struct HermiteWeights {
  double a, b, c;
};
HermiteWeights hermite_weights(double h, double theta) {
  const double u = theta - 1.0;
  return {theta + theta * u * (1.0 - 2.0 * theta), theta * u * u * h, theta * theta * u * h};
}
double hermite(const HermiteWeights& w, double y0, double y1, double f0, double f1) {
  return y0 + w.a * (y1 - y0) + w.b * f0 + w.c * f1;
}

constexpr double kBeta = 0.04, kSafety = 0.9;
constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
}  // namespace

ExplicitRk::ExplicitRk(int n, StepControl control)
    : n_(n),
      ctl_(control),
      y_(n),
      y_prev_(n),
      k1_(n),
      k1_prev_(n),
      k2_(n),
      k3_(n),
      k4_(n),
      k5_(n),
      k6_(n),
      k7_(n),
      ytmp_(n),
      ynew_(n),
      scale_(control.abs_scale) {
  if (!scale_.empty() && static_cast<int>(scale_.size()) != n)
    throw std::invalid_argument("ExplicitRk: abs_scale must have one entry per component");
  h_next_ = std::min(ctl_.max_step, 1e-4);
}

void ExplicitRk::start(const Rhs& f, const double* y0) {
  std::copy(y0, y0 + n_, y_.begin());
  f(y_.data(), k1_.data(), true);
  ++evaluations_;
  y_prev_ = y_;
  k1_prev_ = k1_;
}

void ExplicitRk::refresh(const Rhs& f) {
  f(y_.data(), k1_.data(), true);
  ++evaluations_;
}

void ExplicitRk::reset(const Rhs& f, const double* y) {
  std::copy(y, y + n_, y_.begin());
  refresh(f);
  y_prev_ = y_;
  k1_prev_ = k1_;
}

void ExplicitRk::set_abs_scale(const std::vector<double>& scale) {
  if (scale.size() != scale_.size())
    throw std::invalid_argument("ExplicitRk: abs_scale must have one entry per component");
  std::copy(scale.begin(), scale.end(), scale_.begin());
}

void ExplicitRk::set_max_step(double h_max) {
  ctl_.max_step = h_max;
  h_next_ = std::min(h_next_, h_max);
}

bool ExplicitRk::try_step(const Rhs& f, double h, double& error) {
  const bool bs3 = ctl_.method == RkMethod::bs3;
  if (bs3) {
    stages_bs3(f, h);
  } else {
    stages_dopri5(f, h);
  }
  // Scaled RMS error norm (Hairer eq. 4.11) of the embedded estimate in ytmp_.
  const int n = n_;
  const double* y = y_.data();
  const double* yn = ynew_.data();
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double atol = scale_.empty() ? ctl_.abs_tol : ctl_.abs_tol * scale_[i];
    const double scale = atol + ctl_.rel_tol * std::max(std::abs(y[i]), std::abs(yn[i]));
    const double e = ytmp_[i] / scale;
    sum += e * e;
  }
  error = std::sqrt(sum / n);
  return control_step(h, error, bs3 ? 2 : 4);
}

void ExplicitRk::stages_bs3(const Rhs& f, double h) {
  const int n = n_;
  const double* y = y_.data();
  double* t = ytmp_.data();
  for (int i = 0; i < n; ++i) t[i] = y[i] + h * bs_a21 * k1_[i];
  f(t, k2_.data(), false);
  for (int i = 0; i < n; ++i) t[i] = y[i] + h * bs_a32 * k2_[i];
  f(t, k3_.data(), false);
  double* yn = ynew_.data();
  for (int i = 0; i < n; ++i) yn[i] = y[i] + h * (bs_b1 * k1_[i] + bs_b2 * k2_[i] + bs_b3 * k3_[i]);
  f(yn, k7_.data(), true);
  evaluations_ += 3;
  for (int i = 0; i < n; ++i)
    t[i] = h * (bs_e1 * k1_[i] + bs_e2 * k2_[i] + bs_e3 * k3_[i] + bs_e4 * k7_[i]);
}

void ExplicitRk::stages_dopri5(const Rhs& f, double h) {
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
  for (int i = 0; i < n; ++i)
    t[i] = h * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] + e6 * k6_[i] + e7 * k7_[i]);
}

bool ExplicitRk::control_step(double h, double error, int q) {
  const double alpha = 1.0 / (q + 1) - 0.75 * kBeta;
  if (!std::isfinite(error)) {
    h_next_ = h * kMinFactor;
    return false;
  }
  if (error <= 1.0) {
    const double e = std::max(error, 1e-10);
    double factor = kSafety * std::pow(e, -alpha) * std::pow(err_prev_, kBeta);
    factor = std::clamp(factor, kMinFactor, kMaxFactor);
    h_next_ = std::min(h * factor, ctl_.max_step);
    err_prev_ = std::max(error, 1e-4);
    y_prev_.swap(y_);
    k1_prev_.swap(k1_);
    y_.swap(ynew_);
    k1_.swap(k7_);  // k1_prev_: the step's k1; k1_: its last stage (FSAL); k7_: scratch
    h_last_ = h;
    return true;
  }
  const double factor = std::max(kMinFactor, kSafety * std::pow(error, -alpha));
  h_next_ = h * factor;
  return false;
}

double ExplicitRk::interpolate_component(double h, double theta, int i) const {
  // After acceptance k1_prev_ is the step's k1, k1_ its last stage (FSAL), k2_.. its stages.
  const double y0 = y_prev_[i], y1 = y_[i];
  if (ctl_.method == RkMethod::bs3) {
    const HermiteWeights w = hermite_weights(h, theta);
    return hermite(w, y0, y1, k1_prev_[i], k1_[i]);
  }
  // y(t0 + theta h) = r1 + theta (r2 + (1 - theta) (r3 + theta (r4 + (1 - theta) r5))) with
  // r1 = y0, r2 = y1 - y0, r3 = h k1 - r2, r4 = r2 - h k7 - r3, r5 = h sum d_j k_j.
  const double r2 = y1 - y0;
  const double r3 = h * k1_prev_[i] - r2;
  const double r4 = r2 - h * k1_[i] - r3;
  const double r5 =
      h * (d1 * k1_prev_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] + d7 * k1_[i]);
  const double u = 1.0 - theta;
  return y0 + theta * (r2 + u * (r3 + theta * (r4 + u * r5)));
}

void ExplicitRk::interpolate_path(double h, const double* theta, int m, const int* idx, int n,
                                  double* out) const {
  if (ctl_.method != RkMethod::bs3) {
    for (int j = 0; j < m; ++j)
      for (int c = 0; c < n; ++c) out[j * n + c] = interpolate_component(h, theta[j], idx[c]);
    return;
  }
  // Fractions in chunks: the weights of a chunk first, then each component over it (its four
  // values loaded once; the same sums as hermite(), so the same bits).
  constexpr int kChunk = 64;
  HermiteWeights w[kChunk];
  for (int j0 = 0; j0 < m; j0 += kChunk) {
    const int len = std::min(kChunk, m - j0);
    for (int j = 0; j < len; ++j) w[j] = hermite_weights(h, theta[j0 + j]);
    for (int c = 0; c < n; ++c) {
      const int i = idx[c];
      const double y0 = y_prev_[i], y1 = y_[i], f0 = k1_prev_[i], f1 = k1_[i];
      double* o = out + j0 * n + c;
      for (int j = 0; j < len; ++j) o[j * n] = hermite(w[j], y0, y1, f0, f1);
    }
  }
}

void ExplicitRk::interpolate(double h, double theta, double* out) const {
  if (theta == 1.0) {  // exactly the step's end (the polynomial gives it only to round-off)
    std::copy(y_.begin(), y_.end(), out);
    return;
  }
  for (int i = 0; i < n_; ++i) out[i] = interpolate_component(h, theta, i);
}

}  // namespace egress
