// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/poly_trajectory.hpp"

#include <gtest/gtest.h>

#include <limits>

using apflight::trajectory::evaluate_piece;
using apflight::trajectory::kMaxPieces;
using apflight::trajectory::PieceCoeffs;
using apflight::trajectory::PolyTrajectory;
using apflight::trajectory::TrajectoryError;

namespace {
PieceCoeffs random_coeffs(int seed) {
  std::srand(static_cast<unsigned>(seed));
  return PieceCoeffs::Random();
}
// Independent reference: naive power sum of the analytically differentiated monomials.
double naive(const PieceCoeffs& c, double s, int order, int axis) {
  double sum = 0.0;
  for (int k = order; k < 8; ++k) {
    double f = 1.0;
    for (int m = 0; m < order; ++m) f *= k - m;
    sum += c(k, axis) * f * std::pow(s, k - order);
  }
  return sum;
}
}  // namespace

TEST(PolyTrajectory, EvaluatePieceMatchesPowerSum) {
  const PieceCoeffs c = random_coeffs(3);
  for (int order = 0; order <= 7; ++order) {
    for (double s : {0.0, 0.3, 1.7}) {
      const Eigen::Vector3d v = evaluate_piece(c, s, order);
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(v(a), naive(c, s, order, a), 1e-9);
    }
  }
  EXPECT_TRUE(evaluate_piece(c, 1.0, 8).isZero());
}

TEST(PolyTrajectory, DerivativesMatchFiniteDifferences) {
  PolyTrajectory t;
  ASSERT_TRUE(t.push_back(1.3, random_coeffs(5)));
  const double h = 1e-5;
  for (int order = 0; order < 4; ++order) {
    const double x = 0.7;
    const Eigen::Vector3d fd = (t.derivative(x + h, order) - t.derivative(x - h, order)) / (2 * h);
    EXPECT_TRUE(fd.isApprox(t.derivative(x, order + 1), 1e-6)) << "order " << order;
  }
}

TEST(PolyTrajectory, LocateAndClamp) {
  PolyTrajectory t;
  ASSERT_TRUE(t.push_back(1.0, random_coeffs(1)));
  ASSERT_TRUE(t.push_back(2.0, random_coeffs(2)));
  ASSERT_TRUE(t.push_back(0.5, random_coeffs(3)));
  EXPECT_DOUBLE_EQ(t.total_duration_s(), 3.5);
  EXPECT_DOUBLE_EQ(t.piece_start_s(2), 3.0);
  EXPECT_EQ(t.locate(0.5).index, 0);
  EXPECT_EQ(t.locate(1.0).index, 1);  // a joint belongs to the later piece
  EXPECT_NEAR(t.locate(1.0).local_time_s, 0.0, 1e-15);
  EXPECT_EQ(t.locate(2.9).index, 1);
  EXPECT_NEAR(t.locate(2.9).local_time_s, 1.9, 1e-12);
  EXPECT_EQ(t.locate(3.5).index, 2);
  EXPECT_DOUBLE_EQ(t.locate(3.5).local_time_s, 0.5);
  EXPECT_EQ(t.locate(100.0).index, 2);
  EXPECT_EQ(t.locate(-4.0).index, 0);
  EXPECT_EQ(t.locate(std::numeric_limits<double>::quiet_NaN()).index, 0);
  // Clamping: beyond the end the end state is held.
  EXPECT_TRUE(t.position(50.0).isApprox(evaluate_piece(t.piece(2).coeffs, 0.5, 0)));
  EXPECT_TRUE(t.position(-1.0).isApprox(t.piece(0).coeffs.row(0).transpose()));
  EXPECT_TRUE(t.position(std::numeric_limits<double>::quiet_NaN()).allFinite());
  // Sample agrees with the single-derivative accessors.
  const auto s = t.sample(2.2);
  EXPECT_TRUE(s.velocity_mps.isApprox(t.velocity(2.2)));
  EXPECT_TRUE(s.snap_mps4.isApprox(t.snap(2.2)));
  EXPECT_TRUE(t.is_valid());
}

TEST(PolyTrajectory, RejectsBadPieces) {
  PolyTrajectory t;
  EXPECT_EQ(t.validate(), TrajectoryError::kNoPieces);
  EXPECT_TRUE(t.position(1.0).isZero());
  const PieceCoeffs c = random_coeffs(4);
  EXPECT_FALSE(t.push_back(0.0, c));
  EXPECT_FALSE(t.push_back(-1.0, c));
  EXPECT_FALSE(t.push_back(std::numeric_limits<double>::infinity(), c));
  EXPECT_FALSE(t.push_back(std::numeric_limits<double>::quiet_NaN(), c));
  EXPECT_FALSE(t.push_back(1e5, c));
  PieceCoeffs bad = c;
  bad(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(t.push_back(1.0, bad));
  EXPECT_EQ(t.num_pieces(), 0);
  for (int i = 0; i < kMaxPieces; ++i) ASSERT_TRUE(t.push_back(0.1, c));
  EXPECT_FALSE(t.push_back(0.1, c));
  EXPECT_EQ(t.num_pieces(), kMaxPieces);
  EXPECT_NEAR(t.total_duration_s(), 6.4, 1e-12);
  t.clear();
  EXPECT_TRUE(t.empty());
}

// Found by fuzzing (trajectory_json): finite coefficients whose samples overflow to infinity
// (1e300 s^7 over an hour) were accepted and would have fed inf references to the MPC.
TEST(PolyTrajectory, RejectsPiecesWhoseValuesOverflow) {
  PieceCoeffs c = PieceCoeffs::Zero();
  c(7, 0) = 1e300;
  EXPECT_EQ(apflight::trajectory::check_piece(3600.0, c), TrajectoryError::kValueTooLarge);
  PolyTrajectory t;
  EXPECT_FALSE(t.push_back(3600.0, c));
  // the bound covers every derivative up to snap: a tiny position with a huge snap term
  c.setZero();
  c(4, 2) = 1e5;  // snap 24 * 1e5 = 2.4e6 > 1e6 at once
  EXPECT_EQ(apflight::trajectory::check_piece(0.1, c), TrajectoryError::kValueTooLarge);
  // and stops where it should: 1e5 m/s for 9 s reaches 9e5 m (accepted), 11 s 1.1e6 m (not)
  c.setZero();
  c(1, 1) = 1e5;
  EXPECT_EQ(apflight::trajectory::check_piece(9.0, c), TrajectoryError::kNone);
  EXPECT_EQ(apflight::trajectory::check_piece(11.0, c), TrajectoryError::kValueTooLarge);
  // a planned-looking piece passes and samples finite
  EXPECT_EQ(apflight::trajectory::check_piece(1.5, random_coeffs(4)), TrajectoryError::kNone);
}
