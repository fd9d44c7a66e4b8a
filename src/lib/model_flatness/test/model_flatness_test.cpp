// SPDX-License-Identifier: BSD-3-Clause
// The model-based alpha against the closed form on the phi-theory airframe, and the force balance
// a_T x_b + f_a / m = a - g on the wind-tunnel airframes.
#include "model_flatness/model_flatness.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>

#include "aero/airframe_loader.hpp"
#include "constants/constants.hpp"

namespace apflight::model_flatness {
namespace {

constexpr double kMass = 2.0;

std::unique_ptr<aero::AeroModel> load(const char* name) {
  std::string err;
  auto m = aero::load_airframe(name, aero::default_airframe_dir(), &err);
  EXPECT_TRUE(m) << err;
  return m;
}

// Level turn at 12 m/s (a = 3 m/s^2 centripetal), a climbing forward transition and slow flight.
struct Case {
  Eigen::Vector3d v, a, j;
};
const Case kCases[] = {
    {{12.0, 0.0, 0.0}, {0.0, 3.0, 0.0}, {0.0, 0.0, 0.0}},
    {{6.0, 1.0, -0.5}, {2.5, 0.3, -0.4}, {0.2, 0.0, 0.1}},
    {{2.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}},
};

TEST(ModelFlatness, PhiTheoryAirframeMatchesTheClosedForm) {
  std::string err;
  auto phi = aero::load_phi_theory(aero::default_airframe_dir() / "phi_theory.yaml", &err);
  ASSERT_TRUE(phi) << err;
  flatness::FlatnessConfig cfg;
  const Eigen::Matrix3d P = phi->params().phi_n_s2_per_m2 / kMass;
  cfg.phi.phi11 = P(0, 0), cfg.phi.phi13 = P(0, 2), cfg.phi.phi31 = P(2, 0),
  cfg.phi.phi33 = P(2, 2);
  for (const Case& c : kCases) {
    const auto fs = flatness::forward<double>(c.v, c.a, c.j, cfg);
    const ModelAttitude m = attitude(*phi, kMass, fs, fs.alpha_rad + 0.3);
    EXPECT_TRUE(m.root_found);
    EXPECT_NEAR(m.alpha_rad, fs.alpha_rad, 1e-7);
    EXPECT_NEAR(m.thrust_acc_mps2, fs.thrust_acc_mps2, 1e-6);
    EXPECT_LT((m.R_b - fs.R_b).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(ModelFlatness, ForceBalanceOnTheWindTunnelAirframes) {
  const Eigen::Vector3d g(0.0, 0.0, kGravity_mps2);
  for (const char* name : {"lyu_global", "ma_bspline"}) {
    auto model = load(name);
    ASSERT_TRUE(model);
    for (const Case& c : kCases) {
      const auto fs = flatness::forward<double>(c.v, c.a, c.j, flatness::FlatnessConfig{});
      const ModelAttitude m = attitude(*model, kMass, fs, fs.alpha_rad);
      ASSERT_TRUE(m.root_found) << name;
      EXPECT_LT((m.R_b.transpose() * m.R_b - Eigen::Matrix3d::Identity()).norm(), 1e-9);
      // Airspeed lies in the x_b/z_b plane at the solved alpha (coordinated flight).
      const Eigen::Vector3d v_b = m.R_b.transpose() * c.v;
      EXPECT_NEAR(std::atan2(v_b.z(), v_b.x()), m.alpha_rad, 1e-6) << name;
      // The map balances the x_b/z_b forces; lyu's data carries a small side force at beta = 0
      // (up to 0.07 m/s^2 here) that a coordinated-flight map cannot represent.
      Eigen::Vector3d f_b = model->wrench(v_b).force_b_n / kMass;
      f_b.y() = 0.0;
      const Eigen::Vector3d ap = m.R_b * (m.thrust_acc_mps2 * Eigen::Vector3d::UnitX() + f_b);
      EXPECT_LT((ap - (c.a - g)).norm(), 1e-5) << name << " v " << c.v.transpose();
    }
  }
}

TEST(ModelFlatness, NonFiniteInputKeepsTheGuess) {
  auto model = load("lyu_global");
  ASSERT_TRUE(model);
  bool found = true;
  EXPECT_EQ(
      solve_alpha(*model, kMass, std::numeric_limits<double>::quiet_NaN(), 1.0, -9.0, 0.5, &found),
      0.5);
  EXPECT_FALSE(found);
}

}  // namespace
}  // namespace apflight::model_flatness
