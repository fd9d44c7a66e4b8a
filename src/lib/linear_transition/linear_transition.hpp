// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The conventional tail-sitter transition of the paper's fast-transition comparison (Lyu et al.,
// 2018): the pitch angle of the thrust axis follows linear ramps, hover (90 deg) -> level pitch
// over the forward transition and back over the backward transition, with the heading along the
// path and the wings level, while the thrust holds the altitude (PID). No lateral position
// control and no speed control: the speed follows from the pitch.
//   theta_ref(t): 90 deg before t_f0, linear to theta_level at t_f1, theta_level until t_b0,
//                 linear to 90 deg at t_b1, 90 deg after.
//   a_T = clamp((g - a_down,des) / max(sin theta, sin_min)),  a_down,des = PID on the height,
//   and theta_ref is trimmed by the height error (k_h, clamped): too high -> pitch up.
// Flight-path safe: fixed-size Eigen, no heap, no exceptions.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "constants/constants.hpp"

namespace apflight::linear_transition {

struct LinearTransitionParams {
  double level_pitch_rad = 15.0 * M_PI / 180.0;  // the paper's nominal level-flight pitch
  double kp_per_s2 = 3.0, kd_per_s = 3.0, ki_per_s3 = 1.0;  // altitude PID
  double integral_limit_mps2 = 6.0;
  double sin_pitch_min = 0.25;               // below: thrust is not raised further for height
  double pitch_per_height_rad_per_m = 0.15;  // pitch trim per m of height error (too high: up)
  double pitch_trim_max_rad = 20.0 * M_PI / 180.0;
  Eigen::Vector3d k_att_per_s = Eigen::Vector3d(2.0, 6.0, 6.0);
  Eigen::Vector3d rate_max_radps = Eigen::Vector3d(1.5, 3.5, 1.5);
  double thrust_acc_max_mps2 = 24.0;
  double gravity_mps2 = kGravity_mps2;
};

bool valid(const LinearTransitionParams& p);

// Ramp times along the mission [s] and the heading of the path (rad from north).
struct TransitionSchedule {
  double forward_start_s = 0.0, forward_end_s = 2.0;
  double backward_start_s = 10.0, backward_end_s = 12.0;
  double heading_rad = 0.0;
};

// theta_ref(t) [rad].
double pitch_reference(const TransitionSchedule& s, const LinearTransitionParams& p, double t_s);

// Body attitude with the thrust axis at pitch theta above the horizon towards heading psi,
// wings level (y_b horizontal).
Eigen::Matrix3d attitude_of(double pitch_rad, double heading_rad);

struct LinearTransitionOutput {
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  double thrust_acc_mps2 = 0.0;
  double pitch_ref_rad = M_PI / 2;
  bool valid = false;
};

class LinearTransition {
 public:
  explicit LinearTransition(const LinearTransitionParams& p) : p_(p) {}
  void reset() { integral_ = 0.0; }

  // t_s: mission time; height reference as NED down position [m] and its rate [m/s].
  LinearTransitionOutput update(const TransitionSchedule& s, double t_s,
                                const Eigen::Vector3d& position_m,
                                const Eigen::Vector3d& velocity_mps,
                                const Eigen::Quaterniond& attitude, double ref_down_m,
                                double ref_down_rate_mps, double dt_s);

 private:
  LinearTransitionParams p_;
  double integral_ = 0.0;  // int(e_down) [m s]
};

}  // namespace apflight::linear_transition
