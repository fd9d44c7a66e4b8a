// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Continuous-time rigid-body dynamics of the tail-sitter (paper Section II, eqs. translational-
// and rotational-kinematics, thrust-model) on a packed state vector. Allocation-free.
#include <Eigen/Core>

#include <array>

#include "aero/aero_model.hpp"
#include "plant/plant_params.hpp"

namespace apflight::sitl {

// Packed rigid-body state integrated by CVODE: p (3), v (3), q = (w, x, y, z) (4), omega_B (3).
// The motor thrusts are not in it: for an input held over a step their first-order response is
// known in closed form, so the plant evaluates it exactly (see Plant::thrust_at).
namespace state_index {
inline constexpr int kPosition = 0;
inline constexpr int kVelocity = 3;
inline constexpr int kQuaternion = 6;
inline constexpr int kBodyRate = 10;
inline constexpr int kSize = 13;
}  // namespace state_index

// Inputs held constant over one step.
struct HeldInputs {
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();
  // Resting on the ground: the normal force cancels downward acceleration and the ground holds
  // the attitude (body rates decay with GroundParams::rate_hold_time_constant_s).
  bool ground_contact = false;
  // Resting without sliding (static friction holds): the ground reaction also cancels the
  // horizontal acceleration, so the accelerometer of a vehicle at rest in wind reads exactly -g.
  bool ground_stick = false;
};

// By-products of one derivative evaluation, for the outputs and the contact logic.
struct DynamicsDetail {
  Eigen::Vector3d acceleration_ned_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d free_acceleration_ned_mps2 = Eigen::Vector3d::Zero();  // before ground reaction
  Eigen::Vector3d specific_force_b_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d air_velocity_b_mps = Eigen::Vector3d::Zero();
  aero::AeroWrench aero_wrench;  // the airframe's (continuous_aero.hpp) plus the rate damping
};

class TailsitterDynamics {
 public:
  // aero may be null (no aerodynamics); it must outlive this object.
  TailsitterDynamics(const PlantParams& params, const aero::AeroModel* aero);

  // x_dot = f(x, thrust, u). Returns false (and leaves x_dot unspecified) if x is degenerate or
  // any result is non-finite, e.g. a NaN from the aero model.
  bool derivative(const double* x, const Eigen::Vector4d& thrust_n, const HeldInputs& u,
                  double* x_dot, DynamicsDetail* detail = nullptr) const;

  const PlantParams& params() const { return params_; }

 private:
  PlantParams params_;
  const aero::AeroModel* aero_;
  Eigen::Matrix4d mixing_;
  Eigen::Matrix3d inertia_inv_;
  Eigen::Vector4d spin_dir_;
  double inv_mass_;
  double inv_rate_hold_tau_;
  Eigen::Vector3d damping_per_speed_;  // AeroRateDamping: moment / (airspeed x body rate)
  static double damping_speed(const Eigen::Vector3d& v_air_b);
};

}  // namespace apflight::sitl
