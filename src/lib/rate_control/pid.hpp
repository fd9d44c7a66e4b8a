// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One PID channel shared by the body-rate and thrust-axis loops:
//   u = kp e + I - kd d(y)/dt,   e = r - y,   I += ki e dt  (clamped to +-integrator_limit)
// The derivative acts on the measurement y only (a setpoint step causes no derivative kick) and
// is low-passed.
// Conditional integration for anti-windup: the integrator does not move in the direction the
// downstream actuator reports as saturated.
#include <algorithm>
#include <cmath>

#include "rate_control/low_pass.hpp"

namespace apflight::rate_control {

struct PidGains {
  double kp = 0.0;
  double ki = 0.0;  // per second
  double kd = 0.0;  // seconds
  double integrator_limit = 0.0;
};

class PidChannel {
 public:
  void configure(const PidGains& gains, double sample_hz, double derivative_cutoff_hz,
                 int derivative_filter_order) {
    gains_ = gains;
    dt_s_ = 1.0 / sample_hz;
    derivative_filter_.configure(derivative_cutoff_hz, sample_hz, derivative_filter_order);
    reset();
  }

  void reset(double integrator = 0.0) {
    integrator_ = std::isfinite(integrator)
                      ? std::clamp(integrator, -gains_.integrator_limit, gains_.integrator_limit)
                      : 0.0;
    have_previous_ = false;
    derivative_filter_.reset(0.0);
  }

  // Inputs must be finite (the callers sanitise). saturated_up / saturated_down: the actuator
  // could not deliver more / less than it was asked for on the last cycle.
  double update(double setpoint, double measurement, bool saturated_up, bool saturated_down) {
    const double error = setpoint - measurement;
    const double raw_rate = have_previous_ ? (measurement - previous_) / dt_s_ : 0.0;
    previous_ = measurement;
    have_previous_ = true;
    const double measurement_rate = derivative_filter_.apply(raw_rate);
    const bool freeze = (saturated_up && error > 0.0) || (saturated_down && error < 0.0);
    if (!freeze) {
      integrator_ = std::clamp(integrator_ + gains_.ki * error * dt_s_, -gains_.integrator_limit,
                               gains_.integrator_limit);
    }
    return gains_.kp * error + integrator_ - gains_.kd * measurement_rate;
  }

  double integrator() const { return integrator_; }

 private:
  PidGains gains_{};
  double dt_s_ = 1.0 / 400.0;
  LowPassFilter derivative_filter_{};
  double integrator_ = 0.0;
  double previous_ = 0.0;
  bool have_previous_ = false;
};

}  // namespace apflight::rate_control
