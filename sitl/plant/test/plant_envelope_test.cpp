// SPDX-License-Identifier: BSD-3-Clause
// Every physically sensible state integrates: random attitudes, rates, velocities, winds and
// throttles over the three airframe models (real models, real CVODE), a quarter of them with
// the air along the wing, where alpha is undefined (see continuous_aero.hpp).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <random>
#include <string>

#include "aero/airframe_loader.hpp"
#include "plant/plant.hpp"

namespace apflight::sitl {
namespace {

class PlantEnvelope : public ::testing::TestWithParam<const char*> {};

TEST_P(PlantEnvelope, RandomStatesIntegrate) {
  std::string error;
  const auto model = aero::load_airframe(GetParam(), aero::default_airframe_dir(), &error);
  ASSERT_NE(model, nullptr) << error;
  Plant plant(PlantParams{}, model.get());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) -> Eigen::Vector3d {
    return Eigen::Vector3d(u(rng), u(rng), u(rng)) * scale;
  };
  int failures = 0;
  for (int trial = 0; trial < 300; ++trial) {
    PlantState s;
    s.position_ned_m = Eigen::Vector3d(0.0, 0.0, -50.0);
    s.velocity_ned_mps = vec(trial % 3 == 0 ? 1.0 : 15.0);
    s.attitude_b_to_ned = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    s.body_rate_radps = vec(trial % 2 == 0 ? 0.1 : 3.0);
    for (double& f : s.motor_thrust_n) f = 6.0 * (1.0 + u(rng));
    ASSERT_TRUE(plant.reset(s));
    plant.set_motor_throttle(
        {0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng), 0.5 + 0.5 * u(rng)});
    Eigen::Vector3d wind = vec(trial % 3 == 1 ? 0.5 : 8.0);
    if (trial % 4 == 3) {  // air along the wing (hover in a crosswind): alpha undefined there
      s.body_rate_radps = vec(0.1);
      ASSERT_TRUE(plant.reset(s));
      const Eigen::Vector3d air_b(1e-3 * u(rng), trial % 8 == 3 ? 5.0 : -5.0, 1e-3 * u(rng));
      wind = s.velocity_ned_mps - s.attitude_b_to_ned * air_b;
    }
    plant.set_wind_ned(wind);
    for (int k = 0; k < 160; ++k) {
      if (!plant.step(1.25e-3)) {
        ++failures;
        ADD_FAILURE() << GetParam() << " trial " << trial << " step " << k << ": " << plant.error();
        break;
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(plant.stats().recoveries, 0);
}

INSTANTIATE_TEST_SUITE_P(Airframes, PlantEnvelope,
                         ::testing::Values("lyu_global", "ma_bspline", "phi_theory"));

}  // namespace
}  // namespace apflight::sitl
