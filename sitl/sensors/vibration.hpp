// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Airframe vibration on the accelerometer (a loose motor mount, a damaged propeller): three
// incommensurate tones, one per axis, below the 200 Hz Nyquist frequency of a 400 Hz IMU so
// the samples see them as they are. Deterministic in time.
#include <Eigen/Core>

#include <cmath>
#include <numbers>

namespace apflight::sitl::sensors {

inline Eigen::Vector3d vibration_mps2(double t_s, double peak_mps2) {
  constexpr double kToneHz[3] = {83.0, 117.0, 151.0};
  constexpr double kPhaseRad[3] = {0.0, 1.3, 2.6};
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v(i) = peak_mps2 * std::sin(2.0 * std::numbers::pi * kToneHz[i] * t_s + kPhaseRad[i]);
  }
  return v;
}

}  // namespace apflight::sitl::sensors
