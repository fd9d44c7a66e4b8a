// SPDX-License-Identifier: BSD-3-Clause
// wrench() must not touch the heap (it runs inside the plant's ODE right-hand side at kHz).
// Every global allocation in this binary is counted; the count must not move across calls.
#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "aero/air_angles.hpp"
#include "aero/airframe_loader.hpp"
#include "aero/sideslip_model.hpp"

namespace {

TEST(AeroAllocation, WrenchDoesNotAllocate) {
  namespace aero = apflight::aero;
  for (const std::string& name : aero::airframe_names()) {
    std::string error;
    const auto model = aero::load_airframe(name, aero::default_airframe_dir(), &error);
    ASSERT_TRUE(model) << error;
    const long before = allocation_count();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < 1000; ++i) {
      const double alpha = -3.14 + 0.00628 * i;
      sum += model->wrench(aero::air_velocity_b(0.3 + 0.02 * i, alpha, 0.001 * i - 0.5)).force_b_n;
    }
    EXPECT_EQ(allocation_count(), before) << name;
    EXPECT_TRUE(sum.allFinite());
    EXPECT_GT(allocation_count(), 0);  // the counter is live: loading allocated
  }
}

TEST(AeroAllocation, SideslipWrenchDoesNotAllocate) {
  namespace aero = apflight::aero;
  const aero::SideslipParams params;
  const long before = allocation_count();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 1000; ++i) {  // every attitude, beta over [-90, 90] deg
    const Eigen::Vector3d v =
        aero::air_velocity_b(0.1 + 0.03 * i, 0.0063 * i - 3.14, 0.00314 * i - 1.57);
    sum += aero::sideslip_wrench(params, v, -0.1 * i).moment_b_nm;
  }
  EXPECT_EQ(allocation_count(), before);
  EXPECT_TRUE(sum.allFinite());
}

}  // namespace
