// SPDX-License-Identifier: BSD-3-Clause
// The high-fidelity MPC on a hover reference and along a level turn on the wind-tunnel airframe.
#include "hf_mpc/hf_mpc.hpp"

#include <gtest/gtest.h>
#include <limits>

#include "aero/airframe_loader.hpp"
#include "constants/constants.hpp"
#include "model_flatness/model_flatness.hpp"

namespace apflight::hf_mpc {
namespace {

std::unique_ptr<aero::AeroModel> lyu() {
  std::string err;
  auto m = aero::load_airframe("lyu_global", aero::default_airframe_dir(), &err);
  EXPECT_TRUE(m) << err;
  return m;
}

void set_constant_reference(HfMpc* mpc, const FlatSample& s) {
  for (int k = 0; k <= mpc->num_stages(); ++k) mpc->set_reference(k, s);
}

TEST(HfMpc, HoverOnTheReferenceNeedsGravityAndNoRates) {
  auto model = lyu();
  ASSERT_TRUE(model);
  HfMpc mpc(*model, HfMpcParams{}, flatness::FlatnessConfig{});
  ASSERT_TRUE(mpc.params_valid());
  FlatSample ref;
  ref.position_m = Eigen::Vector3d(0, 0, -10);
  set_constant_reference(&mpc, ref);
  HfMpcState st;
  st.position_m = ref.position_m;
  HfMpcOutput out;
  // First solve: learn the reference attitude, then fly exactly on it.
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  st.attitude = Eigen::Quaterniond(out.attitude_ref);
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  EXPECT_NEAR(out.thrust_acc_mps2, kGravity_mps2, 1e-3);
  EXPECT_LT(out.body_rate_radps.norm(), 1e-3);
  // 0.5 m below the reference: climb (more thrust); 0.5 m south of it: tilt north, i.e. the
  // thrust axis (up at hover) rotates towards north, a negative rate about y_b at heading north.
  st.position_m.z() += 0.5;
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  EXPECT_GT(out.thrust_acc_mps2, kGravity_mps2 + 0.5);
  st.position_m = ref.position_m + Eigen::Vector3d(-0.5, 0, 0);
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  EXPECT_LT(out.body_rate_radps.y(), -0.05);
}

TEST(HfMpc, LevelFlightOnTheReferenceReproducesTheModelThrust) {
  auto model = lyu();
  ASSERT_TRUE(model);
  HfMpc mpc(*model, HfMpcParams{}, flatness::FlatnessConfig{});
  // Straight and level at 12 m/s north: the reference attitude and thrust from the model.
  for (int k = 0; k <= mpc.num_stages(); ++k) {
    FlatSample s;
    s.position_m = Eigen::Vector3d(12.0 * k * mpc.stage_dt_s(), 0, -10);
    s.velocity_mps = Eigen::Vector3d(12, 0, 0);
    mpc.set_reference(k, s);
  }
  HfMpcState st;
  st.position_m = Eigen::Vector3d(0, 0, -10);
  st.velocity_mps = Eigen::Vector3d(12, 0, 0);
  HfMpcOutput out;
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  st.attitude = Eigen::Quaterniond(out.attitude_ref);
  ASSERT_TRUE(usable(mpc.solve(st, &out)));
  const auto fs = flatness::forward<double>(st.velocity_mps, Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero(), flatness::FlatnessConfig{});
  const auto m = model_flatness::attitude(*model, 2.0, fs, fs.alpha_rad);
  EXPECT_NEAR(out.alpha_ref_rad, m.alpha_rad, 1e-6);
  // lyu's small side force at beta = 0 is the only mismatch the residual term absorbs.
  EXPECT_NEAR(out.thrust_acc_mps2, m.thrust_acc_mps2, 0.1);
  EXPECT_LT(out.body_rate_radps.norm(), 0.1);
}

TEST(HfMpc, MissingReferenceOrNonFiniteStateIsRejected) {
  auto model = lyu();
  ASSERT_TRUE(model);
  HfMpc mpc(*model, HfMpcParams{}, flatness::FlatnessConfig{});
  HfMpcOutput out;
  EXPECT_EQ(mpc.solve(HfMpcState{}, &out), HfMpcStatus::kInvalidInput);  // no reference yet
  set_constant_reference(&mpc, FlatSample{});
  HfMpcState st;
  st.velocity_mps.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc.solve(st, &out), HfMpcStatus::kInvalidInput);
  EXPECT_TRUE(out.body_rate_radps.allFinite());
  HfMpcParams bad;
  bad.num_stages = 0;
  EXPECT_FALSE(HfMpc(*model, bad, flatness::FlatnessConfig{}).params_valid());
}

}  // namespace
}  // namespace apflight::hf_mpc
