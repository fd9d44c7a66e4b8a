// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Second-order Butterworth low-pass, discretised by the bilinear transform with frequency
// prewarping (the digital filter has exactly -3 dB at the cutoff), in transposed direct form II.
#include <cmath>

namespace apflight::aero_estimator {

class ButterworthLowpass2 {
 public:
  // Valid for 0 < cutoff_hz < sample_rate_hz / 2. Returns false otherwise and leaves the filter a
  // pass-through (output = input), so a bad parameter never produces NaN or an unstable filter.
  bool configure(double sample_rate_hz, double cutoff_hz) {
    b0_ = 1.0;
    b1_ = b2_ = a1_ = a2_ = 0.0;
    z1_ = z2_ = 0.0;
    if (!(std::isfinite(sample_rate_hz) && std::isfinite(cutoff_hz) && sample_rate_hz > 0.0 &&
          cutoff_hz > 0.0 && cutoff_hz < 0.5 * sample_rate_hz)) {
      return false;
    }
    // analog prototype s^2 + sqrt(2) s + 1 at the prewarped cutoff: K = tan(pi fc / fs)
    const double k = std::tan(M_PI * cutoff_hz / sample_rate_hz);
    const double k2 = k * k;
    const double norm = 1.0 / (1.0 + M_SQRT2 * k + k2);
    b0_ = k2 * norm;
    b1_ = 2.0 * b0_;
    b2_ = b0_;
    a1_ = 2.0 * (k2 - 1.0) * norm;
    a2_ = (1.0 - M_SQRT2 * k + k2) * norm;
    return true;
  }

  // Filter one sample. The caller rejects non-finite samples (the state would be poisoned).
  double apply(double x) {
    const double y = b0_ * x + z1_;
    z1_ = b1_ * x - a1_ * y + z2_;
    z2_ = b2_ * x - a2_ * y;
    return y;
  }

  // Steady state at `value` (no start-up transient).
  void reset(double value) {
    const double y = value;
    z2_ = (b2_ - a2_) * y;
    z1_ = (b1_ - a1_) * y + z2_;
  }

  // |H(exp(j 2 pi f / fs))|, for tests and tuning.
  double gain(double frequency_hz, double sample_rate_hz) const {
    const double w = 2.0 * M_PI * frequency_hz / sample_rate_hz;
    // H = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
    const double nr = b0_ + b1_ * std::cos(w) + b2_ * std::cos(2 * w);
    const double ni = -b1_ * std::sin(w) - b2_ * std::sin(2 * w);
    const double dr = 1.0 + a1_ * std::cos(w) + a2_ * std::cos(2 * w);
    const double di = -a1_ * std::sin(w) - a2_ * std::sin(2 * w);
    return std::sqrt((nr * nr + ni * ni) / (dr * dr + di * di));
  }

 private:
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double z1_ = 0.0, z2_ = 0.0;
};

}  // namespace apflight::aero_estimator
