// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Attitude-level hover controller: the fallback when the MPC is stale or has failed, and the
// controller of the take-off, hold and landing phases. It produces the same commands as the
// MPC (body-rate setpoint, thrust-axis specific force a_T), so the rate and thrust loops below
// it are unchanged.
//   * attitude: thrust axis x_b to world up, tilted by at most max_tilt_rad against the
//     horizontal velocity (damping, so the vehicle does not keep drifting), and the heading
//     latched at entry. The heading is carried by z_b (the belly, horizontal in hover); at entry
//     it is taken from z_b, or from x_b when x_b is the more horizontal axis (coming out of
//     level flight, where a pitch-up turns the nose direction into the belly direction).
//     Rates: Omega_sp = 2 K vec(q_err), q_err = q^-1 q_des (shortest way), clamped per axis.
//   * horizontal: a hold point is latched (at entry, or once the horizontal speed falls below
//     position_latch_speed_mps: coming out of fast flight the vehicle is first slowed, never
//     pulled back to where the fallback began). With a hold point, a P loop on position gives a
//     speed setpoint (at most max_horizontal_speed_mps) and a PI loop on speed the horizontal
//     acceleration; the integrator learns the steady force of a wind on the airframe (frozen
//     while the tilt limit saturates). Without position, or before the latch, speed damping.
//   * vertical: altitude hold (altitude latched at entry or when switching to hold) through a
//     P loop on altitude and a PI loop on vertical speed, or a commanded vertical speed
//     (take-off climb, landing descent). a_T = (g - a_down) / max(cos(tilt), min_tilt_cos).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "constants/constants.hpp"

namespace apflight::rate_control {

enum class VerticalMode : std::uint8_t { kHoldAltitude, kVerticalSpeed };

struct HoverControlConfig {
  double sample_rate_hz = 400.0;
  double gravity_mps2 = kGravity_mps2;
  Eigen::Vector3d attitude_gain_per_s{2.5, 6.0, 6.0};  // x_b (heading), y_b, z_b
  Eigen::Vector3d max_rate_rad_s{1.0, 3.0, 3.0};
  double altitude_gain_per_s = 1.2;        // vertical speed per altitude error
  double vertical_speed_gain_per_s = 3.0;  // vertical acceleration per speed error
  // The thrust loop's integrator already removes errors matched to x_b (mass, thrust curve,
  // axial drag), so by default the vertical loop is P-P; ki > 0 removes a residual bias.
  double vertical_speed_ki_per_s2 = 0.0;
  double vertical_integrator_limit_mps2 = 3.0;
  double max_climb_speed_mps = 2.0;
  double max_descent_speed_mps = 1.5;
  double max_vertical_accel_mps2 = 4.0;
  double horizontal_damping_per_s = 1.2;        // horizontal acceleration per speed error
  double horizontal_position_gain_per_s = 0.8;  // speed setpoint per position error
  double horizontal_speed_ki_per_s2 = 0.4;      // 0: no wind compensation
  double horizontal_integrator_limit_mps2 = 4.0;
  double max_horizontal_speed_mps = 1.5;
  double position_latch_speed_mps = 1.0;
  double max_tilt_rad = 0.35;
  double min_tilt_cos = 0.5;  // limit of the 1/cos(tilt) thrust compensation
  double min_thrust_accel_mps2 = 2.0;
  double max_thrust_accel_mps2 = 20.0;
};

struct HoverInput {
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // R_B, body to world NED
  Eigen::Vector3d velocity_ned_mps = Eigen::Vector3d::Zero();
  double position_down_m = 0.0;
  // Horizontal position (NED north, east); non-finite: no horizontal position hold.
  Eigen::Vector2d position_ne_m{std::nan(""), std::nan("")};
  // Close to the ground while landing: the position loop and the wind integrator stop (the
  // integrator keeps its value), only speed damping acts, so that an estimate drifting at
  // touchdown cannot make the vehicle push itself across the ground.
  bool near_ground = false;
  VerticalMode mode = VerticalMode::kHoldAltitude;
  double vertical_speed_down_sp_mps = 0.0;  // kVerticalSpeed: + descends, - climbs
};

struct HoverOutput {
  Eigen::Vector3d rate_sp_rad_s = Eigen::Vector3d::Zero();
  double thrust_accel_sp_mps2 = 0.0;
  Eigen::Quaterniond attitude_sp = Eigen::Quaterniond::Identity();
  bool attitude_invalid = false;  // rates held at zero
  bool vertical_invalid = false;  // position/velocity bad: no vertical/horizontal correction
};

class HoverController {
 public:
  HoverController() { configure(HoverControlConfig{}); }
  bool configure(const HoverControlConfig& config);
  // Entry: latches the heading and the hold altitude, empties the integrators and forgets the
  // horizontal hold point (latched again by the next update that is slow enough).
  void reset(const Eigen::Quaterniond& attitude, double position_down_m);
  HoverOutput update(const HoverInput& input);

  const Eigen::Vector3d& heading_ned() const { return heading_ned_; }
  double hold_altitude_down_m() const { return hold_down_m_; }
  bool holds_position() const { return hold_ne_latched_; }
  const Eigen::Vector2d& hold_position_ne_m() const { return hold_ne_m_; }
  const Eigen::Vector2d& horizontal_integrator_mps2() const { return horizontal_integrator_mps2_; }
  const HoverControlConfig& config() const { return config_; }

 private:
  // Horizontal acceleration demand (NED north, east) before the tilt limit.
  Eigen::Vector2d horizontal_demand(const HoverInput& in, double dt);

  HoverControlConfig config_{};
  Eigen::Vector3d heading_ned_ = Eigen::Vector3d::UnitX();  // horizontal unit vector
  double hold_down_m_ = 0.0;
  double vertical_integrator_mps2_ = 0.0;
  Eigen::Vector2d hold_ne_m_ = Eigen::Vector2d::Zero();
  bool hold_ne_latched_ = false;
  Eigen::Vector2d horizontal_integrator_mps2_ = Eigen::Vector2d::Zero();
  bool tilt_saturated_ = false;
  VerticalMode last_mode_ = VerticalMode::kHoldAltitude;
  bool thrust_clamped_high_ = false;
  bool thrust_clamped_low_ = false;
};

}  // namespace apflight::rate_control
