// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Local 3-parameter chart of the unit quaternions, used by the MPC to linearise on the manifold.
//
// A perturbed attitude is q = qbar (x) Exp(dtheta): dtheta is a rotation vector in the body frame
// (right perturbation), so Exp/Log are the quaternion forms of the SO(3) exponential and logarithm.
// Quaternions are Hamilton, (w, x, y, z) when stored in a vector, body -> world.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace apflight::mpc {

// Skew-symmetric matrix: skew(a) * b = a x b.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return m;
}

// Quaternion with rotation vector theta (angle |theta| about theta/|theta|).
inline Eigen::Quaterniond quat_exp(const Eigen::Vector3d& theta) {
  const double angle = theta.norm();
  if (angle < 1e-8) {
    // second-order series; normalised so the result is a unit quaternion to machine precision
    Eigen::Quaterniond q(1.0 - angle * angle / 8.0, 0.5 * theta.x(), 0.5 * theta.y(),
                         0.5 * theta.z());
    q.normalize();
    return q;
  }
  const double s = std::sin(0.5 * angle) / angle;
  return Eigen::Quaterniond(std::cos(0.5 * angle), s * theta.x(), s * theta.y(), s * theta.z());
}

// Rotation vector of q (any non-zero scale: the result is scale invariant), angle in [0, pi].
inline Eigen::Vector3d quat_log(const Eigen::Quaterniond& q) {
  Eigen::Vector3d v = q.vec();
  double w = q.w();
  if (w < 0.0) {  // q and -q are the same rotation: take the short way
    v = -v;
    w = -w;
  }
  const double vn = v.norm();
  if (vn < 1e-12 * std::abs(w)) return 2.0 * v / w;
  return 2.0 * std::atan2(vn, w) / vn * v;
}

// Inverse right Jacobian of SO(3): Log(Exp(b) Exp(e)) = b + Jr^{-1}(b) e + O(|e|^2).
inline Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& b) {
  const double t = b.norm();
  const Eigen::Matrix3d k = skew(b);
  // coefficient 1/t^2 - (1 + cos t) / (2 t sin t), with its series near 0 (1/12 + t^2/720)
  const double c = (t < 1e-4) ? 1.0 / 12.0 + t * t / 720.0
                              : 1.0 / (t * t) - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  return Eigen::Matrix3d::Identity() + 0.5 * k + c * k * k;
}

// Xi(q) = the last three columns of the left-multiplication matrix L(q), q (x) p = L(q) p.
// dq/dtheta of q (x) Exp(theta) at theta = 0 is 0.5 Xi(q); and for unit q,
// Log(q^* (x) (q + dq)) = 2 Xi(q)^T dq + O(|dq|^2).
inline Eigen::Matrix<double, 4, 3> quat_xi(const Eigen::Quaterniond& q) {
  Eigen::Matrix<double, 4, 3> m;
  m << -q.x(), -q.y(), -q.z(),  //
      q.w(), -q.z(), q.y(),     //
      q.z(), q.w(), -q.x(),     //
      -q.y(), q.x(), q.w();
  return m;
}

inline Eigen::Vector4d quat_to_vec(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}
inline Eigen::Quaterniond vec_to_quat(const Eigen::Ref<const Eigen::Vector4d>& v) {
  return Eigen::Quaterniond(v(0), v(1), v(2), v(3));
}

}  // namespace apflight::mpc
