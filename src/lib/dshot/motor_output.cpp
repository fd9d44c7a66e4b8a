// SPDX-License-Identifier: BSD-3-Clause
#include "dshot/motor_output.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dshot/dshot_frame.hpp"

namespace apflight::dshot {

bool MotorOutput::configure(const MotorOutputConfig& c) {
  if (!std::isfinite(c.curve.max_thrust_n) || c.curve.max_thrust_n <= 0.0) return false;
  if (!(c.curve.quadratic_k >= 0.0 && c.curve.quadratic_k <= 1.0)) return false;
  if (!(c.idle_throttle >= 0.0 && c.idle_throttle <= 0.3)) return false;
  config_ = c;
  nonfinite_count_ = 0;
  out_of_range_count_ = 0;
  return true;
}

MotorOutputReport MotorOutput::update(const std::array<double, kNumMotors>& thrust_n, bool armed) {
  MotorOutputReport r;
  r.armed = armed;
  const double max_thrust = config_.curve.max_thrust_n;
  // A demand at the limit that arrives as float32 (motor_thrust) rounds by up to half a float
  // ulp either way, as the mixer's own arithmetic does: neither is an error.
  const double tol = static_cast<double>(std::numeric_limits<float>::epsilon()) * max_thrust;
  for (int i = 0; i < kNumMotors; ++i) {
    const double f = thrust_n[i];
    double throttle = 0.0;
    if (!std::isfinite(f)) {
      ++nonfinite_count_;
      r.sanitised[i] = true;
      throttle = config_.idle_throttle;
    } else {
      if (f < -tol || f > max_thrust + tol) {
        ++out_of_range_count_;
        r.sanitised[i] = true;
      }
      throttle = config_.curve.throttle_from_thrust(std::clamp(f, 0.0, max_thrust));
    }
    throttle = std::clamp(throttle, config_.idle_throttle, 1.0);
    if (armed) {
      r.values[i] = throttle_to_value(throttle);
      r.throttle[i] = value_to_throttle(r.values[i]);
    } else {
      r.values[i] = kValueStop;
      r.throttle[i] = 0.0;
    }
    r.frames[i] = encode_frame(r.values[i], config_.request_telemetry);
  }
  r.nonfinite_count = nonfinite_count_;
  r.out_of_range_count = out_of_range_count_;
  return r;
}

}  // namespace apflight::dshot
