// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The planner's unconstrained NLP (internal; exposed for the gradient tests).
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

#include "flatness/flatness.hpp"
#include "minco/minco_s4.hpp"
#include "planner/corridor.hpp"
#include "planner/planner.hpp"

namespace apflight::planner::detail {

// C^2 smoothed L1 exterior penalty: 0 for x <= 0, x^3/mu^2 - x^4/(2 mu^3) on (0, mu),
// x - mu/2 beyond. Returns the value, *d the derivative.
inline double smoothed_l1(double x, double mu, double* d) {
  if (x <= 0.0) {
    *d = 0.0;
    return 0.0;
  }
  if (x < mu) {
    const double r = x / mu;
    *d = r * r * (3.0 - 2.0 * r);
    return x * r * r * (1.0 - 0.5 * r);
  }
  *d = 1.0;
  return x - 0.5 * mu;
}

// The unconstrained NLP: x = [xi_1 .. xi_{M-1}, tau_1 .. tau_M].
class PlanningCost {
 public:
  PlanningCost(const PlanProblem& problem, const PlannerConfig& cfg, std::vector<CorridorMap> maps)
      : cfg_(cfg), maps_(std::move(maps)) {
    num_pieces_ = static_cast<int>(maps_.size()) + 1;
    minco::BoundaryPvaj head = minco::BoundaryPvaj::Zero(), tail = minco::BoundaryPvaj::Zero();
    head.col(0) = problem.start_ned_m;
    head.col(1) = problem.start_velocity_mps;
    head.col(2) = problem.start_acceleration_mps2;
    head.col(3) = problem.start_jerk_mps3;
    tail.col(0) = problem.end_ned_m;
    mc_.setup(head, tail, num_pieces_);
    int off = 0;
    for (const auto& m : maps_) {
      offsets_.push_back(off);
      off += m.dim();
    }
    num_xi_ = off;
    q_.resize(3, num_pieces_ - 1);
    t_.resize(num_pieces_);
    grad_c_.setZero(8 * num_pieces_, 3);
    grad_t_.setZero(num_pieces_);
    const double keep = 1.0 - cfg.constraint_margin;
    v_bound_.assign(static_cast<size_t>(num_pieces_), cfg.v_max_mps * keep);
    for (size_t i = 0; i < problem.piece_speed_max_mps.size() && i < v_bound_.size(); ++i)
      v_bound_[i] = problem.piece_speed_max_mps[i] * keep;
    a_hi_ = cfg.a_max_mps2 * keep;
    a_lo_ = cfg.a_min_mps2 * keep;
    omega_bound_ = cfg.omega_max_radps * keep;
  }

  int size() const { return num_xi_ + num_pieces_; }

  Eigen::VectorXd initial_point(const PlanProblem& problem,
                                const std::vector<double>& durations) const {
    Eigen::VectorXd x(size());
    for (int i = 0; i < num_pieces_ - 1; ++i) {
      x.segment(offsets_[static_cast<size_t>(i)], maps_[static_cast<size_t>(i)].dim()) =
          maps_[static_cast<size_t>(i)].inverse(problem.waypoints_ned_m[static_cast<size_t>(i)]);
    }
    for (int i = 0; i < num_pieces_; ++i) {
      x(num_xi_ + i) = minco::tau_from_duration(durations[static_cast<size_t>(i)]);
    }
    return x;
  }

  // Decodes x into the spline (mc_). False on non-finite values or a singular system.
  bool decode(const Eigen::VectorXd& x) {
    if (!x.allFinite()) return false;
    for (int i = 0; i < num_pieces_ - 1; ++i) {
      const auto& m = maps_[static_cast<size_t>(i)];
      const Eigen::VectorXd xi = x.segment(offsets_[static_cast<size_t>(i)], m.dim());
      if (!(xi.norm() > 1e-12)) return false;
      q_.col(i) = m.forward(xi);
    }
    for (int i = 0; i < num_pieces_; ++i) t_(i) = minco::duration_from_tau(x(num_xi_ + i));
    return mc_.generate(q_, t_);
  }

  const minco::MincoS4& spline() const { return mc_; }

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    grad.setZero(size());
    if (!decode(x)) return std::numeric_limits<double>::infinity();
    grad_c_.setZero();
    grad_t_.setZero();
    double cost = mc_.energy();
    mc_.add_energy_partial_gradient(&grad_c_, &grad_t_);
    cost += cfg_.time_weight * t_.sum();
    grad_t_.array() += cfg_.time_weight;
    cost += sampled_penalties();
    Eigen::Matrix3Xd grad_q;
    Eigen::VectorXd grad_t;
    mc_.propagate_gradient(grad_c_, grad_t_, &grad_q, &grad_t);
    for (int i = 0; i < num_pieces_ - 1; ++i) {
      const auto& m = maps_[static_cast<size_t>(i)];
      const int off = offsets_[static_cast<size_t>(i)];
      const Eigen::VectorXd xi = x.segment(off, m.dim());
      grad.segment(off, m.dim()) = m.backward(xi, grad_q.col(i));
      // Keep |xi| near 1: the map is scale-invariant, so this only fixes the free radius.
      const double excess = xi.squaredNorm() - 1.0;
      cost += cfg_.corridor_norm_weight * excess * excess;
      grad.segment(off, m.dim()) += 4.0 * cfg_.corridor_norm_weight * excess * xi;
    }
    for (int i = 0; i < num_pieces_; ++i) {
      grad(num_xi_ + i) = grad_t(i) * minco::d_duration_d_tau(x(num_xi_ + i));
    }
    if (!std::isfinite(cost) || !grad.allFinite()) {
      grad.setZero();
      return std::numeric_limits<double>::infinity();
    }
    return cost;
  }

 private:
  // Penalty of one sample and its gradient w.r.t. the ground-frame (v, a, j).
  double sample_penalty(double v_bound, const Eigen::Vector3d& v, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& j, Eigen::Vector3d* gv, Eigen::Vector3d* ga,
                        Eigen::Vector3d* gj) const {
    const double mu = cfg_.penalty_smoothing;
    gv->setZero();
    ga->setZero();
    gj->setZero();
    double pen = 0.0, d = 0.0;
    // The speed bound is on the ground speed |v| (V_max is the cruise speed the user sets over
    // the ground), not on the air speed.
    const double vv = v.squaredNorm() / (v_bound * v_bound) - 1.0;
    pen += cfg_.weight_speed * smoothed_l1(vv, mu, &d);
    *gv += cfg_.weight_speed * d * 2.0 * v / (v_bound * v_bound);

    // a_t and Omega_B are air-frame quantities: the flatness map takes the air velocity
    // v - w with the ground acceleration and jerk (the wind is constant, so d(v - w)/dt = a).
    // d(v - w)/dv = I, so the Jacobian's v columns are the gradient w.r.t. v unchanged.
    // Zero wind: v - 0 == v exactly, the still-air results bit for bit.
    const Eigen::Vector3d v_air = v - cfg_.wind_ned_mps;
    const auto st = flatness::forward<double>(v_air, a, j, cfg_.flatness);
    const double at = st.tangential_acc_mps2;
    const double g_hi = at / a_hi_ - 1.0, g_lo = -at / a_lo_ - 1.0;
    Eigen::Matrix<double, 6, 1> d_out = Eigen::Matrix<double, 6, 1>::Zero();
    bool active = false;
    if (g_hi > 0.0) {
      pen += cfg_.weight_tangential_acc * smoothed_l1(g_hi, mu, &d);
      d_out(0) += cfg_.weight_tangential_acc * d / a_hi_;
      active = true;
    }
    if (g_lo > 0.0) {
      pen += cfg_.weight_tangential_acc * smoothed_l1(g_lo, mu, &d);
      d_out(0) -= cfg_.weight_tangential_acc * d / a_lo_;
      active = true;
    }
    for (int i = 0; i < 3; ++i) {
      const double w = st.omega_b_radps(i), b2 = omega_bound_(i) * omega_bound_(i);
      const double g = w * w / b2 - 1.0;
      if (g > 0.0) {
        pen += cfg_.weight_omega * smoothed_l1(g, mu, &d);
        d_out(2 + i) += cfg_.weight_omega * d * 2.0 * w / b2;
        active = true;
      }
    }
    if (active) {
      const auto jac = flatness::forward_with_jacobian(v_air, a, j, cfg_.flatness);
      const Eigen::Matrix<double, 9, 1> g = jac.d_out_d_vaj.transpose() * d_out;
      *gv += g.segment<3>(0);
      *ga += g.segment<3>(3);
      *gj += g.segment<3>(6);
    }
    return pen;
  }

  // Trapezoidal quadrature of the penalties over every piece; fills grad_c_, grad_t_.
  double sampled_penalties() {
    const int k_max = cfg_.samples_per_piece;
    double total = 0.0;
    for (int i = 0; i < num_pieces_; ++i) {
      const trajectory::PieceCoeffs c = mc_.coefficients().middleRows<8>(8 * i);
      const double ti = t_(i), dt = ti / k_max;
      Eigen::Matrix<double, 8, 3> grad_block = Eigen::Matrix<double, 8, 3>::Zero();
      double grad_time = 0.0;
      for (int k = 0; k <= k_max; ++k) {
        const double w = (k == 0 || k == k_max) ? 0.5 : 1.0;
        const double frac = static_cast<double>(k) / k_max;
        const double s = frac * ti;
        // Basis rows of d^n/ds^n (1, s, .., s^7) for n = 1..4.
        Eigen::Matrix<double, 8, 4> basis = Eigen::Matrix<double, 8, 4>::Zero();
        double pw[8];
        pw[0] = 1.0;
        for (int n = 1; n < 8; ++n) pw[n] = pw[n - 1] * s;
        for (int n = 1; n < 8; ++n) {
          basis(n, 0) = n * pw[n - 1];
          if (n >= 2) basis(n, 1) = n * (n - 1) * pw[n - 2];
          if (n >= 3) basis(n, 2) = n * (n - 1) * (n - 2) * pw[n - 3];
          if (n >= 4) basis(n, 3) = n * (n - 1) * (n - 2) * (n - 3) * pw[n - 4];
        }
        const Eigen::Matrix<double, 3, 4> deriv = c.transpose() * basis;  // v, a, j, snap
        Eigen::Vector3d gv, ga, gj;
        const double pen = sample_penalty(v_bound_[static_cast<size_t>(i)], deriv.col(0),
                                          deriv.col(1), deriv.col(2), &gv, &ga, &gj);
        if (pen == 0.0 && gv.isZero() && ga.isZero() && gj.isZero()) continue;
        total += w * dt * pen;
        grad_block += w * dt *
                      (basis.col(0) * gv.transpose() + basis.col(1) * ga.transpose() +
                       basis.col(2) * gj.transpose());
        grad_time +=
            w * pen / k_max +
            w * dt * frac * (gv.dot(deriv.col(1)) + ga.dot(deriv.col(2)) + gj.dot(deriv.col(3)));
      }
      grad_c_.middleRows<8>(8 * i) += grad_block;
      grad_t_(i) += grad_time;
    }
    return total;
  }

  const PlannerConfig& cfg_;
  std::vector<CorridorMap> maps_;
  std::vector<int> offsets_;
  int num_pieces_ = 0, num_xi_ = 0;
  minco::MincoS4 mc_;
  Eigen::Matrix3Xd q_;
  Eigen::VectorXd t_;
  Eigen::MatrixX3d grad_c_;
  Eigen::VectorXd grad_t_;
  std::vector<double> v_bound_;  // per piece
  double a_hi_ = 0.0, a_lo_ = 0.0;
  Eigen::Vector3d omega_bound_ = Eigen::Vector3d::Zero();
};

}  // namespace apflight::planner::detail
