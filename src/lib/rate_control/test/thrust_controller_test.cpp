// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/thrust_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "constants/constants.hpp"

using apflight::mixer::kThrust;
using apflight::rate_control::ThrustControlConfig;
using apflight::rate_control::ThrustControlInput;
using apflight::rate_control::ThrustController;
using apflight::rate_control::ThrustControlOutput;

namespace {

// Axial channel: first-order motor (tau = 0.076 s) on the collective; the accelerometer reads
// a_p,x = T / m + d with d the unmodelled axial aerodynamic acceleration (c_x V^2).
struct AxialResult {
  double final_error = 0.0;  // command - true specific force
  double max_error_last_second = 0.0;
};

AxialResult run_axial(const ThrustControlConfig& cfg, double command, double disturbance,
                      double duration_s) {
  ThrustController tc;
  EXPECT_TRUE(tc.configure(cfg));
  const double dt = 1.0 / cfg.sample_rate_hz;
  double thrust = cfg.mass_kg * apflight::kGravity_mps2;
  tc.reset(thrust / cfg.mass_kg);
  ThrustControlInput in;
  in.thrust_accel_sp_mps2 = command;
  AxialResult r;
  const int n = static_cast<int>(duration_s * cfg.sample_rate_hz);
  for (int k = 0; k < n; ++k) {
    const double accel = thrust / cfg.mass_kg + disturbance;
    in.specific_force_x_mps2 = accel;
    const auto out = tc.update(in);
    for (int s = 0; s < 10; ++s) thrust += dt / 10.0 * (out.thrust_n - thrust) / 0.076;
    const double err = command - (thrust / cfg.mass_kg + disturbance);
    if (k > n - static_cast<int>(cfg.sample_rate_hz))
      r.max_error_last_second = std::max(r.max_error_last_second, std::abs(err));
    r.final_error = err;
  }
  return r;
}

}  // namespace

TEST(ThrustController, RejectsConstantAxialDisturbance) {
  const ThrustControlConfig cfg;
  // drag-like axial disturbance of -1.5 m/s^2 (c_x V^2 at cruise) and a 12 m/s^2 command
  const auto r = run_axial(cfg, 12.0, -1.5, 6.0);
  EXPECT_LT(r.max_error_last_second, 1e-3);
  // the integrator is what removes it: a P-only loop keeps d / (1 + kp) = 1 m/s^2
  ThrustControlConfig p_only = cfg;
  p_only.ki_per_s = 0.0;
  const auto rp = run_axial(p_only, 12.0, -1.5, 6.0);
  EXPECT_NEAR(rp.final_error, 1.5 / (1.0 + cfg.kp), 1e-3);
}

TEST(ThrustController, DisturbanceRejectionIsQuickAndDamped) {
  const ThrustControlConfig cfg;
  const auto r = run_axial(cfg, apflight::kGravity_mps2, 2.0, 1.5);
  EXPECT_LT(r.max_error_last_second, 0.15);  // most of 2 m/s^2 gone within 0.5 s
}

TEST(ThrustController, IntegratorFreezesWhenMixerSaturates) {
  ThrustController tc;
  ThrustControlInput in;
  in.thrust_accel_sp_mps2 = 15.0;
  in.specific_force_x_mps2 = 10.0;  // persistent positive error
  in.saturation.upper[kThrust] = true;
  for (int k = 0; k < 400; ++k) tc.update(in);
  EXPECT_EQ(tc.integrator(), 0.0);
  in.saturation.upper[kThrust] = false;
  tc.update(in);
  EXPECT_GT(tc.integrator(), 0.0);
  // a lower saturation does not block an integrator that wants to increase
  in.saturation.lower[kThrust] = true;
  const double before = tc.integrator();
  tc.update(in);
  EXPECT_GT(tc.integrator(), before);
}

TEST(ThrustController, OutputClampAndBadInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ThrustController tc;
  ThrustControlInput in;
  in.thrust_accel_sp_mps2 = 11.0;
  in.specific_force_x_mps2 = 11.0;
  ThrustControlOutput ok;
  for (int k = 0; k < 800; ++k) ok = tc.update(in);
  // open loop (the measurement does not respond): P is zero once the filter has converged
  EXPECT_NEAR(ok.thrust_n, 2.0 * (11.0 + tc.integrator()), 1e-6);
  in.thrust_accel_sp_mps2 = nan;  // last good command is kept
  const auto held = tc.update(in);
  EXPECT_TRUE(held.input_invalid);
  EXPECT_NEAR(held.thrust_n, ok.thrust_n, 1e-6);
  in.thrust_accel_sp_mps2 = 11.0;
  in.specific_force_x_mps2 = std::numeric_limits<double>::infinity();
  const auto bad_meas = tc.update(in);
  EXPECT_TRUE(bad_meas.input_invalid);
  EXPECT_TRUE(std::isfinite(bad_meas.thrust_n));
  in.thrust_accel_sp_mps2 = 1e300;
  in.specific_force_x_mps2 = -1e300;
  const auto huge = tc.update(in);
  EXPECT_DOUBLE_EQ(huge.thrust_n, 48.0);
  EXPECT_TRUE(huge.input_invalid);  // -1e300 m/s^2 is outside the accelerometer range
  in.thrust_accel_sp_mps2 = -50.0;
  in.specific_force_x_mps2 = 0.0;
  EXPECT_DOUBLE_EQ(tc.update(in).thrust_n, 0.0);
}
