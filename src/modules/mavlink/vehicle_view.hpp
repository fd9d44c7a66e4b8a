// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The snapshot of the vehicle the telemetry is built from, read from the bus topics.
#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "mavlink/telemetry.hpp"

namespace apflight::mavlink_module {

class VehicleViewReader {
 public:
  // The latest of every topic; home and link statistics are the caller's.
  void read(uint64_t now_us, mavlink::VehicleView* v);
  // Airborne by the commander's state (parameters not declared in_flight are refused then).
  bool airborne() const;
  // The commander's status as the last read() saw it.
  const msg::CommanderStatus& status() const { return status_; }

 private:
  msg::CommanderStatus status_{};
  msg::VehicleState state_{};
  msg::SensorGnss gnss_{};
  msg::SensorAirspeed airspeed_{};
  msg::MotorThrust motors_{};
  msg::BatteryStatus battery_{};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::SensorGnss> gnss_sub_{0};
  bus::Subscription<msg::SensorAirspeed> airspeed_sub_{0};
  bus::Subscription<msg::MotorThrust> motors_sub_{0};
  bus::Subscription<msg::BatteryStatus> battery_sub_{0};
};

}  // namespace apflight::mavlink_module
