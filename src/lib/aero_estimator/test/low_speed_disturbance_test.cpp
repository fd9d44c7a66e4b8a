// SPDX-License-Identifier: BSD-3-Clause
#include "aero_estimator/low_speed_disturbance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace {

using apflight::aero_estimator::LowSpeedDisturbance;
using apflight::aero_estimator::LowSpeedDisturbanceParams;

// Nose up (x_b = -z_ned), belly z_b north, y_b = z_b x x_b = west.
Eigen::Quaterniond hover_north() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  r.col(1) = r.col(2).cross(r.col(0));
  return Eigen::Quaterniond(r);
}

}  // namespace

// Hovering with a wind force on the belly (1.5 m/s^2 along z_b, north) and 0.4 m/s^2 on the
// side: the estimate converges to that force in NED with the first-order time constant;
// the thrust-axis reading (x_b, gravity's reaction) is not part of it.
TEST(LowSpeedDisturbance, HoverInWindConvergesToTheUnexplainedForce) {
  LowSpeedDisturbanceParams p;
  LowSpeedDisturbance est(p);
  ASSERT_TRUE(est.params_valid());
  const Eigen::Vector3d f_b(9.8, 0.4, 1.5);
  const Eigen::Vector3d expected = hover_north() * Eigen::Vector3d(0.0, 0.4, 1.5);
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  const int n_tau = static_cast<int>(p.time_constant_s / p.sample_period_s);
  for (int i = 0; i < n_tau; ++i) d = est.update(f_b, hover_north(), Eigen::Vector3d::Zero(), -0.1);
  // one time constant of the discrete first-order filter: 1 - (1 - dt/tau)^(tau/dt) ~ 1 - 1/e
  const double k = p.sample_period_s / p.time_constant_s;
  EXPECT_NEAR(d.norm() / expected.norm(), 1.0 - std::pow(1.0 - k, n_tau), 1e-9);
  for (int i = 0; i < 20 * n_tau; ++i)
    d = est.update(f_b, hover_north(), Eigen::Vector3d::Zero(), -0.1);
  EXPECT_LT((d - expected).norm(), 1e-6);
  EXPECT_NEAR(d.x(), 1.5, 1e-6);  // belly north
  EXPECT_NEAR(d.z(), 0.0, 1e-9);  // nothing vertical: the thrust axis is excluded
}

// The normal force the model explains (c_z V^2) is not a disturbance; and the weight fades
// from full at full_speed to zero at zero_speed.
TEST(LowSpeedDisturbance, ExplainedForceIsExcludedAndTheWeightFadesWithSpeed) {
  LowSpeedDisturbanceParams p;
  const double cz = -0.08;
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();  // x_b north, z_b down
  for (double speed : {0.0, 3.0, 4.5, 6.0, 12.0}) {
    LowSpeedDisturbance est(p);
    const Eigen::Vector3d v(speed, 0.0, 0.0);
    const Eigen::Vector3d f_b(2.0, 0.0, cz * speed * speed + 1.0);  // 1 m/s^2 unexplained
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int i = 0; i < 2000; ++i) d = est.update(f_b, level, v, cz);
    EXPECT_NEAR(est.filtered_mps2().z(), 1.0, 1e-9) << speed;
    const double weight = std::clamp((6.0 - speed) / 3.0, 0.0, 1.0);
    EXPECT_NEAR(d.z(), weight, 1e-9) << speed;
    EXPECT_NEAR(d.x(), 0.0, 1e-12) << speed;
  }
}

TEST(LowSpeedDisturbance, BoundedOffAndSafeOnBadInput) {
  LowSpeedDisturbanceParams p;
  p.max_accel_mps2 = 2.0;
  LowSpeedDisturbance est(p);
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2000; ++i)
    d = est.update(Eigen::Vector3d(9.8, 0.0, 7.0), hover_north(), Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR(d.norm(), 2.0, 1e-9);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d before = est.filtered_mps2();
  d = est.update(Eigen::Vector3d(nan, nan, 1.0), hover_north(), Eigen::Vector3d::Zero(), 0.0);
  EXPECT_TRUE(d.allFinite());
  EXPECT_EQ(est.filtered_mps2(), before);
  EXPECT_TRUE(est.update(Eigen::Vector3d(9.8, 0, 1), hover_north(), Eigen::Vector3d(nan, 0, 0), 0.0)
                  .isZero());
  p.gain = 0.0;
  LowSpeedDisturbance off(p);
  for (int i = 0; i < 100; ++i)
    EXPECT_TRUE(off.update(Eigen::Vector3d(9.8, 1, 1), hover_north(), Eigen::Vector3d::Zero(), 0.0)
                    .isZero());
  p = LowSpeedDisturbanceParams{};
  p.zero_speed_mps = p.full_speed_mps;
  LowSpeedDisturbance bad(p);
  EXPECT_FALSE(bad.params_valid());
  EXPECT_TRUE(
      bad.update(Eigen::Vector3d(9.8, 1, 1), hover_north(), Eigen::Vector3d::Zero(), 0.0).isZero());
}
