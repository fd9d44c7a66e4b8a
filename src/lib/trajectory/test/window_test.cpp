// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/window.hpp"

#include <gtest/gtest.h>

using apflight::trajectory::append_all;
using apflight::trajectory::append_window;
using apflight::trajectory::PieceCoeffs;
using apflight::trajectory::PolyTrajectory;
using apflight::trajectory::shift_piece;

namespace {
PolyTrajectory three_pieces() {
  PolyTrajectory t;
  for (int i = 0; i < 3; ++i) {
    std::srand(static_cast<unsigned>(i + 7));
    const PieceCoeffs c = PieceCoeffs::Random();
    EXPECT_TRUE(t.push_back(1.0 + 0.25 * i, c));
  }
  return t;
}
}  // namespace

TEST(TrajectoryWindow, ShiftedPieceIsTheSamePolynomial) {
  std::srand(3);
  const PieceCoeffs c = PieceCoeffs::Random();
  const PieceCoeffs shifted = shift_piece(c, 0.7);
  for (double s : {0.0, 0.1, 0.45}) {
    for (int order = 0; order <= 4; ++order) {
      EXPECT_LT((apflight::trajectory::evaluate_piece(shifted, s, order) -
                 apflight::trajectory::evaluate_piece(c, s + 0.7, order))
                    .norm(),
                1e-12 * (1 + order * order * 10));
    }
  }
}

TEST(TrajectoryWindow, WindowAcrossJointsReproducesTheSource) {
  const PolyTrajectory src = three_pieces();
  PolyTrajectory w;
  ASSERT_TRUE(append_window(src, 0.6, 2.9, &w));
  EXPECT_EQ(w.num_pieces(), 3);
  EXPECT_NEAR(w.total_duration_s(), 2.3, 1e-12);
  // Off the joints: the random pieces do not join, so a joint's value depends on the side.
  for (double t = 0.013; t <= 2.3; t += 0.05) {
    const auto a = w.sample(t);
    const auto b = src.sample(t + 0.6);
    EXPECT_LT((a.position_m - b.position_m).norm(), 1e-11) << t;
    EXPECT_LT((a.velocity_mps - b.velocity_mps).norm(), 1e-10) << t;
    EXPECT_LT((a.acceleration_mps2 - b.acceleration_mps2).norm(), 1e-9) << t;
  }
}

TEST(TrajectoryWindow, AppendsAfterExistingPiecesAndRejectsBadWindows) {
  const PolyTrajectory src = three_pieces();
  PolyTrajectory out;
  ASSERT_TRUE(append_window(src, 0.0, 1.0, &out));  // exactly the first piece
  EXPECT_EQ(out.num_pieces(), 1);
  ASSERT_TRUE(append_all(src, &out));
  EXPECT_EQ(out.num_pieces(), 4);
  EXPECT_LT((out.position(1.5) - src.position(0.5)).norm(), 1e-12);
  EXPECT_FALSE(append_window(src, 1.0, 1.0, &out));   // empty
  EXPECT_FALSE(append_window(src, -0.1, 1.0, &out));  // before the start
  EXPECT_FALSE(append_window(src, 0.5, 99.0, &out));  // past the end
  EXPECT_EQ(out.num_pieces(), 4);
  PolyTrajectory full;
  for (int i = 0; i < apflight::trajectory::kMaxPieces; ++i)
    full.push_back(0.1, PieceCoeffs::Zero());
  EXPECT_FALSE(append_all(src, &full));
  EXPECT_FALSE(append_window(src, 0.0, 2.0, &full));
}
