// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A synthetic QP shaped like the tail-sitter NMPC's (NX = 18, NU = 4, N = 20, dt = 0.05 s):
// linearised rigid body about a 12 m/s circle with first-order motor states and two position
// integrators. State: p(3) v(3) attitude error(3) body rate(3) motor states(4) int(p_xy)(2).
// Inputs: the four motor commands (deviation from trim). Soft bounds on 7 states (v, roll and
// pitch error, roll and pitch rate), hard bounds on all inputs; the initial error saturates
// inputs and velocity bounds. Used by the benchmark and by the tests.
#include <Eigen/Dense>
#include <cmath>

#include "constants/constants.hpp"
#include "qp/ocp_qp.hpp"

namespace apflight::qp::bench {

constexpr int kMpcNx = 18;
constexpr int kMpcNu = 4;
constexpr int kMpcN = 20;
using MpcQp = OcpQp<kMpcNx, kMpcNu, kMpcN>;

// exp(M) by scaling and squaring of a Taylor series (M small after scaling).
template <typename Mat>
Mat expm_taylor(const Mat& m) {
  const double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.1) {
    scale *= 0.5;
    ++squarings;
  }
  const Mat a = m * scale;
  Mat term = Mat::Identity(m.rows(), m.cols());
  Mat sum = term;
  for (int i = 1; i <= 12; ++i) {
    term = term * a / i;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

inline void make_mpc_like_problem(MpcQp& qp, double initial_offset_m = 3.0) {
  constexpr int nx = kMpcNx, nu = kMpcNu;
  const double dt = 0.05, g = kGravity_mps2, speed = 12.0, radius = 30.0;
  const double turn_rate = speed / radius;
  const double bank = std::atan(speed * turn_rate / g);
  qp.clear(kMpcN);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::Matrix<double, 4, 4> mix;  // rows: collective, roll, pitch, yaw torque per motor
  mix << 1, 1, 1, 1, -1, 1, 1, -1, 1, -1, 1, -1, 1, 1, -1, -1;
  for (int k = 0; k < kMpcN; ++k) {
    const double psi = turn_rate * dt * k;
    Eigen::Matrix<double, nx + nu, nx + nu> m = Eigen::Matrix<double, nx + nu, nx + nu>::Zero();
    m.block<3, 3>(0, 3).setIdentity();                          // p' = v
    m.block<3, 3>(3, 3) = -0.15 * Eigen::Matrix3d::Identity();  // drag
    // attitude error tilts the thrust vector (heading psi, bank angle in the turn)
    const double c = std::cos(psi), s = std::sin(psi), tb = g / std::cos(bank);
    m(3, 6) = -s * tb * std::cos(bank);
    m(3, 7) = c * tb;
    m(4, 6) = c * tb * std::cos(bank);
    m(4, 7) = s * tb;
    m(5, 6) = tb * std::sin(bank);
    m(3, 8) = -speed * turn_rate * c * 0.1;
    m(4, 8) = -speed * turn_rate * s * 0.1;
    m.block<3, 3>(6, 9).setIdentity();  // attitude' = rate
    m.block<3, 3>(9, 9) = -0.5 * Eigen::Matrix3d::Identity();
    m(9, 10) = turn_rate * 0.2;  // gyroscopic coupling in the turn
    m(10, 9) = -turn_rate * 0.2;
    m.block<3, 4>(9, 12) = Eigen::Vector3d(40.0, 30.0, 5.0).asDiagonal() * mix.bottomRows<3>();
    m.block<1, 4>(5, 12) = -2.0 * mix.row(0);  // collective thrust -> v_z
    m.block<4, 4>(12, 12) = -(1.0 / 0.04) * Eigen::Matrix4d::Identity();  // motor lag
    m.block<4, 4>(12, nx) = (1.0 / 0.04) * Eigen::Matrix4d::Identity();
    m.block<2, 2>(16, 0).setIdentity();  // integrators of the horizontal position error
    const auto phi = expm_taylor(Eigen::Matrix<double, nx + nu, nx + nu>(m * dt));
    qp.A[k] = phi.topLeftCorner<nx, nx>();
    qp.B[k] = phi.topRightCorner<nx, nu>();
    qp.b[k].setZero();
    qp.b[k](5) = 0.02 * std::sin(0.3 * k);  // small linearisation defect
  }
  Eigen::Matrix<double, nx, 1> qd;
  qd << 20, 20, 30, 2, 2, 4, 5, 5, 2, 0.2, 0.2, 0.1, 0.01, 0.01, 0.01, 0.01, 1, 1;
  for (int k = 0; k <= kMpcN; ++k) {
    qp.Q[k] = qd.asDiagonal();
    if (k == kMpcN) qp.Q[k] *= 10.0;
    qp.q[k] =
        -0.1 * qp.Q[k].diagonal().cwiseProduct(Eigen::Matrix<double, nx, 1>::Constant(0.01 * k));
    if (k < kMpcN) {
      qp.R[k] = 0.5 * Eigen::Matrix4d::Identity();
      qp.S[k].setZero();
      qp.r[k].setZero();
      qp.lbu[k].setConstant(-0.25);
      qp.ubu[k].setConstant(0.25);
    }
    if (k >= 1) {
      const int bounded[7] = {3, 4, 5, 6, 7, 9, 10};
      const double limit[7] = {1.5, 1.5, 1.0, 0.35, 0.35, 1.5, 1.5};
      for (int j = 0; j < 7; ++j) {
        const int i = bounded[j];
        qp.lbx[k](i) = -limit[j];
        qp.ubx[k](i) = limit[j];
        qp.soft_x[k](i) = true;
        qp.zl[k](i) = qp.zu[k](i) = 50.0;
        qp.Zl[k](i) = qp.Zu[k](i) = 500.0;
      }
    }
  }
  (void)inf;
  qp.x0.setZero();
  qp.x0(0) = initial_offset_m;
  qp.x0(1) = -0.5 * initial_offset_m;
  qp.x0(2) = 0.3 * initial_offset_m;
  qp.x0(3) = -1.0;
  qp.x0(7) = 0.2;
}

}  // namespace apflight::qp::bench
