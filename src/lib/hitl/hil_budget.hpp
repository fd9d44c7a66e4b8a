// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the HITL link costs each direction of a serial line at a baud rate (full duplex, 8N1),
// at full payloads (the worst case): to the board HIL_SENSOR at the IMU rate, HIL_GPS at the
// GNSS rate and the operator's HEARTBEAT; to the simulator HIL_ACTUATOR_CONTROLS at the rate
// loop's rate and the board's MAVLink telemetry (its HEARTBEAT among it), which shares the link.
#include "mavlink/link_budget.hpp"

namespace apflight::hitl {

struct HilRates {
  double imu_hz = 400.0;
  double gnss_hz = 10.0;
  double actuator_hz = 400.0;
  // The board's telemetry streams (mavlink::configured_stream_rates_hz()); all off: a bare
  // HEARTBEAT at 1 Hz.
  std::array<double, mavlink::StreamSchedule::kCount> telemetry_rates_hz{};
};

struct HilBudget {
  mavlink::LinkBudget to_board;
  mavlink::LinkBudget to_simulator;
  double worst_load() const;
  bool fits() const { return to_board.fits() && to_simulator.fits(); }
};

HilBudget hil_budget(const HilRates& rates, int baud);

}  // namespace apflight::hitl
