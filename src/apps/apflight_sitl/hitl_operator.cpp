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
    case HitlPhase::kUpload: return "upload";
    case HitlPhase::kStart: return "start";
    case HitlPhase::kMission: return "mission";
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
  const double limit_s =
      o_.phase_timeout_s + (phase_ == HitlPhase::kMission ? o_.mission_duration_s : 0.0);
  return static_cast<double>(now_us - phase_since_us_) * 1e-6 > limit_s;
}

bool HitlOperator::board_lands(uint64_t now_us) {
  if (nav_state_ != msg::CommanderStatus::NAV_LAND) return false;
  board_land_us_ = now_us;
  enter(HitlPhase::kLand, now_us);
  return true;
}

// Upload, start, fly: each phase ends on the board's answer.
void HitlOperator::fly_mission(uint64_t now_us) {
  if (board_lands(now_us)) return;
  switch (phase_) {
    case HitlPhase::kUpload:
      upload_.tick(now_us, to_board());
      if (upload_.state() == mav::MissionUpload::State::kAccepted) {
        enter(HitlPhase::kStart, now_us);
      } else if (upload_.done()) {
        failure_ =
            "operator: mission upload " +
            std::string(upload_.state() == mav::MissionUpload::State::kTimedOut
                            ? "timed out"
                            : "refused, MAV_MISSION_RESULT " + std::to_string(upload_.result()));
        enter(HitlPhase::kFailed, now_us);
      }
      break;
    case HitlPhase::kStart:
      command(mav::kCmdMissionStart, 0.0f, 0.0f, now_us);
      if (accepted_ && nav_state_ == msg::CommanderStatus::NAV_MISSION)
        enter(HitlPhase::kMission, now_us);
      break;
    case HitlPhase::kMission:  // complete: the commander holds at the route's end
      if (nav_state_ == msg::CommanderStatus::NAV_HOLD) enter(HitlPhase::kLand, now_us);
      break;
    default: break;
  }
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
  } else if (mav::MissionItemReached r{}; from_board && f.decode_as(&r)) {
    reached_.push_back(r.seq);
  } else if (phase_ == HitlPhase::kUpload) {
    upload_.on_frame(f, now_us, to_board());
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
      if (board_lands(now_us)) break;
      if (static_cast<double>(now_us - hold_start_us_) * 1e-6 < o_.hold_s) break;
      if (o_.mission.empty()) {
        enter(HitlPhase::kLand, now_us);
      } else {
        enter(HitlPhase::kUpload, now_us);
        upload_.start(o_.mission.data(), o_.mission.size(), kBoardSystem, kBoardComponent, now_us,
                      to_board());
      }
      break;
    case HitlPhase::kUpload:
    case HitlPhase::kStart:
    case HitlPhase::kMission: fly_mission(now_us); break;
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
          {"mission_items", o_.mission.size()},
          {"mission_items_reached", reached_},
          {"events", ev}};
}

}  // namespace apflight::sitl_app
