// SPDX-License-Identifier: BSD-3-Clause
// dds_bridge module: the offboard link. Carries the bus topics listed in msg/dds_topics.yaml to
// DDS (rt/<ns>/fmu/out/<topic>, rate-limited in vehicle time) and from DDS (rt/<ns>/fmu/in/...)
// onto the bus after validation (commands, trajectories, parameter requests), entirely from the
// generated topic table.
//
// It runs in its own normal-priority thread and touches the control loops only through the
// lock-free bus. The rate limit of a telemetry topic is applied on the publisher's side, in the
// bus callback (O(1): a copy into a bounded ring, dropped and counted when full, never blocking),
// so that what goes out is exactly one sample per period of vehicle time even when this thread
// is scheduled late. Its DDS writers never block (a reliable write that cannot be queued fails
// and is counted); inbound work per cycle is bounded (at most kMaxInboundPerCycle samples per topic
// and a token budget of DDS_CMD_RATE per second).
#include <dds/dds.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "bus/topic.hpp"
#include "dds_topics/dds_participant.hpp"
#include "module/module.hpp"
#include "offboard_validation/offboard_validation.hpp"
#include "param/param.hpp"
#include "time/clock.hpp"

namespace apflight::dds_bridge {

namespace ov = offboard_validation;
using msg::VehicleCommand;

namespace {

constexpr auto kCyclePeriod = std::chrono::milliseconds(1);
constexpr uint64_t kStatusPeriodUs = 500000;  // 2 Hz
constexpr uint64_t kStateFreshUs = 500000;    // vehicle_state older than this: no state
// Inbound samples per topic taken from DDS per cycle: bursts stay well inside the bus queues
// (vehicle_command holds 4), so the commander sees every command let through; a burst waits in
// the DDS reader's history for the next cycles.
constexpr int kMaxInboundPerCycle = 2;

constexpr ov::CommandRule kCommandRules[] = {
    {VehicleCommand::CMD_ARM, 0.0, 0.0},
    {VehicleCommand::CMD_DISARM, 0.0, 1.0},  // param[0] > 0.5: force
    {VehicleCommand::CMD_TAKEOFF, 0.0, 100.0},
    {VehicleCommand::CMD_MISSION_START, 0.0, 0.0},
    {VehicleCommand::CMD_HOLD, 0.0, 0.0},
    {VehicleCommand::CMD_LAND, 0.0, 0.0},
    {VehicleCommand::CMD_LINK_HEARTBEAT, 0.0, 0.0},
    {VehicleCommand::CMD_GOTO, -20000.0, 20000.0},  // param[0..2]: N, E, D [m]
    {VehicleCommand::CMD_RETURN, 0.0, 0.0},
};
constexpr int kCommandRuleCount =
    static_cast<int>(sizeof(kCommandRules) / sizeof(kCommandRules[0]));
static_assert(sizeof(msg::DdsBridgeStatus{}.rejected_by_reason) / sizeof(uint32_t) ==
              static_cast<std::size_t>(ov::Reason::kCount));

// Runs on the thread that publishes a rate-limited topic: keeps the samples due at the
// configured rate (vehicle time) in a single-producer single-consumer ring for the bridge.
class RateTap final : public bus::PublishListener {
 public:
  // 1.28 s of vehicle_state at 50 Hz: a bridge thread starved by a busy machine catches up
  // instead of dropping (320 ms of wall time at --time-factor 4).
  static constexpr int kSlots = 64;
  static constexpr std::size_t kMaxSample = 512;

  void configure(bus::TopicBufferBase* buffer, uint64_t period_us) {
    buffer_ = buffer;
    period_us_ = period_us;
  }

  void on_publish() override {
    const uint64_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) >= kSlots) {
      overflows_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    unsigned char* slot = slots_[head % kSlots].data();
    if (buffer_->copy_latest(0, slot) == 0) return;
    uint64_t ts = 0;
    std::memcpy(&ts, slot, sizeof(ts));  // every message starts with uint64 timestamp
    if (next_due_us_ != 0 && ts < next_due_us_ && next_due_us_ - ts <= 10 * period_us_) return;
    // Keep the average rate: the next slot is one period after this one unless we fell behind
    // (or time jumped back: a restarted simulation).
    next_due_us_ = (next_due_us_ != 0 && ts < next_due_us_ + period_us_) ? next_due_us_ + period_us_
                                                                         : ts + period_us_;
    head_.store(head + 1, std::memory_order_release);
  }

  // Bridge thread: the next due sample, or nullptr; release() it after use.
  const unsigned char* front() const {
    const uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return nullptr;
    return slots_[tail % kSlots].data();
  }
  void release() {
    tail_.store(tail_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }
  uint32_t overflows() const { return overflows_.load(std::memory_order_relaxed); }

 private:
  bus::TopicBufferBase* buffer_ = nullptr;
  uint64_t period_us_ = 0;
  uint64_t next_due_us_ = 0;  // publisher thread only
  std::atomic<uint64_t> head_{0};
  std::atomic<uint64_t> tail_{0};
  std::atomic<uint32_t> overflows_{0};
  std::array<std::array<unsigned char, kMaxSample>, kSlots> slots_{};
};

struct Endpoint {
  const dds::TopicEntry* entry = nullptr;
  dds_entity_t topic = 0;
  dds_entity_t endpoint = 0;  // writer (out) or reader (in)
  bus::TopicBufferBase* buffer = nullptr;
  std::optional<bus::RawSubscription> sub;  // out, every message: reads the bus queue
  RateTap* tap = nullptr;                   // out, rate-limited: fed by the publisher
  int instance = -1;                        // in: the bus instance this bridge writes
  double tokens = 0.0;                      // in: samples that may still go on the bus
};

}  // namespace

class DdsBridge final : public module::Module {
 public:
  const char* name() const override { return "dds_bridge"; }

  bool start(const module::StartContext&) override {
    if (param::get_int(param::Id::DDS_EN) == 0) return true;
    dds::vehicle_namespace(param::get_int(param::Id::DDS_VEH_ID), ns_, sizeof(ns_));
    limits_.max_start_distance_m = param::get(param::Id::DDS_TRJ_DIST);
    inbound_rate_hz_ = param::get(param::Id::DDS_CMD_RATE);
    participant_ = dds_create_participant(param::get_int(param::Id::DDS_DOMAIN), nullptr, nullptr);
    if (participant_ < 0) {
      std::fprintf(stderr, "dds_bridge: cannot create a participant: %s\n",
                   dds_strretcode(participant_));
      return false;
    }
    if (dds::kTopicEntryCount > static_cast<int>(endpoints_.size())) {
      std::fprintf(stderr, "dds_bridge: %d topics, room for %zu\n", dds::kTopicEntryCount,
                   endpoints_.size());
      return false;
    }
    std::size_t max_sample = sizeof(msg::DdsBridgeStatus);
    for (int i = 0; i < dds::kTopicEntryCount; ++i) {
      const dds::TopicEntry& e = dds::kTopics[i];
      Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
      ep.entry = &e;
      ep.buffer = &msg::topic_buffer(e.id);
      ep.topic = dds::create_topic(participant_, e, ns_);
      dds_qos_t* qos = dds::create_qos(e.qos);
      if (e.direction == dds::Direction::kOut) {
        ep.endpoint =
            ep.topic < 0 ? ep.topic : dds_create_writer(participant_, ep.topic, qos, nullptr);
        if (e.rate_hz > 0.0) {
          if (e.sample_size > RateTap::kMaxSample || tap_count_ >= static_cast<int>(taps_.size())) {
            std::fprintf(stderr, "dds_bridge: %s: too large or too many rate-limited topics\n",
                         e.name);
            stop();
            return false;
          }
          ep.tap = &taps_[static_cast<std::size_t>(tap_count_++)];
          ep.tap->configure(ep.buffer, static_cast<uint64_t>(1e6 / e.rate_hz));
        } else {
          ep.sub.emplace(*ep.buffer, 0);
        }
      } else {
        ep.endpoint =
            ep.topic < 0 ? ep.topic : dds_create_reader(participant_, ep.topic, qos, nullptr);
        ep.instance = ep.buffer->advertise();
        ep.tokens = inbound_rate_hz_;
      }
      dds_delete_qos(qos);
      if (ep.endpoint < 0 || (e.direction == dds::Direction::kIn && ep.instance < 0)) {
        std::fprintf(stderr, "dds_bridge: %s %s: %s\n",
                     e.direction == dds::Direction::kOut ? "writer" : "reader", e.name,
                     ep.endpoint < 0 ? dds_strretcode(ep.endpoint) : "no free bus instance");
        stop();
        return false;
      }
      max_sample = std::max(max_sample, e.sample_size);
    }
    endpoint_count_ = dds::kTopicEntryCount;
    for (int i = 0; i < endpoint_count_; ++i) {
      Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
      if (ep.tap != nullptr && !ep.buffer->add_listener(0, ep.tap)) {
        std::fprintf(stderr, "dds_bridge: %s: no free bus listener slot\n", ep.entry->name);
        stop();
        return false;
      }
    }
    sample_size_ = (max_sample + 7) & ~static_cast<std::size_t>(7);
    scratch_.assign(sample_size_ * kMaxInboundPerCycle, 0);
    running_.store(true);
    thread_ = std::thread([this] { thread_main(); });
    return true;
  }

  void stop() override {
    for (int i = 0; i < endpoint_count_; ++i) {
      Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
      if (ep.tap != nullptr) ep.buffer->remove_listener(0, ep.tap);
    }
    running_.store(false);
    if (thread_.joinable()) thread_.join();
    if (participant_ > 0) dds_delete(participant_);
    participant_ = 0;
  }

  void print_status(std::FILE* out) const override {
    std::fprintf(out, "dds_bridge: %s, %u out, %u in (%u accepted, %u rejected, %u dropped)\n",
                 participant_ > 0 ? ns_ : "off", status_.samples_out, status_.samples_in,
                 status_.accepted_in, status_.rejected_in, status_.dropped_in);
  }

 private:
  void thread_main() {
    auto next = std::chrono::steady_clock::now();
    auto last_refill = next;
    while (running_.load(std::memory_order_relaxed)) {
      const auto wall = std::chrono::steady_clock::now();
      const double refill_s = std::chrono::duration<double>(wall - last_refill).count();
      last_refill = wall;
      const uint64_t now = time::now_us();
      for (int i = 0; i < endpoint_count_; ++i) {
        Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
        if (ep.entry->direction == dds::Direction::kIn) {
          ep.tokens = std::min(inbound_rate_hz_, ep.tokens + refill_s * inbound_rate_hz_);
          pump_in(ep, now);
        }
      }
      if (status_changed_ || now >= next_status_us_) publish_status(now);
      for (int i = 0; i < endpoint_count_; ++i) {
        Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
        if (ep.entry->direction == dds::Direction::kOut) pump_out(ep);
      }
      next += kCyclePeriod;
      if (next < wall) next = wall + kCyclePeriod;  // fell behind: do not try to catch up
      std::this_thread::sleep_until(next);
    }
  }

  void write(Endpoint& ep, const void* sample) {
    const dds_return_t r = dds_write(ep.endpoint, sample);
    if (r == DDS_RETCODE_OK) {
      ++status_.samples_out;
    } else {
      ++status_.write_failures;
    }
  }

  void pump_out(Endpoint& ep) {
    if (ep.tap != nullptr) {
      for (int n = 0; n < RateTap::kSlots; ++n) {
        const unsigned char* sample = ep.tap->front();
        if (sample == nullptr) break;
        write(ep, sample);
        ep.tap->release();
      }
      return;
    }
    // Every message, in order (bounded by the topic's queue length).
    unsigned char* buf = scratch_.data();
    for (int n = 0; n < ep.buffer->queue_length() && ep.sub->update(buf); ++n) write(ep, buf);
  }

  void pump_in(Endpoint& ep, uint64_t now) {
    void* samples[kMaxInboundPerCycle];
    dds_sample_info_t infos[kMaxInboundPerCycle];
    for (int i = 0; i < kMaxInboundPerCycle; ++i) samples[i] = scratch_.data() + sample_size_ * i;
    const dds_return_t n =
        dds_take(ep.endpoint, samples, infos, kMaxInboundPerCycle, kMaxInboundPerCycle);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      ++status_.samples_in;
      if (ep.tokens < 1.0) {
        ++status_.dropped_in;
        status_changed_ = true;
        continue;
      }
      ep.tokens -= 1.0;
      accept(ep, samples[i], now);
    }
  }

  void accept(Endpoint& ep, void* sample, uint64_t now) {
    ov::Verdict v;
    uint8_t topic = 0;
    uint32_t sequence = 0;
    if (ep.entry->id == msg::TopicId::vehicle_command) {
      auto* c = static_cast<VehicleCommand*>(sample);
      topic = msg::DdsBridgeStatus::TOPIC_VEHICLE_COMMAND;
      sequence = c->sequence;
      v = ov::check_command(c->command, c->param, kCommandRules, kCommandRuleCount);
      c->source = VehicleCommand::SOURCE_OFFBOARD;  // whatever the sender claims
      c->timestamp = now;
    } else if (ep.entry->id == msg::TopicId::trajectory) {
      auto* t = static_cast<msg::Trajectory*>(sample);
      topic = msg::DdsBridgeStatus::TOPIC_TRAJECTORY;
      const ov::TrajectoryView view{t->piece_count,     64, 8, t->duration_s, t->coefficients,
                                    t->start_position_m};
      v = ov::check_trajectory(view, vehicle_position(now), limits_);
      if (v.ok()) {
        // Slots past piece_count are not part of the trajectory: never pass them on.
        std::fill(t->duration_s + t->piece_count, t->duration_s + 64, 0.0);
        std::fill(t->coefficients + t->piece_count * 24, t->coefficients + 64 * 24, 0.0);
        t->timestamp = now;
        // A trajectory from the ground is a mission to start, never a hand-over in flight
        // (only the onboard planner cuts the active reference).
        t->start_time_us = 0;
        t->continues_trajectory_id = 0;
      }
    } else if (ep.entry->id == msg::TopicId::mission_request) {
      auto* m = static_cast<msg::MissionRequest*>(sample);
      topic = msg::DdsBridgeStatus::TOPIC_MISSION_REQUEST;
      sequence = m->sequence;
      v = ov::check_mission_request(m->kind, msg::MissionRequest::KIND_RETURN, m->text_length,
                                    static_cast<long>(sizeof(m->scenario_yaml)), m->target_ned_m);
      if (v.ok()) {
        // The text ends at text_length, whatever follows it in the sample.
        std::fill(m->scenario_yaml + m->text_length, m->scenario_yaml + sizeof(m->scenario_yaml),
                  '\0');
        m->source = VehicleCommand::SOURCE_OFFBOARD;
        m->timestamp = now;
      }
    } else if (ep.entry->id == msg::TopicId::parameter_request) {
      auto* r = static_cast<msg::ParameterRequest*>(sample);
      topic = msg::DdsBridgeStatus::TOPIC_PARAMETER_REQUEST;
      sequence = r->sequence;
      v = ov::check_parameter_request(r->kind, r->name, sizeof(r->name), r->value);
      r->timestamp = now;
    } else {
      // A subscription in dds_topics.yaml without a validation rule is never put on the bus.
      v.reason = ov::Reason::kUnknownCommand;
      std::snprintf(v.text, sizeof(v.text), "no validation rule for %s", ep.entry->name);
    }
    if (!v.ok()) {
      reject(topic, sequence, v, now);
      return;
    }
    ep.buffer->publish(ep.instance, sample);
    ++status_.accepted_in;
  }

  ov::VehiclePosition vehicle_position(uint64_t now) {
    ov::VehiclePosition p;
    msg::VehicleState s{};
    if (state_sub_.copy(&s) && s.position_valid && now - s.timestamp < kStateFreshUs) {
      p.valid = true;
      for (int a = 0; a < 3; ++a) p.position_m[a] = s.position_m[a];
    }
    return p;
  }

  void reject(uint8_t topic, uint32_t sequence, const ov::Verdict& v, uint64_t now) {
    ++status_.rejected_in;
    ++status_.rejected_by_reason[static_cast<int>(v.reason)];
    status_.last_reason = static_cast<uint8_t>(v.reason);
    status_.last_rejected_topic = topic;
    status_.last_rejected_sequence = sequence;
    status_.last_rejected_us = now;
    std::snprintf(status_.last_reason_text, sizeof(status_.last_reason_text), "%s", v.text);
    status_changed_ = true;
  }

  void publish_status(uint64_t now) {
    status_.timestamp = now;
    uint32_t overflows = 0;
    for (int i = 0; i < tap_count_; ++i)
      overflows += taps_[static_cast<std::size_t>(i)].overflows();
    status_.tap_overflows = overflows;
    uint32_t lost = 0;
    for (int i = 0; i < endpoint_count_; ++i) {
      const Endpoint& ep = endpoints_[static_cast<std::size_t>(i)];
      if (ep.sub) lost += ep.sub->lost_count();
    }
    status_.bus_overruns = lost;
    status_pub_.publish(status_);
    next_status_us_ = now + kStatusPeriodUs;
    status_changed_ = false;
  }

  char ns_[32] = {};
  dds_entity_t participant_ = 0;
  std::array<Endpoint, 32> endpoints_{};
  std::array<RateTap, 16> taps_{};
  int tap_count_ = 0;
  int endpoint_count_ = 0;
  std::size_t sample_size_ = 0;
  std::vector<unsigned char> scratch_;
  ov::TrajectoryLimits limits_;
  double inbound_rate_hz_ = 50.0;
  std::atomic<bool> running_{false};
  std::thread thread_;
  msg::DdsBridgeStatus status_{};
  bool status_changed_ = false;
  uint64_t next_status_us_ = 0;
  bus::Subscription<msg::VehicleState> state_sub_{0};
  bus::Publication<msg::DdsBridgeStatus> status_pub_{0};
};

}  // namespace apflight::dds_bridge

APFLIGHT_MODULE(dds_bridge, apflight::dds_bridge::DdsBridge)
