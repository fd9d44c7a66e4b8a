// SPDX-License-Identifier: BSD-3-Clause
// Bad input never crashes the plant or leaves NaN in its state; step() never allocates.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include "plant/plant.hpp"
#include "test_aero_models.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counting global allocator for this test binary.
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace apflight::sitl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool state_finite(const PlantState& s) {
  bool ok = s.position_ned_m.allFinite() && s.velocity_ned_mps.allFinite() &&
            s.attitude_b_to_ned.coeffs().allFinite() && s.body_rate_radps.allFinite();
  for (double f : s.motor_thrust_n) ok = ok && std::isfinite(f);
  return ok;
}

TEST(PlantRobustness, InvalidParamsAreReported) {
  PlantParams p;
  p.mass_kg = -1.0;
  Plant plant(p, nullptr);
  EXPECT_FALSE(plant.ok());
  EXPECT_NE(std::string(plant.error()).find("mass"), std::string::npos);
  EXPECT_FALSE(plant.step(0.001));
  PlantParams q;
  q.inertia_kgm2(0, 1) = 0.5;  // not symmetric
  EXPECT_NE(plant_params_error(q), nullptr);
  EXPECT_EQ(plant_params_error(PlantParams{}), nullptr);
}

TEST(PlantRobustness, BadDtIsRejectedWithoutSideEffects) {
  Plant plant(PlantParams{}, nullptr);
  PlantState s0;
  s0.position_ned_m.z() = -5.0;
  plant.reset(s0);
  for (double dt : {0.0, -0.001, kNaN, 2.0, std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(plant.step(dt)) << dt;
    EXPECT_EQ(plant.state().time_s, 0.0);
    EXPECT_EQ(plant.state().position_ned_m.z(), -5.0);
  }
  EXPECT_TRUE(plant.step(0.001));
}

TEST(PlantRobustness, NanInputsAreSanitised) {
  PlantParams p;
  Plant plant(p, nullptr);
  PlantState s0;
  s0.position_ned_m = Eigen::Vector3d(0, 0, -50);
  s0.motor_thrust_n = {2.0, 2.0, 2.0, 2.0};
  plant.reset(s0);
  plant.set_motor_throttle({kNaN, 1.0, 2.0, -1.0});  // -> 0, 1, 1, 0
  EXPECT_FALSE(plant.set_wind_ned(Eigen::Vector3d(kNaN, 0, 0)));
  EXPECT_FALSE(plant.set_motor_efficiency({kNaN, 1, 1, 1}));
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(plant.step(0.0005));
  const auto& f = plant.state().motor_thrust_n;
  EXPECT_NEAR(f[0], 2.0 * std::exp(-1.0 / p.motor_time_constant_s), 1e-6);
  EXPECT_NEAR(f[1], 12.0 + (2.0 - 12.0) * std::exp(-1.0 / p.motor_time_constant_s), 1e-6);
  EXPECT_NEAR(f[2], f[1], 1e-12);
  EXPECT_NEAR(f[3], f[0], 1e-12);

  PlantState bad;
  bad.position_ned_m = Eigen::Vector3d(kNaN, 0, -3);
  bad.attitude_b_to_ned.coeffs().setZero();
  bad.motor_thrust_n[2] = kNaN;
  EXPECT_FALSE(plant.reset(bad));
  EXPECT_TRUE(state_finite(plant.state()));
  EXPECT_NEAR(plant.state().attitude_b_to_ned.norm(), 1.0, 1e-12);
  PlantState underground;
  underground.position_ned_m.z() = 2.0;
  EXPECT_FALSE(plant.reset(underground));
  EXPECT_EQ(plant.state().position_ned_m.z(), 0.0);
}

TEST(PlantRobustness, AeroNanFailsTheStepAndKeepsTheState) {
  test::NanAboveSpeedAero aero(20.0);
  Plant plant(PlantParams{}, &aero);
  PlantState s0;
  s0.position_ned_m.z() = -1000.0;
  s0.velocity_ned_mps.z() = 19.0;  // falls past 20 m/s after about 0.1 s
  plant.reset(s0);
  bool failed = false;
  PlantState last_good = plant.state();
  for (int k = 0; k < 1000 && !failed; ++k) {
    if (plant.step(0.0005)) {
      last_good = plant.state();
    } else {
      failed = true;
    }
  }
  ASSERT_TRUE(failed);
  EXPECT_GT(std::string(plant.error()).size(), 0u);
  EXPECT_TRUE(state_finite(plant.state()));
  EXPECT_EQ(plant.state().time_s, last_good.time_s);
  EXPECT_EQ(plant.state().position_ned_m, last_good.position_ned_m);
  // Still usable after a reset.
  s0.velocity_ned_mps.z() = 0.0;
  plant.reset(s0);
  EXPECT_TRUE(plant.step(0.0005)) << plant.error();
}

// A failure CVODE cannot get past by itself (the right-hand side fails at the first evaluation
// after a restart: CV_FIRST_RHSFUNC_ERR) is retried once from the step's start; the retried
// step is the same physics as an undisturbed one.
TEST(PlantRobustness, CvodeFailureIsRetriedOnce) {
  test::TransientNanAero flaky;
  test::PhiTestAero clean;
  Plant plant(PlantParams{}, &flaky);
  Plant reference(PlantParams{}, &clean);
  PlantState s0;
  s0.position_ned_m.z() = -50.0;
  s0.velocity_ned_mps = Eigen::Vector3d(6.0, -2.0, 1.0);
  s0.body_rate_radps = Eigen::Vector3d(0.2, -0.3, 0.1);
  for (Plant* p : {&plant, &reference}) {
    ASSERT_TRUE(p->reset(s0));
    p->set_motor_throttle({0.6, 0.55, 0.6, 0.65});
    ASSERT_TRUE(p->set_wind_ned(Eigen::Vector3d(2.0, 1.0, 0.0)));
  }
  flaky.fail_next(1);  // the reset restarts CVODE: its first evaluation fails
  ASSERT_TRUE(plant.step(0.00125)) << plant.error();
  ASSERT_TRUE(reference.step(0.00125)) << reference.error();
  EXPECT_EQ(plant.stats().recoveries, 1);
  EXPECT_EQ(plant.stats().recovered, 1);
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(plant.step(0.00125)) << plant.error();
    ASSERT_TRUE(reference.step(0.00125)) << reference.error();
  }
  EXPECT_LT((plant.state().position_ned_m - reference.state().position_ned_m).norm(), 1e-5);
  EXPECT_LT(plant.state().attitude_b_to_ned.angularDistance(reference.state().attitude_b_to_ned),
            1e-5);
  // A persistent failure still ends the step, with the state kept.
  const PlantState before = plant.state();
  flaky.fail_next(1000000);
  EXPECT_FALSE(plant.step(0.00125));
  EXPECT_EQ(plant.stats().recoveries, 2);
  EXPECT_EQ(plant.stats().recovered, 1);
  EXPECT_EQ(plant.state().position_ned_m, before.position_ned_m);
  EXPECT_GT(std::string(plant.error()).size(), 0u);
}

TEST(PlantRobustness, StepDoesNotAllocate) {
  test::PhiTestAero aero;
  PlantParams p;
  Plant plant(p, &aero);
  PlantState s0;
  s0.position_ned_m.z() = -2.0;
  s0.velocity_ned_mps = Eigen::Vector3d(3.0, 0.0, 0.0);
  plant.reset(s0);
  plant.set_wind_ned(Eigen::Vector3d(1.0, 2.0, 0.0));
  const long before = g_allocations.load();
  for (int k = 0; k < 4000; ++k) {  // falls, touches down, slides, rests, takes off
    const double u = k < 2000 ? 0.1 : 0.8;
    plant.set_motor_throttle({u, u, u, u});
    ASSERT_TRUE(plant.step(0.0005));
    (void)plant.outputs();
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(plant.outputs().touchdown_count, 1u);
  EXPECT_FALSE(plant.ground_contact());
}

}  // namespace
}  // namespace apflight::sitl
