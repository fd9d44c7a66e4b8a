// SPDX-License-Identifier: BSD-3-Clause
// The wind estimator against a kinematic circle flight in a known wind: the vehicle's span is
// kept horizontal and perpendicular to its air velocity as the controller would (with the
// estimate, or with the ground velocity before it is used), the lateral specific force is the
// side-force law with a gain the filter is not told, plus white noise.
#include "wind_estimator/wind_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace apflight::wind_estimator {
namespace {

using Eigen::Vector3d;

struct Flight {
  Vector3d wind_ned = Vector3d(3.0, -2.0, 0.0);
  double true_gain_per_m = 0.05;  // 2.5 x the filter's guess
  double speed_mps = 12.0;        // ground speed on the circle
  double radius_m = 30.0;
  double noise_mps2 = 0.2;
  bool coordinate_with_estimate = true;  // else with the ground velocity (sideslip stays)
  double pitot_stuck_after_s = -1.0;     // >= 0: the pitot holds its reading from then on
  double lateral_bias_mps2 = 0.0;        // accelerometer bias the navigation filter left
  bool pitot = false;
};

// Level-flight attitude: x_s along the horizontal direction d, y_b horizontal to its right,
// the body pitched up by alpha about y_b.
Eigen::Quaterniond level_attitude(const Vector3d& d, double alpha_rad) {
  const Vector3d xs = Vector3d(d.x(), d.y(), 0.0).normalized();
  const Vector3d yb = Vector3d::UnitZ().cross(xs);
  const Vector3d zs = xs.cross(yb);
  const double c = std::cos(alpha_rad), s = std::sin(alpha_rad);
  Eigen::Matrix3d r;
  r.col(0) = c * xs - s * zs;
  r.col(1) = yb;
  r.col(2) = s * xs + c * zs;
  return Eigen::Quaterniond(r);
}

struct Result {
  double error_after_first_turn_mps = 0.0;  // RMS over the second turn
  double final_error_mps = 0.0;
  bool valid_after_first_turn = false;
  WindEstimate estimate;
};

Result fly(const Flight& f, double turns, WindEstimator* est) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 0.0025;
  const double omega = f.speed_mps / f.radius_m;
  const double turn_s = 2.0 * std::numbers::pi / omega;
  const int steps = static_cast<int>(turns * turn_s / dt);
  Result r;
  double pitot_reading = 0.0;
  double sum_sq = 0.0;
  int count = 0;
  for (int i = 0; i < steps; ++i) {
    const double t = i * dt;
    const Vector3d v(-f.speed_mps * std::sin(omega * t), f.speed_mps * std::cos(omega * t), 0.0);
    const Vector3d w_used =
        f.coordinate_with_estimate ? est->model_wind_ned_mps(v.norm()) : Vector3d::Zero();
    const Eigen::Quaterniond q = level_attitude(v - w_used, 0.3);
    const Vector3d va_b = q.conjugate() * (v - f.wind_ned);
    WindInput in;
    in.attitude = q;
    in.velocity_ned_mps = v;
    in.specific_force_b_mps2 = Vector3d(
        9.0,
        -f.true_gain_per_m * va_b.norm() * va_b.y() + f.lateral_bias_mps2 + f.noise_mps2 * n01(rng),
        -9.0);
    in.state_valid = true;
    if (f.pitot && i % 8 == 0) {
      const bool stuck = f.pitot_stuck_after_s >= 0.0 && t >= f.pitot_stuck_after_s;
      if (!stuck) pitot_reading = va_b.x() + 0.1 * n01(rng);
      est->add_airspeed_sample(pitot_reading);
    }
    est->add_imu_sample(in);
    if (t >= turn_s && t < 2.0 * turn_s) {
      sum_sq += (est->estimate().wind_ned_mps - f.wind_ned).squaredNorm();
      ++count;
      if (count == 1) r.valid_after_first_turn = est->estimate().valid;
    }
  }
  r.error_after_first_turn_mps = count > 0 ? std::sqrt(sum_sq / count) : std::nan("");
  r.final_error_mps = (est->estimate().wind_ned_mps - f.wind_ned).norm();
  r.estimate = est->estimate();
  return r;
}

TEST(WindEstimator, DefaultParametersAreValid) {
  EXPECT_TRUE(valid(WindEstimatorParams{}));
  WindEstimatorParams p;
  p.full_speed_mps = p.zero_speed_mps;
  EXPECT_FALSE(valid(p));
  p = WindEstimatorParams{};
  p.lateral_force_noise_mps2 = std::nan("");
  EXPECT_FALSE(valid(p));
}

TEST(WindEstimator, ConvergesWithinTheFirstTurnWhileCoordinatingWithIt) {
  WindEstimator est;
  const Result r = fly(Flight{}, 3.0, &est);
  EXPECT_TRUE(r.valid_after_first_turn);
  EXPECT_LT(r.error_after_first_turn_mps, 0.5);
  EXPECT_LT(r.final_error_mps, 0.3);
  EXPECT_GT(r.estimate.use_weight, 0.99);
}

TEST(WindEstimator, ConvergesInOpenLoopAndLearnsTheSideForceGain) {
  // Coordinated with the ground velocity the vehicle keeps a sideslip: the gain is observable.
  Flight f;
  f.coordinate_with_estimate = false;
  WindEstimator est;
  const Result r = fly(f, 4.0, &est);
  EXPECT_LT(r.final_error_mps, 0.3);
  EXPECT_NEAR(r.estimate.side_force_gain_per_m, f.true_gain_per_m, 0.3 * f.true_gain_per_m);
}

// A body-fixed lateral accelerometer offset looks like a wind along the span in straight flight;
// turns separate the two.
TEST(WindEstimator, LateralAccelerometerBiasIsNotTakenForWind) {
  for (const Vector3d& wind : {Vector3d(0.0, 0.0, 0.0), Vector3d(3.0, -2.0, 0.0)}) {
    Flight f;
    f.wind_ned = wind;
    f.lateral_bias_mps2 = 0.1;
    WindEstimator est;
    const Result r = fly(f, 3.0, &est);
    EXPECT_LT(r.final_error_mps, 0.15) << "wind " << wind.transpose();
    EXPECT_NEAR(r.estimate.lateral_bias_mps2, 0.1, 0.03);
  }
}

TEST(WindEstimator, FixedPointDoesNotDependOnTheGainGuess) {
  for (double guess : {0.005, 0.1}) {
    WindEstimatorParams p;
    p.initial_gain_per_m = guess;
    WindEstimator est(p);
    const Result r = fly(Flight{}, 5.0, &est);
    EXPECT_LT(r.final_error_mps, 0.3) << "gain guess " << guess;
  }
}

TEST(WindEstimator, NoFusionBelowTheMinimumAirspeed) {
  Flight f;
  f.speed_mps = 3.0;
  f.radius_m = 5.0;
  f.wind_ned = Vector3d(1.0, 0.0, 0.0);
  WindEstimator est;
  const Result r = fly(f, 2.0, &est);
  EXPECT_EQ(r.estimate.fused, 0u);
  EXPECT_FALSE(r.estimate.valid);
  EXPECT_EQ(est.model_wind_ned_mps(3.0), Vector3d::Zero());
}

TEST(WindEstimator, PitotSpeedsUpConvergence) {
  Flight f;
  f.pitot = true;
  WindEstimator with_pitot, without;
  Flight g = f;
  g.pitot = false;
  const Result a = fly(f, 0.6, &with_pitot);
  const Result b = fly(g, 0.6, &without);
  EXPECT_TRUE(a.estimate.pitot_in_use);
  EXPECT_FALSE(a.estimate.pitot_failed);
  EXPECT_LT(a.final_error_mps, b.final_error_mps);
  EXPECT_LT(a.final_error_mps, 0.5);
}

TEST(WindEstimator, StuckPitotIsDroppedAndTheEstimateStillConverges) {
  Flight f;
  f.pitot = true;
  f.pitot_stuck_after_s = 5.0;  // holds a plausible, once true, reading
  WindEstimator est;
  const Result r = fly(f, 4.0, &est);
  EXPECT_TRUE(r.estimate.pitot_failed);
  EXPECT_FALSE(r.estimate.pitot_in_use);
  EXPECT_LT(r.final_error_mps, 0.5);
}

TEST(WindEstimator, NonFinitePitotIsDropped) {
  WindEstimator est;
  est.add_airspeed_sample(std::nan(""));
  EXPECT_TRUE(est.estimate().pitot_failed);
  const Result r = fly(Flight{}, 3.0, &est);
  EXPECT_TRUE(r.estimate.pitot_failed);
  EXPECT_LT(r.final_error_mps, 0.3);
}

TEST(WindEstimator, NonFiniteSamplesAreSkipped) {
  WindEstimator est;
  WindInput in;
  in.state_valid = true;
  in.velocity_ned_mps = Vector3d(12.0, 0.0, 0.0);
  in.specific_force_b_mps2 = Vector3d(9.0, std::nan(""), -9.0);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(est.add_imu_sample(in));
  EXPECT_TRUE(est.estimate().wind_ned_mps.allFinite());
  EXPECT_EQ(est.estimate().fused, 0u);
}

TEST(WindEstimator, ImpossibleForcesResetToThePriorInsteadOfDiverging) {
  // A lateral force no wind within the bound explains, sample after sample.
  WindEstimatorParams p;
  p.innovation_gate_sigma = 1e6;  // let it through the gate
  WindEstimator est(p);
  WindInput in;
  in.state_valid = true;
  in.velocity_ned_mps = Vector3d(12.0, 0.0, 0.0);
  in.attitude = level_attitude(in.velocity_ned_mps, 0.3);
  in.specific_force_b_mps2 = Vector3d(9.0, 1e4, -9.0);
  for (int i = 0; i < 4000; ++i) {
    est.add_imu_sample(in);
    ASSERT_TRUE(est.estimate().wind_ned_mps.allFinite());
    ASSERT_LE(est.estimate().wind_ned_mps.norm(), p.max_wind_mps);
  }
  EXPECT_GT(est.estimate().resets, 0u);
  EXPECT_FALSE(est.estimate().valid);
}

TEST(WindEstimator, ModelWindFadesWithGroundSpeed) {
  WindEstimator est;
  fly(Flight{}, 3.0, &est);
  const Vector3d w = est.estimate().wind_ned_mps;
  EXPECT_EQ(est.model_wind_ned_mps(2.0), Vector3d::Zero());
  EXPECT_NEAR((est.model_wind_ned_mps(4.5) - 0.5 * w).norm(), 0.0, 1e-9);
  EXPECT_NEAR((est.model_wind_ned_mps(10.0) - w).norm(), 0.0, 1e-9);
  EXPECT_EQ(est.model_wind_ned_mps(std::nan("")), Vector3d::Zero());
}

TEST(WindEstimator, LateralForceJacobianMatchesFiniteDifferences) {
  const Vector3d v(10.0, 5.0, 0.5);
  const Eigen::Quaterniond q = level_attitude(Vector3d(1.0, 0.2, 0.0), 0.4);
  const StateVec x0(1.0, -2.0, std::log(0.03), 0.07);
  const LateralForceModel m = lateral_force_model(q, v, x0);
  const Vector3d va_b = q.conjugate() * (v - Vector3d(1.0, -2.0, 0.0));
  EXPECT_NEAR(m.force_mps2, -0.03 * va_b.norm() * va_b.y() + 0.07, 1e-12);
  for (int i = 0; i < 4; ++i) {
    StateVec dx = StateVec::Zero();
    dx(i) = 1e-6;
    const double numeric = (lateral_force_model(q, v, x0 + dx).force_mps2 -
                            lateral_force_model(q, v, x0 - dx).force_mps2) /
                           2e-6;
    EXPECT_NEAR(m.jacobian(i), numeric, 1e-6) << "component " << i;
  }
}

}  // namespace
}  // namespace apflight::wind_estimator
