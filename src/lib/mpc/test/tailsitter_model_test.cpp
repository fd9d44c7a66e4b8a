// SPDX-License-Identifier: BSD-3-Clause
#include "mpc/tailsitter_model.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <Eigen/SVD>

#include <cmath>
#include <random>

#include "constants/constants.hpp"
#include "mpc/quaternion_chart.hpp"

namespace apflight::mpc {
namespace {

// Hover attitude: body x up (-z world), y east, z north: rotation of +90 deg about y.
Eigen::Quaterniond hover_attitude() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()));
}

StateVec make_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Quaterniond& q,
                    const Eigen::Vector3d& om, double cz, const Eigen::Vector4d& fc) {
  StateVec s;
  s << p, v, q.w(), q.x(), q.y(), q.z(), om, cz, fc;
  return s;
}

// A mid-transition state: 10 m/s north, nose pitched 40 deg up from level, some roll and rates.
StateVec transition_state(std::mt19937* rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const Eigen::Quaterniond q =
      Eigen::AngleAxisd(0.2 * d(*rng), Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(0.3 * d(*rng) + 0.1, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(40.0 * M_PI / 180.0 + 0.2 * d(*rng), Eigen::Vector3d::UnitY());
  return make_state(Eigen::Vector3d(d(*rng), d(*rng), -20.0 + d(*rng)),
                    Eigen::Vector3d(10.0 + d(*rng), 1.5 * d(*rng), d(*rng)), q,
                    Eigen::Vector3d(0.8 * d(*rng), 1.5 * d(*rng), 0.7 * d(*rng)),
                    -0.1 + 0.05 * d(*rng),
                    Eigen::Vector4d(5.0 + d(*rng), 4.0 + d(*rng), 6.0 + d(*rng), 5.5 + d(*rng)));
}

TEST(TailsitterModel, HoverIsAnEquilibrium) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  const StateVec s = make_state(Eigen::Vector3d(1, 2, -3), Eigen::Vector3d::Zero(),
                                hover_attitude(), Eigen::Vector3d::Zero(), -0.1,
                                Eigen::Vector4d::Constant(p.mass_kg * kGravity_mps2 / 4.0));
  const StateVec f = m.derivative(s, InputVec::Zero());
  EXPECT_LT(f.norm(), 1e-12) << f.transpose();
}

TEST(TailsitterModel, ThrustMomentMatrixAndAcceleration) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  // Level attitude (identity): x_b north, z_b down. Motor 1 alone, 4 N, at 10 m/s north.
  const double cz = -0.08;
  const StateVec s =
      make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d(10, 0, 0), Eigen::Quaterniond::Identity(),
                 Eigen::Vector3d::Zero(), cz, Eigen::Vector4d(4, 0, 0, 0));
  const StateVec f = m.derivative(s, InputVec(1, 2, 3, 4));
  // a_p = a_T x_b + c_z V^2 z_b, v-dot = g + a_p
  EXPECT_NEAR(f(sidx::kVel + 0), 4.0 / p.mass_kg, 1e-12);
  EXPECT_NEAR(f(sidx::kVel + 2), kGravity_mps2 + cz * 100.0, 1e-12);
  // rows (c_M s_1, d_z, -d_y) of eq. thrust-model, divided by the inertia
  EXPECT_NEAR(f(sidx::kRate + 0), 4.0 * p.torque_coeff_m * p.torque_signs(0) / p.inertia_kgm2.x(),
              1e-12);
  EXPECT_NEAR(f(sidx::kRate + 1), 4.0 * p.arm_z_m / p.inertia_kgm2.y(), 1e-12);
  EXPECT_NEAR(f(sidx::kRate + 2), -4.0 * p.arm_y_m / p.inertia_kgm2.z(), 1e-12);
  EXPECT_EQ(f.segment<4>(sidx::kThrust), Eigen::Vector4d(1, 2, 3, 4));
}

// The moment map must have full rank 3 (every body axis independently controllable), and the
// paper's printed x_b row is rejected as singular.
TEST(TailsitterModel, ThrustMomentMatrixHasFullRank) {
  MpcModelParams p;
  const TailsitterModel m(p);
  Eigen::Matrix<double, 3, 4> M;
  for (int i = 0; i < 4; ++i) {
    StateVec s = StateVec::Zero();
    s(sidx::kQuat) = 1.0;
    s(sidx::kThrust + i) = 1.0;
    M.col(i) =
        m.derivative(s, InputVec::Zero()).segment<3>(sidx::kRate).cwiseProduct(p.inertia_kgm2);
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd(M);
  EXPECT_GT(svd.singularValues()(2), 0.5 * p.torque_coeff_m);
  p.torque_signs = Eigen::Vector4d(1, 1, -1, -1);  // as printed in the paper
  const TailsitterModel paper(p);
  for (int i = 0; i < 4; ++i) {
    StateVec s = StateVec::Zero();
    s(sidx::kQuat) = 1.0;
    s(sidx::kThrust + i) = 1.0;
    M.col(i) =
        paper.derivative(s, InputVec::Zero()).segment<3>(sidx::kRate).cwiseProduct(p.inertia_kgm2);
  }
  const Eigen::JacobiSVD<Eigen::Matrix<double, 3, 4>> svd_paper(M);
  EXPECT_LT(svd_paper.singularValues()(2), 1e-12);
  p.torque_signs(2) = 0.5;
  EXPECT_FALSE(valid(p));
}

TEST(TailsitterModel, GyroscopicTermMatchesEuler) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  const Eigen::Vector3d om(0.7, -1.1, 0.4);
  const StateVec s = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                Eigen::Quaterniond::Identity(), om, 0.0, Eigen::Vector4d::Zero());
  const StateVec f = m.derivative(s, InputVec::Zero());
  const Eigen::Vector3d J = p.inertia_kgm2;
  // Euler's equations written out component-wise
  EXPECT_NEAR(f(sidx::kRate + 0), (J.y() - J.z()) * om.y() * om.z() / J.x(), 1e-12);
  EXPECT_NEAR(f(sidx::kRate + 1), (J.z() - J.x()) * om.z() * om.x() / J.y(), 1e-12);
  EXPECT_NEAR(f(sidx::kRate + 2), (J.x() - J.y()) * om.x() * om.y() / J.z(), 1e-12);
}

// c_z-dot / kappa must be the derivative of alpha = atan2(v_Bz, v_Bx) along the motion
// (longitudinal motion, V >> v_reg so the regularisation is negligible).
TEST(TailsitterModel, AlphaDotMatchesNumericalDerivativeOfAlpha) {
  MpcModelParams p;
  p.alpha_dot_speed_reg_mps = 1e-3;
  const TailsitterModel m(p);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()));
  StateVec s = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d(9, 0, -2), q,
                          Eigen::Vector3d(0, 0.9, 0), -0.12, Eigen::Vector4d(3, 3.5, 5, 4.2));
  auto alpha = [](const StateVec& x) {
    const Eigen::Vector3d vb = attitude(x).conjugate() * x.segment<3>(sidx::kVel);
    return std::atan2(vb.z(), vb.x());
  };
  const double h = 1e-5;
  const InputVec u(2, -1, 0.5, 1);
  const double alpha_dot_num = (alpha(m.step(s, u, h, 1)) - alpha(m.step(s, u, -h, 1))) / (2.0 * h);
  const double alpha_dot_model = m.derivative(s, u)(sidx::kCz) / p.cz_alpha_gain_per_m_rad;
  EXPECT_NEAR(alpha_dot_model, alpha_dot_num, 1e-6 * std::abs(alpha_dot_num) + 1e-8);
  EXPECT_GT(std::abs(alpha_dot_num), 0.1);  // the check is not vacuous
}

TEST(TailsitterModel, AlphaDotIsFiniteAndBoundedAtZeroSpeed) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  for (double speed : {0.0, 1e-12, 1e-6, 0.1}) {
    const StateVec s =
        make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d(speed, 0, speed), hover_attitude(),
                   Eigen::Vector3d::Zero(), -0.1, Eigen::Vector4d::Constant(7.0));
    const StateVec f = m.derivative(s, InputVec::Zero());
    ASSERT_TRUE(f.allFinite());
    // |a| / (2 v_reg) bound of the regularised term
    const double a = (f.segment<3>(sidx::kVel)).norm();
    EXPECT_LE(std::abs(f(sidx::kCz)),
              std::abs(p.cz_alpha_gain_per_m_rad) * a / (2.0 * p.alpha_dot_speed_reg_mps) + 1e-12);
  }
}

// RK4 against a fine-step reference, and its fourth-order convergence.
TEST(TailsitterModel, Rk4AgainstFineIntegration) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const StateVec s = transition_state(&rng);
    const InputVec u(8, -6, 3, -9);
    const double dt = 0.05;
    const StateVec ref = m.step(s, u, dt, 4000);
    const double e1 = boxminus(m.step(s, u, dt, 1), ref).norm();
    const double e2 = boxminus(m.step(s, u, dt, 2), ref).norm();
    // per-stage error of one RK4 step at dt = 50 ms, mid-transition with large rates: ~5e-5
    // (mostly velocity, m/s), i.e. ~1e-3 m over a 1 s horizon, far below the model error
    EXPECT_LT(e1, 1e-4) << "trial " << trial << ": "
                        << boxminus(m.step(s, u, dt, 1), ref).transpose();
    EXPECT_GT(e1 / e2, 12.0) << "order below 4? e1=" << e1 << " e2=" << e2;
    EXPECT_LT(e1 / e2, 40.0) << "e1=" << e1 << " e2=" << e2;
    EXPECT_NEAR(m.step(s, u, dt, 1).segment<4>(sidx::kQuat).norm(), 1.0, 1e-15);
  }
}

TEST(QuaternionChart, ExpLogRoundTripAndJacobian) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d b(1.2 * d(rng), 1.2 * d(rng), 1.2 * d(rng));
    EXPECT_LT((quat_log(quat_exp(b)) - b).norm(), 1e-13);
    // Jr^{-1}(b) against central differences of Log(Exp(b) Exp(e))
    const Eigen::Matrix3d J = right_jacobian_inverse(b);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(j);
      const Eigen::Vector3d fd =
          (quat_log(quat_exp(b) * quat_exp(e)) - quat_log(quat_exp(b) * quat_exp(-e))) / (2 * h);
      EXPECT_LT((fd - J.col(j)).norm(), 1e-8);
    }
  }
  EXPECT_LT(quat_log(quat_exp(Eigen::Vector3d(1e-10, -2e-10, 0))).norm(), 1e-9);
  EXPECT_TRUE(right_jacobian_inverse(Eigen::Vector3d(1e-9, 0, 0)).allFinite());
}

TEST(QuaternionChart, BoxPlusMinusRoundTrip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const StateVec s = transition_state(&rng);
  ErrorVec ds;
  for (int i = 0; i < kNe; ++i) ds(i) = 0.5 * d(rng);
  EXPECT_LT((boxminus(boxplus(s, ds), s) - ds).norm(), 1e-13);
  EXPECT_NEAR(boxplus(s, ds).segment<4>(sidx::kQuat).norm(), 1.0, 1e-15);
}

// A and B in the error chart against central finite differences of the very map the QP
// linearises: ds_{k+1} = step(s (+) ds_k, u + du) (-) s_next.
void check_sensitivities(const TailsitterModel& m, const StateVec& s, const InputVec& u,
                         const StateVec& s_next, double dt, int substeps) {
  StateJacobian A;
  InputJacobian B;
  ErrorVec gap;
  const StateVec end = m.linearize(s, u, s_next, dt, substeps, &A, &B, &gap);
  EXPECT_LT(boxminus(end, m.step(s, u, dt, substeps)).norm(), 1e-14);
  EXPECT_LT((gap - boxminus(m.step(s, u, dt, substeps), s_next)).norm(), 1e-14);
  auto next = [&](const ErrorVec& ds, const InputVec& du) {
    return boxminus(m.step(boxplus(s, ds), u + du, dt, substeps), s_next);
  };
  const double h = 1e-6;
  for (int j = 0; j < kNe; ++j) {
    const ErrorVec e = h * ErrorVec::Unit(j);
    const ErrorVec fd = (next(e, InputVec::Zero()) - next(-e, InputVec::Zero())) / (2 * h);
    EXPECT_LE((fd - A.col(j)).norm(), 1e-6 * std::max(1.0, A.col(j).norm())) << "A column " << j;
  }
  for (int j = 0; j < kNu; ++j) {
    const InputVec e = h * InputVec::Unit(j);
    const ErrorVec fd = (next(ErrorVec::Zero(), e) - next(ErrorVec::Zero(), -e)) / (2 * h);
    EXPECT_LE((fd - B.col(j)).norm(), 1e-6 * std::max(1.0, B.col(j).norm())) << "B column " << j;
    EXPECT_GT(B.col(j).norm(), 1e-3);  // inputs reach the state within one stage
  }
}

TEST(TailsitterModel, SensitivitiesMatchFiniteDifferences) {
  const MpcModelParams p;
  const TailsitterModel m(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const StateVec s = transition_state(&rng);
    const InputVec u(10 * d(rng), 10 * d(rng), 10 * d(rng), 10 * d(rng));
    // next linearisation point away from the stage end (a shooting gap, attitude included)
    ErrorVec off;
    for (int i = 0; i < kNe; ++i) off(i) = 0.2 * d(rng);
    const StateVec s_next = boxplus(m.step(s, u, 0.05, 1), off);
    check_sensitivities(m, s, u, s_next, 0.05, 1);
    check_sensitivities(m, s, u, s_next, 0.05, 3);
  }
  // hover, at rest: the regularised alpha-dot branch
  const StateVec hover = make_state(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.05, 0.0, -0.02),
                                    hover_attitude(), Eigen::Vector3d(0.1, -0.2, 0.05), -0.1,
                                    Eigen::Vector4d::Constant(p.mass_kg * kGravity_mps2 / 4.0));
  check_sensitivities(m, hover, InputVec(1, -1, 2, 0), m.step(hover, InputVec::Zero(), 0.05, 1),
                      0.05, 1);
}

// The external acceleration d adds to v-dot and nothing else; a non-finite component is
// dropped; the sensitivities stay exact with it (it does not depend on the state).
TEST(TailsitterModel, ExternalAccelerationEntersTheTranslationOnly) {
  const MpcModelParams p;
  TailsitterModel m(p);
  std::mt19937 rng(5);
  const StateVec s = transition_state(&rng);
  const InputVec u(1, -2, 3, 0.5);
  const StateVec f0 = m.derivative(s, u);
  const Eigen::Vector3d d(0.7, -1.2, 0.4);
  m.set_external_acceleration(d);
  const StateVec f1 = m.derivative(s, u);
  StateVec expected = f0;
  expected.segment<3>(sidx::kVel) += d;
  EXPECT_LT((f1 - expected).norm(), 1e-12);
  check_sensitivities(m, s, u, m.step(s, u, 0.05, 1), 0.05, 1);
  m.set_external_acceleration(
      Eigen::Vector3d(std::nan(""), 2.0, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(m.external_acceleration(), Eigen::Vector3d(0.0, 2.0, 0.0));
  EXPECT_TRUE(m.derivative(s, u).allFinite());
}

// With a wind w the aerodynamics is that of the air velocity v - w: the derivative at ground
// velocity v in wind w equals the still-air one at v - w, except p-dot (the ground velocity);
// the sensitivities stay exact; a non-finite component is dropped.
TEST(TailsitterModel, WindMakesTheAerodynamicsAirRelative) {
  const MpcModelParams p;
  TailsitterModel windy(p);
  const TailsitterModel still(p);
  std::mt19937 rng(9);
  const Eigen::Vector3d w(2.5, -3.0, 0.5);
  windy.set_wind(w);
  for (int trial = 0; trial < 4; ++trial) {
    const StateVec s = transition_state(&rng);
    const InputVec u(1, -2, 3, 0.5);
    StateVec s_air = s;
    s_air.segment<3>(sidx::kVel) -= w;
    StateVec expected = still.derivative(s_air, u);
    expected.segment<3>(sidx::kPos) = s.segment<3>(sidx::kVel);
    EXPECT_LT((windy.derivative(s, u) - expected).norm(), 1e-12);
    EXPECT_GT((windy.derivative(s, u) - still.derivative(s, u)).norm(), 1e-2);
    check_sensitivities(windy, s, u, windy.step(s, u, 0.05, 1), 0.05, 1);
    check_sensitivities(windy, s, u, windy.step(s, u, 0.05, 1), 0.05, 3);
  }
  windy.set_wind(Eigen::Vector3d(std::nan(""), 1.0, std::numeric_limits<double>::infinity()));
  EXPECT_EQ(windy.wind(), Eigen::Vector3d(0.0, 1.0, 0.0));
}

TEST(TailsitterModel, ParameterValidation) {
  MpcModelParams p;
  EXPECT_TRUE(valid(p));
  p.mass_kg = 0.0;
  EXPECT_FALSE(valid(p));
  p = MpcModelParams{};
  p.inertia_kgm2.y() = std::nan("");
  EXPECT_FALSE(valid(p));
  p = MpcModelParams{};
  p.alpha_dot_speed_reg_mps = 0.0;
  EXPECT_FALSE(valid(p));
}

}  // namespace
}  // namespace apflight::mpc
