// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The range checks that configuration and input validation share. NaN fails every check (a
// comparison with NaN is false), so a NaN never passes as a valid gain, limit or noise level.
#include <Eigen/Core>
#include <cmath>

namespace apflight::validation {

// x is a finite number > 0 (a time constant, a mass, a rate).
inline bool positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

// x is a finite number >= 0 (a noise level, a gain that may be switched off).
inline bool non_negative(double x) {
  return std::isfinite(x) && x >= 0.0;
}

// Every coefficient of v is finite and >= 0 (per-axis gains and weights).
template <typename Derived>
bool non_negative(const Eigen::MatrixBase<Derived>& v) {
  return v.allFinite() && (v.array() >= 0.0).all();
}

}  // namespace apflight::validation
