// SPDX-License-Identifier: BSD-3-Clause
#include "bus/field_vector.hpp"

#include <gtest/gtest.h>

#include <type_traits>

#include "apflight/msg/motor_thrust.hpp"
#include "apflight/msg/vehicle_state.hpp"

namespace apflight::msg {
namespace {

TEST(FieldVector, CopiesEveryCoefficientInItsOwnScalarType) {
  VehicleState s{};
  s.position_m[0] = 1.5;
  s.position_m[1] = -2.0;
  s.position_m[2] = 1e-300;
  s.q[0] = 0.5;
  s.q[3] = -0.5;
  const auto p = to_eigen(s.position_m);
  static_assert(std::is_same_v<std::decay_t<decltype(p)>, Eigen::Vector3d>);
  EXPECT_EQ(p, Eigen::Vector3d(1.5, -2.0, 1e-300));
  EXPECT_EQ(to_eigen(s.q), Eigen::Vector4d(0.5, 0.0, 0.0, -0.5));

  MotorThrust m{};
  for (int i = 0; i < 4; ++i) m.thrust_n[i] = 0.1f * static_cast<float>(i + 1);
  const auto f = to_eigen(m.thrust_n);
  static_assert(std::is_same_v<std::decay_t<decltype(f)>, Eigen::Vector4f>);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f[i], m.thrust_n[i]);
  // a copy: the message may change afterwards
  m.thrust_n[0] = 9.0f;
  EXPECT_NE(f[0], 9.0f);
}

}  // namespace
}  // namespace apflight::msg
