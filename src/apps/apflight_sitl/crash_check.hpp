// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What counts as a crash in SITL, shared by the scripted and the offboard flights.
#include "vehicle/sitl_vehicle.hpp"

namespace apflight::sitl_app {

// nullptr while the flight is fine, else why it is not: NaN, attitude loss (nose more than 45 deg
// below the horizon or tumbling), ground contact while the vehicle should be airborne.
inline const char* crash_reason(const sitl::PlantState& ps, const sitl::PlantOutputs& po,
                                bool airborne_phase) {
  if (!ps.position_ned_m.allFinite() || !ps.attitude_b_to_ned.coeffs().allFinite())
    return "non-finite plant state";
  if ((ps.attitude_b_to_ned * Eigen::Vector3d::UnitX()).z() > 0.707 ||
      ps.body_rate_radps.norm() > 10.0)
    return "attitude loss";
  if (airborne_phase && po.ground_contact) return "ground contact in flight";
  return nullptr;
}

}  // namespace apflight::sitl_app
