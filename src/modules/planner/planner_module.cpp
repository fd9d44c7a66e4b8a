// SPDX-License-Identifier: BSD-3-Clause
// planner module: onboard mission planning on the lowest-priority work queue (lp_planner), so
// that an optimisation of tens of milliseconds never delays the 400 Hz and 50 Hz loops.
//
// Entry: a mission_request (scenario YAML text, goto, return) on either instance (the DDS
// bridge, the MAVLink mission protocol, the SITL script), or vehicle_command CMD_GOTO /
// CMD_RETURN. Answer: mission_ack (accepted, or refused with the reason) with the sequence of
// the request. An accepted plan is published on `trajectory`:
//   - outside a mission (on the ground, in hold) as a trajectory to start with
//     CMD_MISSION_START;
//   - in a mission as a hand-over: start_time_us = now, continues_trajectory_id = the active
//     trajectory; it equals the active reference up to now + PLN_LEAD_S and continues from its
//     p, v, a, j there. The commander adopts it (trajectory_id in commander_status).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "apflight/msg/topics.hpp"
#include "bus/field_vector.hpp"
#include "bus/topic.hpp"
#include "mission_planner/mission_planner.hpp"
#include "module/module.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"
#include "trajectory_msg/trajectory_msg.hpp"
#include "work_queue/work_queue.hpp"

namespace apflight::planner_module {

namespace {
using msg::MissionRequest;
using CS = msg::CommanderStatus;
// A plan must be on the bus this long before its hand-over (the controllers read it there).
constexpr uint64_t kHandoverMarginUs = 20000;
constexpr int kRequestInstances = msg::TopicTraits<MissionRequest>::kMaxInstances;
constexpr int kCommandInstances = msg::TopicTraits<msg::VehicleCommand>::kMaxInstances;
static_assert(kRequestInstances == 2 && kCommandInstances == 2, "one subscription per instance");
}  // namespace

class PlannerModule final : public module::Module, public wq::WorkItem {
 public:
  PlannerModule() : WorkItem("planner", wq::QueueId::kPlanner) {}
  const char* name() const override { return "planner"; }

  bool start(const module::StartContext&) override {
    for (int i = 0; i < kRequestInstances; ++i) {
      if (!ScheduleOnPublish(bus::topic_storage<MissionRequest>(), i)) return false;
    }
    for (int i = 0; i < kCommandInstances; ++i) {
      if (!ScheduleOnPublish(bus::topic_storage<msg::VehicleCommand>(), i)) return false;
    }
    // The status and the newest trajectory are read when a request arrives (the trajectory
    // topic holds the newest one; this module remembers the ones it publishes).
    return true;
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "planner: %u plans accepted, %u refused\n", accepted_, refused_);
  }

 private:
  struct Pending {
    mission_planner::Request request;
    uint32_t sequence = 0;
    uint8_t kind = 0;
  };

  void Run() override {
    status_sub_.copy(&status_);
    while (trajectory_sub_.update(&incoming_)) remember(incoming_);
    track_home();
    for (auto& sub : request_subs_) {
      while (sub.update(&request_msg_)) handle(from_request(request_msg_));
    }
    msg::VehicleCommand c{};
    for (auto& sub : command_subs_) {
      while (sub.update(&c)) {
        if (c.command == msg::VehicleCommand::CMD_GOTO ||
            c.command == msg::VehicleCommand::CMD_RETURN)
          handle(from_command(c));
      }
    }
  }

  static Pending from_request(const MissionRequest& m) {
    Pending p;
    p.sequence = m.sequence;
    p.kind = m.kind;
    p.request.kind = m.kind == MissionRequest::KIND_GOTO ? mission_planner::RequestKind::kGoto
                     : m.kind == MissionRequest::KIND_RETURN
                         ? mission_planner::RequestKind::kReturn
                         : mission_planner::RequestKind::kMission;
    const size_t n = std::min<size_t>(m.text_length, sizeof(m.scenario_yaml));
    p.request.scenario_yaml.assign(m.scenario_yaml, strnlen(m.scenario_yaml, n));
    p.request.target_ned_m = msg::to_eigen(m.target_ned_m);
    if (m.kind > MissionRequest::KIND_RETURN) p.kind = 255;  // refused in handle()
    return p;
  }

  static Pending from_command(const msg::VehicleCommand& c) {
    Pending p;
    p.sequence = c.sequence;
    const bool go = c.command == msg::VehicleCommand::CMD_GOTO;
    p.kind = go ? MissionRequest::KIND_GOTO : MissionRequest::KIND_RETURN;
    p.request.kind =
        go ? mission_planner::RequestKind::kGoto : mission_planner::RequestKind::kReturn;
    p.request.target_ned_m = Eigen::Vector3d(c.param[0], c.param[1], c.param[2]);
    return p;
  }

  // The last two trajectories seen: the active one and a just-published hand-over.
  void remember(const msg::Trajectory& t) {
    last_id_ = std::max(last_id_, t.trajectory_id);
    for (msg::Trajectory& k : known_) {
      if (k.trajectory_id == t.trajectory_id) {
        k = t;  // our own publication coming back
        return;
      }
    }
    known_[next_known_] = t;
    next_known_ ^= 1;
  }
  const msg::Trajectory* find(uint32_t id) const {
    for (const msg::Trajectory& t : known_) {
      if (t.piece_count > 0 && t.trajectory_id == id) return &t;
    }
    return nullptr;
  }

  // `return` flies back to where the flight's first mission started.
  void track_home() {
    if (!status_.armed) {
      mp_.clear_home();
    } else if (!mp_.has_home() && status_.nav_state == CS::NAV_MISSION) {
      if (const msg::Trajectory* t = find(status_.trajectory_id))
        mp_.set_home(Eigen::Vector3d(t->start_position_m[0], t->start_position_m[1],
                                     t->start_position_m[2]));
    }
  }

  void handle(const Pending& p) {
    mission_planner::Limits lim;
    lim.max_plan_ms = param::get(param::Id::PLN_MAX_MS);
    lim.max_violation_frac = param::get(param::Id::PLN_VIOL_MAX);
    mp_.set_limits(lim);
    if (p.kind == 255) return refuse(p, "unknown mission_request kind");
    const uint64_t now = time::now_us();
    const bool in_mission = status_.nav_state == CS::NAV_MISSION && status_.mission_start_us != 0;
    if (p.request.kind != mission_planner::RequestKind::kMission && !in_mission &&
        status_.nav_state != CS::NAV_HOLD)
      return refuse(p, "goto and return need the vehicle in hold or in a mission");
    mission_planner::ActiveReference active;
    uint64_t handover_us = 0;
    if (in_mission) {
      const msg::Trajectory* t = find(status_.trajectory_id);
      if (t == nullptr ||
          trajectory_msg::from_message(*t, &active_) != trajectory::TrajectoryError::kNone)
        return refuse(p, "the active trajectory is unknown to the planner");
      const uint64_t lead_us = static_cast<uint64_t>(param::get(param::Id::PLN_LEAD_S) * 1e6);
      handover_us = now + lead_us;
      active.trajectory = &active_;
      active.now_s =
          static_cast<double>(static_cast<int64_t>(now - status_.mission_start_us)) * 1e-6;
      active.handover_s = active.now_s + static_cast<double>(lead_us) * 1e-6;
    }
    const Eigen::Vector3d hold = msg::to_eigen(status_.hold_position_m);
    const mission_planner::Outcome o = mp_.plan(p.request, active, hold);
    if (!o.ok) return refuse(p, o.reason.c_str(), o.plan_ms);
    if (in_mission) {
      const uint64_t done_us = time::now_us();
      if (done_us + kHandoverMarginUs > handover_us) {
        char why[96];
        std::snprintf(why, sizeof why,
                      "plan ready %.0f ms after the request, PLN_LEAD_S is %.0f ms",
                      static_cast<double>(done_us - now) * 1e-3,
                      static_cast<double>(handover_us - now) * 1e-3);
        return refuse(p, why, o.plan_ms);
      }
      handover_us = now + static_cast<uint64_t>(std::llround(o.handover_s * 1e6));
    }
    publish(p, o, in_mission ? now : 0, handover_us);
  }

  void publish(const Pending& p, const mission_planner::Outcome& o, uint64_t start_time_us,
               uint64_t handover_us) {
    const uint32_t id = last_id_ + 1;
    if (!trajectory_msg::to_message(o.trajectory, id, time::now_us(), &out_))
      return refuse(p, "the plan does not fit the trajectory message", o.plan_ms);
    out_.start_time_us = start_time_us;
    out_.continues_trajectory_id = start_time_us != 0 ? status_.trajectory_id : 0;
    trajectory_pub_.publish(out_);
    remember(out_);
    ++accepted_;
    ack(p, true, "accepted", o.plan_ms, id, o.trajectory.total_duration_s(), handover_us);
  }

  void refuse(const Pending& p, const char* why, double plan_ms = 0.0) {
    ++refused_;
    ack(p, false, why, plan_ms, 0, 0.0, 0);
  }

  void ack(const Pending& p, bool ok, const char* text, double plan_ms, uint32_t id,
           double duration_s, uint64_t handover_us) {
    msg::MissionAck a{};
    a.timestamp = time::now_us();
    a.sequence = p.sequence;
    a.kind = p.kind;
    a.result = ok ? msg::MissionAck::RESULT_ACCEPTED : msg::MissionAck::RESULT_REFUSED;
    a.plan_ms = plan_ms;
    a.trajectory_id = id;
    a.duration_s = duration_s;
    a.handover_us = handover_us;
    std::snprintf(a.reason_text, sizeof(a.reason_text), "%s", text);
    ack_pub_.publish(a);
  }

  mission_planner::MissionPlanner mp_;
  trajectory::PolyTrajectory active_;
  CS status_{};
  MissionRequest request_msg_{};
  msg::Trajectory incoming_{};
  msg::Trajectory out_{};
  msg::Trajectory known_[2]{};
  int next_known_ = 0;
  uint32_t last_id_ = 0;
  uint32_t accepted_ = 0, refused_ = 0;
  bus::Subscription<MissionRequest> request_subs_[kRequestInstances]{
      bus::Subscription<MissionRequest>{0}, bus::Subscription<MissionRequest>{1}};
  bus::Subscription<msg::VehicleCommand> command_subs_[kCommandInstances]{
      bus::Subscription<msg::VehicleCommand>{0}, bus::Subscription<msg::VehicleCommand>{1}};
  bus::Subscription<CS> status_sub_{0};
  bus::Subscription<msg::Trajectory> trajectory_sub_{0};
  bus::Publication<msg::Trajectory> trajectory_pub_{0};
  bus::Publication<msg::MissionAck> ack_pub_{0};
};

}  // namespace apflight::planner_module

APFLIGHT_MODULE(planner, apflight::planner_module::PlannerModule)
