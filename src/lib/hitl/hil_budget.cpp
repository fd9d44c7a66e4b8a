// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_budget.hpp"

#include <algorithm>
#include <cmath>

namespace apflight::hitl {

namespace {
constexpr double kHeartbeatHz = 1.0;

double positive(double rate_hz) {
  return std::isfinite(rate_hz) && rate_hz > 0.0 ? rate_hz : 0.0;
}
}  // namespace

double HilBudget::worst_load() const {
  return std::max(to_board.load(), to_simulator.load());
}

HilBudget hil_budget(const HilRates& rates, int baud) {
  namespace mav = mavlink;
  HilBudget b;
  const double capacity = baud > 0 ? baud / 10.0 : 0.0;
  b.to_board.capacity_bytes_per_s = b.to_simulator.capacity_bytes_per_s = capacity;
  b.to_board.needed_bytes_per_s = positive(rates.imu_hz) * mav::frames_bytes<mav::HilSensor>() +
                                  positive(rates.gnss_hz) * mav::frames_bytes<mav::HilGps>() +
                                  kHeartbeatHz * mav::frames_bytes<mav::Heartbeat>();
  const double telemetry_bytes_per_s =
      mav::link_budget(rates.telemetry_rates_hz, baud).needed_bytes_per_s;
  b.to_simulator.needed_bytes_per_s =
      positive(rates.actuator_hz) * mav::frames_bytes<mav::HilActuatorControls>() +
      std::max(telemetry_bytes_per_s, kHeartbeatHz * mav::frames_bytes<mav::Heartbeat>());
  return b;
}

}  // namespace apflight::hitl
