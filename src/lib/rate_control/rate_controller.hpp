// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Body-rate loop (the 400 Hz inner loop under the MPC, paper Sec. II "low-level controller"):
//   alpha_sp = LPF( PID(Omega_sp - Omega) + alpha_ff )           (rad/s^2, per body axis)
//   M        = J alpha_sp + Omega x (J Omega) - d_hat             (N m, frame B)
// with d_hat the external-moment estimate (moment_observer.hpp; zero when it is off).
// The gyroscopic term makes the loop see the decoupled plant d(Omega)/dt = alpha. Gains are
// therefore in acceleration units and independent of the inertia. Anti-windup: per axis, the
// integrator freezes in the direction the mixer reports as saturated (SaturationFlags of the
// previous cycle, axes kMomentX/Y/Z).
//
// Default tuning (per axis, identical because the gains act on angular acceleration): the
// plant is 1/s behind a first-order motor (tau = 0.076 s). With kp = 45 1/s, kd = 1.8 and
// ki = 100 1/s^2 the characteristic polynomial tau s^3 + (1 + kd) s^2 + kp s + ki (filters
// neglected) has a pair at 22 rad/s, damping 0.76, and the integral pole at 2.6 rad/s, with
// which a constant disturbance torque is removed. That slow pole leaves a long tail on a
// setpoint step; a lead-lag setpoint prefilter F(s) = b (s + p) / (s + ki/kp) (unity DC gain)
// cancels it (p: that pole, from the model below; b = ki / (kp p)). Unlike a setpoint weight in
// the P term, the prefilter does not load the integrator at a constant rate.
// Simulated with the filters and the motor: 0.5 rad/s step, 1-2 % overshoot, 2 % band in 0.15 s.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross product

#include "mixer/mixer.hpp"
#include "rate_control/low_pass.hpp"
#include "rate_control/pid.hpp"

namespace apflight::rate_control {

struct RateControlConfig {
  double sample_rate_hz = 400.0;
  Eigen::Vector3d kp_per_s{45.0, 45.0, 45.0};      // (rad/s^2) per (rad/s)
  Eigen::Vector3d ki_per_s2{100.0, 100.0, 100.0};  // (rad/s^2) per (rad)
  Eigen::Vector3d kd{1.8, 1.8, 1.8};               // (rad/s^2) per (rad/s^2), dimensionless
  Eigen::Vector3d integrator_limit_rad_s2{15.0, 15.0, 15.0};   // 0.27 N m about y_b
  Eigen::Vector3d max_angular_accel_rad_s2{80.0, 80.0, 80.0};  // clamp of alpha_sp
  double derivative_cutoff_hz = 40.0;
  int derivative_filter_order = 1;
  double output_cutoff_hz = 60.0;
  int output_filter_order = 2;                                        // 0 (off), 1 or 2
  Eigen::Vector3d inertia_kg_m2{0.01715066, 0.01818037, 0.01987597};  // diagonal of J
  bool gyroscopic_feedforward = true;
  // Setpoint prefilter cancelling the slow integral pole of the closed loop (model: 1/s plant
  // behind a first-order motor of this time constant). Off: the raw setpoint.
  bool cancel_integral_tail = true;
  double motor_time_constant_s = 0.076;
};

// Prefilter gain b for one axis: the slow real root -p of tau s^3 + (1 + kd) s^2 + kp s + ki
// (the closed-loop characteristic polynomial without filters) gives b = ki / (kp p), so that the
// prefilter zero lands on that pole. 1 (no prefilter) when there is no such root or ki = 0.
double integral_tail_prefilter_gain(double kp, double ki, double kd, double motor_tau_s);

struct RateControlInput {
  Eigen::Vector3d rate_sp_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  // gyro, frame B
  Eigen::Vector3d angular_accel_ff_rad_s2 = Eigen::Vector3d::Zero();
  // Estimated moment on the airframe from anything but the motors (MomentObserver), N m;
  // subtracted from the demand. Non-finite components count as 0.
  Eigen::Vector3d external_moment_nm = Eigen::Vector3d::Zero();
  mixer::SaturationFlags saturation{};  // from the previous mixer call
};

struct RateControlOutput {
  Eigen::Vector3d moment_nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_accel_sp_rad_s2 = Eigen::Vector3d::Zero();
  bool input_invalid = false;  // a setpoint or gyro value was NaN/inf this cycle
  bool reset = false;          // the internal state was non-finite and has been reset
};

class RateController {
 public:
  RateController() { configure(RateControlConfig{}); }
  // Set-up. False for a non-finite or negative gain/limit, a non-positive inertia, or a bad
  // filter; the previous configuration is then kept.
  bool configure(const RateControlConfig& config);
  void reset();

  // NaN/inf handling: a bad setpoint component is replaced by 0 (stop rotating about that axis),
  // a bad gyro component by the last good value of that axis; a bad feed-forward by 0.
  RateControlOutput update(const RateControlInput& input);

  Eigen::Vector3d integrator() const;
  const RateControlConfig& config() const { return config_; }

 private:
  RateControlConfig config_{};
  PidChannel pid_[3];
  LowPassFilter output_filter_[3];
  LowPassFilter setpoint_lag_[3];  // the 1/(s + ki/kp) part of the prefilter
  double prefilter_gain_[3] = {1.0, 1.0, 1.0};
  bool prefilter_primed_ = false;
  Eigen::Vector3d last_good_rate_ = Eigen::Vector3d::Zero();
};

}  // namespace apflight::rate_control
