// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MINCO with s = 4: the minimum-snap 7th-order spline through given intermediate waypoints
// with given piece durations and fixed head/tail states (p, v, a, j), and the adjoint map that
// turns any cost gradient w.r.t. the spline coefficients into gradients w.r.t. the waypoints
// and the durations (Wang et al., "Geometrically constrained trajectory optimization for
// multicopters", 2022: the optimality conditions make C = C(q, T) through A(T) C = b(q)).
//
// Linear system, 8M x 8M, bandwidth 8/8 (row order keeps every diagonal entry nonzero):
//   rows 0..3        head:  p^(d)(0) = head_d                          d = 0..3
//   rows 8i+4..8i+6  joint i: p_i^(d)(T_i) - p_{i+1}^(d)(0) = 0       d = 4, 5, 6
//   row  8i+7        joint i: p_i(T_i) = q_i
//   rows 8i+8..8i+11 joint i: p_i^(d)(T_i) - p_{i+1}^(d)(0) = 0       d = 0..3
//   rows 8M-4..8M-1  tail:  p_{M-1}^(d)(T_{M-1}) = tail_d             d = 0..3
// Set-up allocates (setup()); generate() and the gradient routines reuse that storage.
#include <Eigen/Core>

#include "minco/banded_lu.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::minco {

// Columns: position, velocity, acceleration, jerk (NED, SI).
using BoundaryPvaj = Eigen::Matrix<double, 3, 4>;

class MincoS4 {
 public:
  static constexpr int kCoeffsPerPiece = 8;

  // Fixes the boundary states and the number of pieces (>= 1). Returns false on bad input.
  bool setup(const BoundaryPvaj& head, const BoundaryPvaj& tail, int num_pieces);

  // waypoints: 3 x (M-1), durations_s: M entries, all > 0. Builds and solves the banded system;
  // false on non-finite input, non-positive duration or a singular system.
  bool generate(const Eigen::Matrix3Xd& waypoints, const Eigen::VectorXd& durations_s);

  int num_pieces() const { return num_pieces_; }
  // 8M x 3; rows 8i..8i+7 are piece i's coefficients of s^0..s^7.
  const Eigen::MatrixX3d& coefficients() const { return coeffs_; }
  const Eigen::VectorXd& durations_s() const { return durations_s_; }

  // d^order p_i / ds^order at local time s of piece i.
  Eigen::Vector3d evaluate(int piece, double s, int order) const;

  // Integral of ||p^(4)||^2 over the whole spline.
  double energy() const;
  // Adds the partial derivatives of energy() w.r.t. the coefficients (8M x 3) and the
  // durations (M, at fixed coefficients) to the given accumulators.
  void add_energy_partial_gradient(Eigen::MatrixX3d* grad_coeffs,
                                   Eigen::VectorXd* grad_durations) const;

  // Chain rule through C(q, T): given dK/dC and the partial dK/dT at fixed C, returns the total
  // dK/dq (3 x (M-1)) and dK/dT (M). Requires a successful generate().
  void propagate_gradient(const Eigen::MatrixX3d& partial_grad_coeffs,
                          const Eigen::VectorXd& partial_grad_durations,
                          Eigen::Matrix3Xd* grad_waypoints, Eigen::VectorXd* grad_durations) const;

  // Copies the spline into a flown trajectory (false if M > kMaxPieces or invalid values).
  bool to_trajectory(trajectory::PolyTrajectory* out) const;

 private:
  int num_pieces_ = 0;
  BoundaryPvaj head_ = BoundaryPvaj::Zero();
  BoundaryPvaj tail_ = BoundaryPvaj::Zero();
  BandedLu lu_;
  Eigen::MatrixX3d coeffs_;
  Eigen::VectorXd durations_s_;
  mutable Eigen::MatrixX3d adjoint_;  // scratch for propagate_gradient
};

// GCOPTER's C^2 bijection between an unconstrained tau in R and a duration T > 0:
//   T = (tau^2/2 + tau + 1) for tau > 0,  T = 1 / (tau^2/2 - tau + 1) for tau <= 0.
double duration_from_tau(double tau);
double tau_from_duration(double duration_s);  // inverse (duration_s > 0)
double d_duration_d_tau(double tau);

}  // namespace apflight::minco
