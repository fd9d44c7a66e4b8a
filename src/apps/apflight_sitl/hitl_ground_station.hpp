// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-sitl --hitl with a trajectory: the ground station that flies it, apflight-gcs's
// flight (arm, take off, upload the trajectory moved to where the vehicle holds, start, land,
// disarm) over the board's DDS link, in its own thread beside the plant. Afterwards it tells
// when the board started the mission and which trajectory it flew, for the simulator's tracking
// error against the plant's truth. The board's clock is related to this machine's monotonic one
// by the smallest difference between a vehicle_state's stamp and its arrival (the link's
// fastest delivery, well under a millisecond on loopback).
#include <nlohmann/json.hpp>

#include <atomic>
#include <string>
#include <thread>

#include "apflight_gcs/gcs_link.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::sitl_app {

class HitlGroundStation {
 public:
  ~HitlGroundStation() { join(); }
  // Joins the DDS domain (discovering the board within discover_s) and starts flying.
  bool start(int domain, const trajectory::PolyTrajectory& traj, double discover_s,
             std::string* error);
  bool finished() const { return finished_.load(std::memory_order_acquire); }
  void join();
  // After join(): the flight's summary, the board's mission start and the trajectory flown.
  const nlohmann::json& summary() const { return summary_; }
  // start_mono_us: on this machine's monotonic clock (gcs::monotonic_us()).
  bool mission(uint64_t* start_mono_us, trajectory::PolyTrajectory* flown) const;

 private:
  gcs::GcsLink link_;
  trajectory::PolyTrajectory traj_;
  std::thread thread_;
  std::atomic<bool> finished_{false};
  int64_t board_to_mono_us_ = 0;  // monotonic minus board clock, smallest seen
  bool have_offset_ = false;
  nlohmann::json summary_;
};

}  // namespace apflight::sitl_app
