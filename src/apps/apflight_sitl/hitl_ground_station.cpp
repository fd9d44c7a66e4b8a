// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/hitl_ground_station.hpp"

#include "apflight_gcs/fly.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::sitl_app {

bool HitlGroundStation::start(int domain, const trajectory::PolyTrajectory& traj, double discover_s,
                              std::string* error) {
  if (!link_.open(domain, "", discover_s, error)) return false;
  traj_ = traj;
  thread_ = std::thread([this] {
    gcs::FlyOptions fo;
    fo.verbose = false;
    fo.on_sample = [this](const gcs::Received& r) {
      if (r.entry->id != msg::TopicId::vehicle_state) return;
      const auto* s = static_cast<const msg::VehicleState*>(r.data);
      const int64_t d =
          static_cast<int64_t>(r.receive_mono_us) - static_cast<int64_t>(s->timestamp);
      if (!have_offset_ || d < board_to_mono_us_) board_to_mono_us_ = d;
      have_offset_ = true;
    };
    summary_ = gcs::fly(link_, traj_, fo);
    finished_.store(true, std::memory_order_release);
  });
  return true;
}

void HitlGroundStation::join() {
  if (thread_.joinable()) thread_.join();
}

bool HitlGroundStation::mission(uint64_t* start_mono_us, trajectory::PolyTrajectory* flown) const {
  const uint64_t start_us = link_.status.mission_start_us;
  *start_mono_us = static_cast<uint64_t>(static_cast<int64_t>(start_us) + board_to_mono_us_);
  return start_us != 0 && have_offset_ &&
         trajectory_msg::from_message(link_.active_trajectory, flown) ==
             trajectory::TrajectoryError::kNone;
}

}  // namespace apflight::sitl_app
