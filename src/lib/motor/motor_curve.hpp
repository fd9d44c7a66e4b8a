// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Static thrust curve of one motor + propeller: thrust as a function of normalised throttle.
//   thrust_n = max_thrust_n * (k * t^2 + (1 - k) * t),  t in [0, 1], k in [0, 1]
// k = 1 is the ideal quadratic propeller law in throttle ~ rpm; real ESCs sit around 0.6-0.8.
// The plant uses it as the truth; the firmware inverts it (its own parameters) to command thrust.
#include <algorithm>
#include <cmath>

namespace apflight::motor {

struct MotorCurve {
  double max_thrust_n = 12.0;  // thrust at full throttle
  double quadratic_k = 0.7;    // share of the quadratic term, [0, 1]

  double thrust_from_throttle(double throttle_0_1) const {
    const double t = std::isfinite(throttle_0_1) ? std::clamp(throttle_0_1, 0.0, 1.0) : 0.0;
    return max_thrust_n * (quadratic_k * t * t + (1.0 - quadratic_k) * t);
  }

  // Inverse of thrust_from_throttle, clamped to [0, 1]; non-finite input gives 0.
  double throttle_from_thrust(double thrust_n) const {
    if (!std::isfinite(thrust_n) || thrust_n <= 0.0 || max_thrust_n <= 0.0) return 0.0;
    const double f = std::min(thrust_n / max_thrust_n, 1.0);
    const double k = quadratic_k;
    if (k < 1e-9) return f;
    // k t^2 + (1-k) t - f = 0, positive root, written to avoid cancellation.
    const double lin = 1.0 - k;
    const double t = 2.0 * f / (lin + std::sqrt(lin * lin + 4.0 * k * f));
    return std::clamp(t, 0.0, 1.0);
  }
};

}  // namespace apflight::motor
