// SPDX-License-Identifier: BSD-3-Clause
#include "airframe_family/wing_coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace apflight::airframe_family {

namespace {
// exp of a clamped argument: the sigmoid is flat to 1e-22 beyond it and never overflows.
double bounded_exp(double x) {
  return std::exp(std::clamp(x, -50.0, 50.0));
}
}  // namespace

double stall_blend(const WingParams& w, double alpha_rad) {
  const double a = alpha_rad - w.zero_lift_angle_rad;
  const double m = w.stall_sharpness_per_rad;
  const double e_pos = bounded_exp(-m * (a - w.stall_angle_rad));
  const double e_neg = bounded_exp(m * (a + w.stall_angle_rad));
  return (1.0 + e_pos + e_neg) / ((1.0 + e_pos) * (1.0 + e_neg));
}

double lift_coefficient(const WingParams& w, double alpha_rad) {
  const double sigma = stall_blend(w, alpha_rad);
  const double attached = w.lift_slope_per_rad * (alpha_rad - w.zero_lift_angle_rad);
  const double plate = w.flat_plate_normal * std::sin(alpha_rad) * std::cos(alpha_rad);
  return (1.0 - sigma) * attached + sigma * plate;
}

double drag_coefficient(const WingParams& w, double alpha_rad) {
  const double sigma = stall_blend(w, alpha_rad);
  const double cl_attached = w.lift_slope_per_rad * (alpha_rad - w.zero_lift_angle_rad);
  const double induced =
      cl_attached * cl_attached / (std::numbers::pi * w.oswald_efficiency * w.aspect_ratio);
  const double s = std::sin(alpha_rad);
  return w.zero_lift_drag + (1.0 - sigma) * induced + sigma * w.flat_plate_normal * s * s;
}

double body_cx(const WingParams& w, double alpha_rad) {
  return lift_coefficient(w, alpha_rad) * std::sin(alpha_rad) -
         drag_coefficient(w, alpha_rad) * std::cos(alpha_rad);
}

double body_cz(const WingParams& w, double alpha_rad) {
  return -lift_coefficient(w, alpha_rad) * std::cos(alpha_rad) -
         drag_coefficient(w, alpha_rad) * std::sin(alpha_rad);
}

double helmbold_lift_slope(double aspect_ratio, double section_slope_per_rad) {
  const double k = section_slope_per_rad / std::numbers::pi;
  return section_slope_per_rad * aspect_ratio /
         (std::sqrt(aspect_ratio * aspect_ratio + k * k) + k);
}

double flat_plate_normal_coefficient(double aspect_ratio) {
  return 1.17 + 0.81 * aspect_ratio / (aspect_ratio + 20.0);
}

}  // namespace apflight::airframe_family
