// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Physical constants shared by the flight code, the simulator and their tests.

namespace apflight {

// Standard gravity (CGPM 1901, exact), the magnitude used by every model of the stack: the
// planner's flatness maps, the MPC and estimator models, the rate loop's hover thrust and the
// simulated plant.
inline constexpr double kGravity_mps2 = 9.80665;

}  // namespace apflight
