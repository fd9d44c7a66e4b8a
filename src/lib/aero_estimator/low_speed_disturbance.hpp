// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Low-speed disturbance estimate for the MPC's prediction model (not in the paper).
//
// The model's aerodynamics is c_z V^2 z_b with V the ground speed (it knows no wind), so in
// hover or hold in a steady wind it cannot carry the wind's force on the wing: the MPC then
// holds downwind of its point. This estimate is the part of the measured specific force that
// the model does not explain, the lateral component and the normal one beyond c_z V^2 (the
// thrust-axis component is the low-level loop's: it tracks the specific force along x_b),
// rotated to world NED, low-passed, and weighted by the ground speed: in full up to
// full_speed_mps, faded linearly to zero at zero_speed_mps, so that in fast flight the model
// is the paper's. The result is bounded in magnitude.
//
// Flight-path safe: no heap, no exceptions; a non-finite input leaves the filter unchanged.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace apflight::aero_estimator {

struct LowSpeedDisturbanceParams {
  double sample_period_s = 0.02;  // update() call period (the MPC's)
  double time_constant_s = 0.5;   // first-order low-pass
  double gain = 1.0;              // share given to the model, [0, 1]; 0 = off
  double full_speed_mps = 3.0;
  double zero_speed_mps = 6.0;  // > full_speed_mps
  double max_accel_mps2 = 4.0;
};

bool valid(const LowSpeedDisturbanceParams& p);

class LowSpeedDisturbance {
 public:
  // Invalid parameters: the estimate is always zero (params_valid() says so).
  explicit LowSpeedDisturbance(const LowSpeedDisturbanceParams& params = {});
  bool params_valid() const { return params_ok_; }

  // specific_force_b_mps2: accelerometer (bias-corrected, low-passed) in body axes;
  // attitude: body -> NED; velocity_ned_mps: ground velocity; cz_per_m: the model's c_z.
  // Returns the acceleration d [m/s^2, NED] for a_p = a_T x_b + c_z V^2 z_b + d.
  Eigen::Vector3d update(const Eigen::Vector3d& specific_force_b_mps2,
                         const Eigen::Quaterniond& attitude,
                         const Eigen::Vector3d& velocity_ned_mps, double cz_per_m);

  // The low-passed unexplained acceleration (NED) before the speed weighting and the bound.
  const Eigen::Vector3d& filtered_mps2() const { return filtered_; }
  void reset() { filtered_.setZero(); }

 private:
  LowSpeedDisturbanceParams p_;
  bool params_ok_ = false;
  Eigen::Vector3d filtered_ = Eigen::Vector3d::Zero();
};

}  // namespace apflight::aero_estimator
