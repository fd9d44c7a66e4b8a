// SPDX-License-Identifier: BSD-3-Clause
#include "airframe_family/airframe_yaml.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "constants/constants.hpp"

namespace apflight::airframe_family {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string list(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += (i % 6 == 0) ? ",\n  " : ", ";
    out += number(values[i]);
  }
  return out + "]";
}

std::string entry(const char* key, double value) {
  return std::string("  ") + key + ": " + number(value) + "\n";
}

std::string vehicle_section(const aero::VehicleDescription& v) {
  return "vehicle:\n" + entry("mass_kg", v.mass_kg) + "  inertia_kgm2: [" +
         number(v.inertia_kgm2[0]) + ", " + number(v.inertia_kgm2[1]) + ", " +
         number(v.inertia_kgm2[2]) + "]\n" + entry("motor_arm_y_m", v.motor_arm_y_m) +
         entry("motor_arm_z_m", v.motor_arm_z_m) +
         entry("motor_torque_coefficient_m", v.motor_torque_coefficient_m) +
         entry("motor_max_thrust_n", v.motor_max_thrust_n) +
         entry("motor_quadratic_k", v.motor_quadratic_k) +
         entry("motor_time_constant_s", v.motor_time_constant_s) +
         entry("wing_area_m2", v.wing_area_m2) + entry("wing_span_m", v.wing_span_m) +
         entry("roll_damping_per_rad", v.roll_damping_per_rad) +
         entry("yaw_damping_per_rad", v.yaw_damping_per_rad);
}

std::string sideslip_section(const aero::SideslipParams& p) {
  return "sideslip:\n" + entry("side_force_slope_per_rad", p.side_force_slope_per_rad) +
         entry("side_force_broadside", p.side_force_broadside) +
         entry("yaw_moment_slope_per_rad", p.yaw_moment_slope_per_rad) +
         entry("yaw_moment_broadside", p.yaw_moment_broadside) +
         entry("roll_centre_shift", p.roll_centre_shift);
}

std::string generated_section(const DrawnAirframe& d) {
  const WingParams& w = d.wing;
  return "generated:\n  family: apflight-airframe generate\n" + entry("seed", double(d.seed)) +
         entry("index", d.index) + entry("aspect_ratio", w.aspect_ratio) +
         entry("section_lift_slope_per_rad", d.section_lift_slope_per_rad) +
         entry("lift_slope_per_rad", w.lift_slope_per_rad) +
         entry("zero_lift_angle_deg", w.zero_lift_angle_rad / kDegToRad) +
         entry("stall_angle_deg", w.stall_angle_rad / kDegToRad) +
         entry("stall_sharpness_per_rad", w.stall_sharpness_per_rad) +
         entry("zero_lift_drag", w.zero_lift_drag) +
         entry("oswald_efficiency", w.oswald_efficiency) +
         entry("flat_plate_normal", w.flat_plate_normal) +
         entry("pitch_moment_fraction", d.pitch_moment_fraction) +
         entry("thrust_to_weight",
               aero::thrust_to_weight(d.vehicle.mass_kg, d.vehicle.motor_max_thrust_n,
                                      kGravity_mps2)) +
         entry("wing_loading_n_per_m2", d.vehicle.mass_kg * kGravity_mps2 / d.vehicle.wing_area_m2);
}

}  // namespace

std::vector<double> spline_knots(const WingParams& w) {
  const double fine_half_width = w.stall_angle_rad + 8.0 * kDegToRad;
  const double fine_lo = w.zero_lift_angle_rad - fine_half_width;
  const double fine_hi = w.zero_lift_angle_rad + fine_half_width;
  const double fine_step = 0.5 * kDegToRad;
  const double coarse_step = 3.0 * kDegToRad;
  std::vector<double> knots(4, -kPi);
  const auto fill = [&](double from, double to, double step) {
    const int n = static_cast<int>(std::ceil((to - from) / step));
    for (int i = 1; i < n; ++i) knots.push_back(from + (to - from) * i / n);
  };
  fill(-kPi, fine_lo, coarse_step);
  knots.push_back(fine_lo);
  fill(fine_lo, fine_hi, fine_step);
  knots.push_back(fine_hi);
  fill(fine_hi, kPi, coarse_step);
  knots.insert(knots.end(), 4, kPi);
  return knots;
}

std::vector<double> spline_coefficients(const std::vector<double>& knots,
                                        const std::function<double(double)>& f) {
  std::vector<double> coefs(knots.size() - 4);
  for (std::size_t i = 0; i < coefs.size(); ++i) {
    coefs[i] = f((knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3.0);
  }
  return coefs;
}

std::string airframe_yaml(const DrawnAirframe& d,
                          const std::function<double(double)>& reference_moment_per_v2) {
  const double scale_factor = 0.5 * kAirDensityKgPerM3 * d.vehicle.wing_area_m2;
  const std::vector<double> knots = spline_knots(d.wing);
  const auto cx = spline_coefficients(knots, [&](double a) { return body_cx(d.wing, a); });
  const auto cz = spline_coefficients(knots, [&](double a) { return body_cz(d.wing, a); });
  // Cm in metres: the moment over scale_factor V^2.
  const auto cm = spline_coefficients(knots, [&](double a) {
    return d.pitch_moment_fraction * reference_moment_per_v2(a) / scale_factor;
  });
  char title[160];
  std::snprintf(title, sizeof title,
                "# Tail-sitter %d of seed %llu of the apflight airframe family "
                "(sitl/airframes/README.md).\n",
                d.index, static_cast<unsigned long long>(d.seed));
  return std::string(title) +
         "# ma_bspline format: F_B = scale_factor V^2 cos(beta) [Cx, 0, Cz](alpha),\n"
         "# M_B = scale_factor V^2 cos(beta) [0, Cm, 0](alpha); scale_factor = rho S / 2.\n" +
         generated_section(d) + "scale_factor: " + number(scale_factor) + "\n" +
         "cx_knots: " + list(knots) + "\ncx_coefs: " + list(cx) + "\ncz_knots: " + list(knots) +
         "\ncz_coefs: " + list(cz) + "\ncm_knots: " + list(knots) + "\ncm_coefs: " + list(cm) +
         "\n" + vehicle_section(d.vehicle) + sideslip_section(d.sideslip);
}

}  // namespace apflight::airframe_family
