// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/window.hpp"

#include <algorithm>

namespace apflight::trajectory {

PieceCoeffs shift_piece(const PieceCoeffs& coeffs, double s0_s) {
  // c'_k = sum_{m >= k} c_m binom(m, k) s0^(m - k)
  PieceCoeffs out = PieceCoeffs::Zero();
  for (int k = 0; k < kNumCoeffs; ++k) {
    double binom = 1.0;  // binom(m, k) for m = k
    double power = 1.0;  // s0^(m - k)
    for (int m = k; m < kNumCoeffs; ++m) {
      out.row(k) += binom * power * coeffs.row(m);
      binom = binom * (m + 1) / (m + 1 - k);
      power *= s0_s;
    }
  }
  return out;
}

bool append_window(const PolyTrajectory& src, double t0_s, double t1_s, PolyTrajectory* out) {
  if (src.empty() || !(t0_s >= 0.0) || !(t1_s > t0_s) || t1_s > src.total_duration_s() + 1e-12)
    return false;
  PolyTrajectory result = *out;
  const int first = src.locate(t0_s).index;
  for (int i = first; i < src.num_pieces(); ++i) {
    const double piece_start = src.piece_start_s(i);
    const double lo = std::max(t0_s, piece_start);
    const double hi = std::min(t1_s, piece_start + src.piece(i).duration_s);
    if (lo >= t1_s) break;
    if (hi - lo < kMinWindowPiece_s) continue;
    if (!result.push_back(hi - lo, shift_piece(src.piece(i).coeffs, lo - piece_start)))
      return false;
  }
  if (result.num_pieces() == out->num_pieces()) return false;
  *out = result;
  return true;
}

bool append_all(const PolyTrajectory& src, PolyTrajectory* out) {
  if (out->num_pieces() + src.num_pieces() > kMaxPieces) return false;
  PolyTrajectory result = *out;
  for (int i = 0; i < src.num_pieces(); ++i) {
    if (!result.push_back(src.piece(i).duration_s, src.piece(i).coeffs)) return false;
  }
  *out = result;
  return true;
}

}  // namespace apflight::trajectory
