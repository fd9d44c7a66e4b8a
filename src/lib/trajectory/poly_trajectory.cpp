// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/poly_trajectory.hpp"

#include <algorithm>

namespace apflight::trajectory {

const char* to_string(TrajectoryError e) {
  switch (e) {
    case TrajectoryError::kNone: return "ok";
    case TrajectoryError::kNoPieces: return "trajectory has no pieces";
    case TrajectoryError::kTooManyPieces: return "trajectory has more than 64 pieces";
    case TrajectoryError::kNonFiniteDuration: return "piece duration is not finite";
    case TrajectoryError::kNonPositiveDuration: return "piece duration is not positive";
    case TrajectoryError::kDurationTooLong: return "piece duration exceeds the 3600 s limit";
    case TrajectoryError::kNonFiniteCoefficient: return "piece coefficient is not finite";
    case TrajectoryError::kValueTooLarge:
      return "piece position or a derivative exceeds 1e6 within its duration";
  }
  return "unknown trajectory error";
}

TrajectoryError check_piece(double duration_s, const PieceCoeffs& coeffs) {
  if (!std::isfinite(duration_s)) return TrajectoryError::kNonFiniteDuration;
  if (duration_s <= 0.0) return TrajectoryError::kNonPositiveDuration;
  if (duration_s > kMaxPieceDuration_s) return TrajectoryError::kDurationTooLong;
  if (!coeffs.allFinite()) return TrajectoryError::kNonFiniteCoefficient;
  for (int order = 0; order <= 4; ++order) {
    Eigen::Array3d bound = Eigen::Array3d::Zero();
    for (int k = kNumCoeffs - 1; k >= order; --k) {  // Horner on |c_k| k!/(k-order)!
      double factor = 1.0;
      for (int m = 0; m < order; ++m) factor *= static_cast<double>(k - m);
      bound = bound * duration_s + factor * coeffs.row(k).transpose().array().abs();
    }
    if (!(bound.maxCoeff() < kMaxPieceValue)) return TrajectoryError::kValueTooLarge;
  }
  return TrajectoryError::kNone;
}

Eigen::Vector3d evaluate_piece(const PieceCoeffs& coeffs, double s, int order) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (order < 0 || order >= kNumCoeffs) return out;
  // Horner on the differentiated polynomial: coefficient of s^(k-order) is c_k k!/(k-order)!.
  for (int k = kNumCoeffs - 1; k >= order; --k) {
    double factor = 1.0;
    for (int m = 0; m < order; ++m) factor *= static_cast<double>(k - m);
    out = out * s + factor * coeffs.row(k).transpose();
  }
  return out;
}

bool PolyTrajectory::push_back(double duration_s, const PieceCoeffs& coeffs) {
  if (num_pieces_ >= kMaxPieces) return false;
  if (check_piece(duration_s, coeffs) != TrajectoryError::kNone) return false;
  const auto n = static_cast<size_t>(num_pieces_);
  pieces_[n].duration_s = duration_s;
  pieces_[n].coeffs = coeffs;
  start_s_[n + 1] = start_s_[n] + duration_s;
  ++num_pieces_;
  return true;
}

PieceLocation PolyTrajectory::locate(double t_s) const {
  PieceLocation loc;
  if (num_pieces_ == 0) return loc;
  const double total = total_duration_s();
  double t = std::isnan(t_s) ? 0.0 : std::clamp(t_s, 0.0, total);
  // First piece whose end is > t (upper_bound over the end times start_s_[1..n]).
  const auto* begin = start_s_.data() + 1;
  const auto* end = start_s_.data() + num_pieces_ + 1;
  int idx = static_cast<int>(std::upper_bound(begin, end, t) - begin);
  idx = std::min(idx, num_pieces_ - 1);
  loc.index = idx;
  loc.local_time_s = std::clamp(t - start_s_[static_cast<size_t>(idx)], 0.0,
                                pieces_[static_cast<size_t>(idx)].duration_s);
  return loc;
}

Eigen::Vector3d PolyTrajectory::derivative(double t_s, int order) const {
  if (num_pieces_ == 0) return Eigen::Vector3d::Zero();
  const PieceLocation loc = locate(t_s);
  return evaluate_piece(pieces_[static_cast<size_t>(loc.index)].coeffs, loc.local_time_s, order);
}

TrajectorySample PolyTrajectory::sample(double t_s) const {
  TrajectorySample out;
  if (num_pieces_ == 0) return out;
  const PieceLocation loc = locate(t_s);
  const PieceCoeffs& c = pieces_[static_cast<size_t>(loc.index)].coeffs;
  const double s = loc.local_time_s;
  out.position_m = evaluate_piece(c, s, 0);
  out.velocity_mps = evaluate_piece(c, s, 1);
  out.acceleration_mps2 = evaluate_piece(c, s, 2);
  out.jerk_mps3 = evaluate_piece(c, s, 3);
  out.snap_mps4 = evaluate_piece(c, s, 4);
  return out;
}

TrajectoryError PolyTrajectory::validate() const {
  if (num_pieces_ <= 0) return TrajectoryError::kNoPieces;
  if (num_pieces_ > kMaxPieces) return TrajectoryError::kTooManyPieces;
  for (int i = 0; i < num_pieces_; ++i) {
    const Piece& p = pieces_[static_cast<size_t>(i)];
    const TrajectoryError e = check_piece(p.duration_s, p.coeffs);
    if (e != TrajectoryError::kNone) return e;
  }
  return TrajectoryError::kNone;
}

}  // namespace apflight::trajectory
