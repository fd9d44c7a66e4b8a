// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_budget.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace apflight::hitl {
namespace {

TEST(HilBudget, FullPayloadFramesAtTheirRates) {
  // HIL_SENSOR 65 + 12 bytes, HIL_GPS 39 + 12, HEARTBEAT 9 + 12; HIL_ACTUATOR_CONTROLS 81 + 12.
  const HilBudget b = hil_budget({400.0, 10.0, 400.0}, 921600);
  EXPECT_DOUBLE_EQ(b.to_board.capacity_bytes_per_s, 92160.0);
  EXPECT_DOUBLE_EQ(b.to_board.needed_bytes_per_s, 400.0 * 77 + 10.0 * 51 + 21);
  EXPECT_DOUBLE_EQ(b.to_simulator.needed_bytes_per_s, 400.0 * 93 + 21);
  EXPECT_TRUE(b.fits());
  EXPECT_NEAR(b.worst_load(), (400.0 * 93 + 21) / 92160.0, 1e-12);
}

TEST(HilBudget, TheBoardsTelemetryOnTheLinkCountsTowardsTheSimulatorsDirection) {
  std::array<double, mavlink::StreamSchedule::kCount> telemetry{};
  telemetry[static_cast<std::size_t>(mavlink::Stream::kHeartbeat)] = 1.0;
  telemetry[static_cast<std::size_t>(mavlink::Stream::kAttitude)] = 50.0;
  const double telemetry_bytes_per_s = mavlink::link_budget(telemetry, 921600).needed_bytes_per_s;
  ASSERT_GT(telemetry_bytes_per_s, 50.0 * 21);  // more than a heartbeat's worth
  const HilBudget b = hil_budget({400.0, 10.0, 400.0, telemetry}, 921600);
  EXPECT_DOUBLE_EQ(b.to_simulator.needed_bytes_per_s, 400.0 * 93 + telemetry_bytes_per_s);
  EXPECT_DOUBLE_EQ(b.to_board.needed_bytes_per_s, 400.0 * 77 + 10.0 * 51 + 21);
  // At 230400 baud the sensor stream fits, but not with 200 Hz attitude telemetry beside it.
  telemetry[static_cast<std::size_t>(mavlink::Stream::kAttitude)] = 200.0;
  EXPECT_TRUE(hil_budget({400.0, 10.0, 400.0}, 460800).fits());
  EXPECT_FALSE(hil_budget({400.0, 10.0, 400.0, telemetry}, 460800).fits());
}

TEST(HilBudget, ATelemetryRadioCannotCarryIt) {
  const HilBudget b = hil_budget({400.0, 10.0, 400.0}, 57600);
  EXPECT_FALSE(b.fits());
  EXPECT_GT(b.worst_load(), 5.0);
}

TEST(HilBudget, OffOrNonFiniteRatesCostNothing) {
  const HilBudget b = hil_budget({0.0, -1.0, std::nan("")}, 115200);
  EXPECT_DOUBLE_EQ(b.to_board.needed_bytes_per_s, 21.0);
  EXPECT_DOUBLE_EQ(b.to_simulator.needed_bytes_per_s, 21.0);
}

}  // namespace
}  // namespace apflight::hitl
