// SPDX-License-Identifier: BSD-3-Clause
#include "hitl/hil_actuators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dshot/dshot_frame.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/parser.hpp"

namespace apflight::hitl {
namespace {

TEST(HilActuators, DshotValuesSurviveTheWireExactly) {
  const std::array<uint16_t, kNumMotors> values = {0, 48, 1234, 2047};
  const mavlink::HilActuatorControls m = encode_actuators(values, true, 123456789);
  // Through a real frame: encoded, parsed, decoded.
  mavlink::Sender sender;
  uint8_t frame[mavlink::kMaxFrameBytes];
  const std::size_t n = mavlink::encode_message(m, sender, nullptr, frame);
  mavlink::Parser parser;
  bool got = false;
  for (std::size_t i = 0; i < n; ++i) got = parser.push(frame[i]) || got;
  ASSERT_TRUE(got);
  mavlink::HilActuatorControls back{};
  ASSERT_TRUE(parser.frame().decode_as(&back));
  const DecodedActuators d = decode_actuators(back);
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.dshot_values, values);
  EXPECT_TRUE(d.armed);
  EXPECT_EQ(d.sample_time_us, 123456789u);
  EXPECT_EQ(dshot::decode_frame(dshot::encode_frame(d.dshot_values[2], false))->value, 1234);
}

TEST(HilActuators, DisarmedHasNoArmedFlag) {
  const DecodedActuators d = decode_actuators(encode_actuators({0, 0, 0, 0}, false, 1));
  ASSERT_TRUE(d.ok);
  EXPECT_FALSE(d.armed);
}

TEST(HilActuators, AValueNoEscCanReceiveIsRefusedWhole) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -1.0f, 2048.0f, 100.5f}) {
    mavlink::HilActuatorControls m = encode_actuators({100, 100, 100, 100}, true, 1);
    m.controls[3] = bad;
    EXPECT_FALSE(decode_actuators(m).ok) << bad;
  }
}

}  // namespace
}  // namespace apflight::hitl
