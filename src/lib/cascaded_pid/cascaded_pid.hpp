// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The paper's Cascaded-PID baseline (Sec. V-A; Quan et al., lift-wing flatness controllers):
//   position loop:  a_des = a_ref + Kp e_p + Kd e_v + Ki int(e_p)        (e = ref - measured)
//   flatness map:   (v, a_des, j_ref) -> stability frame (flatness::forward), alpha from the
//                   TRUE airframe model (model_flatness), R_des and a_T,des
//   attitude loop:  Omega_cmd = R^T R_des Omega_ff - K_R e_R,  e_R = vee(log(R_des^T R))
// Omega_ff is the body rate of the reference's own attitude (model flatness at t and t + dt).
// The commands are the same as the MPC's (body rate and thrust acceleration for the 400 Hz loop).
//
// Flight-path safe: fixed-size Eigen, no heap, no exceptions.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "aero/aero_model.hpp"
#include "flatness/flatness.hpp"

namespace apflight::cascaded_pid {

struct CascadedPidParams {
  double mass_kg = 2.0;
  Eigen::Vector3d kp_per_s2 = Eigen::Vector3d(4.0, 4.0, 6.0);    // position gain [1/s^2]
  Eigen::Vector3d kd_per_s = Eigen::Vector3d(3.0, 3.0, 4.0);     // velocity gain [1/s]
  Eigen::Vector3d ki_per_s3 = Eigen::Vector3d(0.5, 0.5, 1.0);    // integral gain [1/s^3]
  double integral_limit_mps2 = 2.0;                              // |Ki int(e)| per axis
  Eigen::Vector3d k_att_per_s = Eigen::Vector3d(6.0, 6.0, 6.0);  // attitude gain [1/s]
  Eigen::Vector3d rate_max_radps = Eigen::Vector3d(1.5, 3.5, 1.5);
  double thrust_acc_max_mps2 = 24.0;  // 4 x 12 N / 2 kg
};

bool valid(const CascadedPidParams& p);

struct ReferenceSample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();
};

struct VehicleState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();
};

struct CascadedPidOutput {
  Eigen::Vector3d body_rate_radps = Eigen::Vector3d::Zero();
  double thrust_acc_mps2 = 0.0;
  Eigen::Matrix3d attitude_sp = Eigen::Matrix3d::Identity();
  double alpha_sp_rad = 0.0;
  bool alpha_root_found = false;
  bool valid = false;  // false: non-finite input; the commands are hover-neutral
};

class CascadedPid {
 public:
  // model must outlive the controller.
  CascadedPid(const aero::AeroModel& model, const CascadedPidParams& params,
              const flatness::FlatnessConfig& flat_cfg);

  void set_hover_heading(double heading_rad) { flat_cfg_.hover_heading_rad = heading_rad; }
  void reset();

  // ref: reference now; ref_next: the reference dt_ff_s later (feed-forward body rate);
  // dt_s: time since the last update (integrator).
  CascadedPidOutput update(const VehicleState& state, const ReferenceSample& ref,
                           const ReferenceSample& ref_next, double dt_ff_s, double dt_s);

 private:
  const aero::AeroModel& model_;
  CascadedPidParams p_;
  flatness::FlatnessConfig flat_cfg_;
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();  // int(e_p) [m s]
  double alpha_prev_ = M_PI / 2, alpha_ref_prev_ = M_PI / 2;
  bool has_alpha_ = false;  // false after reset: search the whole range around the phi guess
};

}  // namespace apflight::cascaded_pid
