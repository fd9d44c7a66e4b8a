// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/active_reference.hpp"

#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::sitl_app {

void ActiveReference::update() {
  const msg::CommanderStatus before = status_;
  status_sub_.copy(&status_);
  if (status_.trajectory_id != before.trajectory_id) {
    previous_id_ = before.trajectory_id;
    previous_start_us_ = before.mission_start_us;
  }
  while (trajectory_sub_.update(&incoming_)) {
    trajectory::PolyTrajectory t;
    if (trajectory_msg::from_message(incoming_, &t) != trajectory::TrajectoryError::kNone) continue;
    known_[next_] = Known{incoming_.trajectory_id, incoming_.start_time_us, t};
    next_ ^= 1;
  }
}

const trajectory::PolyTrajectory* ActiveReference::find(uint32_t id,
                                                        uint64_t* start_time_us) const {
  for (const Known& k : known_) {
    if (k.id == id && !k.trajectory.empty()) {
      if (start_time_us != nullptr) *start_time_us = k.start_time_us;
      return &k.trajectory;
    }
  }
  return nullptr;
}

bool ActiveReference::position_at(uint64_t now_us, Eigen::Vector3d* p_m) const {
  if (status_.nav_state != msg::CommanderStatus::NAV_MISSION || status_.mission_start_us == 0 ||
      now_us < status_.mission_start_us)
    return false;
  const trajectory::PolyTrajectory* t = find(status_.trajectory_id);
  if (t == nullptr) return false;
  const double t_s = static_cast<double>(now_us - status_.mission_start_us) * 1e-6;
  if (t_s > t->total_duration_s()) return false;
  *p_m = t->position(t_s);
  return true;
}

}  // namespace apflight::sitl_app
