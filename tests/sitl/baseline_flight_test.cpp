// SPDX-License-Identifier: BSD-3-Clause
// The baseline controllers in closed loop through the real apflight-sitl binary (same bus,
// estimator, commander and 400 Hz loop as ap-mpc; only the trajectory controller differs), one
// short flight each, against error bounds a wrong controller (sign, frame, model) cannot meet.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/sitl_flight.hpp"

namespace {

using apflight::test_support::FlightRun;
using apflight::test_support::fly;

double phase_rmse(const FlightRun& r, const char* phase) {
  return r.metrics["phases"][phase]["rmse_m"].get<double>();
}

void expect_flown(const FlightRun& r) {
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(r.metrics.is_object()) << r.output;
  ASSERT_FALSE(r.metrics["crashed"].get<bool>()) << r.output;
  EXPECT_EQ(r.metrics["mpc_failures"].get<long>(), 0) << r.output;
  EXPECT_EQ(r.metrics["deadline_misses"]["rate_ctrl"].get<long>(), 0) << r.output;
}

}  // namespace

// hf-mpc knows the true model: on lyu_global at 8 m/s it tracks to 5 cm RMSE (measured 0.049 m).
TEST(BaselineFlight, HfMpcTracksTheCircleOnLyuGlobal) {
  const FlightRun r = fly("hf_mpc", "--controller hf-mpc --speed 8 --airframe lyu_global");
  expect_flown(r);
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.10) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.25) << r.output;
  EXPECT_LE(r.metrics["max_sideslip_deg"].get<double>(), 3.0) << r.output;
  EXPECT_GE(r.metrics["peak_speed_mps"].get<double>(), 7.5) << r.output;
}

// cascaded-pid on ma_bspline at 8 m/s (measured RMSE 0.041 m, MaxAE 0.073 m).
TEST(BaselineFlight, CascadedPidTracksTheCircleOnMaBspline) {
  const FlightRun r =
      fly("cascaded_pid", "--controller cascaded-pid --speed 8 --airframe ma_bspline");
  expect_flown(r);
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.10) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.20) << r.output;
  EXPECT_LE(r.metrics["max_sideslip_deg"].get<double>(), 3.0) << r.output;
  EXPECT_GE(r.metrics["peak_speed_mps"].get<double>(), 7.5) << r.output;
}

// phi-mpc flies, and it does use the planner's flat-plate c_z: on the phi_theory airframe, whose
// normal force is 1.5x the flat plate's, its level flight errs by ~0.27 m where ap-mpc's online
// estimate gives 0.04 m. Both bounds fail if the c_z source were not switched or were broken.
TEST(BaselineFlight, PhiMpcFliesWithThePlannerModelCz) {
  const FlightRun r = fly("phi_mpc", "--controller phi-mpc --speed 8 --airframe phi_theory");
  expect_flown(r);
  EXPECT_LE(r.metrics["rmse_m"].get<double>(), 0.35) << r.output;
  EXPECT_LE(r.metrics["maxae_m"].get<double>(), 0.6) << r.output;
  EXPECT_GE(phase_rmse(r, "level"), 0.15) << "c_z does not look like the phi model's";
}

// linear-transition flies the fast-transition mission (pitch ramps 90 -> 15 -> 90 deg with
// altitude hold) and lands: a wrong ramp sign or thrust law crashes or never reaches speed.
TEST(BaselineFlight, LinearTransitionFliesTheFastTransitions) {
  const FlightRun r = fly("linear_transition",
                          "--controller linear-transition --scenario transition_fast --speed 12 "
                          "--airframe lyu_global");
  expect_flown(r);
  EXPECT_GE(r.metrics["peak_speed_mps"].get<double>(), 11.0) << r.output;
  EXPECT_LE(r.metrics["peak_speed_mps"].get<double>(), 18.0) << r.output;
  EXPECT_LE(r.metrics["phases"]["forward_transition"]["maxae_m"].get<double>(), 3.0) << r.output;
}

TEST(BaselineFlight, UnknownControllerIsRejected) {
  const FlightRun r = fly("bad_controller", "--controller pid");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}
