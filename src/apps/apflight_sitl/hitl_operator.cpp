// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/hitl_operator.hpp"

#include "apflight/msg/topics.hpp"
#include "mavlink/mav_enums.hpp"

namespace apflight::sitl_app {

namespace mav = mavlink;

namespace {
constexpr uint64_t kHeartbeatPeriodUs = 1'000'000;
constexpr uint64_t kRepeatUs = 1'000'000;  // a command not answered or refused is sent again
constexpr uint8_t kBoardSystem = 1, kBoardComponent = 1;
}  // namespace

const char* to_string(HitlPhase p) {
  switch (p) {
    case HitlPhase::kWaitVehicle: return "wait-board";
    case HitlPhase::kArm: return "arm";
    case HitlPhase::kTakeoff: return "takeoff";
    case HitlPhase::kHold: return "hold";
    case HitlPhase::kLand: return "land";
    case HitlPhase::kDone: return "done";
    case HitlPhase::kFailed: return "failed";
  }
  return "?";
}

void HitlOperator::open(const HitlOperatorOptions& o, hitl::HilLink* link) {
  o_ = o;
  link_ = link;
}

void HitlOperator::enter(HitlPhase p, uint64_t now_us) {
  phase_ = p;
  phase_since_us_ = now_us;
  pending_ = 0;
  accepted_ = false;
  events_.push_back({static_cast<double>(now_us - t0_us_) * 1e-6, to_string(p)});
}

bool HitlOperator::expired(uint64_t now_us) const {
  return static_cast<double>(now_us - phase_since_us_) * 1e-6 > o_.phase_timeout_s;
}

void HitlOperator::command(uint16_t id, float param1, float param7, uint64_t now_us) {
  if (pending_ == id && (accepted_ || now_us < next_send_us_)) return;
  mav::CommandLong c{};
  c.command = id;
  c.param1 = param1;
  c.param7 = param7;
  c.target_system = kBoardSystem;
  c.target_component = kBoardComponent;
  send(c);
  pending_ = id;
  accepted_ = false;
  next_send_us_ = now_us + kRepeatUs;
}

void HitlOperator::on_frame(const mav::Frame& f, uint64_t now_us) {
  if (t0_us_ == 0) t0_us_ = phase_since_us_ = now_us;
  mav::Heartbeat hb{};
  mav::CommandAck ack{};
  const bool from_board = f.system_id == kBoardSystem && f.component_id == kBoardComponent;
  if (from_board && f.decode_as(&hb) && hb.type != mav::kMavTypeGcs) {
    ++vehicle_heartbeats_;
    armed_ = (hb.base_mode & mav::kModeFlagSafetyArmed) != 0;
    if (hb.custom_mode != nav_state_) {
      events_.push_back({static_cast<double>(now_us - t0_us_) * 1e-6,
                         "board nav state " + std::to_string(hb.custom_mode)});
    }
    nav_state_ = static_cast<uint8_t>(hb.custom_mode);
  } else if (f.decode_as(&ack) && ack.command == pending_) {
    if (ack.result == mav::kResultAccepted) {
      accepted_ = true;
    } else if (ack.result != mav::kResultInProgress) {
      last_refusal_ = "result " + std::to_string(ack.result);
    }
  }
}

void HitlOperator::step(uint64_t now_us) {
  if (t0_us_ == 0) t0_us_ = phase_since_us_ = now_us;
  if (now_us >= next_heartbeat_us_) {
    next_heartbeat_us_ = now_us + kHeartbeatPeriodUs;
    mav::Heartbeat hb{};
    hb.type = mav::kMavTypeGcs;
    hb.autopilot = 8;  // MAV_AUTOPILOT_INVALID: not a vehicle
    hb.mavlink_version = mav::kMavVersion;
    send(hb);
  }
  if (finished()) return;
  if (expired(now_us)) {
    failure_ = std::string("operator: ") + to_string(phase_) + " did not complete in time" +
               (last_refusal_.empty() ? "" : " (last refusal: " + last_refusal_ + ")");
    enter(HitlPhase::kFailed, now_us);
    return;
  }
  switch (phase_) {
    case HitlPhase::kWaitVehicle:
      if (vehicle_heartbeats_ > 0) enter(HitlPhase::kArm, now_us);
      break;
    case HitlPhase::kArm:
      command(mav::kCmdComponentArmDisarm, 1.0f, 0.0f, now_us);
      if (accepted_ && armed_) enter(HitlPhase::kTakeoff, now_us);
      break;
    case HitlPhase::kTakeoff:
      command(mav::kCmdNavTakeoff, 0.0f,
              static_cast<float>(o_.home_altitude_m + o_.takeoff_height_m), now_us);
      if (accepted_ && nav_state_ == msg::CommanderStatus::NAV_HOLD) {
        hold_start_us_ = now_us;
        enter(HitlPhase::kHold, now_us);
      }
      break;
    case HitlPhase::kHold:
      if (nav_state_ == msg::CommanderStatus::NAV_LAND) {
        board_land_us_ = now_us;
        enter(HitlPhase::kLand, now_us);
      } else if (static_cast<double>(now_us - hold_start_us_) * 1e-6 >= o_.hold_s) {
        enter(HitlPhase::kLand, now_us);
      }
      break;
    case HitlPhase::kLand:
      if (nav_state_ != msg::CommanderStatus::NAV_LAND && armed_)
        command(mav::kCmdNavLand, 0.0f, 0.0f, now_us);
      if (!armed_ && nav_state_ == msg::CommanderStatus::NAV_DISARMED)
        enter(HitlPhase::kDone, now_us);
      break;
    case HitlPhase::kDone:
    case HitlPhase::kFailed: break;
  }
}

nlohmann::json HitlOperator::to_json() const {
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& [t, what] : events_) ev.push_back({{"t_s", t}, {"event", what}});
  return {{"phase", to_string(phase_)},
          {"board_landed_itself", board_landed_itself()},
          {"vehicle_heartbeats", vehicle_heartbeats_},
          {"events", ev}};
}

}  // namespace apflight::sitl_app
