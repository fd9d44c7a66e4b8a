// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The reference the vehicle flies, as the commander announces it: the trajectory whose id
// commander_status names, on the clock commander_status gives (mission_start_us, moved by
// every hand-over of a replan). The SITL's tracking error is measured against it.
#include <Eigen/Core>
#include <cstdint>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::sitl_app {

class ActiveReference {
 public:
  // Reads the bus; call once per step before the queries.
  void update();
  // The trajectory with this id (the last two seen), or nullptr; *start_time_us (if given)
  // gets its trajectory.start_time_us (0: not a hand-over).
  const trajectory::PolyTrajectory* find(uint32_t id, uint64_t* start_time_us = nullptr) const;
  // The mission trajectory and its clock before the last change of the commander's
  // trajectory_id (what a hand-over took over from).
  uint32_t previous_id() const { return previous_id_; }
  uint64_t previous_start_us() const { return previous_start_us_; }
  // The active reference's position at now_us; false outside a mission or past its end.
  bool position_at(uint64_t now_us, Eigen::Vector3d* p_m) const;
  const msg::CommanderStatus& status() const { return status_; }

 private:
  struct Known {
    uint32_t id = 0;
    uint64_t start_time_us = 0;
    trajectory::PolyTrajectory trajectory;
  };
  uint32_t previous_id_ = 0;
  uint64_t previous_start_us_ = 0;
  Known known_[2];
  int next_ = 0;
  msg::CommanderStatus status_{};
  msg::Trajectory incoming_{};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
  bus::Subscription<msg::CommanderStatus> status_sub_{0};
};

}  // namespace apflight::sitl_app
