// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The paper's high-fidelity MPC upper bound (Lu et al., IJRR 2024): the vehicle model
//   p' = v,  v' = g + R (a_T e_x + f_a(R^T v) / m),  R' = R [Omega]x
// with the TRUE aerodynamic force f_a (an aero::AeroModel), linearised along the reference
// trajectory (p_r, v_r, R_r, Omega_r, a_T,r) from the model-based flatness map, as a
// time-varying error-state model in
//   dx = (p - p_r, v - v_r, log(R_r^T R)) in R^9,   du = (Omega - Omega_r, a_T - a_T,r) in R^4.
// One QP per control step (the linearisation is along the reference, so it does not depend on
// the solution): min sum |dx_k|^2_Q + |du_k|^2_R, s.t. dx_{k+1} = A_k dx_k + B_k du_k + c_k,
// |Omega| <= Omega_max and 0 <= a_T <= a_T,max (hard input bounds). A_k, B_k: second-order
// discretisation of the continuous Jacobians (df_a/dv_B by central differences); c_k: the
// model residual of the reference (g + R_r b_r - a_r), so an inconsistent reference does not
// bias the solution. The command is the first input, Omega_r,0 + du_0 and a_T,r,0 + du_0.
//
// Flight-path safe: fixed-size storage, no heap after construction, no exceptions, no I/O.
// Large object (QP and solver workspace): construct once, off the task stack.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "aero/aero_model.hpp"
#include "constants/constants.hpp"
#include "flatness/flatness.hpp"
#include "qp/ocp_qp.hpp"
#include "qp/riccati_ipm.hpp"

namespace apflight::hf_mpc {

inline constexpr int kNx = 9, kNu = 4, kMaxStages = 40;

struct HfMpcParams {
  double mass_kg = 2.0;
  double gravity_mps2 = kGravity_mps2;
  Eigen::Vector3d q_position = Eigen::Vector3d(15.0, 15.0, 80.0);  // [1/m^2]
  Eigen::Vector3d q_velocity = Eigen::Vector3d(1.0, 1.0, 1.0);     // [s^2/m^2]
  Eigen::Vector3d q_attitude = Eigen::Vector3d(20.0, 20.0, 20.0);  // [1/rad^2]
  Eigen::Vector3d r_rate = Eigen::Vector3d(1.0, 1.0, 1.0);         // [s^2/rad^2]
  double r_thrust = 0.02;                                          // [s^4/m^2]
  Eigen::Vector3d rate_max_radps = Eigen::Vector3d(1.5, 3.5, 1.5);
  double thrust_acc_max_mps2 = 24.0;
  double horizon_s = 1.0;
  int num_stages = 20;
  qp::IpmSettings qp{};
};

bool valid(const HfMpcParams& p);

// One stage of the reference (a trajectory sample at t_now + k dt).
struct FlatSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();
};

struct HfMpcState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

enum class HfMpcStatus : uint8_t {
  kOk = 0,
  kQpMaxIterations = 1,
  kQpFailed = 2,
  kInvalidInput = 3,  // state or reference not finite, or a reference stage missing
  kInvalidParams = 4,
};
inline bool usable(HfMpcStatus s) {
  return s == HfMpcStatus::kOk || s == HfMpcStatus::kQpMaxIterations;
}

struct HfMpcOutput {
  HfMpcStatus status = HfMpcStatus::kInvalidInput;
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  double thrust_acc_mps2 = 0.0;
  Eigen::Matrix3d attitude_ref = Eigen::Matrix3d::Identity();  // R_r,0
  double alpha_ref_rad = 0.0;
  int qp_iterations = 0;
};

class HfMpc {
 public:
  // model must outlive the controller.
  HfMpc(const aero::AeroModel& model, const HfMpcParams& params,
        const flatness::FlatnessConfig& flat_cfg);

  bool params_valid() const { return params_ok_; }
  int num_stages() const { return n_; }
  double stage_dt_s() const { return dt_; }
  void set_hover_heading(double heading_rad) { flat_cfg_.hover_heading_rad = heading_rad; }
  void reset() { has_alpha_ = false; }

  // Reference stage k = 0..N (all must be set before solve()).
  void set_reference(int k, const FlatSample& s);

  HfMpcStatus solve(const HfMpcState& state, HfMpcOutput* out);

 private:
  using Qp = qp::OcpQp<kNx, kNu, kMaxStages>;
  void build_reference();
  void linearise(int k, Eigen::Matrix<double, kNx, kNx>* A, Eigen::Matrix<double, kNx, kNu>* B,
                 Eigen::Matrix<double, kNx, 1>* c) const;

  const aero::AeroModel& model_;
  HfMpcParams p_;
  flatness::FlatnessConfig flat_cfg_;
  bool params_ok_ = false;
  int n_ = 0;
  double dt_ = 0.0;
  double alpha_guess_ = M_PI / 2;
  bool has_alpha_ = false;
  std::array<FlatSample, kMaxStages + 1> samples_{};
  std::array<bool, kMaxStages + 1> sample_set_{};
  // Reference state and input along the horizon.
  std::array<Eigen::Matrix3d, kMaxStages + 1> R_ref_{};
  std::array<Eigen::Vector3d, kMaxStages + 1> omega_ref_{};
  std::array<double, kMaxStages + 1> thrust_ref_{};
  std::array<double, kMaxStages + 1> alpha_ref_{};
  Qp qp_{};
  qp::OcpQpSolution<kNx, kNu, kMaxStages> sol_{};
  qp::RiccatiIpm<kNx, kNu, kMaxStages> solver_{};
};

}  // namespace apflight::hf_mpc
