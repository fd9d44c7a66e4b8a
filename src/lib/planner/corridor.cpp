// SPDX-License-Identifier: BSD-3-Clause
#include "planner/corridor.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace apflight::planner {

HPolytope box_polytope(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  HPolytope p;
  p.a.setZero(6, 3);
  p.b.resize(6);
  for (int d = 0; d < 3; ++d) {
    p.a(2 * d, d) = 1.0;
    p.b(2 * d) = hi(d);
    p.a(2 * d + 1, d) = -1.0;
    p.b(2 * d + 1) = -lo(d);
  }
  return p;
}

HPolytope intersect(const HPolytope& p1, const HPolytope& p2) {
  HPolytope p;
  p.a.resize(p1.a.rows() + p2.a.rows(), 3);
  p.a << p1.a, p2.a;
  p.b.resize(p1.b.size() + p2.b.size());
  p.b << p1.b, p2.b;
  return p;
}

bool contains(const HPolytope& p, const Eigen::Vector3d& x, double tol_m) {
  for (Eigen::Index i = 0; i < p.a.rows(); ++i) {
    const double n = p.a.row(i).norm();
    if (!(n > 0.0)) return false;
    if ((p.a.row(i).dot(x) - p.b(i)) / n > tol_m) return false;
  }
  return true;
}

Eigen::Matrix3Xd enumerate_vertices(const HPolytope& p) {
  const Eigen::Index m = p.a.rows();
  std::vector<Eigen::Vector3d> verts;
  double scale = 1.0;
  for (Eigen::Index i = 0; i < m; ++i)
    scale = std::max(scale, std::abs(p.b(i)) / p.a.row(i).norm());
  const double tol = 1e-9 * scale;
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = i + 1; j < m; ++j) {
      for (Eigen::Index k = j + 1; k < m; ++k) {
        Eigen::Matrix3d a;
        a << p.a.row(i).normalized(), p.a.row(j).normalized(), p.a.row(k).normalized();
        if (std::abs(a.determinant()) < 1e-9) continue;
        const Eigen::Vector3d rhs(p.b(i) / p.a.row(i).norm(), p.b(j) / p.a.row(j).norm(),
                                  p.b(k) / p.a.row(k).norm());
        const Eigen::Vector3d x = a.partialPivLu().solve(rhs);
        if (!x.allFinite() || !contains(p, x, tol)) continue;
        const bool dup = std::any_of(verts.begin(), verts.end(), [&](const Eigen::Vector3d& v) {
          return (v - x).norm() < 1e3 * tol;
        });
        if (!dup) verts.push_back(x);
      }
    }
  }
  if (verts.size() < 4) return {};  // no 3-D interior
  Eigen::Matrix3Xd out(3, static_cast<Eigen::Index>(verts.size()));
  for (size_t i = 0; i < verts.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = verts[i];
  return out;
}

Eigen::Vector3d CorridorMap::forward(const Eigen::VectorXd& xi) const {
  const Eigen::VectorXd u = xi / xi.norm();
  return vertices_ * u.cwiseAbs2();
}

Eigen::VectorXd CorridorMap::backward(const Eigen::VectorXd& xi,
                                      const Eigen::Vector3d& grad_q) const {
  const double r = xi.norm();
  const Eigen::VectorXd u = xi / r;
  const Eigen::VectorXd grad_u = 2.0 * u.cwiseProduct(vertices_.transpose() * grad_q);
  // Through the normalisation u = xi / |xi|: (I - u u^T) / |xi|.
  return (grad_u - u * u.dot(grad_u)) / r;
}

namespace {
// Euclidean projection onto {w >= floor, sum w = 1} (sort-based).
Eigen::VectorXd project_simplex(const Eigen::VectorXd& y, double floor) {
  const Eigen::Index n = y.size();
  const double budget = 1.0 - floor * static_cast<double>(n);
  Eigen::VectorXd z = y.array() - floor;
  std::vector<double> s(z.data(), z.data() + n);
  std::sort(s.begin(), s.end(), std::greater<>());
  double cum = 0.0, theta = 0.0;
  for (Eigen::Index k = 0; k < n; ++k) {
    cum += s[static_cast<size_t>(k)];
    const double t = (cum - budget) / static_cast<double>(k + 1);
    if (s[static_cast<size_t>(k)] - t > 0.0) theta = t;
  }
  return (z.array() - theta).max(0.0) + floor;
}
}  // namespace

Eigen::VectorXd CorridorMap::inverse(const Eigen::Vector3d& q) const {
  const Eigen::Index n = vertices_.cols();
  const double floor = 1e-3 / static_cast<double>(n);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(n, 1.0 / static_cast<double>(n));
  // Centred coordinates (sum w = 1 makes this equivalent) keep the problem well conditioned.
  const Eigen::Vector3d centre = vertices_.rowwise().mean();
  const Eigen::Matrix3Xd v = vertices_.colwise() - centre;
  const Eigen::Vector3d target = q - centre;
  const Eigen::MatrixXd gram = v.transpose() * v;
  const double lipschitz = std::max(1e-12, gram.operatorNorm());
  for (int it = 0; it < 2000; ++it) {
    const Eigen::VectorXd grad = v.transpose() * (v * w - target);
    const Eigen::VectorXd next = project_simplex(w - grad / lipschitz, floor);
    const double step = (next - w).norm();
    w = next;
    if (step < 1e-13) break;
  }
  return w.cwiseSqrt();  // unit norm since sum w = 1
}

Eigen::Vector3d polyline_point_at(const std::vector<Eigen::Vector3d>& pts,
                                  const std::vector<double>& arc, double s) {
  if (pts.size() < 2) return pts.front();
  const size_t idx = static_cast<size_t>(std::lower_bound(arc.begin(), arc.end(), s) - arc.begin());
  const size_t i1 = std::clamp<size_t>(idx, 1, pts.size() - 1);
  const double seg = arc[i1] - arc[i1 - 1];
  const double f = seg > 0.0 ? std::clamp((s - arc[i1 - 1]) / seg, 0.0, 1.0) : 0.0;
  return pts[i1 - 1] + f * (pts[i1] - pts[i1 - 1]);
}

}  // namespace apflight::planner
