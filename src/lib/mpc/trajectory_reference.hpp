// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The MPC's per-stage reference from the planned flat output: position and velocity of the
// trajectory, and the lateral axis y_b of the coordinated-flight attitude the flatness map gives
// for its velocity, acceleration and jerk (paper, Sec. IV). One definition for the flight
// module and the benchmarks.
#include <Eigen/Core>

#include "flatness/flatness.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::mpc {

struct StageReference {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();       // zero after the end
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();  // of the flat output
  Eigen::Vector3d yb = Eigen::Vector3d::UnitY();                // valid only if yb_valid
  double alpha_rad = 0.0;  // flatness angle of attack (air-relative)
  bool yb_valid = false;   // false where the flatness map has no finite attitude
};

// Reference at trajectory time t_s (clamped into [0, total duration]; past the end the
// vehicle is to stop at the final point). wind_ned_mps: the (constant) wind the attitude is to
// be coordinated with: the flatness map takes the air velocity v - w (with the same
// acceleration and jerk); position and velocity stay those of the ground track.
StageReference sample_stage_reference(
    const trajectory::PolyTrajectory& traj, double t_s, const flatness::FlatnessConfig& flat_cfg,
    const Eigen::Vector3d& wind_ned_mps = Eigen::Vector3d::Zero());

}  // namespace apflight::mpc
