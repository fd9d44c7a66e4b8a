// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The project's topics as PX4's (vehicle_local_position, vehicle_attitude, ...), with PX4's
// field names, units, mode numbers and tail-sitter conventions, so that Flight Review, pyulog
// and PlotJuggler layouts read apflight logs. Pure functions of the messages; the module
// (px4_topics_module.cpp) wires them to the bus.
//
// Tail-sitter conventions, as PX4 logs one (and as Flight Review undoes them in level flight):
// attitude, rates and their setpoints are in the multicopter FRD frame M of the hover, so a
// hover reads level. M from our body frame B (x thrust axis / nose, y right wing, z belly):
// x_M = z_B, y_M = y_B, z_M = -x_B, a -90 deg rotation about y; thrust is along -z_M. VTOL
// state: rotary wing in hover and during the forward transition, fixed wing in level flight
// and during the backward transition.
#include <Eigen/Geometry>
#include <cstdint>

#include "apflight/msg/topics.hpp"
#include "geo/local_projection.hpp"

namespace apflight::px4_topics {

// Body frame B -> PX4's multicopter frame M (see above).
Eigen::Quaterniond multicopter_attitude(const Eigen::Quaterniond& q_world_from_body);
Eigen::Vector3d multicopter_axes(const Eigen::Vector3d& v_body);

struct Home {
  geo::LocalProjection projection{0.0, 0.0};
  double alt_msl_m = 0.0;  // AMSL altitude of the local origin (NED down = 0)
};

msg::VehicleLocalPosition local_position(const msg::VehicleState& s, const Home& home,
                                         uint64_t ref_timestamp_us);
msg::VehicleAttitude attitude(const msg::VehicleState& s);
msg::VehicleAngularVelocity angular_velocity(const msg::VehicleState& s);
// max_total_thrust_n: all motors at full throttle (normalizes thrust_body).
msg::VehicleRatesSetpoint rates_setpoint(const msg::RateSetpoint& r, double max_total_thrust_n);
msg::VehicleAttitudeSetpoint attitude_setpoint(const msg::MpcCommand& c, double max_total_thrust_n);
msg::VehicleGpsPosition gps_position(const msg::SensorGnss& g, const Home& home);
// The reference the MPC tracks; yaw from its lateral axis (y of the multicopter frame).
msg::VehicleLocalPositionSetpoint local_position_setpoint(const msg::TrajectoryReference& r);
// max_motor_thrust_n: one motor at full throttle.
msg::ActuatorMotors actuator_motors(const msg::MotorThrust& m, double max_motor_thrust_n);

// PX4's nav_state for a commander nav_state (NAV_*).
uint8_t px4_nav_state(uint8_t nav_state);

struct VtolState {
  uint8_t vehicle_type = msg::VehicleStatus::VEHICLE_TYPE_ROTARY_WING;
  bool in_transition_mode = false;
  bool in_transition_to_fw = false;
};
// From the phase of the trajectory the MPC tracks (trajectory_reference PHASE_*); only a mission
// has phases, any other nav_state is a hover (rotary wing).
VtolState vtol_state(uint8_t nav_state, bool reference_valid, uint8_t reference_phase);

// vehicle_status from commander_status. Keeps PX4's arming and take-off times across calls.
class StatusConverter {
 public:
  msg::VehicleStatus convert(const msg::CommanderStatus& c, const VtolState& vtol);

 private:
  bool was_armed_ = false;
  bool took_off_ = false;
  uint64_t armed_time_us_ = 0;
  uint64_t takeoff_time_us_ = 0;
};

}  // namespace apflight::px4_topics
