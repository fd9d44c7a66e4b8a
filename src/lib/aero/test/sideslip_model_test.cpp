// SPDX-License-Identifier: BSD-3-Clause
// The sideslip wrench (sideslip_model.hpp) alone and composed by load_airframe with phi_theory
// and ma_bspline: signs (side force against the sideslip, weathercock yaw, dihedral roll), zero
// and unchanged airframe at beta = 0, odd in beta, its derivatives at beta = 0 equal to the
// stated C_Y_beta, C_n_beta, C_l_beta, continuity and bounded slopes (also across the span
// axis, where alpha is undefined), finiteness at every finite input, and the magnitudes
// against lyu_global's own identified sideslip terms at the same dynamic pressure.
#include "aero/sideslip_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "aero/air_angles.hpp"
#include "aero/airframe_loader.hpp"
#include "constants/constants.hpp"

namespace {

namespace aero = apflight::aero;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct Airframe {
  std::unique_ptr<aero::AeroModel> composed;  // load_airframe (the plant's)
  std::unique_ptr<aero::AeroModel> bare;      // the data model alone
};

Airframe load(const char* name) {
  Airframe a;
  std::string error;
  a.composed = aero::load_airframe(name, aero::default_airframe_dir(), &error);
  EXPECT_TRUE(a.composed) << error;
  aero::AirframeOptions bare;
  bare.sideslip = false;
  a.bare = aero::load_airframe(name, aero::default_airframe_dir(), &error, bare);
  EXPECT_TRUE(a.bare) << error;
  return a;
}

class Sideslip : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    airframe_ = load(GetParam());
    ASSERT_TRUE(airframe_.composed && airframe_.bare);
  }
  // The composed wrench minus the data model's: the sideslip part.
  aero::AeroWrench side(double speed, double alpha, double beta) const {
    const aero::AeroWrench c = aero::wrench_at(*airframe_.composed, speed, alpha, beta);
    const aero::AeroWrench b = aero::wrench_at(*airframe_.bare, speed, alpha, beta);
    return {c.force_b_n - b.force_b_n, c.moment_b_nm - b.moment_b_nm};
  }
  Airframe airframe_;
};

const aero::SideslipParams kParams;

double dynamic_pressure(double speed) {
  return 0.5 * kParams.air_density_kg_per_m3 * speed * speed;
}

TEST_P(Sideslip, ComposedByTheLoaderUnderTheDataModelsName) {
  EXPECT_STREQ(airframe_.composed->name(), GetParam());
  const auto* composed = dynamic_cast<const aero::SideslipAirframe*>(airframe_.composed.get());
  ASSERT_NE(composed, nullptr);
  EXPECT_STREQ(composed->base().name(), GetParam());
  EXPECT_EQ(dynamic_cast<const aero::SideslipAirframe*>(airframe_.bare.get()), nullptr);
}

TEST_P(Sideslip, ZeroAtZeroSideslipForEveryAlpha) {
  for (double speed : {0.0, 0.3, 0.5, 3.0, 12.0, 40.0}) {
    for (int deg = -180; deg <= 180; deg += 5) {
      const Vector3d v = aero::air_velocity_b(speed, deg * kDeg, 0.0);
      const aero::AeroWrench c = airframe_.composed->wrench(v);
      const aero::AeroWrench b = airframe_.bare->wrench(v);
      // Exactly the data model: still-air coordinated flight is unchanged.
      EXPECT_EQ(c.force_b_n, b.force_b_n) << speed << " " << deg;
      EXPECT_EQ(c.moment_b_nm, b.moment_b_nm) << speed << " " << deg;
    }
  }
}

TEST_P(Sideslip, SideForceOpposesTheSideslipAtEveryAttitude) {
  for (double speed : {1.0, 12.0, 30.0}) {
    for (int deg = -180; deg <= 180; deg += 10) {
      for (double b : {0.5, 5.0, 20.0, 60.0, 89.0, 90.0}) {
        for (double sign : {-1.0, 1.0}) {
          const double beta = sign * b * kDeg;
          const aero::AeroWrench w = side(speed, deg * kDeg, beta);
          EXPECT_LT(w.force_b_n.y() * sign, 0.0) << speed << " " << deg << " " << b;
          // Only a side force: the data model's x and z forces and pitch moment are its own.
          EXPECT_EQ(w.force_b_n.x(), 0.0);
          EXPECT_EQ(w.force_b_n.z(), 0.0);
          EXPECT_EQ(w.moment_b_nm.y(), 0.0);
        }
      }
    }
  }
}

TEST_P(Sideslip, YawMomentIsWeathercockStable) {
  // beta > 0: air from the right; the fins behind the CG turn the nose (+x) towards it (+z).
  for (double speed : {1.0, 12.0, 30.0}) {
    for (int deg = -180; deg <= 180; deg += 10) {
      for (double b : {0.5, 5.0, 20.0, 60.0, 90.0}) {
        EXPECT_GT(side(speed, deg * kDeg, b * kDeg).moment_b_nm.z(), 0.0) << deg << " " << b;
        EXPECT_LT(side(speed, deg * kDeg, -b * kDeg).moment_b_nm.z(), 0.0) << deg << " " << b;
      }
    }
  }
}

TEST_P(Sideslip, RollMomentIsAStableDihedralEffectWithLift) {
  // With lift (F_z < 0, normal force towards -z) the windward wing rises: beta > 0 rolls left.
  int lifting = 0;
  for (double deg = 2.0; deg <= 90.0; deg += 4.0) {
    for (double b : {1.0, 5.0, 20.0, 45.0}) {
      const double fz = aero::wrench_at(*airframe_.bare, 12.0, deg * kDeg, b * kDeg).force_b_n.z();
      ASSERT_LT(fz, 0.0) << deg;
      ++lifting;
      EXPECT_LT(side(12.0, deg * kDeg, b * kDeg).moment_b_nm.x(), 0.0) << deg << " " << b;
      EXPECT_GT(side(12.0, deg * kDeg, -b * kDeg).moment_b_nm.x(), 0.0) << deg << " " << b;
    }
  }
  EXPECT_GT(lifting, 40);
  // Negative lift reverses it (as C_l_beta proportional to C_L), and with the air along the
  // span there is none (the wing is edge-on).
  const double fz = aero::wrench_at(*airframe_.bare, 12.0, -30 * kDeg, 10 * kDeg).force_b_n.z();
  ASSERT_GT(fz, 0.0);
  EXPECT_GT(side(12.0, -30 * kDeg, 10 * kDeg).moment_b_nm.x(), 0.0);
  EXPECT_NEAR(side(12.0, 0.4, 90 * kDeg).moment_b_nm.x(), 0.0, 1e-12);
}

TEST_P(Sideslip, OddInBeta) {
  for (double speed : {2.0, 12.0}) {
    for (int deg = -180; deg <= 180; deg += 15) {
      for (double b : {3.0, 30.0, 75.0, 90.0}) {
        const aero::AeroWrench p = side(speed, deg * kDeg, b * kDeg);
        const aero::AeroWrench m = side(speed, deg * kDeg, -b * kDeg);
        const double scale = 1e-12 * std::max(1.0, p.force_b_n.norm() + p.moment_b_nm.norm());
        EXPECT_LT((p.force_b_n + m.force_b_n).norm(), scale) << deg << " " << b;
        EXPECT_LT((p.moment_b_nm + m.moment_b_nm).norm(), scale) << deg << " " << b;
      }
    }
  }
}

// dC/dbeta at beta = 0 by central differences: the stated derivatives, at every alpha.
TEST_P(Sideslip, DerivativesAtZeroSideslipAreTheStatedOnes) {
  constexpr double kSpeed = 12.0, kH = 1e-7;  // crossflow: O(C_Y_90 h)
  const double qs = dynamic_pressure(kSpeed) * kParams.reference_area_m2;
  const double qsb = qs * kParams.reference_span_m;
  for (int deg = -90; deg <= 180; deg += 15) {
    const double a = deg * kDeg;
    const aero::AeroWrench p = side(kSpeed, a, kH), m = side(kSpeed, a, -kH);
    const double cy_beta = (p.force_b_n.y() - m.force_b_n.y()) / (2 * kH * qs);
    const double cn_beta = (p.moment_b_nm.z() - m.moment_b_nm.z()) / (2 * kH * qsb);
    const double cl_beta = (p.moment_b_nm.x() - m.moment_b_nm.x()) / (2 * kH * qsb);
    const double c_normal = -aero::wrench_at(*airframe_.bare, kSpeed, a, 0.0).force_b_n.z() / qs;
    EXPECT_NEAR(cy_beta, kParams.side_force_slope_per_rad, 1e-6) << deg;
    EXPECT_NEAR(cn_beta, kParams.yaw_moment_slope_per_rad, 1e-6) << deg;
    EXPECT_NEAR(cl_beta, -kParams.roll_centre_shift * c_normal, 1e-6) << deg;
  }
}

// Broadside (beta = +-90 deg, hover with the wind along the span): the crossflow terms only.
TEST_P(Sideslip, BroadsideIsTheCrossflowDrag) {
  for (double speed : {4.0, 12.0}) {
    const aero::AeroWrench w = side(speed, 0.0, 90 * kDeg);
    const double q = dynamic_pressure(speed);
    EXPECT_NEAR(w.force_b_n.y(), -q * kParams.reference_area_m2 * kParams.side_force_broadside,
                1e-9);
    EXPECT_NEAR(
        w.moment_b_nm.z(),
        q * kParams.reference_area_m2 * kParams.reference_span_m * kParams.yaw_moment_broadside,
        1e-9);
  }
}

// Lipschitz in v_B with a slope proportional to V (the wrench is quadratic in the speed), also
// across beta = 0 and around the span axis where the data models' alpha is undefined, and the
// finite-difference slope converges (no kinks bigger than the step) away from that axis.
TEST_P(Sideslip, ContinuousWithBoundedSlope) {
  const double h = 1e-4;
  double max_slope_per_speed = 0.0;
  for (double speed : {1.0, 6.0, 25.0}) {
    for (int deg = -180; deg < 180; deg += 9) {
      for (double b = -90.0; b <= 90.0; b += 2.5) {
        const Vector3d v = aero::air_velocity_b(speed, deg * kDeg, b * kDeg);
        const aero::AeroWrench w0 = aero::sideslip_wrench(kParams, v, 0.0);
        for (int axis = 0; axis < 3; ++axis) {
          const Vector3d dv = h * Vector3d::Unit(axis);
          const aero::AeroWrench wp = aero::sideslip_wrench(kParams, v + dv, 0.0);
          const double change =
              (wp.force_b_n - w0.force_b_n).norm() + (wp.moment_b_nm - w0.moment_b_nm).norm();
          max_slope_per_speed = std::max(max_slope_per_speed, change / h / speed);
        }
      }
    }
  }
  // |grad(v_y |v_xz|)|, |grad(v_y |v_y|)| <= 2 V: rho S (|C_Y_beta| + C_Y_90) (1 + b).
  const double bound = kParams.air_density_kg_per_m3 * kParams.reference_area_m2 *
                       (std::abs(kParams.side_force_slope_per_rad) + kParams.side_force_broadside) *
                       (1.0 + kParams.reference_span_m);
  EXPECT_LT(max_slope_per_speed, bound);
  EXPECT_GT(max_slope_per_speed, 0.1 * bound);

  // Around the span axis: the value no longer depends on the direction of the x-z airflow.
  for (double vy : {-5.0, 3.0}) {
    const aero::AeroWrench axis = aero::sideslip_wrench(kParams, Vector3d(0, vy, 0), 0.0);
    for (int k = 0; k < 16; ++k) {
      const double dir = 2 * kPi * k / 16;
      const Vector3d v(1e-7 * std::cos(dir), vy, 1e-7 * std::sin(dir));
      const aero::AeroWrench w = aero::sideslip_wrench(kParams, v, 0.0);
      EXPECT_LT((w.force_b_n - axis.force_b_n).norm(), 1e-6);
      EXPECT_LT((w.moment_b_nm - axis.moment_b_nm).norm(), 1e-6);
    }
  }

  // Off the span axis the central difference with h and h/2 agree: C1 there.
  for (int deg = -170; deg < 180; deg += 20) {
    for (double b : {-60.0, -10.0, 0.0, 10.0, 60.0}) {
      const Vector3d v = aero::air_velocity_b(10.0, deg * kDeg, b * kDeg);
      for (int axis = 0; axis < 3; ++axis) {
        auto slope = [&](double step) {
          const Vector3d dv = step * Vector3d::Unit(axis);
          return (aero::sideslip_wrench(kParams, v + dv, -20.0).force_b_n.y() -
                  aero::sideslip_wrench(kParams, v - dv, -20.0).force_b_n.y()) /
                 (2 * step);
        };
        // (x |x| has a second-derivative step at 0: an O(h) difference of ~2e-5 there.)
        EXPECT_NEAR(slope(1e-3), slope(5e-4), 1e-4) << deg << " " << b << " axis " << axis;
      }
    }
  }
}

TEST_P(Sideslip, FiniteForEveryFiniteInputAndZeroAtRest) {
  const aero::AeroWrench rest = airframe_.composed->wrench(Vector3d::Zero());
  EXPECT_EQ(rest.force_b_n, Vector3d::Zero());
  EXPECT_EQ(rest.moment_b_nm, Vector3d::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vector3d& bad : {Vector3d(nan, 1, 1), Vector3d(1, inf, 1), Vector3d(1, 1, -inf)}) {
    const aero::AeroWrench w = airframe_.composed->wrench(bad);
    EXPECT_EQ(w.force_b_n, Vector3d::Zero());
    EXPECT_EQ(w.moment_b_nm, Vector3d::Zero());
    const aero::AeroWrench s = aero::sideslip_wrench(kParams, bad, -3.0);
    EXPECT_EQ(s.force_b_n, Vector3d::Zero());
    EXPECT_EQ(s.moment_b_nm, Vector3d::Zero());
  }
  const double max = std::numeric_limits<double>::max();
  for (double speed : {1e-300, 1e-12, 0.3, 0.5, 1.0, 30.0, 999.0, 1e6, 1e300, max}) {
    for (double a = -kPi; a <= kPi; a += 15.0 * kDeg) {
      for (double b = -90.0; b <= 90.0; b += 7.5) {
        const aero::AeroWrench w = aero::wrench_at(*airframe_.composed, speed, a, b * kDeg);
        EXPECT_TRUE(w.force_b_n.allFinite() && w.moment_b_nm.allFinite())
            << "V " << speed << " alpha " << a << " beta " << b;
      }
    }
    // Pure sideslip and an infinite normal force given by a caller.
    for (const Vector3d& v : {Vector3d(0, speed, 0), Vector3d(0, -speed, 0)}) {
      const aero::AeroWrench w = airframe_.composed->wrench(v);
      EXPECT_TRUE(w.force_b_n.allFinite() && w.moment_b_nm.allFinite()) << speed;
      const aero::AeroWrench s = aero::sideslip_wrench(kParams, v, inf);
      EXPECT_TRUE(s.force_b_n.allFinite() && s.moment_b_nm.allFinite()) << speed;
    }
  }
  // Saturated like the data models: 1e6 m/s gives the wrench at kMaxAirspeedMps.
  const Vector3d dir = aero::air_velocity_b(1.0, 0.3, 0.4);
  const aero::AeroWrench huge = airframe_.composed->wrench(1e6 * dir);
  const aero::AeroWrench at_max = airframe_.composed->wrench(aero::kMaxAirspeedMps * dir);
  EXPECT_LT((huge.force_b_n - at_max.force_b_n).norm(), 1e-9 * at_max.force_b_n.norm());
  EXPECT_LT((huge.moment_b_nm - at_max.moment_b_nm).norm(), 1e-9 * at_max.moment_b_nm.norm());
}

// The stated coefficients against lyu_global's identified CY, Cl, Cn (their odd parts: lyu also
// has small offsets at beta = 0) at the same dynamic pressure, in level flight at 12 m/s with
// the lift that carries the 2.0 kg vehicle: the classical estimates are within a factor of 2.
TEST_P(Sideslip, MagnitudesComparableWithLyuGlobalsIdentification) {
  std::string error;
  aero::LyuGlobalOptions options;
  options.roll_yaw_moments = true;
  const auto lyu =
      aero::load_lyu_global(aero::default_airframe_dir() / "lyu_global.json", &error, options);
  ASSERT_TRUE(lyu) << error;
  constexpr double kSpeed = 12.0, kAlpha = 12 * kDeg, kBeta = 5 * kDeg;
  const aero::LyuCoefficients lp = lyu->coefficients(kAlpha, kBeta);
  const aero::LyuCoefficients lm = lyu->coefficients(kAlpha, -kBeta);
  const double q = 0.5 * lyu->rho_kg_per_m3() * kSpeed * kSpeed;
  const double lyu_side = q * (lp.side - lm.side) / 2;  // N, odd part at +5 deg
  const double lyu_roll = q * (lp.roll - lm.roll) / 2;  // N m
  const double lyu_yaw = q * (lp.yaw - lm.yaw) / 2;
  // Ours at the same q and trimmed lift (F_z = -m g): the roll from the normal force directly.
  const double speed = kSpeed * std::sqrt(lyu->rho_kg_per_m3() / kParams.air_density_kg_per_m3);
  const aero::AeroWrench ours = aero::sideslip_wrench(
      kParams, aero::air_velocity_b(speed, kAlpha, kBeta), -2.0 * apflight::kGravity_mps2);
  auto ratio = [](double a, double b) { return a / b; };
  EXPECT_GT(ratio(ours.force_b_n.y(), lyu_side), 0.5);
  EXPECT_LT(ratio(ours.force_b_n.y(), lyu_side), 2.0);
  EXPECT_GT(ratio(ours.moment_b_nm.x(), lyu_roll), 0.5);
  EXPECT_LT(ratio(ours.moment_b_nm.x(), lyu_roll), 2.0);
  EXPECT_GT(ratio(ours.moment_b_nm.z(), lyu_yaw), 0.5);
  EXPECT_LT(ratio(ours.moment_b_nm.z(), lyu_yaw), 2.0);
}

INSTANTIATE_TEST_SUITE_P(Airframes, Sideslip, ::testing::Values("phi_theory", "ma_bspline"));

TEST(SideslipModel, RejectsUnusableParametersAndNoBase) {
  std::string error;
  aero::SideslipParams p;
  EXPECT_EQ(aero::sideslip_params_error(p), nullptr);
  p.reference_area_m2 = 0.0;
  EXPECT_NE(aero::sideslip_params_error(p), nullptr);
  p = {};
  p.yaw_moment_slope_per_rad = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(aero::sideslip_params_error(p), nullptr);
  p = {};
  p.side_force_broadside = -0.1;
  EXPECT_NE(aero::sideslip_params_error(p), nullptr);
  EXPECT_EQ(aero::SideslipAirframe::create(nullptr, {}, &error), nullptr);
  EXPECT_NE(error.find("no base model"), std::string::npos) << error;
  // Through the loader: the message names the file.
  aero::AirframeOptions options;
  options.sideslip_params.air_density_kg_per_m3 = -1.0;
  EXPECT_EQ(aero::load_airframe("phi_theory", aero::default_airframe_dir(), &error, options),
            nullptr);
  EXPECT_NE(error.find("phi_theory.yaml:"), std::string::npos) << error;
  EXPECT_NE(error.find(": sideslip: air density"), std::string::npos) << error;
}

TEST(SideslipModel, LyuGlobalKeepsItsOwnTermsWithTheSideslipPartOfRollAndYaw) {
  std::string error;
  const auto lyu = aero::load_airframe("lyu_global", aero::default_airframe_dir(), &error);
  ASSERT_TRUE(lyu) << error;
  const auto* model = dynamic_cast<const aero::LyuGlobalModel*>(lyu.get());
  ASSERT_NE(model, nullptr);  // not composed with the sideslip model
  EXPECT_TRUE(model->options().roll_yaw_moments);
  EXPECT_FALSE(model->options().roll_yaw_offsets);
  const aero::AeroWrench w = aero::wrench_at(*lyu, 12.0, 12 * kDeg, 5 * kDeg);
  EXPECT_LT(w.moment_b_nm.x(), 0.0);  // dihedral effect
  EXPECT_GT(w.moment_b_nm.z(), 0.0);  // weathercock
  // Without the beta-even blocks the roll and yaw moments are the odd part of Cl, Cn exactly:
  // q (C(beta) - cos^2(beta) C(alpha, 0)), zero at beta = 0; pitch and forces are untouched.
  for (int deg = -180; deg <= 180; deg += 10) {
    const double a = deg * kDeg;
    const aero::AeroWrench zero = aero::wrench_at(*lyu, 9.0, a, 0.0);
    EXPECT_EQ(zero.moment_b_nm.x(), 0.0) << deg;
    EXPECT_EQ(zero.moment_b_nm.z(), 0.0) << deg;
    for (double b : {7.0, 40.0, 90.0}) {
      const double beta = b * kDeg;
      const aero::AeroWrench p = aero::wrench_at(*lyu, 9.0, a, beta);
      const aero::AeroWrench m = aero::wrench_at(*lyu, 9.0, a, -beta);
      EXPECT_NEAR(p.moment_b_nm.x(), -m.moment_b_nm.x(), 1e-12) << deg << " " << b;
      EXPECT_NEAR(p.moment_b_nm.z(), -m.moment_b_nm.z(), 1e-12) << deg << " " << b;
      const aero::LyuCoefficients c = model->coefficients(a, beta);
      const aero::LyuCoefficients c0 = model->coefficients(a, 0.0);
      const double q = 0.5 * model->rho_kg_per_m3() * 81.0, cb2 = std::cos(beta) * std::cos(beta);
      EXPECT_NEAR(p.moment_b_nm.x(), q * (c.roll - cb2 * c0.roll), 1e-12) << deg << " " << b;
      EXPECT_NEAR(p.moment_b_nm.z(), q * (c.yaw - cb2 * c0.yaw), 1e-12) << deg << " " << b;
      EXPECT_NEAR(p.moment_b_nm.y(), q * c.pitch, 1e-12);
      EXPECT_NEAR(p.force_b_n.y(), q * c.side, 1e-12);
    }
  }
  // The offsets left out: up to 0.19 N m of roll at 12 m/s in coordinated flight.
  const aero::LyuCoefficients cruise = model->coefficients(12 * kDeg, 0.0);
  EXPECT_GT(std::abs(cruise.roll) * 0.5 * model->rho_kg_per_m3() * 144.0, 0.15);
}

}  // namespace
