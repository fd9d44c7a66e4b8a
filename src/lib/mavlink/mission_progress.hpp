// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Progress through an accepted mission, for MISSION_CURRENT and MISSION_ITEM_REACHED: the
// point items in order, each reached when the vehicle enters the box the planner threads the
// trajectory through at that point (horizontal half-width param2, or the scenario default, the
// default half-height; docs/missions.md), grown by kTrackingMargin_m for the tracking error.
// The position, not the trajectory, says which item was passed.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/telemetry.hpp"

namespace apflight::mavlink {

class MissionProgress {
 public:
  static constexpr int kMaxItems = 64;
  static constexpr double kTrackingMargin_m = 1.0;  // the MaxAE bound flights are held to

  // Starts at the first point item (NAV_WAYPOINT, NAV_LOITER_TIME, NAV_LAND with a position;
  // NAV_TAKEOFF is reached at the first update: the mission starts where the vehicle hovers).
  // Items past kMaxItems are ignored.
  void start(const MissionItemInt* items, int count, const Home& home);
  void stop() { active_ = false; }
  bool active() const { return active_; }
  // True when the position reaches the current point: *reached_seq is its item, and the next
  // point becomes current.
  bool update(const Eigen::Vector3d& position_ned_m, uint16_t* reached_seq);
  // The item being flown to (MISSION_CURRENT.seq); the item count once all are reached.
  uint16_t current_seq() const;
  bool complete() const { return active_ && next_ >= point_count_; }

 private:
  struct Point {
    Eigen::Vector3d ned_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();  // of the box, margin included
    uint16_t seq = 0;
    bool at_start = false;  // NAV_TAKEOFF
  };
  std::array<Point, kMaxItems> points_{};
  int point_count_ = 0;
  int next_ = 0;
  uint16_t item_count_ = 0;
  bool active_ = false;
};

}  // namespace apflight::mavlink
