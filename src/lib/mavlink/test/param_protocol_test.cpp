// SPDX-License-Identifier: BSD-3-Clause
#include <gtest/gtest.h>

#include <cstring>

#include "mavlink/mav_enums.hpp"
#include "mavlink/param_protocol.hpp"

using namespace apflight;
using namespace apflight::mavlink;

TEST(MavlinkParams, IntegersTravelBytewiseAndNamesFillSixteenBytes) {
  param::reset_all_to_defaults();
  ParamValue v = param_value(param::Id::MAV_GCS_PORT);
  EXPECT_EQ(v.param_type, kParamTypeInt32);
  int32_t bits = 0;
  std::memcpy(&bits, &v.param_value, 4);
  EXPECT_EQ(bits, 14550);
  EXPECT_EQ(v.param_count, param::kParamCount);
  EXPECT_EQ(v.param_index, static_cast<uint16_t>(param::Id::MAV_GCS_PORT));
  v = param_value(param::Id::COM_DISARM_LAND);  // 15 characters
  EXPECT_EQ(std::string(v.param_id, 15), "COM_DISARM_LAND");
  param::Id id{};
  ASSERT_TRUE(find_param(v.param_id, &id));
  EXPECT_EQ(id, param::Id::COM_DISARM_LAND);
  char sixteen[16];
  std::memcpy(sixteen, "COM_DISARM_LANDX", 16);  // no NUL: all 16 bytes are the name
  EXPECT_FALSE(find_param(sixteen, &id));
}

TEST(MavlinkParams, SetValueChecksTheWireType) {
  const param::Def& d = *param::definition(param::Id::MAV_GCS_PORT);
  ParamSet s;
  s.param_type = kParamTypeInt32;
  const int32_t port = 14551;
  std::memcpy(&s.param_value, &port, 4);
  double value = 0;
  std::string err;
  ASSERT_TRUE(value_of_set(s, d, &value, &err));
  EXPECT_EQ(value, 14551.0);
  s.param_type = kParamTypeReal32;
  EXPECT_FALSE(value_of_set(s, d, &value, &err));
  EXPECT_NE(err.find("MAV_GCS_PORT: wrong type"), std::string::npos) << err;
}
