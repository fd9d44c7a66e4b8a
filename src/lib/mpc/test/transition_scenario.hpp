// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test / benchmark scenario: from hover, a straight-line acceleration north to a cruise speed at
// constant altitude, flown by the MPC against its own prediction model as the plant.
//
// Reference: v(t) = v_cruise * smoothstep((t - t_start) / t_accel) north, p its integral,
// y_b,ref = east (wings level in a vertical flight plane: the flatness map's y_s is horizontal and
// perpendicular to the velocity for straight flight, so it is exactly this).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mpc/tailsitter_model.hpp"
#include "mpc/tailsitter_mpc.hpp"

namespace apflight::mpc::scenario {

struct Acceleration {
  double start_s = 0.5;
  double duration_s = 6.0;
  double cruise_mps = 8.0;
  double altitude_m = 20.0;  // above the origin (NED z = -altitude)

  // Position and velocity of the reference at time t.
  void sample(double t, Eigen::Vector3d* p, Eigen::Vector3d* v) const {
    const double T = duration_s;
    const double x = std::clamp((t - start_s) / T, 0.0, 1.0);
    // smoothstep s(x) = 3x^2 - 2x^3, its integral S(x) = x^3 - x^4 / 2 (S(1) = 1/2)
    const double speed = cruise_mps * (3.0 * x * x - 2.0 * x * x * x);
    double dist = cruise_mps * T * (x * x * x - 0.5 * x * x * x * x);
    if (t > start_s + T) dist += cruise_mps * (t - start_s - T);
    *p = Eigen::Vector3d(dist, 0.0, -altitude_m);
    *v = Eigen::Vector3d(speed, 0.0, 0.0);
  }
};

inline Eigen::Quaterniond hover_attitude() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()));
}

inline StateVec hover_state(const MpcModelParams& p, double altitude_m, double cz) {
  StateVec s;
  const Eigen::Quaterniond q = hover_attitude();
  s << 0.0, 0.0, -altitude_m, 0.0, 0.0, 0.0, q.w(), q.x(), q.y(), q.z(), 0.0, 0.0, 0.0, cz,
      Eigen::Vector4d::Constant(p.mass_kg * p.gravity_mps2 / 4.0);
  return s;
}

inline MpcState measure(const StateVec& s) {
  MpcState m;
  m.position_m = s.segment<3>(sidx::kPos);
  m.velocity_mps = s.segment<3>(sidx::kVel);
  m.attitude = attitude(s);
  m.body_rate_radps = s.segment<3>(sidx::kRate);
  m.cz_per_m = s(sidx::kCz);
  return m;
}

inline void set_references(const Acceleration& sc, double t, TailsitterMpc* mpc) {
  for (int k = 0; k <= mpc->num_stages(); ++k) {
    Eigen::Vector3d p, v;
    sc.sample(t + k * mpc->stage_dt_s(), &p, &v);
    mpc->set_reference(k, p, v, Eigen::Vector3d::UnitY());
  }
}

}  // namespace apflight::mpc::scenario
