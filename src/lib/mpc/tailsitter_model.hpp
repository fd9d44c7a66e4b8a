// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Prediction model of the aerodynamic-prior-free MPC (paper Sec. IV-A), its explicit RK4
// discretisation and the exact forward sensitivities of that discretisation.
//
// Augmented state s = (p, v, q, Omega_B, c_z, f_c), 18 numbers:
//   p, v     position / velocity, world NED [m, m/s]
//   q        attitude, unit quaternion body -> world, stored (w, x, y, z)
//   Omega_B  body rate in B [rad/s]
//   c_z      mass-normalised normal-force coefficient [1/m], a_p = a_T x_b + c_z V^2 z_b
//   f_c      the four motor thrusts [N]
// Input u = d f_c / dt [N/s].
//
// Why a quaternion and not the rotation matrix of the paper: 4 numbers instead of 9 keep the
// integrator and the sensitivities cheap, and the only constraint to maintain is |q| = 1 instead
// of the six of R^T R = I. The QP never sees the redundant fourth parameter: it works in the
// 3-parameter local error dtheta (quaternion_chart.hpp), q = qbar (x) Exp(dtheta). That gives a
// 17-state QP without a gauge direction, and the SQP update qbar (x) Exp(dtheta) stays on the
// unit sphere exactly; the RK4 result is renormalised (its drift is O(h^5) per step).
//
// Deliberately absent (paper eq. nmpc-aerodynamics): aerodynamic moment, c_x and c_y.
// An optional acceleration d (world NED, constant over the horizon) may be added:
// a_p = a_T x_b + c_z V^2 z_b + d. It carries what c_z V^2 cannot at low ground speed: in
// hover or hold in a steady wind, the wind's force on the wing (V is the ground speed: the
// model knows no wind). The aerodynamic term of alpha-dot leaves d out: d is meant for low
// speed, where that term is regularised towards zero anyway.
//
// Beyond the paper (which assumes still air): an optional wind w (world NED, constant over the
// horizon, from the onboard estimate) makes the aerodynamics air-relative, V and alpha of
// v_a = v - w in c_z V^2 and in alpha-dot; p-dot stays the ground velocity. w = 0 is the
// paper's model.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "constants/constants.hpp"

namespace apflight::mpc {

inline constexpr int kNs = 18;  // augmented state
inline constexpr int kNe = 17;  // error state (attitude as a rotation vector)
inline constexpr int kNu = 4;   // thrust rates

// Offsets in the augmented state s.
namespace sidx {
inline constexpr int kPos = 0, kVel = 3, kQuat = 6, kRate = 10, kCz = 13, kThrust = 14;
}
// Offsets in the error state ds (same as s up to the attitude, then shifted by one).
namespace eidx {
inline constexpr int kPos = 0, kVel = 3, kAtt = 6, kRate = 9, kCz = 12, kThrust = 13;
}

using StateVec = Eigen::Matrix<double, kNs, 1>;
using ErrorVec = Eigen::Matrix<double, kNe, 1>;
using InputVec = Eigen::Matrix<double, kNu, 1>;
using StateJacobian = Eigen::Matrix<double, kNe, kNe>;  // A = d ds_{k+1} / d ds_k
using InputJacobian = Eigen::Matrix<double, kNe, kNu>;  // B = d ds_{k+1} / d u_k
// Sensitivity of the full state to (ds_k, u_k) while integrating one stage.
using Sensitivity = Eigen::Matrix<double, kNs, kNe + kNu>;

// Everything the prediction model knows about the vehicle. No aerodynamic data: c_z is a state.
struct MpcModelParams {
  double mass_kg = 2.0;
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(0.01715066, 0.01818037, 0.01987597);  // diag J
  double arm_y_m = 0.23;          // d_y, lateral motor offset (yaw row of the thrust matrix)
  double arm_z_m = 0.10;          // d_z, vertical motor offset (pitch row)
  double torque_coeff_m = 0.016;  // c_M, propeller drag torque per thrust (x_b row)
  // Sign of each motor's drag torque about x_b: M_x = c_M sum_i s_i f_i. The paper prints the row
  // as c_M [1, 1, -1, -1], which is -c_M / d_y times the M_z row: that matrix is singular (no
  // control about x_b independent of z_b; an MPC on it lets the hover heading drift). Diagonal
  // motor pairs spin the same way on a real quadrotor, hence [+1, -1, -1, +1], the same default
  // as mixer/mixer.hpp. Must match the plant / mixer in use.
  Eigen::Vector4d torque_signs = Eigen::Vector4d(1.0, -1.0, -1.0, 1.0);
  double gravity_mps2 = kGravity_mps2;
  // kappa in dc_z/dt = kappa * alpha_dot [1/(m rad)]. Negative: pitching up (alpha_dot > 0)
  // makes c_z more negative (more normal force), as the paper states. -0.1 is of the order of
  // the flat-plate slope (-0.094 1/m at alpha = 0) and below the pre-stall wind-tunnel slopes.
  double cz_alpha_gain_per_m_rad = -0.1;
  // Low-speed regularisation of alpha_dot (see alpha_dot_aero_term in the .cpp):
  // (a_Bz v_Bx - a_Bx v_Bz) / (V^2 + v_reg^2) instead of (a_Bz cos a - a_Bx sin a) / V.
  double alpha_dot_speed_reg_mps = 0.5;
};

// Checks that every parameter is finite and physically meaningful.
bool valid(const MpcModelParams& p);

// Body axes of s's quaternion and the thrust acceleration a_T = sum(f_c) / m.
Eigen::Quaterniond attitude(const StateVec& s);
double thrust_accel_mps2(const StateVec& s, const MpcModelParams& p);

// s (+) ds and s1 (-) s0: the error-state chart (attitude through quat_exp / quat_log).
StateVec boxplus(const StateVec& s, const ErrorVec& ds);
ErrorVec boxminus(const StateVec& s1, const StateVec& s0);

class TailsitterModel {
 public:
  explicit TailsitterModel(const MpcModelParams& p);

  const MpcModelParams& params() const { return p_; }

  // Wind w in world NED [m/s] for the air-relative aerodynamics; a non-finite component counts
  // as zero.
  void set_wind(const Eigen::Vector3d& wind_ned_mps);
  const Eigen::Vector3d& wind() const { return wind_ned_mps_; }

  // d in world NED [m/s^2]; a non-finite component counts as zero.
  void set_external_acceleration(const Eigen::Vector3d& accel_ned_mps2);
  const Eigen::Vector3d& external_acceleration() const { return external_accel_mps2_; }

  // kappa of dc_z/dt = kappa alpha_dot [1/(m rad)], e.g. from an online slope estimate; a
  // non-finite value is ignored (the previous one is kept).
  void set_cz_alpha_gain(double kappa_per_m_rad) {
    if (std::isfinite(kappa_per_m_rad)) p_.cz_alpha_gain_per_m_rad = kappa_per_m_rad;
  }

  // ds/dt = f_MPC(s, u).
  StateVec derivative(const StateVec& s, const InputVec& u) const;

  // One stage of length dt_s: `substeps` explicit RK4 steps from s (its quaternion normalised
  // first), then the quaternion is normalised again.
  StateVec step(const StateVec& s, const InputVec& u, double dt_s, int substeps) const;

  // The same stage linearised in the error chart around (s_lin, u_lin), relative to the next
  // linearisation point s_next_lin:  ds_{k+1} ~= gap + A ds_k + B du_k with
  //   ds_{k+1} = step(s_lin (+) ds_k, u_lin + du_k) (-) s_next_lin,  gap = step(s_lin, u_lin) (-)
  //   s_next_lin.
  // A and B are the exact derivatives of that map at (0, 0) (RK4 sensitivities, normalisation,
  // the chart and the inverse right Jacobian of the attitude gap included). Returns the stage end
  // state step(s_lin, u_lin) (not normalised for the derivative, normalised in the return value).
  StateVec linearize(const StateVec& s_lin, const InputVec& u_lin, const StateVec& s_next_lin,
                     double dt_s, int substeps, StateJacobian* A, InputJacobian* B,
                     ErrorVec* gap) const;

 private:
  // f(s, u) and, if S != nullptr, d f / dz = (df/ds) S + (df/du) dU/dz for a sensitivity S = ds/dz
  // (z = (ds_k, u_k); u enters only through f_c-dot = u).
  void evaluate(const StateVec& s, const InputVec& u, const Sensitivity* S, StateVec* f,
                Sensitivity* fS) const;

  MpcModelParams p_;
  Eigen::Vector3d inertia_inv_;
  Eigen::Matrix<double, 3, 4> moment_matrix_;  // M_T = moment_matrix_ * f_c (eq. thrust-model)
  Eigen::Vector3d external_accel_mps2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_ned_mps_ = Eigen::Vector3d::Zero();
};

}  // namespace apflight::mpc
