// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Seeded standard-normal source on std::mt19937_64. The normal deviates are drawn with the
// Marsaglia polar method on the raw 64-bit engine output, so the sequence is the same for a
// seed on every standard library (std::normal_distribution's algorithm is unspecified).
#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <random>

namespace apflight::sitl::sensors {

class GaussianRng {
 public:
  explicit GaussianRng(std::uint64_t seed) : engine_(seed) {}

  // Standard normal deviate.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    spare_ = v * scale;
    has_spare_ = true;
    return u * scale;
  }

  double normal(double sigma) { return sigma == 0.0 ? 0.0 : sigma * normal(); }

  Eigen::Vector3d normal3(double sigma) {
    if (sigma == 0.0) return Eigen::Vector3d::Zero();
    const double x = normal(), y = normal(), z = normal();
    return sigma * Eigen::Vector3d(x, y, z);
  }

 private:
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace apflight::sitl::sensors
