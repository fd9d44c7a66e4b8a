// SPDX-License-Identifier: BSD-3-Clause
// Rate loop + mixer + four first-order motors on the full rigid body (coupled, gyroscopic):
// checks the wiring of the saturation flags and the allocation priorities end to end.
#include <gtest/gtest.h>

#include <cmath>

#include "constants/constants.hpp"
#include "mixer/mixer.hpp"
#include "rate_control/rate_controller.hpp"

using apflight::mixer::Mixer;
using apflight::mixer::Wrench;
using apflight::rate_control::RateControlInput;
using apflight::rate_control::RateController;

namespace {

struct InnerLoopResult {
  Eigen::Vector3d settle_s = Eigen::Vector3d::Zero();  // last exit from the 5 % band
  Eigen::Vector3d final_rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d peak_integrator = Eigen::Vector3d::Zero();
  double min_thrust_n = 1e9;
};

InnerLoopResult fly(const Eigen::Vector3d& rate_sp, double thrust_demand_n, double duration_s) {
  RateController rc;
  const Mixer mixer;
  const Eigen::Vector3d j = rc.config().inertia_kg_m2;
  const double dt = 1.0 / 400.0;
  const double tau = 0.076;
  Eigen::Vector4d motor = Eigen::Vector4d::Constant(thrust_demand_n / 4.0).cwiseMin(12.0);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  RateControlInput in;
  rc.update(in);
  InnerLoopResult r;
  const int n = static_cast<int>(duration_s * 400.0);
  for (int k = 0; k < n; ++k) {
    in.rate_sp_rad_s = rate_sp;
    in.rate_rad_s = w;
    const auto out = rc.update(in);
    const Wrench demand(thrust_demand_n, out.moment_nm.x(), out.moment_nm.y(), out.moment_nm.z());
    const auto mixed = mixer.mix(demand);
    in.saturation = mixed.saturation;
    for (int s = 0; s < 10; ++s) {
      const double h = dt / 10.0;
      motor += h * (mixed.thrust_n - motor) / tau;
      const Wrench achieved = mixer.effectiveness() * motor;
      const Eigen::Vector3d m = achieved.tail<3>();
      w += h * (m - w.cross(j.cwiseProduct(w))).cwiseQuotient(j);
    }
    r.min_thrust_n = std::min(r.min_thrust_n, mixed.achieved[0]);
    for (int i = 0; i < 3; ++i) {
      if (std::abs(w[i] - rate_sp[i]) > 0.05 * std::max(std::abs(rate_sp[i]), 0.1))
        r.settle_s[i] = (k + 1) * dt;
      r.peak_integrator[i] = std::max(r.peak_integrator[i], std::abs(rc.integrator()[i]));
    }
  }
  r.final_rate = w;
  return r;
}

}  // namespace

TEST(InnerLoop, CoupledRateStepAtHoverThrust) {
  const Eigen::Vector3d sp(0.5, -0.5, 0.5);
  const auto r = fly(sp, 2.0 * apflight::kGravity_mps2, 2.0);
  EXPECT_LT(r.settle_s.y(), 0.3);
  EXPECT_LT(r.settle_s.z(), 0.3);
  EXPECT_LT(r.settle_s.x(), 0.5);  // spin axis: prop torque only, may saturate briefly
  EXPECT_TRUE(r.final_rate.isApprox(sp, 1e-3));
}

TEST(InnerLoop, TiltRatesKeptWhenThrustDemandExceedsTheMotors) {
  // 47 N of 48 N: the tilt moments need differential thrust, so the collective must give.
  const Eigen::Vector3d sp(0.5, 1.0, -1.0);
  const auto r = fly(sp, 47.0, 3.0);
  EXPECT_LT(r.settle_s.y(), 0.35);
  EXPECT_LT(r.settle_s.z(), 0.35);
  EXPECT_LT(r.min_thrust_n, 47.0 - 1.0);  // the collective did give
  // the spin axis (lowest priority, ~1 rad/s^2 left at this thrust) is slow but gets there,
  // and its integrator does not wind up while it is saturated
  EXPECT_GT(r.settle_s.x(), 0.35);
  EXPECT_LT(r.settle_s.x(), 2.5);
  EXPECT_LT(r.peak_integrator.x(), 3.0);
  EXPECT_TRUE(r.final_rate.isApprox(sp, 1e-3));
}
