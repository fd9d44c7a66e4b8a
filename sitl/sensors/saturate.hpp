// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Per-axis saturation of a sensor reading; a non-finite axis reads 0 and counts as clipped.
#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace apflight::sitl::sensors {

inline Eigen::Vector3d saturate(const Eigen::Vector3d& x, double range, bool* clipped) {
  Eigen::Vector3d out;
  *clipped = false;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(x(i))) {
      out(i) = 0.0;
      *clipped = true;
    } else {
      out(i) = std::clamp(x(i), -range, range);
      *clipped = *clipped || std::abs(x(i)) >= range;
    }
  }
  return out;
}

}  // namespace apflight::sitl::sensors
