// SPDX-License-Identifier: BSD-3-Clause
// External-moment observer: on its own against a rigid body with first-order motors (the
// estimate converges to the true external moment), and in the rate loop (a fast aerodynamic
// moment ramp, as in a tail-sitter pitch-up, is rejected far better than by the integrator).
#include "rate_control/moment_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mixer/mixer.hpp"
#include "rate_control/rate_controller.hpp"

using apflight::mixer::Mixer;
using apflight::mixer::Wrench;
using apflight::rate_control::MomentObserver;
using apflight::rate_control::MomentObserverConfig;
using apflight::rate_control::RateControlInput;
using apflight::rate_control::RateController;

namespace {

constexpr double kDt = 1.0 / 400.0;
constexpr double kMotorTau = 0.076;

// Rigid body (diagonal J, gyroscopic coupling) behind four first-order motors, 10 substeps.
struct Body {
  Eigen::Vector3d j{0.01715066, 0.01818037, 0.01987597};
  Eigen::Vector4d motor = Eigen::Vector4d::Constant(5.0);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  void step(const Mixer& mixer, const Eigen::Vector4d& thrust_cmd_n, const Eigen::Vector3d& ext) {
    for (int s = 0; s < 10; ++s) {
      const double h = kDt / 10.0;
      motor += h * (thrust_cmd_n - motor) / kMotorTau;
      const Eigen::Vector3d m = (mixer.effectiveness() * motor).tail<3>() + ext;
      w += h * (m - w.cross(j.cwiseProduct(w))).cwiseQuotient(j);
    }
  }
};

MomentObserverConfig observer_config(double cutoff_hz) {
  MomentObserverConfig c;
  c.cutoff_hz = cutoff_hz;
  c.motor_time_constant_s = kMotorTau;
  return c;
}

}  // namespace

TEST(MomentObserver, ConvergesToTheExternalMoment) {
  const Mixer mixer;
  MomentObserver obs;
  ASSERT_TRUE(obs.configure(observer_config(10.0)));
  Body body;
  const Eigen::Vector3d ext(0.02, -0.8, 0.3);
  Eigen::Vector3d last_moment = (mixer.effectiveness() * body.motor).tail<3>();
  for (int k = 0; k < 800; ++k) {  // 2 s of varying motor commands
    const double t = k * kDt;
    const Wrench demand(20.0, 0.01 * std::sin(3.0 * t), 0.3 * std::sin(5.0 * t),
                        -0.2 * std::cos(4.0 * t));
    obs.update(body.w, last_moment);
    const auto mixed = mixer.mix(demand);
    last_moment = mixed.achieved.tail<3>();
    body.step(mixer, mixed.thrust_n, ext);
  }
  // The body spins up (gyroscopic terms on); the estimate still sits on the true moment.
  EXPECT_GT(body.w.norm(), 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(obs.estimate()[i], ext[i], 0.02) << i;
}

TEST(MomentObserver, OffBadInputAndLimits) {
  MomentObserver obs;  // default: off
  EXPECT_FALSE(obs.enabled());
  EXPECT_TRUE(obs.update(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 1, 1)).isZero());
  MomentObserverConfig c = observer_config(10.0);
  c.limit_nm.setConstant(0.5);
  ASSERT_TRUE(obs.configure(c));
  obs.update(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int k = 0; k < 400; ++k) obs.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(-2, 0, 0));
  EXPECT_DOUBLE_EQ(obs.estimate().x(), 0.5);  // 2 N m of motor moment that does not turn it
  const Eigen::Vector3d held = obs.estimate();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(obs.update(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d::Zero()), held);
  EXPECT_EQ(obs.update(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, nan, 0)), held);
  obs.reset();
  EXPECT_TRUE(obs.estimate().isZero());
  MomentObserverConfig bad = c;
  bad.cutoff_hz = 250.0;  // above Nyquist
  EXPECT_FALSE(obs.configure(bad));
  bad = c;
  bad.inertia_kg_m2.x() = 0.0;
  EXPECT_FALSE(obs.configure(bad));
  bad = c;
  bad.limit_nm.y() = -1.0;
  EXPECT_FALSE(obs.configure(bad));
}

namespace {
// Hold zero rate while an external pitch moment ramps from 0 to -1.5 N m in 0.4 s and stays
// (the lyu_global pitching moment grows like this when alpha rises through 20-60 deg at
// 12 m/s). Largest |pitch rate| error, and the error 2.1 s after the ramp.
struct RampResult {
  double worst_rad_s = 0.0;
  double final_rad_s = 0.0;
};
RampResult pitch_rate_error_under_moment_ramp(double observer_hz) {
  const Mixer mixer;
  RateController rc;
  apflight::rate_control::RateControlConfig rcc;  // the module's defaults (RC_*)
  rcc.kp_per_s.setConstant(80.0);
  rcc.integrator_limit_rad_s2.setConstant(150.0);
  rcc.max_angular_accel_rad_s2.setConstant(400.0);
  EXPECT_TRUE(rc.configure(rcc));
  MomentObserver obs;
  EXPECT_TRUE(obs.configure(observer_config(observer_hz)));
  Body body;
  RateControlInput in;
  Eigen::Vector3d last_moment = (mixer.effectiveness() * body.motor).tail<3>();
  RampResult r;
  for (int k = 0; k < 1200; ++k) {
    const double t = k * kDt;
    const Eigen::Vector3d ext(0.0, -1.5 * std::clamp((t - 0.5) / 0.4, 0.0, 1.0), 0.0);
    in.rate_rad_s = body.w;
    in.external_moment_nm = obs.update(body.w, last_moment);
    const auto out = rc.update(in);
    const auto mixed =
        mixer.mix(Wrench(20.0, out.moment_nm.x(), out.moment_nm.y(), out.moment_nm.z()));
    in.saturation = mixed.saturation;
    last_moment = mixed.achieved.tail<3>();
    body.step(mixer, mixed.thrust_n, ext);
    r.worst_rad_s = std::max(r.worst_rad_s, std::abs(body.w.y()));
  }
  r.final_rad_s = std::abs(body.w.y());
  return r;
}
}  // namespace

TEST(MomentObserver, RejectsAMomentRampFarBetterThanTheIntegrator) {
  // The motor lag (76 ms) bounds what any observer can do; the integrator's slow pole (2.6 rad/s)
  // lets the ramp through and leaves a long tail.
  const RampResult integrator_only = pitch_rate_error_under_moment_ramp(0.0);
  const RampResult with_observer = pitch_rate_error_under_moment_ramp(10.0);
  EXPECT_GT(integrator_only.worst_rad_s, 0.6);
  EXPECT_LT(with_observer.worst_rad_s, 0.4 * integrator_only.worst_rad_s);
  EXPECT_GT(integrator_only.final_rad_s, 0.02);
  EXPECT_LT(with_observer.final_rad_s, 0.25 * integrator_only.final_rad_s);
}
