// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Discrete low-pass filters for the 400 Hz loop: first order (exact discretisation of
// 1/(tau s + 1)) or second-order Butterworth (bilinear transform with pre-warping, so the -3 dB
// point is exactly at the cutoff). Unity DC gain. A non-finite sample is ignored (the filter
// holds its output) so one bad sensor value cannot poison the state; an order of 0, or a cutoff
// that is not below the Nyquist frequency, makes the filter a pass-through.
#include <cmath>
#include <numbers>

namespace apflight::rate_control {

class LowPassFilter {
 public:
  // order: 0 (pass-through), 1 or 2. Returns false (and becomes a pass-through) if the cutoff
  // is not in (0, sample_hz / 2) or the order is not 0, 1, 2.
  bool configure(double cutoff_hz, double sample_hz, int order) {
    order_ = 0;
    if (order == 0) return true;
    if (!(sample_hz > 0.0) || !(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_hz) ||
        (order != 1 && order != 2) || !std::isfinite(sample_hz)) {
      return false;
    }
    order_ = order;
    if (order == 1) {
      alpha_ = 1.0 - std::exp(-2.0 * std::numbers::pi * cutoff_hz / sample_hz);
    } else {
      const double k = std::tan(std::numbers::pi * cutoff_hz / sample_hz);
      const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
      b0_ = k * k * norm;
      b1_ = 2.0 * b0_;
      b2_ = b0_;
      a1_ = 2.0 * (k * k - 1.0) * norm;
      a2_ = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
    }
    return true;
  }

  // Sets the state to the steady state for a constant input x.
  void reset(double x) {
    if (!std::isfinite(x)) x = 0.0;
    y_ = x;
    z1_ = (b1_ - a1_ + b2_ - a2_) * x;
    z2_ = (b2_ - a2_) * x;
  }

  double apply(double x) {
    if (!std::isfinite(x)) return y_;
    if (order_ == 0) {
      y_ = x;
    } else if (order_ == 1) {
      y_ += alpha_ * (x - y_);
    } else {
      // direct form II transposed
      const double y = b0_ * x + z1_;
      z1_ = b1_ * x - a1_ * y + z2_;
      z2_ = b2_ * x - a2_ * y;
      y_ = y;
    }
    if (!std::isfinite(y_)) reset(x);  // cannot happen for finite x and a stable filter
    return y_;
  }

  double output() const { return y_; }
  int order() const { return order_; }

 private:
  int order_ = 0;
  double alpha_ = 1.0;
  double b0_ = 1.0, b1_ = 0.0, b2_ = 0.0, a1_ = 0.0, a2_ = 0.0;
  double y_ = 0.0, z1_ = 0.0, z2_ = 0.0;
};

}  // namespace apflight::rate_control
