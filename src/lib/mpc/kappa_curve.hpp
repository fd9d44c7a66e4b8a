// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// kappa of the c_z model as a function of the angle of attack, on a uniform grid: the slope of
// the c_z(alpha) curve learnt in flight, taken at the predicted alpha of each stage of the
// horizon instead of one value at the current alpha.
//
// Why: in one 1 s horizon alpha may travel 20-40 deg (a backward transition, a pitch
// correction at 16 m/s) across the stall break, where the slope changes by an order of magnitude
// (lyu_global: -0.26 1/(m rad) at 0 deg, ~0 on its plateau above 18 deg). A single slope is
// then wrong for most of the horizon: at the plateau's -0.03 the model promises almost no force
// change for a large pitch-down and the vehicle overshoots into negative alpha; at the
// pre-stall slope it promises lift that the stalled wing never gives.
//
// Flight-path safe: fixed-size storage, no heap, no exceptions; any non-finite or invalid entry
// falls back to the caller's kappa.
#include <array>

namespace apflight::mpc {

struct KappaCurve {
  static constexpr int kMaxPoints = 96;
  double alpha_min_rad = 0.0;  // lower edge of point 0's interval
  double step_rad = 0.0;       // grid spacing; point i sits at alpha_min + (i + 0.5) step
  int num_points = 0;          // 0: no curve
  std::array<double, kMaxPoints> kappa_per_m_rad{};
  std::array<bool, kMaxPoints> valid{};
};

// Linear interpolation between the two grid points around alpha_rad where both are valid, the
// valid one where only one is, `fallback` where neither is (or alpha is outside the grid).
double kappa_at(const KappaCurve& c, double alpha_rad, double fallback);

// Gives every invalid point of the grid the kappa of the nearest valid point (the lower one on a
// tie): beyond the alphas flown so far the slope is extrapolated from the nearest learnt one.
// A curve with no valid point is left as it is.
void extend_to_nearest(KappaCurve* c);

}  // namespace apflight::mpc
