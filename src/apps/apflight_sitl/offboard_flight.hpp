// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-sitl --offboard: the simulated vehicle with no scripted operator. The DDS bridge and
// the MAVLink link run and whoever is on them (apflight-gcs, QGroundControl, a test) flies it;
// the simulation is paced at
// the wall clock times a speed-up factor so that outside processes see a plausible vehicle.
#include <cstdint>
#include <string>

#include "vehicle/sitl_vehicle.hpp"

namespace apflight::sitl_app {

struct OffboardOptions {
  double time_factor = 1.0;        // simulated seconds per wall second
  double max_sim_s = 600.0;        // stop after this much simulated time
  bool exit_after_landing = true;  // stop once the vehicle, having flown, is disarmed again
  std::string out = "out/sitl";
  bool quiet = false;
};

// Flies until a stop condition; writes out/metrics.json. Returns the exit status (0: no crash).
int run_offboard(const OffboardOptions& o, sitl::SitlVehicle& vehicle);

}  // namespace apflight::sitl_app
