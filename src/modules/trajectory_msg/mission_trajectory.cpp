// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory_msg/mission_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "apflight/msg/trajectory_reference.hpp"
#include "bus/field_vector.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::trajectory_msg {

bool MissionTrajectory::take(const msg::Trajectory& m) {
  trajectory::PolyTrajectory t;
  if (from_message(m, &t) != trajectory::TrajectoryError::kNone) return false;
  trajectory_ = t;
  trajectory_id_ = m.trajectory_id;
  continues_id_ = m.start_time_us != 0 ? m.continues_trajectory_id : 0;
  start_time_us_ = m.start_time_us;
  phases_ = trajectory::flight_phase_times(trajectory_);
  return true;
}

bool MissionTrajectory::active(const msg::CommanderStatus& status) const {
  const bool ours = status.trajectory_id == trajectory_id_ ||
                    (continues_id_ != 0 && status.trajectory_id == continues_id_);
  return status.nav_state == msg::CommanderStatus::NAV_MISSION && !trajectory_.empty() && ours &&
         status.mission_start_us != 0;
}

double MissionTrajectory::mission_time_s(const msg::CommanderStatus& status,
                                         uint64_t now_us) const {
  const uint64_t start_us = start_time_us_ != 0 ? start_time_us_ : status.mission_start_us;
  return static_cast<double>(static_cast<int64_t>(now_us - start_us)) * 1e-6;
}

bool MissionTrajectory::departure_heading_rad(double* heading_rad) const {
  if (trajectory_.empty()) return false;
  const Eigen::Vector3d v1 = trajectory_.velocity(std::min(1.0, trajectory_.total_duration_s()));
  if (!(Eigen::Vector2d(v1.x(), v1.y()).norm() > 1e-3)) return false;
  *heading_rad = std::atan2(v1.y(), v1.x());
  return true;
}

uint8_t MissionTrajectory::phase_at(double t_s) const {
  if (t_s < 0.0) return msg::TrajectoryReference::PHASE_HOVER;
  return static_cast<uint8_t>(
      trajectory::flight_phase_at(phases_, trajectory_.total_duration_s(), t_s));
}

Eigen::Vector3d hold_point_m(const msg::CommanderStatus& status, const Eigen::Vector3d& current_m) {
  if (status.nav_state != msg::CommanderStatus::NAV_HOLD) return current_m;
  return msg::to_eigen(status.hold_position_m);
}

}  // namespace apflight::trajectory_msg
