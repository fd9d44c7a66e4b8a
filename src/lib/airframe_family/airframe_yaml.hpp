// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A drawn airframe written in the ma_bspline format (sitl/airframes/README.md, "Your own
// airframe"), so it can be flown with apflight-sitl --airframe-file: the wing's C_x, C_z and the
// pitching moment as clamped cubic B-splines, plus the vehicle and sideslip sections and, for
// reference, the drawn parameters under `generated` (ignored by the loader).
#include <functional>
#include <string>
#include <vector>

#include "airframe_family/family.hpp"

namespace apflight::airframe_family {

// Knots over [-pi, pi] (clamped, cubic): 0.5 deg apart within 8 deg beyond the stall on either
// side of the zero-lift angle, where the coefficients bend sharply, 3 deg elsewhere.
std::vector<double> spline_knots(const WingParams& wing);

// Coefficients of the clamped cubic B-spline on `knots` approximating f: f at the Greville
// abscissae (Schoenberg's variation-diminishing approximation, exact for straight lines, error
// O(h^2); it adds no wiggles a stall break could excite).
std::vector<double> spline_coefficients(const std::vector<double>& knots,
                                        const std::function<double(double)>& f);

// The file. reference_moment_per_v2(alpha) is the moment M_By / V^2 (N s^2 / m^2 times m) the
// pitch_moment_fraction scales (lyu_global's at beta = 0).
std::string airframe_yaml(const DrawnAirframe& drawn,
                          const std::function<double(double)>& reference_moment_per_v2);

}  // namespace apflight::airframe_family
