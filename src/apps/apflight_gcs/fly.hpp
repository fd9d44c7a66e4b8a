// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The ground station's flight: arm, take off to the trajectory's start height, upload the
// trajectory (moved so that it starts where the vehicle holds), start, fly, land, disarm;
// with telemetry statistics and the tracking error seen from the ground.
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

#include "apflight_gcs/gcs_link.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::gcs {

struct FlyOptions {
  double settle_s = 3.0;      // hover after take-off and after the mission [s vehicle time]
  double max_wall_s = 600.0;  // the whole flight, wall clock
  bool verbose = true;
  // Also sees every sample the flight receives (e.g. to relate the vehicle's clock to ours).
  std::function<void(const Received&)> on_sample;
};

// Flies; returns the summary (ok, failure, steps, telemetry statistics, tracking error).
nlohmann::json fly(GcsLink& link, const trajectory::PolyTrajectory& trajectory,
                   const FlyOptions& options);

// The trajectory moved by a constant offset (every piece's p(0) shifted).
trajectory::PolyTrajectory translated(const trajectory::PolyTrajectory& t,
                                      const Eigen::Vector3d& offset_m);

}  // namespace apflight::gcs
