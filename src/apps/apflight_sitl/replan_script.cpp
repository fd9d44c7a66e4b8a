// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_sitl/replan_script.hpp"

#include <cstdio>
#include <cstring>

#include "time/clock.hpp"
#include "trajectory_msg/mission_text.hpp"

namespace apflight::sitl_app {

namespace {
// Both references are compared just after the hand-over instant, so that the new one is
// sampled on its own plan (a joint belongs to the later piece, and times are rounded).
constexpr double kAfterJointS = 1e-6;
}  // namespace

void ReplanScript::step(uint64_t now_us, uint64_t mission_start_us, const ActiveReference& ref) {
  msg::MissionAck a{};
  while (ack_sub_.update(&a)) on_ack(a, ref);
  if (!enabled() || mission_start_us == 0 || static_cast<int>(events_.size()) >= o_.count) return;
  if (next_us_ == 0) next_us_ = mission_start_us + static_cast<uint64_t>(o_.every_s * 1e6);
  if (now_us < next_us_) return;
  next_us_ = now_us + static_cast<uint64_t>(o_.every_s * 1e6);
  request_ = msg::MissionRequest{};
  request_.timestamp = time::now_us();
  request_.kind = msg::MissionRequest::KIND_MISSION;
  request_.source = msg::VehicleCommand::SOURCE_CLI;
  request_.sequence = static_cast<uint32_t>(events_.size()) + 1;
  trajectory_msg::set_mission_text(o_.mission_yaml, &request_);  // main() checked its length
  request_pub_.publish(request_);
  Event e;
  e.sequence = request_.sequence;
  e.sent_us = now_us;
  events_.push_back(e);
}

void ReplanScript::on_ack(const msg::MissionAck& a, const ActiveReference& ref) {
  if (a.sequence == 0 || a.sequence > events_.size()) return;
  Event& e = events_[a.sequence - 1];
  e.answered = true;
  e.accepted = a.result == msg::MissionAck::RESULT_ACCEPTED;
  e.reason = a.reason_text;
  e.plan_ms = a.plan_ms;
  e.handover_us = a.handover_us;
  if (!e.accepted || a.handover_us == 0) return;
  uint32_t old_id = ref.status().trajectory_id;
  uint64_t old_start_us = ref.status().mission_start_us;
  if (old_id == a.trajectory_id) {  // the commander adopted it already
    old_id = ref.previous_id();
    old_start_us = ref.previous_start_us();
  }
  uint64_t new_start_us = 0;
  const trajectory::PolyTrajectory* old_t = ref.find(old_id);
  const trajectory::PolyTrajectory* new_t = ref.find(a.trajectory_id, &new_start_us);
  if (old_t == nullptr || new_t == nullptr || new_start_us == 0) return;
  const auto o =
      old_t->sample(static_cast<double>(a.handover_us - old_start_us) * 1e-6 + kAfterJointS);
  const auto n =
      new_t->sample(static_cast<double>(a.handover_us - new_start_us) * 1e-6 + kAfterJointS);
  e.speed_mps = o.velocity_mps.norm();
  e.jump_pos_m = (n.position_m - o.position_m).norm();
  e.jump_vel_mps = (n.velocity_mps - o.velocity_mps).norm();
  e.jump_acc_mps2 = (n.acceleration_mps2 - o.acceleration_mps2).norm();
  e.jump_measured = true;
}

void ReplanScript::add_tracking(uint64_t now_us, double error_m) {
  for (Event& e : events_) {
    if (e.accepted && e.handover_us != 0 && now_us >= e.handover_us &&
        now_us <= e.handover_us + static_cast<uint64_t>(kAfterHandoverS * 1e6))
      e.error_after_m.add(error_m);
  }
}

nlohmann::json ReplanScript::to_json() const {
  nlohmann::json a = nlohmann::json::array();
  for (const Event& e : events_) {
    a.push_back({{"sequence", e.sequence},
                 {"sent_s", static_cast<double>(e.sent_us) * 1e-6},
                 {"answered", e.answered},
                 {"accepted", e.accepted},
                 {"reason", e.reason},
                 {"plan_ms", e.plan_ms},
                 {"handover_s", static_cast<double>(e.handover_us) * 1e-6},
                 {"handover_speed_mps", e.speed_mps},
                 {"jump_measured", e.jump_measured},
                 {"jump_position_m", e.jump_pos_m},
                 {"jump_velocity_mps", e.jump_vel_mps},
                 {"jump_acceleration_mps2", e.jump_acc_mps2},
                 {"after_handover_s", kAfterHandoverS},
                 {"after_handover_samples", e.error_after_m.n},
                 {"after_handover_rmse_m", e.error_after_m.rms()},
                 {"after_handover_maxae_m", e.error_after_m.max}});
  }
  return a;
}

void ReplanScript::print(std::FILE* out) const {
  for (const Event& e : events_) {
    if (!e.accepted) {
      std::fprintf(out, "  replan %u: %s (%s)\n", e.sequence, e.answered ? "REFUSED" : "NO ANSWER",
                   e.reason.c_str());
      continue;
    }
    std::fprintf(out,
                 "  replan %u: plan %.1f ms, hand-over at %.1f m/s, jump %.1e m, %.1e m/s, %.1e "
                 "m/s^2; next %.0f s: RMSE %.3f m, MaxAE %.3f m\n",
                 e.sequence, e.plan_ms, e.speed_mps, e.jump_pos_m, e.jump_vel_mps, e.jump_acc_mps2,
                 kAfterHandoverS, e.error_after_m.rms(), e.error_after_m.max);
  }
}

}  // namespace apflight::sitl_app
