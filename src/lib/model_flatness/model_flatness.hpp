// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The coordinated-flight flatness map with the angle of attack solved numerically from a full
// aerodynamic model (paper eq. alpha-cal-body-frame-z, the prior-based baselines' subroutine):
//   a_p,sz cos(alpha) + a_p,sx sin(alpha) = f_a,z(alpha, V) / m,
// with f_a evaluated at v_B = V (cos alpha, 0, sin alpha) (wind-free, coordinated). The stability
// frame and its regularisation at low speed come from flatness::forward (the phi-theory map);
// only alpha, the attitude and the thrust acceleration are replaced.
//
// Flight-path safe: fixed-size types, no heap, no exceptions (AeroModel::wrench is
// allocation-free).
#include <Eigen/Core>
#include <cmath>

#include "aero/aero_model.hpp"
#include "flatness/flatness.hpp"

namespace apflight::model_flatness {

struct ModelAttitude {
  double alpha_rad = 0.0;
  Eigen::Matrix3d R_b = Eigen::Matrix3d::Identity();  // body -> world
  double thrust_acc_mps2 = 0.0;                       // a_T along x_b
  bool root_found = false;  // false: no root near the guess, the guess was kept
};

// Root of the z-force equation nearest to alpha_guess_rad within +-window_rad (bracketing scan
// in 3 deg steps, then bisection to 1e-9 rad). Without a root in the window (the demanded normal
// force exceeds what the wing gives near the guess, e.g. beyond stall): the scanned alpha with
// the smallest residual, *found = false -- never a jump to a distant branch of the lift curve.
double solve_alpha(const aero::AeroModel& model, double mass_kg, double speed_mps, double ap_sx,
                   double ap_sz, double alpha_guess_rad, bool* found, double window_rad = M_PI / 2);

// Mass-normalised aerodynamic force in B at alpha for airspeed V in the x_b/z_b plane.
Eigen::Vector3d aero_accel_b(const aero::AeroModel& model, double mass_kg, double speed_mps,
                             double alpha_rad);

// Attitude and thrust acceleration of the flat state fs (from flatness::forward) with alpha from
// the model. alpha_guess_rad: the previous solution (continuity) or fs.alpha_rad.
ModelAttitude attitude(const aero::AeroModel& model, double mass_kg,
                       const flatness::FlatState<double>& fs, double alpha_guess_rad,
                       double window_rad = M_PI / 2);

// vee(log(R)) of a rotation matrix, |result| <= pi (through the quaternion: robust near pi).
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R);

// The attitude loop of the prior-based baselines: Omega = R^T R_des Omega_ff - K vee(log(R_des^T
// R)), clamped to +-rate_max (body rates, rad/s).
Eigen::Vector3d attitude_rate_command(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_des,
                                      const Eigen::Vector3d& omega_ff_radps,
                                      const Eigen::Vector3d& gain_per_s,
                                      const Eigen::Vector3d& rate_max_radps);

}  // namespace apflight::model_flatness
