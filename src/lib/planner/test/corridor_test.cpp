// SPDX-License-Identifier: BSD-3-Clause
#include "planner/corridor.hpp"

#include <gtest/gtest.h>

using apflight::planner::box_polytope;
using apflight::planner::contains;
using apflight::planner::CorridorMap;
using apflight::planner::enumerate_vertices;
using apflight::planner::HPolytope;
using apflight::planner::intersect;

namespace {
HPolytope tetrahedron() {  // x, y, z >= 0, x + y + z <= 1
  HPolytope p;
  p.a.resize(4, 3);
  p.a << -1, 0, 0, 0, -1, 0, 0, 0, -1, 1, 1, 1;
  p.b = Eigen::Vector4d(0, 0, 0, 1);
  return p;
}
bool has_vertex(const Eigen::Matrix3Xd& v, const Eigen::Vector3d& x) {
  for (Eigen::Index i = 0; i < v.cols(); ++i) {
    if ((v.col(i) - x).norm() < 1e-9) return true;
  }
  return false;
}
}  // namespace

TEST(Corridor, VertexEnumeration) {
  const Eigen::Matrix3Xd t = enumerate_vertices(tetrahedron());
  ASSERT_EQ(t.cols(), 4);
  EXPECT_TRUE(has_vertex(t, {0, 0, 0}));
  EXPECT_TRUE(has_vertex(t, {1, 0, 0}));
  EXPECT_TRUE(has_vertex(t, {0, 0, 1}));
  const Eigen::Matrix3Xd b = enumerate_vertices(box_polytope({-1, 2, 3}, {1, 4, 3.5}));
  ASSERT_EQ(b.cols(), 8);
  EXPECT_TRUE(has_vertex(b, {1, 2, 3.5}));
  // Box cut by the plane x + y <= 4.5 (through the top edge region): corner (1, 4) removed,
  // replaced by two new vertices per z level.
  HPolytope cut;
  cut.a = Eigen::RowVector3d(1, 1, 0);
  cut.b = Eigen::VectorXd::Constant(1, 4.5);
  const Eigen::Matrix3Xd c =
      enumerate_vertices(intersect(box_polytope({-1, 2, 3}, {1, 4, 3.5}), cut));
  EXPECT_EQ(c.cols(), 10);
  EXPECT_TRUE(has_vertex(c, {0.5, 4, 3}));
  EXPECT_TRUE(has_vertex(c, {1, 3.5, 3.5}));
  EXPECT_FALSE(has_vertex(c, {1, 4, 3}));
  // Empty and unbounded sets give no vertices.
  EXPECT_EQ(enumerate_vertices(box_polytope({0, 0, 0}, {-1, 1, 1})).cols(), 0);
  HPolytope half;
  half.a = Eigen::RowVector3d(0, 0, 1);
  half.b = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(enumerate_vertices(half).cols(), 0);
}

TEST(Corridor, SurjectionStaysInsideAndInverts) {
  const HPolytope p = tetrahedron();
  const CorridorMap map(enumerate_vertices(p));
  std::srand(2);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd xi = Eigen::VectorXd::Random(map.dim()) * 5.0;
    EXPECT_TRUE(contains(p, map.forward(xi), 1e-12));
  }
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.6, 0.1, 0.05),
                                   Eigen::Vector3d(0.25, 0.25, 0.25)}) {
    const Eigen::VectorXd xi = map.inverse(q);
    EXPECT_NEAR(xi.norm(), 1.0, 1e-9);
    EXPECT_LT((map.forward(xi) - q).norm(), 2e-3) << q.transpose();
    EXPECT_GT(xi.minCoeff(), 0.0);  // no stuck zero weight
  }
}

TEST(Corridor, BackwardMatchesFiniteDifferences) {
  const CorridorMap map(enumerate_vertices(box_polytope({-1, 0, 2}, {3, 1, 2.5})));
  std::srand(9);
  const Eigen::VectorXd xi = Eigen::VectorXd::Random(map.dim()) * 0.8;
  const Eigen::Vector3d w(0.3, -1.2, 2.0);  // cost = w . q
  const Eigen::VectorXd g = map.backward(xi, w);
  const double h = 1e-6;
  for (int i = 0; i < map.dim(); ++i) {
    Eigen::VectorXd xp = xi, xm = xi;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (w.dot(map.forward(xp)) - w.dot(map.forward(xm))) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-6);
  }
}
