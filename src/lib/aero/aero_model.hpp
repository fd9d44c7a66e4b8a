// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Full-envelope aerodynamic models of the virtual airframes (../shared/aero, copied to
// sitl/airframes/). They are plant data: the SITL plant uses them, and so do the
// prior-based baseline controllers that are allowed to know the true model. The
// aerodynamic-prior-free stack (planner, ap-mpc) never touches them.
#include <Eigen/Core>

namespace apflight::aero {

struct AeroWrench {
  Eigen::Vector3d force_b_n = Eigen::Vector3d::Zero();    // in body frame B, newtons
  Eigen::Vector3d moment_b_nm = Eigen::Vector3d::Zero();  // in body frame B, N m
};

// Angles of the relative wind, radians. Below kMinAirspeedMps both are 0 (see the data README).
struct AirAngles {
  double airspeed_mps = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
};

inline constexpr double kMinAirspeedMps = 0.5;

class AeroModel {
 public:
  virtual ~AeroModel() = default;
  // v_air_b_mps: air-relative velocity in frame B, v_B = R_B^T (v - w).
  // Must be finite for every finite input (no NaN at V = 0), allocation-free and thread-compatible.
  virtual AeroWrench wrench(const Eigen::Vector3d& v_air_b_mps) const = 0;
  virtual const char* name() const = 0;
};

}  // namespace apflight::aero
