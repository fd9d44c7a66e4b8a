// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// External-moment observer for the body-rate loop (incremental / disturbance-observer idea of
// INDI controllers for tail-sitters): the moment the airframe receives from anything but the
// motors, from the measured rotation and the moment the motors were asked for,
//   d = J dOmega/dt + Omega x (J Omega) - M_motor,
// with M_motor the mixer's achieved moment through the first-order motor lag, and every signal
// passed through the same low-pass Q(s) so the derivative and the motor moment stay in step:
//   d_hat = Q(s) [J s Omega + Omega x (J Omega) - M_motor].
// Why: the aerodynamic pitching moment of a tail-sitter changes by N m within a fraction of a
// second of pitch-up (no model of it on board); the rate loop's integrator (pole at 2.6 rad/s)
// follows it far too slowly. Subtracting d_hat from the moment demand leaves the integrator only
// the observer's error. Allocation-free; non-finite input keeps the last estimate.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross product

#include "rate_control/low_pass.hpp"

namespace apflight::rate_control {

struct MomentObserverConfig {
  double sample_rate_hz = 400.0;
  double cutoff_hz = 0.0;  // Q(s) cutoff (second-order Butterworth); 0: observer off
  Eigen::Vector3d inertia_kg_m2{0.01715066, 0.01818037, 0.01987597};  // diagonal of J
  double motor_time_constant_s = 0.076;
  Eigen::Vector3d limit_nm{3.0, 3.0, 3.0};  // |d_hat| clamp per axis
};

class MomentObserver {
 public:
  MomentObserver() { configure(MomentObserverConfig{}); }
  // False for a non-positive inertia or rate, a negative time constant or limit, or a cutoff
  // not in [0, sample_rate / 2); the previous configuration is then kept.
  bool configure(const MomentObserverConfig& config);
  void reset();
  bool enabled() const { return config_.cutoff_hz > 0.0; }

  // rate_rad_s: gyro now; motor_moment_nm: the moment the mixer delivered one period ago (the
  // command now acting on the motors). Returns the estimate (zero while off).
  const Eigen::Vector3d& update(const Eigen::Vector3d& rate_rad_s,
                                const Eigen::Vector3d& motor_moment_nm);
  const Eigen::Vector3d& estimate() const { return estimate_nm_; }
  const MomentObserverConfig& config() const { return config_; }

 private:
  MomentObserverConfig config_{};
  double motor_alpha_ = 1.0;  // per-sample step of the motor lag
  LowPassFilter rate_filter_[3];
  LowPassFilter gyro_filter_[3];                               // Omega x (J Omega)
  LowPassFilter motor_filter_[3];                              // lagged motor moment
  Eigen::Vector3d motor_moment_nm_ = Eigen::Vector3d::Zero();  // after the motor lag
  Eigen::Vector3d last_filtered_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d estimate_nm_ = Eigen::Vector3d::Zero();
  bool primed_ = false;
};

}  // namespace apflight::rate_control
