// SPDX-License-Identifier: BSD-3-Clause
#include "airframe_family/family.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "constants/constants.hpp"

namespace apflight::airframe_family {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// SplitMix64 (Steele, Lea, Flood 2014): the same stream on every platform and library, unlike
// the standard distributions.
class Stream {
 public:
  Stream(uint64_t seed, int index)
      : state_(seed * 0x9E3779B97F4A7C15ull +
               static_cast<uint64_t>(index) * 0xD1B54A32D192ED03ull) {}
  double uniform(const Range& r) { return r.lo + (r.hi - r.lo) * unit(); }
  double log_uniform(const Range& r) {
    return std::exp(std::log(r.lo) + (std::log(r.hi) - std::log(r.lo)) * unit());
  }

 private:
  double unit() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }
  uint64_t state_;
};

WingParams draw_wing(Stream& s, const FamilyRanges& r, double* section_slope) {
  WingParams w;
  w.aspect_ratio = s.log_uniform(r.aspect_ratio);
  *section_slope = s.uniform(r.section_lift_slope_per_rad);
  w.lift_slope_per_rad = helmbold_lift_slope(w.aspect_ratio, *section_slope);
  w.zero_lift_angle_rad = s.uniform(r.zero_lift_angle_deg) * kDegToRad;
  w.stall_angle_rad = s.uniform(r.stall_angle_deg) * kDegToRad;
  w.stall_sharpness_per_rad = s.uniform(r.stall_sharpness_per_rad);
  w.zero_lift_drag = s.uniform(r.zero_lift_drag);
  w.oswald_efficiency = s.uniform(r.oswald_efficiency);
  w.flat_plate_normal = flat_plate_normal_coefficient(w.aspect_ratio);
  return w;
}

// Mass and inertia. The reference inertia splits into the mass's second moments along each body
// axis, I_xx = m (s_y^2 + s_z^2), I_yy = m (s_x^2 + s_z^2), I_zz = m (s_x^2 + s_y^2); each is
// scaled with the size along its axis (x_B: the chord S / b, y_B: the span b, z_B: sqrt(S)), so
// every drawn inertia is a rigid body's.
void draw_mass_and_wing_size(Stream& s, const FamilyRanges& r, double aspect_ratio,
                             aero::VehicleDescription* v) {
  v->mass_kg = s.uniform(r.mass_kg);
  v->wing_area_m2 = v->mass_kg * kGravity_mps2 / s.uniform(r.wing_loading_n_per_m2);
  v->wing_span_m = std::sqrt(aspect_ratio * v->wing_area_m2);
  const auto& i0 = kReferenceInertiaKgm2;
  const double two_m0 = 2.0 * kReferenceMassKg;
  const double chord = v->wing_area_m2 / v->wing_span_m;
  const double chord0 = kReferenceAreaM2 / kReferenceSpanM;
  const double sx2 = (i0[1] + i0[2] - i0[0]) / two_m0 * std::pow(chord / chord0, 2);
  const double sy2 =
      (i0[0] + i0[2] - i0[1]) / two_m0 * std::pow(v->wing_span_m / kReferenceSpanM, 2);
  const double sz2 = (i0[0] + i0[1] - i0[2]) / two_m0 * (v->wing_area_m2 / kReferenceAreaM2);
  v->inertia_kgm2 = {v->mass_kg * (sy2 + sz2), v->mass_kg * (sx2 + sz2), v->mass_kg * (sx2 + sy2)};
}

// Motors sized for the weight. A larger propeller responds more slowly: tau scaled with the
// square root of the thrust from the reference's 0.076 s at 12 N (an assumed scaling: for
// geometrically similar propellers at the same tip speed tau grows with the diameter, and the
// thrust with its square).
void draw_motors(Stream& s, const FamilyRanges& r, aero::VehicleDescription* v) {
  v->motor_max_thrust_n = s.uniform(r.thrust_to_weight) * v->mass_kg * kGravity_mps2 / 4.0;
  v->motor_quadratic_k = s.uniform(r.motor_quadratic_k);
  v->motor_torque_coefficient_m = s.uniform(r.motor_torque_coefficient_m);
  v->motor_time_constant_s =
      kReferenceMotorTauS * std::sqrt(v->motor_max_thrust_n / kReferenceMotorThrustN);
  v->motor_arm_y_m = std::min(s.uniform(r.motor_arm_y_m), 0.45 * v->wing_span_m);
  v->motor_arm_z_m = s.uniform(r.motor_arm_z_m);
}

// Roll damping from strip theory, -a_L / 8 scaled by the reference's 0.45 / 0.53 (the
// antisymmetric loading sees a lower slope); yaw damping from the wing's drag at C_L = 0.8 plus
// the fins, -(C_D0 + C_L^2 / (pi e A)) / 4 - 0.008 (sitl/airframes/README.md, "Rate damping").
void set_damping(const WingParams& w, aero::VehicleDescription* v) {
  v->roll_damping_per_rad = -w.lift_slope_per_rad / 8.0 * (0.45 / 0.53);
  v->yaw_damping_per_rad =
      -(w.zero_lift_drag + 0.64 / (std::numbers::pi * w.oswald_efficiency * w.aspect_ratio)) / 4.0 -
      0.008;
}

}  // namespace

DrawnAirframe draw_airframe(uint64_t seed, int index, const FamilyRanges& r) {
  Stream s(seed, index);
  DrawnAirframe d;
  d.seed = seed;
  d.index = index;
  d.wing = draw_wing(s, r, &d.section_lift_slope_per_rad);
  d.pitch_moment_fraction = s.uniform(r.pitch_moment_fraction);
  draw_mass_and_wing_size(s, r, d.wing.aspect_ratio, &d.vehicle);
  draw_motors(s, r, &d.vehicle);
  set_damping(d.wing, &d.vehicle);
  d.sideslip.air_density_kg_per_m3 = kAirDensityKgPerM3;
  d.sideslip.reference_area_m2 = d.vehicle.wing_area_m2;
  d.sideslip.reference_span_m = d.vehicle.wing_span_m;
  d.sideslip.side_force_slope_per_rad = s.uniform(r.side_force_slope_per_rad);
  d.sideslip.side_force_broadside = s.uniform(r.side_force_broadside);
  d.sideslip.yaw_moment_slope_per_rad = s.uniform(r.yaw_moment_slope_per_rad);
  d.sideslip.yaw_moment_broadside = s.uniform(r.yaw_moment_broadside);
  d.sideslip.roll_centre_shift = s.uniform(r.roll_centre_shift);
  return d;
}

}  // namespace apflight::airframe_family
