// SPDX-License-Identifier: BSD-3-Clause
// commander module: the vehicle state machine on the lp_default queue. Runs on every
// vehicle_command and at 50 Hz; publishes commander_status (what to fly), command acks and a
// log_message for every transition.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>

#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "commander/battery_warning.hpp"
#include "commander/commander.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::commander_module {

using commander::Commander;
using commander::State;

namespace {

constexpr uint32_t kIntervalUs = 20000;       // 50 Hz
constexpr uint64_t kStatusPeriodUs = 200000;  // 5 Hz when nothing changes
constexpr double kLandedHeightM = 0.25;       // above the take-off point
constexpr double kLandedSpeedMps = 0.3;

uint8_t nav_state(State s) {
  switch (s) {
    case State::kDisarmed: return msg::CommanderStatus::NAV_DISARMED;
    case State::kArmed: return msg::CommanderStatus::NAV_ARMED;
    case State::kTakeoff: return msg::CommanderStatus::NAV_TAKEOFF;
    case State::kHold: return msg::CommanderStatus::NAV_HOLD;
    case State::kMission: return msg::CommanderStatus::NAV_MISSION;
    case State::kLand: return msg::CommanderStatus::NAV_LAND;
  }
  return msg::CommanderStatus::NAV_DISARMED;
}

commander::CommanderConfig config_from_params() {
  commander::CommanderConfig c;
  c.takeoff_height_m = param::get(param::Id::COM_TKO_HEIGHT);
  c.takeoff_climb_speed_mps = param::get(param::Id::COM_TKO_SPEED);
  c.land_descent_speed_mps = param::get(param::Id::COM_LAND_SPEED);
  c.max_mission_start_distance_m = param::get(param::Id::COM_MIS_DIST);
  c.mpc_failure_land_timeout_s = param::get(param::Id::COM_MPC_LAND_T);
  c.link_loss_action =
      static_cast<commander::LinkLossAction>(param::get_int(param::Id::COM_LINK_ACT));
  c.auto_disarm_delay_s = param::get(param::Id::COM_DISARM_LAND);
  c.hover_hold_handback_speed_mps = param::get(param::Id::COM_HOLD_HB_V);
  return c;
}

}  // namespace

class CommanderModule final : public module::Module, public wq::WorkItem {
 public:
  CommanderModule() : WorkItem("commander", wq::QueueId::kLpDefault) {}
  const char* name() const override { return "commander"; }

  bool start(const module::StartContext&) override {
    if (!reconfigure()) {
      std::fprintf(stderr, "commander: invalid parameters\n");
      return false;
    }
    publish_status(time::now_us());
    for (int i = 0; i < kCommandInstances; ++i) {
      if (!ScheduleOnPublish(bus::topic_storage<msg::VehicleCommand>(), i)) return false;
    }
    return ScheduleOnInterval(kIntervalUs);
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "commander: %s, %u transitions\n", commander::to_string(commander_.state()),
                 transitions_);
  }

 private:
  void Run() override {
    const uint64_t now = time::now_us();
    commander::CommanderStatus s = snapshot(now);
    msg::VehicleCommand cmd{};
    for (auto& sub : command_subs_) {
      while (sub.update(&cmd)) handle(cmd, s);
    }
    if (commander_.state() == State::kDisarmed && param::change_count() != param_changes_seen_) {
      reconfigure();  // parameters changed at run time take effect on the ground
    }
    s = snapshot(now);
    const commander::ControlSource source_before = commander_.control_request().source;
    const std::optional<commander::TransitionEvent> ev = commander_.update(s);
    if (ev) on_transition(*ev, s);
    if (!ev && commander_.state() == State::kHold &&
        source_before == commander::ControlSource::kHover &&
        commander_.control_request().source == commander::ControlSource::kMpc) {
      // The hover controller braked the vehicle (it may have overshot the hold point by the
      // braking distance): the MPC holds where the vehicle is now.
      hold_position_ = s.position_ned_m;
      changed_ = true;
    }
    if (changed_ || now - last_status_us_ >= kStatusPeriodUs) publish_status(now);
    check_battery();
  }

  // A warning each time the flight battery's charge falls through BAT_LOW_THR / BAT_CRIT_THR.
  void check_battery() {
    msg::BatteryStatus b{};
    if (!battery_sub_.update(&b) || !b.connected) return;
    const double remaining = static_cast<double>(b.remaining);
    if (!battery_warning_.update(remaining, param::get(param::Id::BAT_LOW_THR),
                                 param::get(param::Id::BAT_CRIT_THR)))
      return;
    const bool critical = battery_warning_.level() == commander::BatteryWarning::kCritical;
    msg::LogMessage lm{};
    lm.timestamp = b.timestamp;
    lm.severity = critical ? 2 : 4;  // critical, warning
    std::snprintf(lm.text, sizeof(lm.text), "battery %s: %.0f %% remaining, %.2f V",
                  commander::to_string(battery_warning_.level()), 100.0 * remaining,
                  static_cast<double>(b.voltage_v));
    log_pub_.publish(lm);
  }

  bool reconfigure() {
    param_changes_seen_ = param::change_count();
    config_ = config_from_params();
    mpc_timeout_us_ = static_cast<uint64_t>(param::get(param::Id::COM_MPC_TOUT) * 1e6);
    link_timeout_us_ = static_cast<uint64_t>(param::get(param::Id::COM_LINK_TOUT) * 1e6);
    return commander_.configure(config_);
  }

  commander::CommanderStatus snapshot(uint64_t now) {
    commander::CommanderStatus s;
    s.time_us = now;
    state_sub_.copy(&state_);
    const bool have_state = state_.timestamp != 0 && time::age_us(state_.timestamp, now) < 100000;
    s.estimate_valid =
        have_state && state_.attitude_valid && state_.velocity_valid && state_.position_valid;
    s.dead_reckoning = state_.dead_reckoning;
    s.position_ned_m = msg::to_eigen(state_.position_m);
    s.velocity_ned_mps = msg::to_eigen(state_.velocity_mps);
    msg::MpcStatus ms{};
    msg::MpcCommand mc{};
    const bool have_status = mpc_status_sub_.copy(&ms);
    const bool have_cmd = mpc_command_sub_.copy(&mc);
    s.mpc_ok = have_status && (ms.status == msg::MpcStatus::STATUS_OK ||
                               ms.status == msg::MpcStatus::STATUS_QP_MAX_ITER);
    s.mpc_command_fresh =
        have_cmd && mc.valid && time::age_us(mc.timestamp, now) <= mpc_timeout_us_;
    if (trajectory_sub_.update(&trajectory_)) adopt_handover(now);
    if (trajectory_.piece_count > 0) {
      s.trajectory_loaded = trajectory_.piece_count > 0;
      s.trajectory_start_ned_m = msg::to_eigen(trajectory_.start_position_m);
    }
    if (commander_.state() == State::kMission) {
      double total_s = 0.0;
      for (int i = 0; i < trajectory_.piece_count && i < 64; ++i)
        total_s += trajectory_.duration_s[i];
      s.trajectory_complete = static_cast<double>(now - mission_start_us_) * 1e-6 >= total_s;
    }
    s.offboard_link_alive =
        !link_seen_ || time::age_us(last_heartbeat_us_, now) <= link_timeout_us_;
    const double speed = std::sqrt(state_.velocity_mps[0] * state_.velocity_mps[0] +
                                   state_.velocity_mps[1] * state_.velocity_mps[1] +
                                   state_.velocity_mps[2] * state_.velocity_mps[2]);
    s.landed = have_state && (home_down_m_ - state_.position_m[2]) < kLandedHeightM &&
               speed < kLandedSpeedMps;
    return s;
  }

  // A trajectory that continues the active one (a replan in flight) becomes the mission's,
  // on its own clock; it equals the old reference up to its hand-over, so nothing steps.
  void adopt_handover(uint64_t now) {
    if (commander_.state() != State::kMission || trajectory_.start_time_us == 0 ||
        trajectory_.continues_trajectory_id != mission_trajectory_id_)
      return;
    mission_start_us_ = trajectory_.start_time_us;
    mission_trajectory_id_ = trajectory_.trajectory_id;
    changed_ = true;
    msg::LogMessage lm{};
    lm.timestamp = now;
    lm.severity = 6;
    std::snprintf(lm.text, sizeof(lm.text), "commander: hand-over to trajectory %u (from %u)",
                  trajectory_.trajectory_id, trajectory_.continues_trajectory_id);
    log_pub_.publish(lm);
  }

  void handle(const msg::VehicleCommand& c, const commander::CommanderStatus& s) {
    if (c.source == msg::VehicleCommand::SOURCE_OFFBOARD) {
      link_seen_ = true;
      last_heartbeat_us_ = time::now_us();
    }
    if (c.command == msg::VehicleCommand::CMD_LINK_HEARTBEAT) return;
    // Planned and answered (mission_ack) by the planner module.
    if (c.command == msg::VehicleCommand::CMD_GOTO || c.command == msg::VehicleCommand::CMD_RETURN)
      return;
    if (c.command == msg::VehicleCommand::CMD_INJECT_FAILURE) {
      // Acted on by the module that owns the unit (e.g. mpc); only acknowledged here.
      const bool enabled = param::get_bool(param::Id::SYS_FAILURE_EN);
      ack(c, enabled, enabled ? 0 : 254, enabled ? "accepted" : "failure injection disabled");
      return;
    }
    commander::Command cmd;
    switch (c.command) {
      case msg::VehicleCommand::CMD_ARM: cmd.type = commander::CommandType::kArm; break;
      case msg::VehicleCommand::CMD_DISARM:
        cmd.type = commander::CommandType::kDisarm;
        cmd.force = c.param[0] > 0.5;
        break;
      case msg::VehicleCommand::CMD_TAKEOFF: cmd.type = commander::CommandType::kTakeoff; break;
      case msg::VehicleCommand::CMD_MISSION_START:
        cmd.type = commander::CommandType::kMissionStart;
        break;
      case msg::VehicleCommand::CMD_HOLD: cmd.type = commander::CommandType::kHold; break;
      case msg::VehicleCommand::CMD_LAND: cmd.type = commander::CommandType::kLand; break;
      default: ack(c, false, 255, "unknown command"); return;
    }
    if (cmd.type == commander::CommandType::kTakeoff) {
      commander::CommanderConfig cfg = config_;
      if (std::isfinite(c.param[0]) && c.param[0] > 0.0) cfg.takeoff_height_m = c.param[0];
      commander_.configure(cfg);
    }
    const commander::CommandResult r = commander_.handle_command(cmd, s);
    if (r.accepted && cmd.type == commander::CommandType::kArm) {
      // The take-off point, latched by an accepted arm only: a refused arm in the air must not
      // move it (the landed detector measures height above it).
      home_ = s.position_ned_m;
      home_down_m_ = home_.z();
    }
    ack(c, r.accepted, static_cast<uint8_t>(r.reason), r.accepted ? "accepted" : r.message);
    if (r.event) on_transition(*r.event, s);
  }

  void on_transition(const commander::TransitionEvent& ev, const commander::CommanderStatus& s) {
    ++transitions_;
    changed_ = true;
    previous_ = ev.from;
    reason_ = static_cast<uint8_t>(ev.reason);
    entered_us_ = ev.time_us;
    if (ev.to == State::kMission) {
      mission_start_us_ = ev.time_us;
      mission_trajectory_id_ = trajectory_.trajectory_id;
    }
    if (ev.to == State::kHold) {
      // After take-off, hold the point straight above the take-off position (the hover
      // controller's climb drifts horizontally); otherwise hold where the vehicle is.
      hold_position_ = s.position_ned_m;
      if (ev.reason == commander::TransitionReason::kTakeoffComplete) {
        hold_position_ = Eigen::Vector3d(home_.x(), home_.y(), commander_.takeoff_target_down_m());
      }
    }
    msg::LogMessage lm{};
    lm.timestamp = ev.time_us;
    lm.severity = (ev.reason == commander::TransitionReason::kCommand ||
                   ev.reason == commander::TransitionReason::kTakeoffComplete ||
                   ev.reason == commander::TransitionReason::kMissionComplete ||
                   ev.reason == commander::TransitionReason::kLanded)
                      ? 6
                      : 4;
    std::snprintf(lm.text, sizeof(lm.text), "commander: %s -> %s (%s)",
                  commander::to_string(ev.from), commander::to_string(ev.to),
                  commander::to_string(ev.reason));
    log_pub_.publish(lm);
  }

  void ack(const msg::VehicleCommand& c, bool accepted, uint8_t reason, const char* text) {
    msg::VehicleCommandAck a{};
    a.timestamp = time::now_us();
    a.sequence = c.sequence;
    a.command = c.command;
    a.result =
        accepted ? msg::VehicleCommandAck::RESULT_ACCEPTED : msg::VehicleCommandAck::RESULT_REFUSED;
    a.reason = reason;
    std::snprintf(a.reason_text, sizeof(a.reason_text), "%s", text);
    ack_pub_.publish(a);
  }

  void publish_status(uint64_t now) {
    msg::CommanderStatus v{};
    v.timestamp = now;
    v.state_entered_us = entered_us_;
    v.mission_start_us = mission_start_us_;
    for (int i = 0; i < 3; ++i) v.hold_position_m[i] = hold_position_[i];
    v.transition_count = transitions_;
    v.trajectory_id = mission_trajectory_id_;
    v.nav_state = nav_state(commander_.state());
    v.previous_nav_state = nav_state(previous_);
    v.last_reason = reason_;
    const commander::ControlRequest r = commander_.control_request();
    v.control_source = static_cast<uint8_t>(r.source);  // same numbering as CONTROL_*
    v.vertical_mode = r.vertical == commander::HoverVertical::kVerticalSpeed
                          ? msg::CommanderStatus::VERTICAL_SPEED
                          : msg::CommanderStatus::VERTICAL_HOLD_ALTITUDE;
    v.vertical_speed_down_mps = static_cast<float>(r.vertical_speed_down_mps);
    v.takeoff_target_down_m = static_cast<float>(commander_.takeoff_target_down_m());
    v.home_down_m = static_cast<float>(home_down_m_);
    v.armed = commander_.state() != State::kDisarmed;
    v.trajectory_loaded = trajectory_.piece_count > 0;
    v.mission_complete =
        reason_ == static_cast<uint8_t>(commander::TransitionReason::kMissionComplete);
    status_pub_.publish(v);
    last_status_us_ = now;
    changed_ = false;
  }

  Commander commander_;
  commander::CommanderConfig config_;
  uint64_t mpc_timeout_us_ = 60000;
  uint64_t link_timeout_us_ = 2000000;
  bool link_seen_ = false;
  uint64_t last_heartbeat_us_ = 0;
  double home_down_m_ = 0.0;
  Eigen::Vector3d home_ = Eigen::Vector3d::Zero();
  uint64_t entered_us_ = 0;
  uint64_t mission_start_us_ = 0;
  uint32_t mission_trajectory_id_ = 0;
  Eigen::Vector3d hold_position_ = Eigen::Vector3d::Zero();
  State previous_ = State::kDisarmed;
  uint8_t reason_ = 0;
  uint32_t transitions_ = 0;
  bool changed_ = false;
  uint64_t last_status_us_ = 0;
  msg::VehicleState state_{};
  msg::Trajectory trajectory_{};
  static constexpr int kCommandInstances = msg::TopicTraits<msg::VehicleCommand>::kMaxInstances;
  static_assert(kCommandInstances == 2, "one subscription per vehicle_command instance");
  bus::Subscription<msg::VehicleCommand> command_subs_[kCommandInstances]{
      bus::Subscription<msg::VehicleCommand>{0}, bus::Subscription<msg::VehicleCommand>{1}};
  uint32_t param_changes_seen_ = 0;
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Subscription<msg::MpcStatus> mpc_status_sub_{0};
  bus::Subscription<msg::MpcCommand> mpc_command_sub_{0};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
  bus::Subscription<msg::BatteryStatus> battery_sub_{0};
  commander::BatteryWarningLatch battery_warning_;
  bus::Publication<msg::CommanderStatus> status_pub_{0};
  bus::Publication<msg::VehicleCommandAck> ack_pub_{0};
  bus::Publication<msg::LogMessage> log_pub_{0};
};

static_assert(static_cast<int>(commander::ControlSource::kMotorsOff) ==
              msg::CommanderStatus::CONTROL_MOTORS_OFF);
static_assert(static_cast<int>(commander::ControlSource::kIdle) ==
              msg::CommanderStatus::CONTROL_IDLE);
static_assert(static_cast<int>(commander::ControlSource::kHover) ==
              msg::CommanderStatus::CONTROL_HOVER);
static_assert(static_cast<int>(commander::ControlSource::kMpc) ==
              msg::CommanderStatus::CONTROL_MPC);

}  // namespace apflight::commander_module

APFLIGHT_MODULE(commander, apflight::commander_module::CommanderModule)
