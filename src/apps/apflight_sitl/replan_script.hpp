// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Scripted replans in flight (apflight-sitl --replan-every S): every S seconds of a mission the
// operator uploads a mission (scenario YAML text) as a ground station would, and the vehicle
// replans from its active reference. Records each answer and hand-over: the plan time, the
// reference's jump at the hand-over (position, velocity, acceleration) and the tracking error
// over the 2 s after it (metrics.json "replans").
#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "apflight_sitl/active_reference.hpp"
#include "apflight_sitl/flight_metrics.hpp"
#include "bus/topic.hpp"

namespace apflight::sitl_app {

struct ReplanOptions {
  double every_s = 0.0;  // 0: no replans
  int count = 1;         // replans to send
  std::string mission_yaml;
};

// Tracking error over this long after each hand-over.
inline constexpr double kAfterHandoverS = 2.0;

class ReplanScript {
 public:
  explicit ReplanScript(ReplanOptions o) : o_(std::move(o)) {}
  bool enabled() const { return o_.every_s > 0.0 && o_.count > 0; }
  // Once per step after the firmware ran; mission_start_us: the operator's mission start (0
  // before it). Sends the next request when due and reads the answers.
  void step(uint64_t now_us, uint64_t mission_start_us, const ActiveReference& ref);
  // A tracking sample (true position against the active reference).
  void add_tracking(uint64_t now_us, double error_m);
  nlohmann::json to_json() const;
  // One line per replan for the console.
  void print(std::FILE* out) const;

 private:
  struct Event {
    uint32_t sequence = 0;
    uint64_t sent_us = 0;
    bool answered = false, accepted = false;
    std::string reason;
    double plan_ms = 0.0;
    uint64_t handover_us = 0;
    double speed_mps = 0.0;  // of the reference at the hand-over
    double jump_pos_m = 0.0, jump_vel_mps = 0.0, jump_acc_mps2 = 0.0;
    bool jump_measured = false;
    SampleStats error_after_m;
  };
  void on_ack(const msg::MissionAck& a, const ActiveReference& ref);

  ReplanOptions o_;
  std::vector<Event> events_;
  uint64_t next_us_ = 0;
  msg::MissionRequest request_{};
  bus::Publication<msg::MissionRequest> request_pub_{0};
  bus::Subscription<msg::MissionAck> ack_sub_{0};
};

}  // namespace apflight::sitl_app
