// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Piecewise 7th-order 3-D polynomial trajectory (the MINCO s = 4 output), fixed capacity.
//
// Piece i covers global time [t_i, t_i + duration_i]; inside it p(t) = sum_k c_k s^k with
// s = t - t_i the local time and c_k = row k of the piece's 8x3 coefficient matrix.
// Storage is std::array, so evaluating or copying never allocates: safe for the flight loops.
#include <Eigen/Core>
#include <array>
#include <cmath>

namespace apflight::trajectory {

inline constexpr int kMaxPieces = 64;
inline constexpr int kNumCoeffs = 8;  // 7th order
// Upper bound on a single piece's duration; longer pieces are treated as corrupt input.
inline constexpr double kMaxPieceDuration_s = 3600.0;
// Bound on the position and its first four derivatives anywhere in a piece (SI units). Finite
// coefficients alone do not keep samples finite (1e300 s^7 overflows); the bound also keeps
// squares and products in the MPC and planner far from overflow.
inline constexpr double kMaxPieceValue = 1e6;

using PieceCoeffs = Eigen::Matrix<double, kNumCoeffs, 3>;

struct Piece {
  double duration_s = 0.0;
  PieceCoeffs coeffs = PieceCoeffs::Zero();  // row k: coefficient of s^k (m / s^k)
};

// Position and its first four time derivatives at one instant (NED, SI units).
struct TrajectorySample {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();
  Eigen::Vector3d snap_mps4 = Eigen::Vector3d::Zero();
};

// Where a global time falls: piece index and local time inside that piece.
struct PieceLocation {
  int index = 0;
  double local_time_s = 0.0;
};

enum class TrajectoryError {
  kNone,
  kNoPieces,
  kTooManyPieces,
  kNonFiniteDuration,
  kNonPositiveDuration,
  kDurationTooLong,
  kNonFiniteCoefficient,
  kValueTooLarge,
};
const char* to_string(TrajectoryError e);

// Why a piece is invalid (kNone if it is valid): duration not finite or not in
// (0, kMaxPieceDuration_s], a coefficient not finite, or the position or a derivative up to
// snap reaching kMaxPieceValue within the piece (checked with the bound sum_k |c_k| k!/(k-d)!
// T^(k-d), so every sample stays finite).
TrajectoryError check_piece(double duration_s, const PieceCoeffs& coeffs);

class PolyTrajectory {
 public:
  // Removes all pieces.
  void clear() { num_pieces_ = 0; }

  // Appends a piece. Returns false (and leaves the trajectory unchanged) when full or when the
  // piece is invalid (non-finite values, duration not in (0, kMaxPieceDuration_s]).
  bool push_back(double duration_s, const PieceCoeffs& coeffs);

  int num_pieces() const { return num_pieces_; }
  bool empty() const { return num_pieces_ == 0; }
  const Piece& piece(int i) const { return pieces_[static_cast<size_t>(i)]; }
  // Global start time of piece i (0 for the first piece).
  double piece_start_s(int i) const { return start_s_[static_cast<size_t>(i)]; }
  double total_duration_s() const {
    return num_pieces_ == 0 ? 0.0 : start_s_[static_cast<size_t>(num_pieces_)];
  }

  // Piece containing t, t clamped to [0, total]; NaN maps to t = 0. A joint belongs to the
  // later piece except at the very end, which belongs to the last one.
  PieceLocation locate(double t_s) const;

  // d^order p / dt^order at t (order 0..7), t clamped as in locate(). Zero for an empty
  // trajectory.
  Eigen::Vector3d derivative(double t_s, int order) const;
  Eigen::Vector3d position(double t_s) const { return derivative(t_s, 0); }
  Eigen::Vector3d velocity(double t_s) const { return derivative(t_s, 1); }
  Eigen::Vector3d acceleration(double t_s) const { return derivative(t_s, 2); }
  Eigen::Vector3d jerk(double t_s) const { return derivative(t_s, 3); }
  Eigen::Vector3d snap(double t_s) const { return derivative(t_s, 4); }
  // All of position..snap at once (one piece lookup).
  TrajectorySample sample(double t_s) const;

  // Checks every invariant (also those push_back enforces, so a trajectory whose storage was
  // corrupted is caught).
  TrajectoryError validate() const;
  bool is_valid() const { return validate() == TrajectoryError::kNone; }

 private:
  std::array<Piece, kMaxPieces> pieces_{};
  std::array<double, kMaxPieces + 1> start_s_{};  // start_s_[n] = total duration
  int num_pieces_ = 0;
};

// d^order/ds^order of sum_k c_k s^k at local time s (order 0..7); Horner evaluation.
Eigen::Vector3d evaluate_piece(const PieceCoeffs& coeffs, double s, int order);

}  // namespace apflight::trajectory
