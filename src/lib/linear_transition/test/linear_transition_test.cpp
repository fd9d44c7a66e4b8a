// SPDX-License-Identifier: BSD-3-Clause
#include "linear_transition/linear_transition.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

namespace apflight::linear_transition {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(LinearTransition, PitchRampsLinearlyBetweenHoverAndLevel) {
  LinearTransitionParams p;
  TransitionSchedule s;
  s.forward_start_s = 1.0, s.forward_end_s = 3.0, s.backward_start_s = 10.0,
  s.backward_end_s = 12.0;
  EXPECT_DOUBLE_EQ(pitch_reference(s, p, 0.0), M_PI / 2);
  EXPECT_NEAR(pitch_reference(s, p, 2.0), 0.5 * (M_PI / 2 + 15.0 * kDeg), 1e-12);
  EXPECT_NEAR(pitch_reference(s, p, 5.0), 15.0 * kDeg, 1e-12);
  EXPECT_NEAR(pitch_reference(s, p, 11.5), 15.0 * kDeg + 0.75 * (M_PI / 2 - 15.0 * kDeg), 1e-12);
  EXPECT_DOUBLE_EQ(pitch_reference(s, p, 20.0), M_PI / 2);
}

TEST(LinearTransition, AttitudePointsTheThrustAxisAtThePitchWithWingsLevel) {
  const Eigen::Matrix3d R = attitude_of(15.0 * kDeg, M_PI / 2);  // heading east
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR(R(1, 0), std::cos(15.0 * kDeg), 1e-12);   // x_b east ...
  EXPECT_NEAR(R(2, 0), -std::sin(15.0 * kDeg), 1e-12);  // ... and up
  EXPECT_NEAR(R(2, 1), 0.0, 1e-12);                     // y_b horizontal
  EXPECT_GT(R(2, 2), 0.0);                              // belly down-ish
}

TEST(LinearTransition, HoldsHeightWithThrustAndTracksThePitchRamp) {
  LinearTransitionParams p;
  LinearTransition lt(p);
  TransitionSchedule s;
  const Eigen::Quaterniond hover(attitude_of(M_PI / 2, 0.0));
  // On the reference at hover: a_T = g, no rate demand beyond the ramp's feed-forward (zero).
  LinearTransitionOutput o = lt.update(s, -1.0, Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::Zero(),
                                       hover, -10.0, 0.0, 0.02);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.thrust_acc_mps2, p.gravity_mps2, 1e-9);
  EXPECT_LT(o.body_rate_radps.norm(), 1e-6);
  // 1 m below the reference: more thrust.
  lt.reset();
  o = lt.update(s, -1.0, Eigen::Vector3d(0, 0, -9), Eigen::Vector3d::Zero(), hover, -10.0, 0.0,
                0.02);
  EXPECT_GT(o.thrust_acc_mps2, p.gravity_mps2 + 2.0);
  // Mid forward ramp, still at hover attitude: pitch the nose down towards the heading (north),
  // which is a negative rate about y_b.
  lt.reset();
  o = lt.update(s, 1.0, Eigen::Vector3d(0, 0, -10), Eigen::Vector3d::Zero(), hover, -10.0, 0.0,
                0.02);
  EXPECT_LT(o.body_rate_radps.y(), -0.5);
  EXPECT_LT(std::abs(o.body_rate_radps.x()) + std::abs(o.body_rate_radps.z()), 1e-6);
}

TEST(LinearTransition, NonFiniteInputGivesAnInvalidNeutralCommand) {
  LinearTransition lt(LinearTransitionParams{});
  const LinearTransitionOutput o = lt.update(
      TransitionSchedule{}, std::numeric_limits<double>::quiet_NaN(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), 0.0, 0.0, 0.02);
  EXPECT_FALSE(o.valid);
  EXPECT_TRUE(o.body_rate_radps.allFinite());
}

}  // namespace
}  // namespace apflight::linear_transition
