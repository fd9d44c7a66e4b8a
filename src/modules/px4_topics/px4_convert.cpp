// SPDX-License-Identifier: BSD-3-Clause
#include "px4_topics/px4_convert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bus/field_vector.hpp"
#include "constants/constants.hpp"

namespace apflight::px4_topics {

namespace {
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

Eigen::Quaterniond quat(const double q[4]) {
  return {q[0], q[1], q[2], q[3]};
}

void store(const Eigen::Quaterniond& q, float out[4]) {
  out[0] = static_cast<float>(q.w());
  out[1] = static_cast<float>(q.x());
  out[2] = static_cast<float>(q.y());
  out[3] = static_cast<float>(q.z());
}

void store(const Eigen::Vector3d& v, float out[3]) {
  for (int i = 0; i < 3; ++i) out[i] = static_cast<float>(v[i]);
}

// Yaw of the ZYX Euler angles of q (FRD -> NED).
float yaw_rad(const Eigen::Quaterniond& q) {
  return static_cast<float>(std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                                       1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z())));
}

float normalized(double value, double full_scale) {
  return full_scale > 0.0 && std::isfinite(value) ? static_cast<float>(value / full_scale) : kNaNf;
}
}  // namespace

Eigen::Quaterniond multicopter_attitude(const Eigen::Quaterniond& q_world_from_body) {
  // q_body_from_m: -90 deg about y (its columns x_M = z_B, y_M = y_B, z_M = -x_B).
  static const Eigen::Quaterniond q_body_from_m(std::sqrt(0.5), 0.0, -std::sqrt(0.5), 0.0);
  return q_world_from_body * q_body_from_m;
}

Eigen::Vector3d multicopter_axes(const Eigen::Vector3d& v_body) {
  return {v_body.z(), v_body.y(), -v_body.x()};
}

msg::VehicleLocalPosition local_position(const msg::VehicleState& s, const Home& home,
                                         uint64_t ref_timestamp_us) {
  msg::VehicleLocalPosition p{};
  p.timestamp = s.timestamp;
  p.timestamp_sample = s.timestamp_sample;
  p.x = static_cast<float>(s.position_m[0]);
  p.y = static_cast<float>(s.position_m[1]);
  p.z = static_cast<float>(s.position_m[2]);
  p.vx = static_cast<float>(s.velocity_mps[0]);
  p.vy = static_cast<float>(s.velocity_mps[1]);
  p.vz = static_cast<float>(s.velocity_mps[2]);
  p.z_deriv = p.vz;
  // NED acceleration from the specific force in B: a = R f + g.
  const Eigen::Quaterniond q = quat(s.q);
  const Eigen::Vector3d f_b = msg::to_eigen(s.specific_force_mps2);
  const Eigen::Vector3d a = q * f_b + Eigen::Vector3d(0.0, 0.0, kGravity_mps2);
  p.ax = static_cast<float>(a.x());
  p.ay = static_cast<float>(a.y());
  p.az = static_cast<float>(a.z());
  p.heading = yaw_rad(multicopter_attitude(q));
  p.eph = std::max(s.position_std_m[0], s.position_std_m[1]);
  p.epv = s.position_std_m[2];
  p.evh = std::max(s.velocity_std_mps[0], s.velocity_std_mps[1]);
  p.evv = s.velocity_std_mps[2];
  p.xy_valid = p.z_valid = s.position_valid;
  p.v_xy_valid = p.v_z_valid = s.velocity_valid;
  p.dead_reckoning = s.dead_reckoning;
  p.xy_global = p.z_global = home.projection.valid();
  p.ref_timestamp = ref_timestamp_us;
  p.ref_lat = home.projection.reference().lat_deg;
  p.ref_lon = home.projection.reference().lon_deg;
  p.ref_alt = static_cast<float>(home.alt_msl_m);
  return p;
}

msg::VehicleLocalPositionSetpoint local_position_setpoint(const msg::TrajectoryReference& r) {
  msg::VehicleLocalPositionSetpoint sp{};
  sp.timestamp = r.timestamp;
  sp.x = static_cast<float>(r.position_m[0]);
  sp.y = static_cast<float>(r.position_m[1]);
  sp.z = static_cast<float>(r.position_m[2]);
  sp.vx = static_cast<float>(r.velocity_mps[0]);
  sp.vy = static_cast<float>(r.velocity_mps[1]);
  sp.vz = static_cast<float>(r.velocity_mps[2]);
  for (int i = 0; i < 3; ++i) {
    sp.acceleration[i] = static_cast<float>(r.acceleration_mps2[i]);
    sp.thrust[i] = kNaNf;
  }
  // x_M = y_M x z_M with z_M down: its heading is atan2(-y_north, y_east) of the lateral axis.
  const double yn = r.lateral_axis[0], ye = r.lateral_axis[1];
  sp.yaw = std::hypot(yn, ye) > 1e-6 ? static_cast<float>(std::atan2(-yn, ye)) : kNaNf;
  sp.yawspeed = kNaNf;
  return sp;
}

msg::VehicleAttitude attitude(const msg::VehicleState& s) {
  msg::VehicleAttitude a{};
  a.timestamp = s.timestamp;
  a.timestamp_sample = s.timestamp_sample;
  store(multicopter_attitude(quat(s.q)), a.q);
  a.delta_q_reset[0] = 1.0f;  // identity: no reset
  return a;
}

msg::VehicleAngularVelocity angular_velocity(const msg::VehicleState& s) {
  msg::VehicleAngularVelocity w{};
  w.timestamp = s.timestamp;
  w.timestamp_sample = s.timestamp_sample;
  const Eigen::Vector3d w_b = msg::to_eigen(s.angular_velocity_radps);
  store(multicopter_axes(w_b), w.xyz);
  return w;
}

msg::VehicleRatesSetpoint rates_setpoint(const msg::RateSetpoint& r, double max_total_thrust_n) {
  msg::VehicleRatesSetpoint v{};
  v.timestamp = r.timestamp;
  const Eigen::Vector3d w_m =
      multicopter_axes(msg::to_eigen(r.angular_velocity_radps).cast<double>());
  v.roll = static_cast<float>(w_m.x());
  v.pitch = static_cast<float>(w_m.y());
  v.yaw = static_cast<float>(w_m.z());
  v.thrust_body[2] =
      -normalized(static_cast<double>(r.thrust_n), max_total_thrust_n);  // along -z_M
  return v;
}

msg::VehicleAttitudeSetpoint attitude_setpoint(const msg::MpcCommand& c,
                                               double max_total_thrust_n) {
  msg::VehicleAttitudeSetpoint a{};
  a.timestamp = c.timestamp;
  store(multicopter_attitude(quat(c.q_predicted)), a.q_d);
  double thrust_n = 0.0;
  for (double f : c.motor_thrust_n) thrust_n += f;
  a.thrust_body[2] = -normalized(thrust_n, max_total_thrust_n);
  return a;
}

msg::VehicleGpsPosition gps_position(const msg::SensorGnss& g, const Home& home) {
  msg::VehicleGpsPosition p{};
  p.timestamp = g.timestamp;
  p.timestamp_sample = g.timestamp_sample;
  const geo::LatLonDeg ll = home.projection.to_global(g.position_m[0], g.position_m[1]);
  p.latitude_deg = ll.lat_deg;
  p.longitude_deg = ll.lon_deg;
  p.altitude_msl_m = home.alt_msl_m - g.position_m[2];
  p.eph = p.epv = g.position_std_m;
  p.s_variance_m_s = g.velocity_std_mps;
  p.vel_n_m_s = g.velocity_mps[0];
  p.vel_e_m_s = g.velocity_mps[1];
  p.vel_d_m_s = g.velocity_mps[2];
  p.vel_m_s = std::hypot(p.vel_n_m_s, p.vel_e_m_s);
  p.cog_rad = std::atan2(p.vel_e_m_s, p.vel_n_m_s);
  p.vel_ned_valid = g.fix_type >= msg::SensorGnss::FIX_3D;
  p.fix_type = g.fix_type;  // our FIX_* use PX4's numbers
  p.satellites_used = g.satellites_used;
  return p;
}

msg::ActuatorMotors actuator_motors(const msg::MotorThrust& m, double max_motor_thrust_n) {
  msg::ActuatorMotors a{};
  a.timestamp = m.timestamp;
  a.timestamp_sample = m.timestamp;
  std::fill(std::begin(a.control), std::end(a.control), kNaNf);  // NaN: motor stopped
  if (m.armed) {
    for (int i = 0; i < 4; ++i)
      a.control[i] = normalized(static_cast<double>(m.thrust_n[i]), max_motor_thrust_n);
  }
  return a;
}

uint8_t px4_nav_state(uint8_t nav_state) {
  using C = msg::CommanderStatus;
  using V = msg::VehicleStatus;
  switch (nav_state) {
    case C::NAV_TAKEOFF: return V::NAVIGATION_STATE_AUTO_TAKEOFF;
    case C::NAV_MISSION: return V::NAVIGATION_STATE_AUTO_MISSION;
    case C::NAV_LAND: return V::NAVIGATION_STATE_AUTO_LAND;
    default:  // disarmed, armed on the ground, hold: the vehicle holds its position
      return V::NAVIGATION_STATE_AUTO_LOITER;
  }
}

VtolState vtol_state(uint8_t nav_state, bool reference_valid, uint8_t reference_phase) {
  using R = msg::TrajectoryReference;
  VtolState v;
  if (nav_state != msg::CommanderStatus::NAV_MISSION || !reference_valid) return v;
  switch (reference_phase) {
    case R::PHASE_FORWARD_TRANSITION: v.in_transition_mode = v.in_transition_to_fw = true; break;
    case R::PHASE_LEVEL: v.vehicle_type = msg::VehicleStatus::VEHICLE_TYPE_FIXED_WING; break;
    case R::PHASE_BACKWARD_TRANSITION:
      v.vehicle_type = msg::VehicleStatus::VEHICLE_TYPE_FIXED_WING;
      v.in_transition_mode = true;
      break;
    default:  // hover
      break;
  }
  return v;
}

msg::VehicleStatus StatusConverter::convert(const msg::CommanderStatus& c, const VtolState& vtol) {
  using V = msg::VehicleStatus;
  if (c.armed && !was_armed_) {
    armed_time_us_ = c.timestamp;
    took_off_ = false;
    takeoff_time_us_ = 0;
  }
  if (!c.armed) armed_time_us_ = 0;
  was_armed_ = c.armed;
  if (c.armed && !took_off_ && c.nav_state == msg::CommanderStatus::NAV_TAKEOFF) {
    took_off_ = true;
    takeoff_time_us_ = c.state_entered_us;
  }
  V s{};
  s.timestamp = c.timestamp;
  s.armed_time = armed_time_us_;
  s.takeoff_time = takeoff_time_us_;
  s.nav_state_timestamp = c.state_entered_us;
  s.arming_state = c.armed ? V::ARMING_STATE_ARMED : V::ARMING_STATE_DISARMED;
  s.nav_state = s.nav_state_user_intention = px4_nav_state(c.nav_state);
  s.vehicle_type = vtol.vehicle_type;
  s.in_transition_mode = vtol.in_transition_mode;
  s.in_transition_to_fw = vtol.in_transition_to_fw;
  s.system_type = V::MAV_TYPE_VTOL_TAILSITTER_QUADROTOR;
  s.system_id = 1;
  s.component_id = 1;
  s.failsafe = c.failsafe != 0;
  s.is_vtol = s.is_vtol_tailsitter = true;
  return s;
}

}  // namespace apflight::px4_topics
