// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Cutting and joining piecewise-polynomial trajectories: the part of a trajectory over a time
// window as a trajectory of its own, and appending one trajectory after another. A replan in
// flight keeps the active reference up to the hand-over time and appends the new plan.
// Set-up code (runs on the planner's thread, not in the flight loops).
#include "trajectory/poly_trajectory.hpp"

namespace apflight::trajectory {

// The coefficients of the same polynomial in local time s' = s - s0_s (Taylor shift).
PieceCoeffs shift_piece(const PieceCoeffs& coeffs, double s0_s);

// Appends src over [t0_s, t1_s] (0 <= t0_s < t1_s <= src's total) to out: src(t0_s) lands at
// out's current end. Parts of pieces shorter than kMinWindowPiece_s are left out (the
// neighbouring piece, C^6 across the joint for MINCO, covers that time). False, out
// unchanged, if the window is empty or outside src, or out has no room.
inline constexpr double kMinWindowPiece_s = 1e-6;
bool append_window(const PolyTrajectory& src, double t0_s, double t1_s, PolyTrajectory* out);

// Appends all pieces of src to out; false, out unchanged, if they do not fit.
bool append_all(const PolyTrajectory& src, PolyTrajectory* out);

}  // namespace apflight::trajectory
