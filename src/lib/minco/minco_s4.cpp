// SPDX-License-Identifier: BSD-3-Clause
#include "minco/minco_s4.hpp"

#include <cmath>

namespace apflight::minco {

namespace {

constexpr int kN = MincoS4::kCoeffsPerPiece;

// Coefficient of s^n in d^d/ds^d (s^n) evaluated at s = t: n!/(n-d)! t^(n-d), 0 if n < d.
double monomial_derivative(int n, int d, double t) {
  if (n < d) return 0.0;
  double f = 1.0;
  for (int m = 0; m < d; ++m) f *= static_cast<double>(n - m);
  for (int m = 0; m < n - d; ++m) f *= t;  // integer power without std::pow
  return f;
}

// Snap-energy Gram entry of piece duration t for monomials s^k, s^l (k, l >= 4):
// integral_0^t (k!/(k-4)! s^(k-4)) (l!/(l-4)! s^(l-4)) ds.
double energy_gram(int k, int l, double t) {
  const int p = k + l - 7;
  return monomial_derivative(k, 4, 1.0) * monomial_derivative(l, 4, 1.0) *
         monomial_derivative(p, 0, t) / p;
}

double factorial(int d) {
  double f = 1.0;
  for (int m = 2; m <= d; ++m) f *= m;
  return f;
}

// Derivative order encoded by row r of joint / tail block (offset inside the 8 rows 8i+4..).
constexpr int kJointRowOrder[8] = {4, 5, 6, 0, 0, 1, 2, 3};

}  // namespace

bool MincoS4::setup(const BoundaryPvaj& head, const BoundaryPvaj& tail, int num_pieces) {
  if (num_pieces < 1 || !head.allFinite() || !tail.allFinite()) return false;
  num_pieces_ = num_pieces;
  head_ = head;
  tail_ = tail;
  const int n = kN * num_pieces;
  lu_.resize(n, 8, 8);
  coeffs_.setZero(n, 3);
  adjoint_.setZero(n, 3);
  durations_s_.setZero(num_pieces);
  return true;
}

bool MincoS4::generate(const Eigen::Matrix3Xd& waypoints, const Eigen::VectorXd& durations_s) {
  const int m = num_pieces_;
  if (m < 1 || waypoints.cols() != m - 1 || durations_s.size() != m) return false;
  if (!waypoints.allFinite() || !durations_s.allFinite() || !(durations_s.minCoeff() > 0.0)) {
    return false;
  }
  durations_s_ = durations_s;
  lu_.set_zero();
  coeffs_.setZero();
  for (int d = 0; d < 4; ++d) {
    lu_(d, d) = factorial(d);
    coeffs_.row(d) = head_.col(d).transpose();
  }
  for (int i = 0; i < m - 1; ++i) {
    const double t = durations_s(i);
    const int r0 = kN * i + 4;
    for (int off = 0; off < 8; ++off) {
      const int r = r0 + off;
      const int d = kJointRowOrder[off];
      for (int k = d; k < kN; ++k) lu_(r, kN * i + k) = monomial_derivative(k, d, t);
      if (off != 3) lu_(r, kN * (i + 1) + d) = -factorial(d);  // continuity with next piece
    }
    coeffs_.row(r0 + 3) = waypoints.col(i).transpose();
  }
  const double t_last = durations_s(m - 1);
  for (int d = 0; d < 4; ++d) {
    const int r = kN * m - 4 + d;
    for (int k = d; k < kN; ++k) lu_(r, kN * (m - 1) + k) = monomial_derivative(k, d, t_last);
    coeffs_.row(r) = tail_.col(d).transpose();
  }
  if (!lu_.factorize()) return false;
  lu_.solve(coeffs_);
  return coeffs_.allFinite();
}

Eigen::Vector3d MincoS4::evaluate(int piece, double s, int order) const {
  const trajectory::PieceCoeffs c = coeffs_.middleRows<kN>(kN * piece);
  return trajectory::evaluate_piece(c, s, order);
}

double MincoS4::energy() const {
  double e = 0.0;
  for (int i = 0; i < num_pieces_; ++i) {
    const double t = durations_s_(i);
    for (int k = 4; k < kN; ++k) {
      for (int l = 4; l < kN; ++l) {
        e += energy_gram(k, l, t) * coeffs_.row(kN * i + k).dot(coeffs_.row(kN * i + l));
      }
    }
  }
  return e;
}

void MincoS4::add_energy_partial_gradient(Eigen::MatrixX3d* grad_coeffs,
                                          Eigen::VectorXd* grad_durations) const {
  for (int i = 0; i < num_pieces_; ++i) {
    const double t = durations_s_(i);
    for (int k = 4; k < kN; ++k) {
      for (int l = 4; l < kN; ++l) {
        grad_coeffs->row(kN * i + k) += 2.0 * energy_gram(k, l, t) * coeffs_.row(kN * i + l);
      }
    }
    // d/dT of the integral at fixed coefficients is the integrand at the end point.
    (*grad_durations)(i) += evaluate(i, t, 4).squaredNorm();
  }
}

void MincoS4::propagate_gradient(const Eigen::MatrixX3d& partial_grad_coeffs,
                                 const Eigen::VectorXd& partial_grad_durations,
                                 Eigen::Matrix3Xd* grad_waypoints,
                                 Eigen::VectorXd* grad_durations) const {
  const int m = num_pieces_;
  adjoint_ = partial_grad_coeffs;
  lu_.solve_transposed(adjoint_);  // G = A^{-T} dK/dC = dK/db
  grad_waypoints->resize(3, m - 1);
  *grad_durations = partial_grad_durations;
  // dK/dT_i -= G_r . (dA_r/dT_i C) and dA_r/dT_i C = p_i^(d_r + 1)(T_i) for every row r that
  // evaluates derivative d_r of piece i at its end.
  for (int i = 0; i < m - 1; ++i) {
    const double t = durations_s_(i);
    const int r0 = kN * i + 4;
    grad_waypoints->col(i) = adjoint_.row(r0 + 3).transpose();
    double g = 0.0;
    for (int off = 0; off < 8; ++off) {
      g += adjoint_.row(r0 + off).dot(evaluate(i, t, kJointRowOrder[off] + 1).transpose());
    }
    (*grad_durations)(i) -= g;
  }
  const double t_last = durations_s_(m - 1);
  double g = 0.0;
  for (int d = 0; d < 4; ++d) {
    g += adjoint_.row(kN * m - 4 + d).dot(evaluate(m - 1, t_last, d + 1).transpose());
  }
  (*grad_durations)(m - 1) -= g;
}

bool MincoS4::to_trajectory(trajectory::PolyTrajectory* out) const {
  out->clear();
  if (num_pieces_ < 1 || num_pieces_ > trajectory::kMaxPieces) return false;
  for (int i = 0; i < num_pieces_; ++i) {
    if (!out->push_back(durations_s_(i), coeffs_.middleRows<kN>(kN * i))) {
      out->clear();
      return false;
    }
  }
  return true;
}

double duration_from_tau(double tau) {
  if (tau > 0.0) return (0.5 * tau + 1.0) * tau + 1.0;
  return 1.0 / ((0.5 * tau - 1.0) * tau + 1.0);
}

double tau_from_duration(double duration_s) {
  if (duration_s > 1.0) return std::sqrt(2.0 * duration_s - 1.0) - 1.0;
  return 1.0 - std::sqrt(2.0 / duration_s - 1.0);
}

double d_duration_d_tau(double tau) {
  if (tau > 0.0) return tau + 1.0;
  const double den = (0.5 * tau - 1.0) * tau + 1.0;
  return (1.0 - tau) / (den * den);
}

}  // namespace apflight::minco
