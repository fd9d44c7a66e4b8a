// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The airframe models are functions of alpha = atan2(v_z, v_x), which is undefined on the span
// axis (v_x = v_z = 0, pure sideslip): there the direction of the air velocity in the x-z plane
// turns a full circle within any neighbourhood, and a model whose coefficients still depend on
// alpha at |beta| = 90 deg (lyu_global: its sin(beta)^2 terms and alpha windows, about 1 N of
// longitudinal force at 4 m/s) is discontinuous in v_B there. A hovering tail-sitter in a
// crosswind along its wing has exactly that airflow, and no ODE solver integrates through a
// discontinuous right-hand side (CVODE ends in mxstep).
//
// continuous_wrench() is the model's wrench outside a cone of half-angle `cone_half_angle_rad`
// about the span axis and, inside it, a smooth blend (C2 in the cone's polar angle) towards the
// model's wrench at the same airspeed and sideslip with alpha = 0, the value the models already
// define on the axis itself. On the axis the result no longer depends on alpha, so it is
// continuous in v_B everywhere the model is continuous elsewhere. Allocation-free.
#include <Eigen/Core>

#include "aero/aero_model.hpp"

namespace apflight::sitl {

// cone_half_angle_rad <= 0: the model as it is.
aero::AeroWrench continuous_wrench(const aero::AeroModel& model, const Eigen::Vector3d& v_air_b_mps,
                                   double cone_half_angle_rad);

}  // namespace apflight::sitl
