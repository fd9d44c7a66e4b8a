// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Waypoint corridors: convex polytopes in H-representation {x : A x <= b} and GCOPTER's smooth
// surjection from an unconstrained vector xi onto a polytope through its vertices:
//   u = xi / |xi|,  q = V (u o u)      (u o u lies on the probability simplex)
// which reaches every point of conv(V) and is smooth wherever xi != 0. Set-up code (allocates).
#include <Eigen/Core>
#include <string>
#include <vector>

namespace apflight::planner {

struct HPolytope {
  Eigen::MatrixX3d a;  // one outward normal per row (any scale)
  Eigen::VectorXd b;   // offsets: a.row(i) x <= b(i)
};

// Axis-aligned box [lo, hi] as an H-polytope.
HPolytope box_polytope(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
// Stacks the half-spaces of both (the intersection).
HPolytope intersect(const HPolytope& p1, const HPolytope& p2);
// True if every half-space holds with slack >= -tol_m (normals normalised).
bool contains(const HPolytope& p, const Eigen::Vector3d& x, double tol_m = 1e-9);

// Vertices (3 x n) of a bounded 3-D polytope by intersecting every triple of planes; empty on
// failure (unbounded, empty or degenerate).
Eigen::Matrix3Xd enumerate_vertices(const HPolytope& p);

// The surjection q = V (u o u) for one corridor.
class CorridorMap {
 public:
  // vertices: 3 x n, n >= 1.
  explicit CorridorMap(Eigen::Matrix3Xd vertices) : vertices_(std::move(vertices)) {}
  int dim() const { return static_cast<int>(vertices_.cols()); }
  const Eigen::Matrix3Xd& vertices() const { return vertices_; }

  Eigen::Vector3d forward(const Eigen::VectorXd& xi) const;
  // Gradient w.r.t. xi of a cost whose gradient w.r.t. q is grad_q.
  Eigen::VectorXd backward(const Eigen::VectorXd& xi, const Eigen::Vector3d& grad_q) const;
  // A unit xi whose image is (close to) q: convex weights by projected gradient, floored so
  // that no weight is exactly zero (a zero weight has zero gradient and would stay stuck).
  Eigen::VectorXd inverse(const Eigen::Vector3d& q) const;

 private:
  Eigen::Matrix3Xd vertices_;
};

// The point at arc length s of the polyline pts, whose cumulative arc lengths are arc (arc[0] = 0,
// one per point); clamped to the polyline's ends.
Eigen::Vector3d polyline_point_at(const std::vector<Eigen::Vector3d>& pts,
                                  const std::vector<double>& arc, double s);

}  // namespace apflight::planner
