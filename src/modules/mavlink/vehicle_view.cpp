// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/vehicle_view.hpp"

#include <cmath>

#include "bus/field_vector.hpp"
#include "time/clock.hpp"
#include "vehicle/vehicle_params.hpp"

namespace apflight::mavlink_module {

namespace {

constexpr uint64_t kFreshUs = 500000;  // older samples count as absent

bool fresh(uint64_t stamp_us, uint64_t now_us) {
  return stamp_us != 0 && time::age_us(stamp_us, now_us) < kFreshUs;
}

// The commander's nav_state numbers are its State values (commander module).
static_assert(msg::CommanderStatus::NAV_DISARMED == static_cast<int>(commander::State::kDisarmed));
static_assert(msg::CommanderStatus::NAV_ARMED == static_cast<int>(commander::State::kArmed));
static_assert(msg::CommanderStatus::NAV_TAKEOFF == static_cast<int>(commander::State::kTakeoff));
static_assert(msg::CommanderStatus::NAV_HOLD == static_cast<int>(commander::State::kHold));
static_assert(msg::CommanderStatus::NAV_MISSION == static_cast<int>(commander::State::kMission));
static_assert(msg::CommanderStatus::NAV_LAND == static_cast<int>(commander::State::kLand));

}  // namespace

void VehicleViewReader::read(uint64_t now_us, mavlink::VehicleView* v) {
  status_sub_.copy(&status_);
  state_sub_.copy(&state_);
  v->time_us = now_us;
  v->state = status_.nav_state <= msg::CommanderStatus::NAV_LAND
                 ? static_cast<commander::State>(status_.nav_state)
                 : commander::State::kDisarmed;
  v->failsafe_bits = status_.failsafe;
  const bool have_state = fresh(state_.timestamp, now_us);
  v->state_valid = have_state && state_.attitude_valid && state_.position_valid;
  if (have_state) {
    v->position_ned_m = msg::to_eigen(state_.position_m);
    v->velocity_ned_mps = msg::to_eigen(state_.velocity_mps);
    const Eigen::Quaterniond q(state_.q[0], state_.q[1], state_.q[2], state_.q[3]);
    if (std::isfinite(q.norm()) && q.norm() > 0.5) v->body_to_ned = q.normalized();
    v->rates_body_radps = msg::to_eigen(state_.angular_velocity_radps);
  }
  gnss_sub_.copy(&gnss_);
  v->gnss.present = fresh(gnss_.timestamp, now_us);
  v->gnss.fix_type = gnss_.fix_type;
  v->gnss.satellites = gnss_.satellites_used;
  v->gnss.sample_us = gnss_.timestamp_sample;
  v->gnss.position_ned_m = msg::to_eigen(gnss_.position_m);
  v->gnss.velocity_ned_mps = msg::to_eigen(gnss_.velocity_mps).cast<double>();
  v->gnss.position_std_m = static_cast<double>(gnss_.position_std_m);
  airspeed_sub_.copy(&airspeed_);
  v->airspeed_present = fresh(airspeed_.timestamp, now_us);
  v->airspeed_mps = static_cast<double>(airspeed_.indicated_airspeed_mps);
  motors_sub_.copy(&motors_);
  double thrust_n = 0.0;
  for (float t : motors_.thrust_n) thrust_n += std::isfinite(t) ? static_cast<double>(t) : 0.0;
  const double max_n = 4.0 * vehicle::motor_curve().max_thrust_n;
  v->throttle_fraction = fresh(motors_.timestamp, now_us) && max_n > 0.0 ? thrust_n / max_n : 0.0;
  battery_sub_.copy(&battery_);
  v->battery.present = battery_.connected && fresh(battery_.timestamp, now_us);
  v->battery.voltage_v = static_cast<double>(battery_.voltage_v);
  v->battery.current_a = static_cast<double>(battery_.current_a);
  v->battery.discharged_mah = static_cast<double>(battery_.discharged_mah);
  v->battery.remaining = static_cast<double>(battery_.remaining);
}

bool VehicleViewReader::airborne() const {
  return commander::airborne_code(status_.nav_state);
}

}  // namespace apflight::mavlink_module
