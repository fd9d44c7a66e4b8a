// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Thrust-axis loop: tracks the MPC's specific-force command along x_b (a_T, paper eq.
// nmpc-ap-simple-modeling; the accelerometer measures a_p,x = (f_T + f_a,x) / m):
//   T = m (a_sp + PID(a_sp - LPF(accel_x)))        (N, collective demand to the mixer)
// The unmodelled axial aerodynamic force (c_x V^2, paper Sec. II) enters as a matched,
// slowly varying disturbance on accel_x; the integrator removes it in steady state.
// Default tuning: PI around the first-order motor (tau = 0.076 s, pole 13 rad/s) and the
// accelerometer filter (2nd order, 15 Hz). kp = 0.5, ki = 6 1/s: the loop crosses over near
// 6 rad/s, below the motor pole, so the loop is well damped; a disturbance step is ~90 % removed
// within 0.5 s (tested with the motor model).
#include "constants/constants.hpp"
#include "mixer/mixer.hpp"
#include "rate_control/low_pass.hpp"
#include "rate_control/pid.hpp"

namespace apflight::rate_control {

struct ThrustControlConfig {
  double sample_rate_hz = 400.0;
  double mass_kg = 2.0;
  double kp = 0.5;                     // (m/s^2) per (m/s^2)
  double ki_per_s = 6.0;               // (m/s^2) per (m/s)
  double kd_s = 0.0;                   // on the filtered measurement
  double integrator_limit_mps2 = 6.0;  // largest disturbance it may absorb
  double accel_cutoff_hz = 15.0;       // accelerometer (vibration) filter
  int accel_filter_order = 2;
  double derivative_cutoff_hz = 20.0;
  double min_thrust_n = 0.0;  // collective clamp
  double max_thrust_n = 48.0;
  double default_thrust_accel_mps2 = kGravity_mps2;  // used until the first finite command
  double max_specific_force_mps2 = 160.0;  // accelerometer range (16 g): beyond is a bad sample
};

struct ThrustControlInput {
  double thrust_accel_sp_mps2 = kGravity_mps2;  // a_T command (specific force along x_b)
  double specific_force_x_mps2 = 0.0;           // accelerometer x, frame B
  mixer::SaturationFlags saturation{};          // previous mixer call (axis kThrust)
};

struct ThrustControlOutput {
  double thrust_n = 0.0;
  double filtered_specific_force_x_mps2 = 0.0;
  bool input_invalid = false;
};

class ThrustController {
 public:
  ThrustController() { configure(ThrustControlConfig{}); }
  bool configure(const ThrustControlConfig& config);
  // Starts the filter at the given specific force (e.g. +g at rest, nose up) and empties the
  // integrator.
  void reset(double specific_force_x_mps2);

  // A non-finite command is replaced by the last finite one, and commands are clamped to the
  // achievable [min, max] thrust / m. A non-finite or out-of-range accelerometer sample holds
  // the filter and the integrator (feed-forward plus the held integrator).
  ThrustControlOutput update(const ThrustControlInput& input);

  double integrator() const { return pid_.integrator(); }
  const ThrustControlConfig& config() const { return config_; }

 private:
  ThrustControlConfig config_{};
  PidChannel pid_{};
  LowPassFilter accel_filter_{};
  double last_command_mps2_ = kGravity_mps2;
  bool clamped_high_ = false;  // own output clamp hit last cycle (anti-windup)
  bool clamped_low_ = false;
};

}  // namespace apflight::rate_control
