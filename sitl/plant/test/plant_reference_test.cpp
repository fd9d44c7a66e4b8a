// SPDX-License-Identifier: BSD-3-Clause
// CVODE plant against an independent fixed-step RK4 reference of the same physics, written here
// in rotation-matrix form from the paper's equations (Section II and eq. thrust-model) with the
// motor positions as vectors: any sign or frame error in the plant shows as a large mismatch.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "plant/plant.hpp"
#include "test_aero_models.hpp"

namespace apflight::sitl {
namespace {

struct RefState {
  Eigen::Vector3d p, v, w;
  Eigen::Matrix3d R;
  Eigen::Vector4d f;
  RefState operator+(const RefState& o) const {
    return {p + o.p, v + o.v, w + o.w, R + o.R, f + o.f};
  }
  RefState operator*(double s) const { return {p * s, v * s, w * s, R * s, f * s}; }
};

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

struct Reference {
  PlantParams p;
  const aero::AeroModel* aero;
  Eigen::Vector4d target;
  // The plant's wind semantics: a linear ramp from wind_from to wind_to over ramp_s from t0.
  Eigen::Vector3d wind_from, wind_to;
  double t0 = 0.0, ramp_s = 1.0;

  Eigen::Vector3d wind(double t) const {
    return wind_from + (wind_to - wind_from) * std::clamp((t - t0) / ramp_s, 0.0, 1.0);
  }

  RefState derivative(const RefState& s, double t) const {
    const double dy = p.geometry.arm_y_m, dz = p.geometry.arm_z_m,
                 cm = p.geometry.torque_coefficient_m;
    const Eigen::Vector3d r[4] = {{0, dy, dz}, {0, dy, -dz}, {0, -dy, dz}, {0, -dy, -dz}};
    const double spin[4] = {-1.0, 1.0, 1.0, -1.0};  // rotor spin about +x_B; drag torque opposes it
    const Eigen::Vector3d v_air = s.R.transpose() * (s.v - wind(t));
    const aero::AeroWrench a = aero->wrench(v_air);
    Eigen::Vector3d force = a.force_b_n;
    Eigen::Vector3d moment = a.moment_b_nm;
    // Rate damping, textbook form: q S b C (omega b / 2V).
    const AeroRateDamping& dmp = p.aero_rate_damping;
    const double speed = v_air.norm();
    const double qsb = 0.5 * dmp.air_density_kg_per_m3 * speed * speed * dmp.reference_area_m2 *
                       dmp.reference_span_m;
    if (speed > 0.0) {
      const double per_rate = qsb * dmp.reference_span_m / (2.0 * speed);
      moment += per_rate * Eigen::Vector3d(dmp.roll_damping_per_rad * s.w.x(), 0.0,
                                           dmp.yaw_damping_per_rad * s.w.z());
    }
    Eigen::Vector3d h_rotor = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d thrust(s.f(i), 0, 0);
      force += thrust;
      moment += r[i].cross(thrust) - spin[i] * cm * thrust;
      h_rotor.x() +=
          spin[i] * p.rotor_gyro.rotor_inertia_kgm2 *
          std::sqrt(std::max(s.f(i), 0.0) / p.rotor_gyro.thrust_coefficient_n_per_radps2);
    }
    if (p.rotor_gyro.enabled) moment -= s.w.cross(h_rotor);
    const Eigen::Matrix3d& J = p.inertia_kgm2;
    RefState d;
    d.p = s.v;
    d.v = Eigen::Vector3d(0, 0, p.gravity_mps2) + s.R * force / p.mass_kg;
    d.R = s.R * skew(s.w);
    d.w = J.inverse() * (moment - s.w.cross(J * s.w));
    d.f = (target - s.f) / p.motor_time_constant_s;
    return d;
  }

  void rk4(RefState& s, double t, double h) const {
    const RefState k1 = derivative(s, t);
    const RefState k2 = derivative(s + k1 * (0.5 * h), t + 0.5 * h);
    const RefState k3 = derivative(s + k2 * (0.5 * h), t + 0.5 * h);
    const RefState k4 = derivative(s + k3 * h, t + h);
    s = s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
  }
};

struct Case {
  bool rotor_gyro;
  int plant_steps_per_input;  // 5: 2 kHz physics, 1: 400 Hz physics (one step per command)
  double relative_tolerance;
  double bound_scale;  // error bounds: scale * (1e-4 m, 1e-4 m/s, 2e-5 rad, 1e-4 rad/s)
};

class PlantVsRk4 : public ::testing::TestWithParam<Case> {};

TEST_P(PlantVsRk4, ManoeuvreWithVaryingInputs) {
  PlantParams p;
  p.rotor_gyro.enabled = GetParam().rotor_gyro;
  p.integrator.relative_tolerance = GetParam().relative_tolerance;
  p.integrator.absolute_tolerance = 0.01 * GetParam().relative_tolerance;
  // The reference evaluates the aero model as it is; PhiTestAero is continuous on the span axis,
  // so the plant's blend there (continuous_aero.hpp) is off for this comparison.
  p.aero_span_cone_half_angle_rad = 0.0;
  test::PhiTestAero aero;
  Plant plant(p, &aero);

  PlantState s0;
  s0.position_ned_m = Eigen::Vector3d(10.0, -5.0, -100.0);
  s0.velocity_ned_mps = Eigen::Vector3d(6.0, 1.0, -0.5);
  s0.attitude_b_to_ned =
      upright_attitude(0.3) * Eigen::Quaterniond(Eigen::AngleAxisd(-0.6, Eigen::Vector3d::UnitY()));
  s0.body_rate_radps = Eigen::Vector3d(0.2, -0.4, 0.1);
  s0.motor_thrust_n = {5.0, 5.2, 4.8, 5.1};
  ASSERT_TRUE(plant.reset(s0));
  const Eigen::Vector3d wind(2.0, -3.0, 0.5);
  plant.set_wind_ned(wind);

  Reference ref{p, &aero, Eigen::Vector4d::Zero(), wind, wind};
  RefState r{s0.position_ned_m, s0.velocity_ned_mps, s0.body_rate_radps,
             s0.attitude_b_to_ned.toRotationMatrix(),
             Eigen::Vector4d(s0.motor_thrust_n[0], s0.motor_thrust_n[1], s0.motor_thrust_n[2],
                             s0.motor_thrust_n[3])};

  const double input_period = 0.0025;  // 400 Hz commands
  const int plant_steps_per_input = GetParam().plant_steps_per_input;
  const int rk4_steps_per_input = 100;  // 25 us
  const double phase[4] = {0.0, 1.3, 2.1, 4.0};
  for (int k = 0; k < 1200; ++k) {  // 3 s
    const double t = k * input_period;
    std::array<double, 4> u{};
    for (int i = 0; i < 4; ++i) {
      u[i] = 0.42 + 0.08 * std::sin(2.0 * M_PI * 1.1 * t + phase[i]) +
             0.03 * std::sin(2.0 * M_PI * 7.0 * t + 2 * phase[i]);
      ref.target(i) = p.motor_curve.thrust_from_throttle(u[i]);
    }
    plant.set_motor_throttle(u);
    // Smoothly varying wind (turbulence-like, updated with every command) and a 3 m/s gust step.
    const Eigen::Vector3d w = wind +
                              Eigen::Vector3d(1.5 * std::sin(2.0 * M_PI * 0.5 * t), 0.0, 0.0) +
                              (t >= 1.5 ? Eigen::Vector3d(0.0, 3.0, 0.0) : Eigen::Vector3d::Zero());
    ASSERT_TRUE(plant.set_wind_ned(w));
    ref.wind_from =
        (w - ref.wind_to).norm() > p.integrator.wind_step_restart_threshold_mps ? w : ref.wind_to;
    ref.wind_to = w;
    ref.t0 = t;
    ref.ramp_s = input_period / plant_steps_per_input;
    for (int j = 0; j < plant_steps_per_input; ++j)
      ASSERT_TRUE(plant.step(input_period / plant_steps_per_input)) << plant.error();
    const double h = input_period / rk4_steps_per_input;
    for (int j = 0; j < rk4_steps_per_input; ++j) ref.rk4(r, t + j * h, h);
  }
  const PlantState& s = plant.state();
  const Eigen::Quaterniond q_ref(r.R);
  // The manoeuvre is not trivial: it moved and turned the vehicle a lot.
  EXPECT_GT((r.p - s0.position_ned_m).norm(), 5.0);
  EXPECT_GT(q_ref.angularDistance(s0.attitude_b_to_ned), 0.5);
  // Observed (rtol 1e-6): 2 kHz 3e-5 m, 5e-5 m/s, 6e-6 rad, 6e-5 rad/s; 800 Hz 1e-4 m, 2e-4 rad/s;
  // 400 Hz 6e-4 m, 1e-3 rad/s (2e-5 m at rtol 1e-8). A physics error gives centimetres or more.
  const double k = GetParam().bound_scale;
  EXPECT_LT((s.position_ned_m - r.p).norm(), k * 1e-4);
  EXPECT_LT((s.velocity_ned_mps - r.v).norm(), k * 1e-4);
  EXPECT_LT(s.attitude_b_to_ned.angularDistance(q_ref), k * 2e-5);
  EXPECT_LT((s.body_rate_radps - r.w).norm(), k * 1e-4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.motor_thrust_n[i], r.f(i), 1e-9);  // closed form
  std::printf(
      "pos err %.3e m, vel err %.3e m/s, att err %.3e rad, rate err %.3e rad/s; "
      "%ld internal steps, %ld rhs, %ld reinits, %ld renormalisations\n",
      (s.position_ned_m - r.p).norm(), (s.velocity_ned_mps - r.v).norm(),
      s.attitude_b_to_ned.angularDistance(q_ref), (s.body_rate_radps - r.w).norm(),
      plant.stats().internal_steps, plant.stats().rhs_evaluations, plant.stats().reinits,
      plant.stats().renormalizations);
}

INSTANTIATE_TEST_SUITE_P(Variants, PlantVsRk4,
                         ::testing::Values(Case{false, 5, 1e-6, 1.0}, Case{true, 5, 1e-6, 1.0},
                                           Case{false, 2, 1e-6, 3.0}, Case{false, 1, 1e-6, 20.0},
                                           Case{false, 1, 1e-8, 1.0}));

}  // namespace
}  // namespace apflight::sitl
