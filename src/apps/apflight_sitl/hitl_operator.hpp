// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// apflight-sitl --hitl: the scripted operator, a MAVLink ground station (system 255) on the
// HITL link itself, beside the sensor stream, as an operator's ground station on the board's
// USB port would be: arm, take off to the hover height, hold, land, wait for the disarm;
// heartbeats at 1 Hz. With a mission: after the hold it uploads the mission (the MAVLink mission
// protocol), starts it, waits until the board holds at its end, then lands.
// MISSION_ITEM_REACHED is recorded. Refused commands are repeated (arming waits for the board's
// estimator) until a phase's time runs out. The board's nav state is read from its HEARTBEAT
// (custom_mode); a LAND the board chose itself (a failsafe) is recorded and not fought.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "apflight_sitl/hitl_plant_link.hpp"
#include "hitl/hil_link.hpp"
#include "mavlink/mission_upload.hpp"

namespace apflight::sitl_app {

enum class HitlPhase {
  kWaitVehicle,
  kArm,
  kTakeoff,
  kHold,
  kUpload,
  kStart,
  kMission,
  kLand,
  kDone,
  kFailed
};
const char* to_string(HitlPhase p);

struct HitlOperatorOptions {
  double home_altitude_m = 488.0;  // MAV_HOME_ALT: take-off altitudes are above sea level
  double takeoff_height_m = 5.0;
  double hold_s = 20.0;                          // before the mission, or the whole hover
  double phase_timeout_s = 90.0;                 // the mission phase: this plus mission_duration_s
  double mission_duration_s = 0.0;               // as planned here
  std::vector<mavlink::MissionItemInt> mission;  // empty: a hover
};

class HitlOperator final : public FrameSink {
 public:
  // Sends on link (the simulator's end, which the caller polls and owns).
  void open(const HitlOperatorOptions& o, hitl::HilLink* link);
  // A frame the link received that is not the simulator's (not HIL_ACTUATOR_CONTROLS).
  void on_frame(const mavlink::Frame& f, uint64_t now_us) override;
  void step(uint64_t now_us);
  HitlPhase phase() const { return phase_; }
  bool finished() const { return phase_ == HitlPhase::kDone || phase_ == HitlPhase::kFailed; }
  const std::string& failure() const { return failure_; }
  uint64_t hold_start_us() const { return hold_start_us_; }
  bool holding() const { return phase_ == HitlPhase::kHold; }
  bool flying_mission() const { return phase_ == HitlPhase::kMission; }
  // The mission items the board said it reached (MISSION_ITEM_REACHED), in order.
  const std::vector<uint16_t>& reached() const { return reached_; }
  // The board switched to LAND by itself (not commanded) while holding.
  bool board_landed_itself() const { return board_land_us_ != 0; }
  uint64_t board_land_us() const { return board_land_us_; }
  nlohmann::json to_json() const;

 private:
  template <class Message>
  void send(const Message& m) {
    link_->send(m, sender_);
  }
  auto to_board() {
    return [this](const auto& m) { send(m); };
  }
  void command(uint16_t id, float param1, float param7, uint64_t now_us);
  void enter(HitlPhase p, uint64_t now_us);
  bool expired(uint64_t now_us) const;
  void fly_mission(uint64_t now_us);
  bool board_lands(uint64_t now_us);  // a LAND the board chose: recorded, the phase is land

  HitlOperatorOptions o_;
  hitl::HilLink* link_ = nullptr;
  mavlink::Sender sender_{255, 190, 0};  // a ground station
  HitlPhase phase_ = HitlPhase::kWaitVehicle;
  uint64_t phase_since_us_ = 0;
  uint64_t next_heartbeat_us_ = 0;
  uint64_t next_send_us_ = 0;  // the pending command's next repetition
  uint16_t pending_ = 0;       // command waiting for its ACK (0: none)
  bool accepted_ = false;      // the pending command's ACK said accepted
  std::string last_refusal_;
  int vehicle_heartbeats_ = 0;
  uint8_t nav_state_ = 0;
  bool armed_ = false;
  uint64_t hold_start_us_ = 0;
  uint64_t board_land_us_ = 0;
  mavlink::MissionUpload upload_;
  std::vector<uint16_t> reached_;
  std::string failure_;
  std::vector<std::pair<double, std::string>> events_;  // [s since open, what]
  uint64_t t0_us_ = 0;
};

}  // namespace apflight::sitl_app
