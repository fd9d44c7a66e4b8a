// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The thrust model of the paper (eq. thrust-model), [F_x; M_x; M_y; M_z] = A f, f the four
// thrusts, with one correction: the paper prints the M_x (propeller drag torque) row as
// c_M [1, 1, -1, -1], which is -c_M / d_y times the M_z row, so that matrix is singular (no
// moment about the thrust axis independent of M_z). On a quadrotor the diagonal motor pairs
// (1, 4) and (2, 3) spin the same way, so the drag-torque signs are [+1, -1, -1, +1]: the
// same layout as the mixer (mixer/mixer.hpp) and the MPC model (mpc/tailsitter_model.hpp).
#include <Eigen/Core>

#include "plant/plant_params.hpp"

namespace apflight::sitl {

// Sign of each motor's propeller drag torque about +x_B.
inline Eigen::Vector4d drag_torque_signs() {
  return Eigen::Vector4d(1.0, -1.0, -1.0, 1.0);
}

inline Eigen::Matrix4d thrust_mixing_matrix(const MotorGeometry& g) {
  const double cm = g.torque_coefficient_m;
  const double dz = g.arm_z_m;
  const double dy = g.arm_y_m;
  const Eigen::Vector4d s = drag_torque_signs();
  Eigen::Matrix4d a;
  a << 1.0, 1.0, 1.0, 1.0,                         //
      cm * s[0], cm * s[1], cm * s[2], cm * s[3],  //
      dz, -dz, dz, -dz,                            //
      -dy, -dy, dy, dy;
  return a;
}

// Spin direction of each rotor about +x_B (+1 or -1), opposite to its drag-torque sign on the body.
inline Eigen::Vector4d rotor_spin_directions() {
  return -drag_torque_signs();
}

}  // namespace apflight::sitl
