// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// MAVLink mission items (MISSION_ITEM_INT) converted into the waypoint-route scenario the
// onboard planner plans (`path: type: waypoints`, docs/missions.md), or the MAV_MISSION_RESULT
// and the reason with which the mission is refused before it reaches the planner.
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/telemetry.hpp"
#include "planner/scenario.hpp"

namespace apflight::mavlink {

// Cruise speed of a mission without a DO_CHANGE_SPEED before its first point (apflight-sitl's
// default speed).
inline constexpr double kDefaultMissionSpeed_mps = 12.0;

struct MissionConversion {
  bool ok = false;
  uint8_t result = 0;         // MAV_MISSION_RESULT: kMissionAccepted when ok
  int bad_item = -1;          // the item refused (0-based), -1 for the mission as a whole
  bool land_at_end = false;   // the mission ends with NAV_LAND
  std::string reason;         // why, when !ok
  std::string scenario_yaml;  // the scenario, when ok
};

// The items in order: NAV_TAKEOFF (param7: height above home; before the first point),
// NAV_WAYPOINT (lat/lon/alt; param1 hold time s, param2 acceptance radius m = the corridor
// half-width, 0 the default), NAV_LOITER_TIME (param1 hold time s), DO_CHANGE_SPEED (param2
// m/s: the first one before any point the cruise speed, any later one the limit of the points
// after it), NAV_LAND (last; lat/lon 0: at the previous point). Points in
// MAV_FRAME_GLOBAL_RELATIVE_ALT(_INT) (altitude above home) or GLOBAL(_INT) (above sea level).
// start_ned_m: where the vehicle hovers when the mission is uploaded in the air (the route then
// starts there and NAV_TAKEOFF is a no-op); empty on the ground.
MissionConversion mission_to_scenario(const MissionItemInt* items, std::size_t count,
                                      const Home& home,
                                      const std::optional<Eigen::Vector3d>& start_ned_m = {});

// The inverse, for a ground station: a waypoint route (`path: type: waypoints`) as mission items
// to upload while the vehicle holds at the route's start: DO_CHANGE_SPEED to the cruise speed,
// then per point NAV_WAYPOINT (MAV_FRAME_GLOBAL_RELATIVE_ALT_INT about home; param1 its hold,
// param2 its corridor half-width or 0 for the default), each point with its own speed limit
// between DO_CHANGE_SPEEDs. No take-off and no landing item: the ground station flies those.
// Writes at most max_items; returns the count, 0 when the scenario is not a waypoint route or
// its items do not fit.
std::size_t scenario_to_mission_items(const planner::Scenario& s, const Home& home,
                                      MissionItemInt* out, std::size_t max_items);

}  // namespace apflight::mavlink
