// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the pure EKF models: Jacobians against central finite differences, the
// strapdown step against analytic motion, static alignment against known attitudes.
#include "ekf/ekf_models.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cmath>
#include <random>

#include "constants/constants.hpp"
#include "ekf/ekf.hpp"
#include "ekf/ring_buffer.hpp"

namespace apflight::ekf {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

NominalState randomState(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const auto v3 = [&](double s) { return Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  NominalState x;
  x.pos_ned_m = v3(20.0);
  x.vel_ned_mps = v3(8.0);
  x.att = quat_exp(v3(1.5));
  x.gyro_bias_radps = v3(0.01);
  x.accel_bias_mps2 = v3(0.2);
  x.baro_bias_m = 2.0 * n(rng);
  return x;
}

StateVector unit(int i) {
  return StateVector::Unit(i);
}

TEST(EkfModels, QuaternionExpLogRoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    Vector3d v(u(rng), u(rng), u(rng));
    v *= (k % 4 == 0 ? 1e-10 : 3.0) / std::max(v.norm(), 1e-12) * std::abs(u(rng));
    const Vector3d back = quat_log(quat_exp(v));
    EXPECT_LT((back - v).norm(), 1e-12 + 1e-12 * v.norm()) << v.transpose();
    // Against Eigen's angle-axis.
    if (v.norm() > 1e-6) {
      const Quaterniond ref(Eigen::AngleAxisd(v.norm(), v.normalized()));
      EXPECT_LT(quat_exp(v).angularDistance(ref), 1e-12);
    }
  }
}

TEST(EkfModels, StrapdownAtRestAndConstantRate) {
  // Tail-sitter at rest, thrust axis up: the accelerometer reads +g on body x.
  NominalState x;
  x.att = Quaterniond::FromTwoVectors(Vector3d::UnitX(), Vector3d(0, 0, -1));
  ImuDelta imu{0, Vector3d::Zero(), Vector3d(kGravity_mps2, 0, 0), 0.0025};
  for (int i = 0; i < 4000; ++i) x = propagate_nominal(x, imu, kGravity_mps2);
  EXPECT_LT(x.vel_ned_mps.norm(), 1e-9);
  EXPECT_LT(x.pos_ned_m.norm(), 1e-9);

  // Constant body rate + constant world acceleration: exact rotation, exact parabola.
  NominalState y;
  const Vector3d w(0.3, -0.7, 1.1);
  const Vector3d a_ned(1.0, -2.0, 0.5);
  const double dt = 0.0025;
  const int n = 800;
  for (int i = 0; i < n; ++i) {
    // Mean specific force over the step in body axes (Simpson on the rotating frame).
    const double t0 = i * dt;
    const auto f_at = [&](double t) {
      return Vector3d(quat_exp(w * t).conjugate() * (a_ned - Vector3d(0, 0, kGravity_mps2)));
    };
    const Vector3d f = (f_at(t0) + 4.0 * f_at(t0 + 0.5 * dt) + f_at(t0 + dt)) / 6.0;
    y = propagate_nominal(y, ImuDelta{0, w, f, dt}, kGravity_mps2);
  }
  const double T = n * dt;
  EXPECT_LT(y.att.angularDistance(quat_exp(w * T)), 1e-12);
  EXPECT_LT((y.vel_ned_mps - a_ned * T).norm(), 1e-5);
  EXPECT_LT((y.pos_ned_m - 0.5 * a_ned * T * T).norm(), 1e-5);
}

TEST(EkfModels, ErrorTransitionMatchesFiniteDifferences) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const NominalState x = randomState(rng);
    std::normal_distribution<double> n(0.0, 1.0);
    const ImuDelta imu{0, Vector3d(n(rng), n(rng), n(rng)) * 2.0,
                       Vector3d(kGravity_mps2, 0, 0) + 5.0 * Vector3d(n(rng), n(rng), n(rng)),
                       0.0025};
    const Covariance phi = error_transition(x, imu);
    const double eps = 1e-6;
    for (int i = 0; i < kNumStates; ++i) {
      const NominalState yp = propagate_nominal(box_plus(x, eps * unit(i)), imu, kGravity_mps2);
      const NominalState ym = propagate_nominal(box_plus(x, -eps * unit(i)), imu, kGravity_mps2);
      const NominalState y0 = propagate_nominal(x, imu, kGravity_mps2);
      const StateVector col = (box_minus(yp, y0) - box_minus(ym, y0)) / (2.0 * eps);
      // Phi drops O(dt^3) terms and the right-Jacobian of the small step rotation.
      EXPECT_LT((col - phi.col(i)).norm(), 2e-6) << "trial " << trial << " column " << i << "\n"
                                                 << col.transpose() << "\n"
                                                 << phi.col(i).transpose();
    }
  }
}

template <int M, typename F>
void expectJacobian(const NominalState& x, const Eigen::Matrix<double, M, kNumStates>& H, F h,
                    double tol) {
  const double eps = 1e-6;
  for (int i = 0; i < kNumStates; ++i) {
    const Eigen::Matrix<double, M, 1> col =
        (h(box_plus(x, eps * unit(i))) - h(box_plus(x, -eps * unit(i)))) / (2.0 * eps);
    EXPECT_LT((col - H.col(i)).norm(), tol) << "column " << i;
  }
}

TEST(EkfModels, GnssAndBaroJacobians) {
  std::mt19937_64 rng(5);
  const Vector3d lever(0.3, -0.1, 0.2);
  const Vector3d gyro(0.4, -1.2, 0.8);
  for (int trial = 0; trial < 10; ++trial) {
    const NominalState x = randomState(rng);
    expectJacobian<3>(
        x, gnss_position_model(x, lever).H,
        [&](const NominalState& s) { return gnss_position_model(s, lever).predicted; }, 1e-8);
    expectJacobian<3>(
        x, gnss_velocity_model(x, gyro, lever).H,
        [&](const NominalState& s) { return gnss_velocity_model(s, gyro, lever).predicted; }, 1e-8);
    expectJacobian<1>(
        x, baro_model(x).H, [&](const NominalState& s) { return baro_model(s).predicted; }, 1e-8);
  }
}

TEST(EkfModels, MagHeadingInnovationIsLinearisedCorrectlyForAllAttitudes) {
  const Vector3d earth = earth_field_direction(0.2, 1.15);
  std::vector<Quaterniond> attitudes = {
      Quaterniond::FromTwoVectors(Vector3d::UnitX(), Vector3d(0, 0, -1)),   // hover, x up
      Quaterniond::Identity(),                                              // level flight
      Quaterniond(Eigen::AngleAxisd(3.0, Vector3d(1, 1, 0).normalized())),  // near inverted
  };
  std::mt19937_64 rng(9);
  for (int i = 0; i < 20; ++i) attitudes.push_back(quat_exp(randomState(rng).att.vec() * 3.0));
  for (const Quaterniond& att : attitudes) {
    NominalState est;
    est.att = att;
    const auto innovation = [&](const Vector3d& dtheta) {
      const Quaterniond truth = quat_exp(dtheta) * att;
      const Vector3d field_body = truth.conjugate() * (0.48 * earth);
      return mag_heading_innovation(est, field_body, earth, 0.005, 0.1);
    };
    const MagHeadingInnovation at0 = innovation(Vector3d::Zero());
    ASSERT_TRUE(at0.valid);
    EXPECT_NEAR(at0.innovation_rad, 0.0, 1e-12);
    // Noise: 0.005 / horizontal field magnitude.
    EXPECT_NEAR(std::sqrt(at0.noise_var_rad2), 0.005 / (0.48 * std::cos(1.15)), 1e-9);
    const double eps = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const double d = (innovation(eps * Vector3d::Unit(k)).innovation_rad -
                        innovation(-eps * Vector3d::Unit(k)).innovation_rad) /
                       (2.0 * eps);
      EXPECT_NEAR(d, at0.H(0, kAtt + k), 1e-7) << "axis " << k;
    }
    // A pure yaw error of 30 deg is seen as exactly -30 deg (wrapped, large angle).
    EXPECT_NEAR(innovation(Vector3d(0, 0, 0.5236)).innovation_rad, -0.5236, 1e-9);
  }
  // Field (nearly) vertical: no heading information, rejected.
  NominalState est;
  EXPECT_FALSE(mag_heading_innovation(est, Vector3d(0.001, 0, 0.5), earth, 0.005, 0.1).valid);
}

TEST(EkfModels, StaticAlignmentRecoversAttitude) {
  const Vector3d earth = earth_field_direction(-0.3, 1.1);
  std::mt19937_64 rng(17);
  std::vector<Quaterniond> attitudes = {
      Quaterniond::FromTwoVectors(Vector3d::UnitX(), Vector3d(0, 0, -1)),
      Quaterniond(Eigen::AngleAxisd(2.0, Vector3d::UnitZ())) *
          Quaterniond::FromTwoVectors(Vector3d::UnitX(), Vector3d(0, 0, -1))};
  for (int i = 0; i < 30; ++i) attitudes.push_back(quat_exp(randomState(rng).att.vec() * 3.0));
  for (const Quaterniond& truth : attitudes) {
    const Vector3d f_body = truth.conjugate() * Vector3d(0, 0, -kGravity_mps2);
    const Vector3d m_body = truth.conjugate() * (0.5 * earth);
    Quaterniond est;
    ASSERT_TRUE(align_attitude(f_body, m_body, earth, est));
    EXPECT_LT(est.angularDistance(truth), 1e-9);
  }
  Quaterniond est;
  const Vector3d f_body(0, 0, -kGravity_mps2);  // level, field straight down -> no heading
  EXPECT_FALSE(align_attitude(f_body, Vector3d(0, 0, 0.5), earth, est));
  EXPECT_FALSE(align_attitude(Vector3d::Zero(), Vector3d(0.2, 0, 0.4), earth, est));
  EXPECT_FALSE(align_attitude(Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0),
                              Vector3d(0.2, 0, 0.4), earth, est));
}

TEST(EkfModels, RingBufferFifoAndOverwrite) {
  RingBuffer<int, 4> b;
  EXPECT_TRUE(b.empty());
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(b.push_back(i));
  EXPECT_TRUE(b.full());
  EXPECT_FALSE(b.push_back(4));  // overwrote 0
  EXPECT_EQ(b.front(), 1);
  EXPECT_EQ(b.back(), 4);
  EXPECT_EQ(b[2], 3);
  b.pop_front();
  b.pop_front();
  EXPECT_EQ(b.size(), 2u);
  EXPECT_EQ(b.front(), 3);
  b.clear();
  b.pop_front();  // harmless on empty
  EXPECT_TRUE(b.empty());
}

TEST(EkfModels, ConfigValidation) {
  EXPECT_EQ(validate(EkfConfig{}), nullptr);
  EkfConfig c;
  c.gyro_noise_radps_rthz = -1.0;
  EXPECT_NE(validate(c), nullptr);
  c = EkfConfig{};
  c.fusion_delay_s = 1.0;  // longer than the IMU buffer at 400 Hz
  EXPECT_NE(validate(c), nullptr);
  c = EkfConfig{};
  c.mag_gate = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(c), nullptr);
  const Ekf ekf(c);  // falls back to the defaults and says why
  EXPECT_NE(ekf.config_error(), nullptr);
  EXPECT_EQ(ekf.config().mag_gate, EkfConfig{}.mag_gate);
}

}  // namespace
}  // namespace apflight::ekf
