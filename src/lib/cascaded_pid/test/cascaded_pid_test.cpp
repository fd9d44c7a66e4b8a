// SPDX-License-Identifier: BSD-3-Clause
#include "cascaded_pid/cascaded_pid.hpp"

#include <gtest/gtest.h>
#include <limits>

#include "aero/airframe_loader.hpp"
#include "constants/constants.hpp"
#include "model_flatness/model_flatness.hpp"

namespace apflight::cascaded_pid {
namespace {

std::unique_ptr<aero::AeroModel> ma() {
  std::string err;
  auto m = aero::load_airframe("ma_bspline", aero::default_airframe_dir(), &err);
  EXPECT_TRUE(m) << err;
  return m;
}

TEST(CascadedPid, OnTheReferenceItCommandsTheModelThrustAndNoCorrection) {
  auto model = ma();
  ASSERT_TRUE(model);
  CascadedPid pid(*model, CascadedPidParams{}, flatness::FlatnessConfig{});
  ReferenceSample ref;
  ref.position_m = Eigen::Vector3d(0, 0, -10);
  ref.velocity_mps = Eigen::Vector3d(10, 0, 0);
  const auto fs = flatness::forward<double>(ref.velocity_mps, ref.acceleration_mps2, ref.jerk_mps3,
                                            flatness::FlatnessConfig{});
  const auto m = model_flatness::attitude(*model, 2.0, fs, fs.alpha_rad);
  ASSERT_TRUE(m.root_found);
  VehicleState st;
  st.position_m = ref.position_m;
  st.velocity_mps = ref.velocity_mps;
  st.attitude = Eigen::Quaterniond(m.R_b);
  const CascadedPidOutput o = pid.update(st, ref, ref, 0.02, 0.02);
  ASSERT_TRUE(o.valid);
  EXPECT_NEAR(o.alpha_sp_rad, m.alpha_rad, 1e-6);
  EXPECT_NEAR(o.thrust_acc_mps2, m.thrust_acc_mps2, 1e-6);
  EXPECT_LT(o.body_rate_radps.norm(), 1e-6);
}

TEST(CascadedPid, PositionErrorsGiveRestoringCommands) {
  auto model = ma();
  ASSERT_TRUE(model);
  CascadedPid pid(*model, CascadedPidParams{}, flatness::FlatnessConfig{});
  ReferenceSample ref;
  ref.position_m = Eigen::Vector3d(0, 0, -10);
  VehicleState st;
  st.attitude =
      Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));  // nose up
  st.position_m = ref.position_m + Eigen::Vector3d(0, 0, 0.5);                    // 0.5 m low
  CascadedPidOutput o = pid.update(st, ref, ref, 0.02, 0.02);
  EXPECT_GT(o.thrust_acc_mps2, kGravity_mps2 + 1.0);
  pid.reset();
  st.position_m = ref.position_m + Eigen::Vector3d(-0.5, 0, 0);  // 0.5 m south: tilt north
  o = pid.update(st, ref, ref, 0.02, 0.02);
  EXPECT_GT(o.attitude_sp.col(0).x(), 0.1);  // thrust axis leans north
  EXPECT_LT(o.body_rate_radps.y(), -0.1);
}

TEST(CascadedPid, RejectsBadParametersAndInput) {
  CascadedPidParams p;
  p.kp_per_s2.x() = -1.0;
  EXPECT_FALSE(valid(p));
  EXPECT_TRUE(valid(CascadedPidParams{}));
  auto model = ma();
  ASSERT_TRUE(model);
  CascadedPid pid(*model, CascadedPidParams{}, flatness::FlatnessConfig{});
  VehicleState st;
  st.position_m.x() = std::numeric_limits<double>::quiet_NaN();
  const CascadedPidOutput o = pid.update(st, ReferenceSample{}, ReferenceSample{}, 0.02, 0.02);
  EXPECT_FALSE(o.valid);
  EXPECT_TRUE(o.body_rate_radps.allFinite());
}

}  // namespace
}  // namespace apflight::cascaded_pid
