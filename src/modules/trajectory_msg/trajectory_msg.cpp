// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory_msg/trajectory_msg.hpp"

#include <cmath>

namespace apflight::trajectory_msg {

namespace {
constexpr int kMsgPieces = 64;
constexpr int kCoeffs = 8;
static_assert(sizeof(msg::Trajectory::coefficients) / sizeof(double) == kMsgPieces * kCoeffs * 3);
}  // namespace

bool to_message(const trajectory::PolyTrajectory& t, uint32_t trajectory_id, uint64_t timestamp_us,
                msg::Trajectory* m) {
  *m = msg::Trajectory{};
  if (t.empty() || t.num_pieces() > kMsgPieces) return false;
  m->timestamp = timestamp_us;
  m->trajectory_id = trajectory_id;
  m->piece_count = static_cast<uint16_t>(t.num_pieces());
  for (int i = 0; i < t.num_pieces(); ++i) {
    m->duration_s[i] = t.piece(i).duration_s;
    for (int k = 0; k < kCoeffs; ++k) {
      for (int a = 0; a < 3; ++a)
        m->coefficients[(i * kCoeffs + k) * 3 + a] = t.piece(i).coeffs(k, a);
    }
  }
  const Eigen::Vector3d p0 = t.position(0.0);
  for (int a = 0; a < 3; ++a) m->start_position_m[a] = p0[a];
  return true;
}

trajectory::TrajectoryError from_message(const msg::Trajectory& m, trajectory::PolyTrajectory* t) {
  t->clear();
  if (m.piece_count == 0) return trajectory::TrajectoryError::kNoPieces;
  if (m.piece_count > kMsgPieces) return trajectory::TrajectoryError::kTooManyPieces;
  for (int i = 0; i < m.piece_count; ++i) {
    trajectory::PieceCoeffs c;
    for (int k = 0; k < kCoeffs; ++k) {
      for (int a = 0; a < 3; ++a) c(k, a) = m.coefficients[(i * kCoeffs + k) * 3 + a];
    }
    if (!t->push_back(m.duration_s[i], c)) {
      t->clear();
      return trajectory::check_piece(m.duration_s[i], c);
    }
  }
  const trajectory::TrajectoryError e = t->validate();
  if (e != trajectory::TrajectoryError::kNone) t->clear();
  return e;
}

}  // namespace apflight::trajectory_msg
