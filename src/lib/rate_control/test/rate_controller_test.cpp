// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/rate_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

using apflight::mixer::kMomentY;
using apflight::rate_control::RateControlConfig;
using apflight::rate_control::RateControlInput;
using apflight::rate_control::RateController;
using apflight::rate_control::RateControlOutput;

namespace {

// Single body axis (y_b): J dw/dt = M + M_dist, with a first-order motor lag on the moment
// (tau = 0.076 s) and an optional actuator limit reported back as mixer saturation.
struct AxisPlant {
  double inertia = 0.01818037;
  double tau_s = 0.076;
  double rate = 0.0;
  double moment = 0.0;
  void step(double moment_cmd, double disturbance_nm, double dt) {
    const int sub = 10;
    const double h = dt / sub;
    for (int i = 0; i < sub; ++i) {
      rate += h * (moment + disturbance_nm) / inertia;
      moment += h * (moment_cmd - moment) / tau_s;
    }
  }
};

struct StepResult {
  double overshoot = 0.0;      // relative
  double settle_time_s = 0.0;  // last exit from the +-band
  double peak_integrator = 0.0;
};

StepResult run_step(const RateControlConfig& cfg, double step, double duration_s, double band,
                    double moment_limit_nm, bool report_saturation) {
  RateController rc;
  EXPECT_TRUE(rc.configure(cfg));
  AxisPlant plant;
  plant.inertia = cfg.inertia_kg_m2[1];
  const double dt = 1.0 / cfg.sample_rate_hz;
  RateControlInput in;
  rc.update(in);  // at rest before the step (primes the setpoint prefilter at 0)
  StepResult r;
  double peak = 0.0;
  const int n = static_cast<int>(duration_s * cfg.sample_rate_hz);
  for (int k = 0; k < n; ++k) {
    in.rate_sp_rad_s = {0.0, step, 0.0};
    in.rate_rad_s = {0.0, plant.rate, 0.0};
    const auto out = rc.update(in);
    const double cmd = out.moment_nm[1];
    const double applied = std::clamp(cmd, -moment_limit_nm, moment_limit_nm);
    in.saturation = {};
    if (report_saturation) {
      in.saturation.upper[kMomentY] = cmd > moment_limit_nm;
      in.saturation.lower[kMomentY] = cmd < -moment_limit_nm;
    }
    plant.step(applied, 0.0, dt);
    peak = std::max(peak, plant.rate);
    if (std::abs(plant.rate - step) > band * std::abs(step)) r.settle_time_s = (k + 1) * dt;
    r.peak_integrator = std::max(r.peak_integrator, std::abs(rc.integrator()[1]));
  }
  r.overshoot = peak / step - 1.0;
  return r;
}

}  // namespace

TEST(RateController, StepSettlesFastWithSmallOvershoot) {
  const RateControlConfig cfg;
  const auto r = run_step(cfg, 0.5, 2.0, 0.02, 1e9, true);
  EXPECT_LT(r.overshoot, 0.20);
  EXPECT_LT(r.settle_time_s, 0.30) << "2 % band";
  // the same holds on the other axes' inertia (gains are in acceleration units)
  RateControlConfig heavy = cfg;
  heavy.inertia_kg_m2 = {0.01987597, 0.01987597, 0.01987597};
  const auto r2 = run_step(heavy, -0.5, 2.0, 0.02, 1e9, true);
  EXPECT_LT(r2.overshoot, 0.20);
  EXPECT_LT(r2.settle_time_s, 0.30);
}

TEST(RateController, RobustToMotorTimeConstantAndPrefilterRemovesTail) {
  // the real motor may be 30 % faster or slower than the model behind the prefilter
  for (double tau : {0.053, 0.099}) {
    RateControlConfig cfg;
    RateController rc;
    ASSERT_TRUE(rc.configure(cfg));
    AxisPlant plant;
    plant.tau_s = tau;
    RateControlInput in;
    rc.update(in);
    double peak = 0.0, settle = 0.0;
    for (int k = 0; k < 800; ++k) {
      in.rate_sp_rad_s = {0.5, 0.0, 0.0};
      in.rate_rad_s = {plant.rate, 0.0, 0.0};
      plant.step(rc.update(in).moment_nm.x(), 0.0, 1.0 / 400.0);
      peak = std::max(peak, plant.rate);
      if (std::abs(plant.rate - 0.5) > 0.025) settle = (k + 1) / 400.0;
    }
    EXPECT_LT(peak / 0.5 - 1.0, 0.20) << "tau " << tau;
    EXPECT_LT(settle, 0.30) << "tau " << tau;
  }
  // without the prefilter the slow integral pole leaves a tail outside the 2 % band
  RateControlConfig raw;
  raw.cancel_integral_tail = false;
  const auto tail = run_step(raw, 0.5, 2.0, 0.02, 1e9, true);
  const auto shaped = run_step(RateControlConfig{}, 0.5, 2.0, 0.02, 1e9, true);
  EXPECT_GT(tail.settle_time_s, shaped.settle_time_s + 0.1);
}

TEST(RateController, PrefilterGainCancelsTheSlowRoot) {
  const double kp = 45.0, ki = 100.0, kd = 1.8, tau = 0.076;
  const double b = apflight::rate_control::integral_tail_prefilter_gain(kp, ki, kd, tau);
  ASSERT_GT(b, 0.0);
  ASSERT_LT(b, 1.0);
  const double p = ki / (kp * b);  // the root the gain was built for
  EXPECT_NEAR(((-tau * p + (1.0 + kd)) * p - kp) * p + ki, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(apflight::rate_control::integral_tail_prefilter_gain(kp, 0.0, kd, tau), 1.0);
}

TEST(RateController, RejectsConstantDisturbanceTorque) {
  RateController rc;
  AxisPlant plant;
  RateControlInput in;
  for (int k = 0; k < 1600; ++k) {
    in.rate_sp_rad_s = {0.0, 0.2, 0.0};
    in.rate_rad_s = {0.0, plant.rate, 0.0};
    plant.step(rc.update(in).moment_nm.y(), 0.1, 1.0 / 400.0);  // 0.1 N m aerodynamic moment
  }
  EXPECT_NEAR(plant.rate, 0.2, 1e-4);
  EXPECT_NEAR(rc.integrator().y(), -0.1 / plant.inertia, 1e-3);
}

TEST(RateController, IntegratorFreezesUnderSaturation) {
  const RateControlConfig cfg;
  // 3 rad/s step with only 0.03 N m available (1.65 rad/s^2): ~2 s at the limit.
  const auto with_flags = run_step(cfg, 3.0, 5.0, 0.05, 0.03, true);
  const auto without_flags = run_step(cfg, 3.0, 5.0, 0.05, 0.03, false);
  // Ideal: ~1.8 s at the acceleration limit (3 rad/s / 1.65 rad/s^2), then no overshoot.
  EXPECT_LT(with_flags.peak_integrator, 2.0);
  EXPECT_LT(with_flags.overshoot, 0.02);
  EXPECT_LT(with_flags.settle_time_s, 1.95);
  // the same run without the flags winds the integrator up to its limit: the test would catch
  // a broken freeze
  EXPECT_GT(without_flags.peak_integrator, 10.0);
  EXPECT_GT(without_flags.settle_time_s, with_flags.settle_time_s + 0.3);
  EXPECT_GT(without_flags.overshoot, 3.0 * with_flags.overshoot + 0.05);
}

TEST(RateController, DerivativeOnMeasurementNoKick) {
  RateControlConfig cfg;
  cfg.output_filter_order = 0;  // see the PID output directly
  cfg.cancel_integral_tail = false;
  RateController rc;
  ASSERT_TRUE(rc.configure(cfg));
  RateControlInput in;
  for (int k = 0; k < 10; ++k) rc.update(in);
  // setpoint step of 0.5 rad/s: P and one I step only (a D on the error would add kd*0.5*400 = 10)
  in.rate_sp_rad_s = {0.5, 0.5, 0.5};
  const auto out = rc.update(in);
  const double expected = cfg.kp_per_s[0] * 0.5 + cfg.ki_per_s2[0] * 0.5 / cfg.sample_rate_hz;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.angular_accel_sp_rad_s2[i], expected, 1e-12);

  // a measurement step of the same size does produce a derivative response
  RateController rc2;
  ASSERT_TRUE(rc2.configure(cfg));
  RateControlInput in2;
  for (int k = 0; k < 10; ++k) rc2.update(in2);
  in2.rate_rad_s = {-0.05, -0.05, -0.05};
  const auto out2 = rc2.update(in2);
  const double alpha =
      1.0 - std::exp(-2.0 * std::numbers::pi * cfg.derivative_cutoff_hz / cfg.sample_rate_hz);
  const double d_term = cfg.kd[0] * alpha * 0.05 * cfg.sample_rate_hz;
  EXPECT_NEAR(out2.angular_accel_sp_rad_s2[0], 0.1 * expected + d_term, 1e-9);
}

TEST(RateController, GyroscopicFeedForward) {
  RateControlConfig cfg;
  RateController rc;
  ASSERT_TRUE(rc.configure(cfg));
  RateControlInput in;
  in.rate_rad_s = {1.0, -2.0, 3.0};
  in.rate_sp_rad_s = in.rate_rad_s;  // no error: no P, I; constant: no D
  RateControlOutput out;
  for (int k = 0; k < 5; ++k) out = rc.update(in);
  const Eigen::Vector3d j = cfg.inertia_kg_m2;
  const Eigen::Vector3d w = in.rate_rad_s;
  const Eigen::Vector3d expected(w.y() * w.z() * (j.z() - j.y()), w.z() * w.x() * (j.x() - j.z()),
                                 w.x() * w.y() * (j.y() - j.x()));
  EXPECT_TRUE(out.moment_nm.isApprox(expected, 1e-12)) << out.moment_nm.transpose();
  // feed-forward angular acceleration is passed through J (after the output filter settles)
  in.angular_accel_ff_rad_s2 = {2.0, 0.0, 0.0};
  for (int k = 0; k < 400; ++k) out = rc.update(in);
  EXPECT_NEAR(out.moment_nm.x(), expected.x() + 2.0 * j.x(), 1e-9);
}

TEST(RateController, NonFiniteInputsGiveSafeOutputAndFlag) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  RateController a;
  RateController b;
  RateControlInput good;
  good.rate_sp_rad_s = {0.2, 0.1, -0.3};
  good.rate_rad_s = {0.05, -0.02, 0.01};
  for (int k = 0; k < 20; ++k) {
    a.update(good);
    b.update(good);
  }
  RateControlInput bad = good;
  bad.rate_rad_s = {nan, inf, -inf};
  const auto out_bad = a.update(bad);
  const auto out_good = b.update(good);  // a bad gyro sample is replaced by the last good one
  EXPECT_TRUE(out_bad.input_invalid);
  EXPECT_FALSE(out_good.input_invalid);
  EXPECT_TRUE(out_bad.moment_nm.isApprox(out_good.moment_nm, 1e-12));
  bad = good;
  bad.rate_sp_rad_s = {nan, inf, 0.0};
  bad.angular_accel_ff_rad_s2 = {nan, 0.0, inf};
  const auto out2 = a.update(bad);
  EXPECT_TRUE(out2.input_invalid);
  EXPECT_TRUE(out2.moment_nm.allFinite());
  // huge but finite gyro values cannot overflow the output into inf/NaN
  bad = good;
  bad.rate_rad_s = {1e200, -1e200, 1e200};
  const auto out3 = a.update(bad);
  EXPECT_TRUE(out3.moment_nm.allFinite());
  EXPECT_TRUE(out3.angular_accel_sp_rad_s2.allFinite());
}

TEST(RateController, RejectsBadConfiguration) {
  RateController rc;
  RateControlConfig cfg;
  cfg.kp_per_s.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(rc.configure(cfg));
  cfg = RateControlConfig{};
  cfg.inertia_kg_m2.y() = 0.0;
  EXPECT_FALSE(rc.configure(cfg));
  cfg = RateControlConfig{};
  cfg.output_cutoff_hz = 300.0;  // above Nyquist at 400 Hz
  EXPECT_FALSE(rc.configure(cfg));
  EXPECT_TRUE(rc.configure(RateControlConfig{}));
}
