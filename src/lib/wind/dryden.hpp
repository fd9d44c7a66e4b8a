// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Dryden turbulence shaping filters (MIL-F-8785C), exactly discretised.
//
// With Taylor's frozen-turbulence hypothesis the spectra become time filters driven by white
// noise, time constant tau = L / V (L: length scale, V: airspeed):
//   longitudinal  H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + tau_u s)
//   lateral/vert. H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) tau_v s) / (1 + tau_v s)^2
// Both are realised in state coordinates scaled to unit stationary covariance, so that the
// exact zero-order discretisation over a step depends on r = V dt / L only:
//   first order:  x+ = e^-r x + sqrt(1 - e^-2r) n,                 u = sigma_u x
//   second order: x+ = e^-r [[1+r, r], [-r, 1-r]] x + chol(Q) n,   v = sigma_v (x1 + sqrt3 x2) / 2
//                 Q = I - Phi Phi^T (stationary covariance I),
// whose output autocorrelations are the Dryden ones, sigma^2 e^-xi/L and
// sigma^2 (1 - xi / (2L)) e^-xi/L at separation xi = V t, for every step size. Changing
// sigma, L or V between steps keeps the state's unit covariance: no transients.
#include <array>

namespace apflight::wind {

// Discrete transition of one step for r = V dt / L >= 0.
struct DrydenStep1 {
  double phi = 1.0;         // e^-r
  double noise_gain = 0.0;  // sqrt(1 - e^-2r)
};
struct DrydenStep2 {
  std::array<double, 4> phi{1.0, 0.0, 0.0, 1.0};  // row-major
  // Lower-triangular Cholesky factor of Q, row-major [l11, 0, l21, l22].
  std::array<double, 4> noise_gain{0.0, 0.0, 0.0, 0.0};
};

DrydenStep1 dryden_step_first_order(double r);
DrydenStep2 dryden_step_second_order(double r);

}  // namespace apflight::wind
