// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-sitl --hitl: the plant and the sensor models only, paced by the wall clock, against
// a board running apflight --hitl: sensors out and motor commands in over the HITL link
// (PlantLink). A hover is flown by the operator on the same link (HitlOperator), a
// trajectory by the ground station on its DDS link (HitlGroundStation); with --offboard by
// whoever is on those links. Sensor gaps are injected on the link. Writes DIR/metrics.json: the
// hover's tracking error (plant truth against the held take-off point), the link statistics
// (frames, bytes, load of the baud rate, checksum errors, round trip, commands from stale samples)
// and the operator's log. A trajectory's tracking error is the plant's truth against the trajectory
// the board flew, from the mission start it reports, as in a lockstep flight.
#include <cstdint>
#include <string>
#include <vector>

#include "apflight_sitl/hitl_plant_link.hpp"
#include "trajectory/poly_trajectory.hpp"
#include "vehicle/sitl_vehicle.hpp"

namespace apflight::sitl_app {

struct MissionWaypoint {
  Eigen::Vector3d position_ned_m;
  double corridor_half_width_m;
};

struct HitlFlightOptions {
  std::string link;      // DEVICE | udp:HOST:PORT | pty
  int baud = 921600;     // HIL_SER_BAUD
  bool scripted = true;  // false: a ground station flies it (--offboard)
  // >= 0: fly this trajectory with the ground station on the board's DDS domain
  int dds_domain = -1;
  trajectory::PolyTrajectory trajectory;
  Eigen::Vector3d hover_point_ned_m = Eigen::Vector3d(0, 0, -5);
  double hold_s = 20.0;
  // A waypoint route: uploaded over the link after hold_s, and how close the vehicle came to
  // each point.
  std::vector<mavlink::MissionItemInt> mission;
  std::vector<MissionWaypoint> waypoints;
  double mission_duration_s = 0.0;
  std::vector<SensorGap> gaps;
  double board_wait_s = 30.0;  // for the board's first frame
  double max_s = 600.0;
  std::string out = "out/sitl";
  bool quiet = false;
};

// Flies until the operator is done (or the time runs out); returns the exit status (0: flown
// and landed, every command a DShot value, none computed from stale samples, no crash).
int run_hitl(const HitlFlightOptions& o, sitl::SitlVehicle& vehicle);

}  // namespace apflight::sitl_app
