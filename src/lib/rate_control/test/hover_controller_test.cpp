// SPDX-License-Identifier: BSD-3-Clause
#include "rate_control/hover_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "constants/constants.hpp"

using apflight::rate_control::HoverController;
using apflight::rate_control::HoverInput;
using apflight::rate_control::HoverOutput;
using apflight::rate_control::VerticalMode;

namespace {

// Point mass with thrust along x_b and perfect rate tracking (the inner loops are tested on
// their own): checks the outer hover logic end to end.
struct Kinematic {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double accel_bias_down = 0.0;                             // unmodelled vertical acceleration
  Eigen::Vector2d wind_accel_ne = Eigen::Vector2d::Zero();  // steady horizontal force / mass
  void step(const HoverOutput& u, double dt) {
    const Eigen::Vector3d w = u.rate_sp_rad_s * dt;
    if (w.norm() > 0.0)
      q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
    const Eigen::Vector3d a = q * Eigen::Vector3d(u.thrust_accel_sp_mps2, 0.0, 0.0) +
                              Eigen::Vector3d(wind_accel_ne.x(), wind_accel_ne.y(),
                                              apflight::kGravity_mps2 + accel_bias_down);
    p += dt * v + 0.5 * dt * dt * a;
    v += dt * a;
  }
  HoverInput input(VerticalMode mode, double vz_sp = 0.0, bool with_position = false) const {
    HoverInput in;
    if (with_position) in.position_ne_m = p.head<2>();
    in.attitude = q;
    in.velocity_ned_mps = v;
    in.position_down_m = p.z();
    in.mode = mode;
    in.vertical_speed_down_sp_mps = vz_sp;
    return in;
  }
};

// Nose up (x_b = -z_ned) with the belly (z_b) pointing along heading psi.
Eigen::Quaterniond hover_attitude(double psi) {
  Eigen::Matrix3d r;
  const Eigen::Vector3d x(0, 0, -1), z(std::cos(psi), std::sin(psi), 0);
  r << x, z.cross(x), z;
  return Eigen::Quaterniond(r);
}

}  // namespace

TEST(HoverController, AtEquilibriumCommandsNothing) {
  HoverController hc;
  Kinematic k;
  k.q = hover_attitude(0.7);
  k.p.z() = -5.0;
  hc.reset(k.q, k.p.z());
  const auto out = hc.update(k.input(VerticalMode::kHoldAltitude));
  EXPECT_LT(out.rate_sp_rad_s.norm(), 1e-12);
  EXPECT_NEAR(out.thrust_accel_sp_mps2, apflight::kGravity_mps2, 1e-12);
  EXPECT_NEAR(hc.heading_ned().x(), std::cos(0.7), 1e-12);
}

TEST(HoverController, SmallTiltGivesProportionalRate) {
  HoverController hc;
  const Eigen::Quaterniond hover = hover_attitude(0.0);
  hc.reset(hover, 0.0);
  // pitched by +0.05 rad about y_b: the command turns back, rate = -K_y * 0.05 (small angle)
  Kinematic k;
  k.q = hover * Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()));
  const auto out = hc.update(k.input(VerticalMode::kHoldAltitude));
  EXPECT_NEAR(out.rate_sp_rad_s.y(), -hc.config().attitude_gain_per_s.y() * 2.0 * std::sin(0.025),
              1e-9);
  EXPECT_NEAR(out.rate_sp_rad_s.x(), 0.0, 1e-9);
  EXPECT_NEAR(out.rate_sp_rad_s.z(), 0.0, 1e-9);
  // tilted thrust axis: a_T compensates 1 / cos(tilt)
  EXPECT_NEAR(out.thrust_accel_sp_mps2, apflight::kGravity_mps2 / std::cos(0.05), 1e-9);
}

TEST(HoverController, RecoversFromLevelFlightToNoseUpHover) {
  HoverController hc;
  Kinematic k;  // identity: level flight, nose north, belly down
  k.p.z() = -20.0;
  hc.reset(k.q, k.p.z());
  EXPECT_NEAR(hc.heading_ned().x(), 1.0, 1e-12);  // nose direction becomes the belly direction
  const double dt = 1.0 / 400.0;
  double min_down = k.p.z(), max_down = k.p.z();
  for (int i = 0; i < 400 * 10; ++i) {
    k.step(hc.update(k.input(VerticalMode::kHoldAltitude)), dt);
    min_down = std::min(min_down, k.p.z());
    max_down = std::max(max_down, k.p.z());
  }
  const Eigen::Vector3d x_b = k.q * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z_b = k.q * Eigen::Vector3d::UnitZ();
  EXPECT_GT(-x_b.z(), std::cos(0.01));
  EXPECT_GT(z_b.x(), 0.999);  // heading held
  EXPECT_NEAR(k.p.z(), -20.0, 0.02);
  EXPECT_LT(k.v.norm(), 0.02);
  EXPECT_LT(max_down - (-20.0), 3.0);  // bounded altitude loss during the pitch-up
}

TEST(HoverController, VerticalSpeedModeClimbsAndDescends) {
  HoverController hc;
  Kinematic k;
  k.q = hover_attitude(-1.0);
  hc.reset(k.q, 0.0);
  const double dt = 1.0 / 400.0;
  for (int i = 0; i < 400 * 4; ++i)
    k.step(hc.update(k.input(VerticalMode::kVerticalSpeed, -1.0)), dt);
  EXPECT_NEAR(k.v.z(), -1.0, 0.01);
  for (int i = 0; i < 400 * 4; ++i)
    k.step(hc.update(k.input(VerticalMode::kVerticalSpeed, 0.7)), dt);
  EXPECT_NEAR(k.v.z(), 0.7, 0.01);
  // switching to hold latches the altitude at the switch
  const double at_switch = k.p.z();
  for (int i = 0; i < 400 * 6; ++i) k.step(hc.update(k.input(VerticalMode::kHoldAltitude)), dt);
  EXPECT_NEAR(hc.hold_altitude_down_m(), at_switch, 1e-12);
  EXPECT_NEAR(k.p.z(), at_switch, 0.05);
  // descent faster than the limit is clamped
  for (int i = 0; i < 400 * 4; ++i)
    k.step(hc.update(k.input(VerticalMode::kVerticalSpeed, 9.0)), dt);
  EXPECT_NEAR(k.v.z(), hc.config().max_descent_speed_mps, 0.01);
}

TEST(HoverController, VerticalIntegratorRemovesBias) {
  for (double ki : {0.0, 0.5}) {
    apflight::rate_control::HoverControlConfig cfg;
    cfg.vertical_speed_ki_per_s2 = ki;
    HoverController hc;
    ASSERT_TRUE(hc.configure(cfg));
    Kinematic k;
    k.q = hover_attitude(0.0);
    k.accel_bias_down = 0.5;
    hc.reset(k.q, 0.0);
    for (int i = 0; i < 400 * 40; ++i)
      k.step(hc.update(k.input(VerticalMode::kHoldAltitude)), 1.0 / 400.0);
    // P-P: offset = bias / (k_v k_alt); PI: none
    const double expected =
        ki > 0.0 ? 0.0 : 0.5 / (cfg.vertical_speed_gain_per_s * cfg.altitude_gain_per_s);
    EXPECT_NEAR(k.p.z(), expected, 5e-3) << "ki " << ki;
  }
}

TEST(HoverController, HorizontalDriftIsDampedWithinTiltLimit) {
  HoverController hc;
  Kinematic k;
  k.q = hover_attitude(0.0);
  k.v = {6.0, -3.0, 0.0};
  hc.reset(k.q, 0.0);
  const double dt = 1.0 / 400.0;
  double max_tilt = 0.0;
  for (int i = 0; i < 400 * 12; ++i) {
    const auto out = hc.update(k.input(VerticalMode::kHoldAltitude));
    const Eigen::Vector3d xd = out.attitude_sp * Eigen::Vector3d::UnitX();
    max_tilt = std::max(max_tilt, std::acos(std::clamp(-xd.z(), -1.0, 1.0)));
    k.step(out, dt);
  }
  EXPECT_LE(max_tilt, hc.config().max_tilt_rad + 1e-9);
  EXPECT_LT(k.v.head<2>().norm(), 0.05);
}

TEST(HoverController, BadInputsGiveSafeOutput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  HoverController hc;
  hc.reset(hover_attitude(0.0), -3.0);
  HoverInput in;
  in.attitude = Eigen::Quaterniond(nan, 0, 0, 0);
  in.velocity_ned_mps = {nan, 0.0, 0.0};
  in.position_down_m = std::numeric_limits<double>::infinity();
  const auto out = hc.update(in);
  EXPECT_TRUE(out.attitude_invalid);
  EXPECT_TRUE(out.vertical_invalid);
  EXPECT_TRUE(out.rate_sp_rad_s.isZero());
  EXPECT_NEAR(out.thrust_accel_sp_mps2, apflight::kGravity_mps2, 1e-12);
  in.attitude = Eigen::Quaterniond(0, 0, 0, 0);  // zero quaternion
  EXPECT_TRUE(hc.update(in).attitude_invalid);
  // an unnormalised but valid quaternion is accepted
  in.attitude = hover_attitude(0.0);
  in.attitude.coeffs() *= 1.3;
  in.velocity_ned_mps.setZero();
  in.position_down_m = -3.0;
  const auto ok = hc.update(in);
  EXPECT_FALSE(ok.attitude_invalid);
  EXPECT_LT(ok.rate_sp_rad_s.norm(), 1e-9);
}

// A steady wind force (1.5 m/s^2, about what 4 m/s of wind does to a hovering tail-sitter's
// wing): with position the vehicle returns to where it was when the controller took over and
// stays there (the integrator holds the wind); without, it only damps and drifts downwind.
TEST(HoverController, PositionHoldRejectsASteadyWindForce) {
  const double dt = 1.0 / 400.0;
  for (bool with_position : {true, false}) {
    HoverController hc;
    Kinematic k;
    k.q = hover_attitude(0.3);
    k.p = {2.0, -1.0, -5.0};
    k.wind_accel_ne = {1.5, -0.6};
    hc.reset(k.q, k.p.z());
    double max_error = 0.0;
    for (int i = 0; i < 400 * 40; ++i) {
      k.step(hc.update(k.input(VerticalMode::kHoldAltitude, 0.0, with_position)), dt);
      max_error = std::max(max_error, (k.p.head<2>() - Eigen::Vector2d(2.0, -1.0)).norm());
    }
    const double error = (k.p.head<2>() - Eigen::Vector2d(2.0, -1.0)).norm();
    if (with_position) {
      EXPECT_TRUE(hc.holds_position());
      EXPECT_LT(error, 0.02);
      EXPECT_LT(max_error, 2.0);
      EXPECT_LT(k.v.norm(), 0.01);
      EXPECT_NEAR(hc.horizontal_integrator_mps2().x(), -1.5, 0.02);
      EXPECT_NEAR(hc.horizontal_integrator_mps2().y(), 0.6, 0.02);
    } else {
      EXPECT_FALSE(hc.holds_position());
      EXPECT_GT(error, 20.0);  // drifting at force / damping gain, about 1.3 m/s
    }
    EXPECT_NEAR(k.p.z(), -5.0, 0.05);
  }
}

// Entered at speed (the fallback out of fast flight), the controller slows the vehicle first
// and holds where it became slow, never flying back to where the fallback began.
TEST(HoverController, FastEntryLatchesTheHoldPointOnceSlow) {
  HoverController hc;
  Kinematic k;
  k.q = hover_attitude(0.0);
  k.v = {8.0, 0.0, 0.0};
  hc.reset(k.q, 0.0);
  const double dt = 1.0 / 400.0;
  double min_north = 0.0;
  bool latched_slow = false;
  for (int i = 0; i < 400 * 40; ++i) {
    const bool before = hc.holds_position();
    k.step(hc.update(k.input(VerticalMode::kHoldAltitude, 0.0, true)), dt);
    if (!before && hc.holds_position()) {
      latched_slow = k.v.head<2>().norm() <= hc.config().position_latch_speed_mps + 0.05;
      EXPECT_GT(hc.hold_position_ne_m().x(), 10.0);
    }
    if (hc.holds_position()) min_north = std::min(min_north, k.p.x() - hc.hold_position_ne_m().x());
  }
  EXPECT_TRUE(latched_slow);
  EXPECT_GT(min_north, -1.0);  // overshoots back past the latch point by less than 1 m
  EXPECT_LT((k.p.head<2>() - hc.hold_position_ne_m()).norm(), 0.02);
}

// Near the ground while landing, a hold point left behind (an estimate that jumped at
// touchdown) must not tilt the vehicle: only speed damping and the learnt wind force act.
TEST(HoverController, NearTheGroundThePositionLoopStops) {
  for (bool near_ground : {false, true}) {
    HoverController hc;
    Kinematic k;
    k.q = hover_attitude(0.0);
    hc.reset(k.q, 0.0);
    HoverInput in = k.input(VerticalMode::kVerticalSpeed, 0.5, true);
    hc.update(in);  // latches the hold point here
    ASSERT_TRUE(hc.holds_position());
    in.position_ne_m = Eigen::Vector2d(2.0, -1.0);  // now 2.2 m away, at rest
    in.near_ground = near_ground;
    const HoverOutput out = hc.update(in);
    const Eigen::Vector3d xd = out.attitude_sp * Eigen::Vector3d::UnitX();
    const double tilt = std::acos(std::clamp(-xd.z(), -1.0, 1.0));
    if (near_ground) {
      EXPECT_LT(tilt, 1e-9);
    } else {
      EXPECT_GT(tilt, 0.1);  // leaning back towards the hold point
    }
  }
}
