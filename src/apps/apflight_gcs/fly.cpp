// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_gcs/fly.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>
#include <vector>

#include "bus/field_vector.hpp"
#include "trajectory_msg/trajectory_msg.hpp"

namespace apflight::gcs {

namespace {

using msg::CommanderStatus;
using msg::VehicleCommand;

// Telemetry continuity of vehicle_state in vehicle time: samples, largest gap, gaps over 1.5
// periods of the configured rate.
struct StreamStats {
  uint64_t samples = 0;
  uint64_t first_us = 0;
  uint64_t last_us = 0;
  uint64_t max_gap_us = 0;
  uint64_t gaps = 0;
  uint64_t period_us = 0;
  std::vector<double> gap_times_s;  // vehicle time of the first gaps
  void add(uint64_t t_us) {
    if (samples > 0 && t_us > last_us) {
      const uint64_t gap = t_us - last_us;
      max_gap_us = std::max(max_gap_us, gap);
      if (2 * gap > 3 * period_us) {
        ++gaps;
        if (gap_times_s.size() < 20) gap_times_s.push_back(static_cast<double>(t_us) * 1e-6);
      }
    }
    if (samples == 0) first_us = t_us;
    last_us = t_us;
    ++samples;
  }
  double rate_hz() const {
    return last_us > first_us
               ? static_cast<double>(samples - 1) * 1e6 / static_cast<double>(last_us - first_us)
               : 0.0;
  }
};

class Flight {
 public:
  Flight(GcsLink& link, const trajectory::PolyTrajectory& traj, const FlyOptions& o)
      : link_(link), traj_(traj), o_(o), wall0_(monotonic_us()) {
    const dds::TopicEntry* e = dds::find_entry("vehicle_state", dds::Direction::kOut);
    state_stats_.period_us = e && e->rate_hz > 0 ? static_cast<uint64_t>(1e6 / e->rate_hz) : 0;
  }

  nlohmann::json run() {
    link_.set_observer([this](const Received& r) { on_sample(r); });
    const bool ok = steps();
    link_.set_observer({});
    summary_["ok"] = ok;
    if (!ok) summary_["failure"] = failure_;
    summary_["vehicle"] = link_.vehicle();
    summary_["wall_s"] = static_cast<double>(monotonic_us() - wall0_) * 1e-6;
    summary_["vehicle_state"] = {
        {"samples", state_stats_.samples},
        {"rate_hz", state_stats_.rate_hz()},
        {"max_gap_ms", static_cast<double>(state_stats_.max_gap_us) * 1e-3},
        {"gaps", state_stats_.gaps},
        {"gap_times_s", state_stats_.gap_times_s},
        {"configured_rate_hz", 1e6 / static_cast<double>(state_stats_.period_us)}};
    const double rmse = track_n_ ? std::sqrt(track_sq_ / static_cast<double>(track_n_)) : 0.0;
    summary_["tracking"] = {{"samples", track_n_}, {"rmse_m", rmse}, {"maxae_m", track_max_}};
    summary_["bridge"] = {{"samples_out", link_.bridge.samples_out},
                          {"accepted_in", link_.bridge.accepted_in},
                          {"rejected_in", link_.bridge.rejected_in},
                          {"write_failures", link_.bridge.write_failures},
                          {"tap_overflows", link_.bridge.tap_overflows}};
    return summary_;
  }

 private:
  void say(const char* what) {
    if (o_.verbose) {
      std::printf("apflight-gcs: %s\n", what);
      std::fflush(stdout);
    }
    summary_["steps"].push_back(what);
  }

  // Polls telemetry (statistics, tracking) until done() or the vehicle-time limit.
  bool wait_for(const std::function<bool()>& done, double vehicle_s, const char* what) {
    const uint64_t start_vehicle = link_.state.timestamp;
    for (;;) {
      link_.poll();
      if (done()) return true;
      if (link_.state.timestamp != last_state_us_) {
        last_state_us_ = link_.state.timestamp;
        last_state_wall_us_ = monotonic_us();
      } else if (last_state_wall_us_ != 0 && monotonic_us() - last_state_wall_us_ > 3000000) {
        failure_ = std::string("vehicle telemetry lost while waiting for ") + what;
        return false;
      }
      if (monotonic_us() - wall0_ > static_cast<uint64_t>(o_.max_wall_s * 1e6)) {
        failure_ = std::string("wall-clock limit while waiting for ") + what;
        return false;
      }
      if (start_vehicle != 0 && link_.state.timestamp > start_vehicle &&
          link_.state.timestamp - start_vehicle > static_cast<uint64_t>(vehicle_s * 1e6)) {
        failure_ = std::string("timed out waiting for ") + what;
        return false;
      }
      link_.heartbeat();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void on_sample(const Received& r) {
    if (o_.on_sample) o_.on_sample(r);
    if (r.entry->id == msg::TopicId::log_message) {
      const auto* m = static_cast<const msg::LogMessage*>(r.data);
      const std::string text(m->text, strnlen(m->text, sizeof(m->text)));
      if (o_.verbose) std::printf("  vehicle: %s\n", text.c_str());
      summary_["vehicle_log"].push_back(text);
      return;
    }
    if (r.entry->id != msg::TopicId::vehicle_state) return;
    const auto* s = static_cast<const msg::VehicleState*>(r.data);
    state_stats_.add(s->timestamp);
    if (link_.status.nav_state == CommanderStatus::NAV_MISSION &&
        link_.status.mission_start_us != 0 && s->timestamp >= link_.status.mission_start_us) {
      const double t = static_cast<double>(s->timestamp - link_.status.mission_start_us) * 1e-6;
      if (t <= flown_.total_duration_s()) {
        const Eigen::Vector3d p(s->position_m[0], s->position_m[1], s->position_m[2]);
        const double e = (p - flown_.position(t)).norm();
        track_sq_ += e * e;
        track_max_ = std::max(track_max_, e);
        ++track_n_;
      }
    }
  }

  bool command(uint16_t cmd, double param0, const char* what) {
    const uint32_t seq = link_.send_command(cmd, param0);
    std::string text;
    if (seq == 0) {
      failure_ = std::string(what) + ": DDS write failed";
      return false;
    }
    if (!link_.wait_answer(seq, 10.0, &text)) {
      failure_ = std::string(what) + " refused: " + text;
      return false;
    }
    say((std::string(what) + " accepted").c_str());
    return true;
  }

  bool settle(double s) {
    const uint64_t until = link_.state.timestamp + static_cast<uint64_t>(s * 1e6);
    return wait_for([&] { return link_.state.timestamp >= until; }, s + 5.0, "settling");
  }

  bool steps() {
    if (!wait_for(
            [&] {
              return link_.state.position_valid &&
                     link_.received[static_cast<int>(msg::TopicId::commander_status)] > 0;
            },
            60.0, "a valid state estimate"))
      return false;
    say("vehicle state valid");
    const double height_m = std::max(1.0, -traj_.position(0.0).z() + link_.state.position_m[2]);
    if (!command(VehicleCommand::CMD_ARM, 0.0, "arm")) return false;
    if (!command(VehicleCommand::CMD_TAKEOFF, height_m, "take-off")) return false;
    if (!wait_for([&] { return link_.status.nav_state == CommanderStatus::NAV_HOLD; }, 60.0,
                  "the end of the take-off"))
      return false;
    say("holding after take-off");
    if (!settle(o_.settle_s)) return false;

    const Eigen::Vector3d hold = msg::to_eigen(link_.status.hold_position_m);
    flown_ = translated(traj_, hold - traj_.position(0.0));
    msg::Trajectory m{};
    const uint32_t id = static_cast<uint32_t>(monotonic_us() & 0x7fffffffu) | 1u;
    if (!trajectory_msg::to_message(flown_, id, monotonic_us(), &m)) {
      failure_ = "trajectory does not fit the message";
      return false;
    }
    const uint64_t rejected_before = link_.bridge.last_rejected_us;
    if (!link_.send_trajectory(m)) {
      failure_ = "trajectory upload: DDS write failed";
      return false;
    }
    if (!wait_for(
            [&] {
              return link_.active_trajectory.trajectory_id == id ||
                     (link_.bridge.last_rejected_us != rejected_before &&
                      link_.bridge.last_rejected_topic == msg::DdsBridgeStatus::TOPIC_TRAJECTORY);
            },
            10.0, "the trajectory upload"))
      return false;
    if (link_.active_trajectory.trajectory_id != id) {
      failure_ = std::string("trajectory refused: ") + link_.bridge.last_reason_text;
      return false;
    }
    say("trajectory accepted");
    if (!command(VehicleCommand::CMD_MISSION_START, 0.0, "mission start")) return false;
    if (!wait_for([&] { return link_.status.nav_state == CommanderStatus::NAV_MISSION; }, 5.0,
                  "the mission to begin"))
      return false;
    if (!wait_for([&] { return link_.status.nav_state != CommanderStatus::NAV_MISSION; },
                  flown_.total_duration_s() + 30.0, "the end of the mission"))
      return false;
    summary_["mission_complete"] = static_cast<bool>(link_.status.mission_complete);
    if (!link_.status.mission_complete) {
      failure_ = "mission ended early (nav state " + std::to_string(link_.status.nav_state) + ")";
      return false;
    }
    say("mission complete");
    if (!settle(o_.settle_s)) return false;
    if (!command(VehicleCommand::CMD_LAND, 0.0, "land")) return false;
    if (!wait_for([&] { return !link_.status.armed; }, 120.0, "landing and disarm")) return false;
    say("landed and disarmed");
    return true;
  }

  GcsLink& link_;
  const trajectory::PolyTrajectory& traj_;
  FlyOptions o_;
  uint64_t wall0_;
  uint64_t last_state_us_ = 0;
  uint64_t last_state_wall_us_ = 0;
  trajectory::PolyTrajectory flown_;
  StreamStats state_stats_;
  double track_sq_ = 0.0;
  double track_max_ = 0.0;
  uint64_t track_n_ = 0;
  std::string failure_;
  nlohmann::json summary_;
};

}  // namespace

trajectory::PolyTrajectory translated(const trajectory::PolyTrajectory& t,
                                      const Eigen::Vector3d& offset_m) {
  trajectory::PolyTrajectory out;
  for (int i = 0; i < t.num_pieces(); ++i) {
    trajectory::PieceCoeffs c = t.piece(i).coeffs;
    c.row(0) += offset_m.transpose();
    out.push_back(t.piece(i).duration_s, c);
  }
  return out;
}

nlohmann::json fly(GcsLink& link, const trajectory::PolyTrajectory& trajectory,
                   const FlyOptions& options) {
  Flight f(link, trajectory, options);
  return f.run();
}

}  // namespace apflight::gcs
