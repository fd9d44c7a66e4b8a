// SPDX-License-Identifier: BSD-3-Clause
#include "wind/dryden.hpp"

#include <cmath>

namespace apflight::wind {

namespace {
// Below this r, Q = I - Phi Phi^T loses its leading digits to cancellation (q11 ~ 4/3 r^3):
// use the series of Q = 4 int_0^r e^-2s [s^2, s(1-s); s(1-s), (1-s)^2] ds instead.
constexpr double kSeriesBelowR = 0.25;
constexpr int kMaxSeriesTerms = 24;  // (2r)^n / n! < 1e-25 for r < 0.25, n = 24

struct Moments {
  double i0, i1, i2;  // int_0^r s^k e^-2s ds, k = 0, 1, 2
};

Moments moments(double r) {
  if (r >= kSeriesBelowR) {
    const double e = std::exp(-2.0 * r);
    return {0.5 * (-std::expm1(-2.0 * r)), 0.25 * (1.0 - e * (1.0 + 2.0 * r)),
            0.25 * (1.0 - e * (1.0 + 2.0 * r + 2.0 * r * r))};
  }
  // e^-2s = sum_n (-2)^n s^n / n!  =>  I_k = sum_n (-2)^n / n! r^(n+k+1) / (n+k+1).
  Moments m{0.0, 0.0, 0.0};
  double term = r;  // (-2)^n r^(n+1) / n!
  for (int n = 0; n < kMaxSeriesTerms; ++n) {
    m.i0 += term / (n + 1);
    m.i1 += term * r / (n + 2);
    m.i2 += term * r * r / (n + 3);
    term *= -2.0 * r / (n + 1);
    if (std::abs(term) < 1e-18 * r) break;  // alternating, decreasing: error below the term
  }
  return m;
}
}  // namespace

DrydenStep1 dryden_step_first_order(double r) {
  DrydenStep1 step;
  if (!(r > 0.0)) return step;  // r = 0 or NaN: frozen
  step.phi = std::exp(-r);
  step.noise_gain = std::sqrt(-std::expm1(-2.0 * r));
  return step;
}

DrydenStep2 dryden_step_second_order(double r) {
  DrydenStep2 step;
  if (!(r > 0.0)) return step;
  const double e = std::exp(-r);
  step.phi = {e * (1.0 + r), e * r, -e * r, e * (1.0 - r)};
  const Moments m = moments(r);
  const double q11 = 4.0 * m.i2;
  const double q12 = 4.0 * (m.i1 - m.i2);
  const double q22 = 4.0 * (m.i0 - 2.0 * m.i1 + m.i2);
  if (!(q11 > 0.0)) return step;
  const double l11 = std::sqrt(q11);
  const double l21 = q12 / l11;
  const double l22_sq = q22 - l21 * l21;
  step.noise_gain = {l11, 0.0, l21, l22_sq > 0.0 ? std::sqrt(l22_sq) : 0.0};
  return step;
}

}  // namespace apflight::wind
