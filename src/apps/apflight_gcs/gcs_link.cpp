// SPDX-License-Identifier: BSD-3-Clause
#include "apflight_gcs/gcs_link.hpp"

#include "trajectory_msg/mission_text.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace apflight::gcs {

namespace {
constexpr int kMaxTake = 16;
// 10 Hz: well inside the commander's link timeout (COM_LINK_TOUT, vehicle time) even when a
// simulated vehicle runs several times faster than the wall clock.
constexpr uint64_t kHeartbeatPeriodUs = 100000;
}  // namespace

uint64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1000000u + static_cast<uint64_t>(ts.tv_nsec) / 1000u;
}

GcsLink::~GcsLink() {
  if (participant_ > 0) dds_delete(participant_);
}

bool GcsLink::open(int domain, const std::string& vehicle_ns, double discover_s,
                   std::string* error) {
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0) {
    *error = std::string("cannot create a DDS participant: ") + dds_strretcode(participant_);
    return false;
  }
  ns_ = vehicle_ns;
  if (ns_.empty()) {
    const std::vector<std::string> found = discover(discover_s);
    if (found.empty()) {
      *error = "no vehicle found on DDS domain " + std::to_string(domain);
      return false;
    }
    ns_ = found.front();
  }
  if (!dds::valid_namespace(ns_.c_str())) {
    *error = "invalid vehicle namespace '" + ns_ + "'";
    return false;
  }
  // Start the sequence numbers somewhere this process is unlikely to share with another.
  next_sequence_ = static_cast<uint32_t>(monotonic_us() & 0x7fffffffu) | 1u;
  std::size_t max_size = 0;
  for (int i = 0; i < dds::kTopicEntryCount; ++i) {
    const dds::TopicEntry& e = dds::kTopics[i];
    Endpoint ep{&e, dds::create_topic(participant_, e, ns_.c_str()), 0};
    if (ep.topic < 0) {
      *error = std::string("topic ") + e.name + ": " + dds_strretcode(ep.topic);
      return false;
    }
    dds_qos_t* qos = dds::create_qos(e.qos);
    if (e.direction == dds::Direction::kOut) {
      // Deeper than the writer's history: nothing is lost between two polls of this process.
      dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, e.qos == dds::QosProfile::kState ? 1 : 64);
      ep.endpoint = dds_create_reader(participant_, ep.topic, qos, nullptr);
    } else {
      // The ground side may wait for a reliable write to be accepted.
      dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(200));
      ep.endpoint = dds_create_writer(participant_, ep.topic, qos, nullptr);
    }
    dds_delete_qos(qos);
    if (ep.endpoint < 0) {
      *error = std::string("endpoint ") + e.name + ": " + dds_strretcode(ep.endpoint);
      return false;
    }
    endpoints_.push_back(ep);
    max_size = std::max(max_size, e.sample_size);
  }
  scratch_.assign(((max_size + 7) & ~static_cast<std::size_t>(7)) * kMaxTake, 0);
  return true;
}

std::vector<std::string> GcsLink::discover(double wait_s) {
  std::vector<std::string> found;
  const dds_entity_t reader =
      dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  if (reader < 0) return found;
  const std::string suffix = "/fmu/out/vehicle_state";
  const uint64_t until = monotonic_us() + static_cast<uint64_t>(wait_s * 1e6);
  while (found.empty() && monotonic_us() < until) {
    void* samples[kMaxTake] = {};
    dds_sample_info_t infos[kMaxTake];
    const dds_return_t n = dds_take(reader, samples, infos, kMaxTake, kMaxTake);
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string name = ep->topic_name ? ep->topic_name : "";
      if (name.rfind("rt/", 0) == 0 && name.size() > suffix.size() + 3 &&
          name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
        const std::string ns = name.substr(3, name.size() - suffix.size() - 3);
        if (std::find(found.begin(), found.end(), ns) == found.end()) found.push_back(ns);
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (found.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_delete(reader);
  std::sort(found.begin(), found.end());
  return found;
}

void GcsLink::keep(const dds::TopicEntry& e, const void* data) {
  ++received[static_cast<std::size_t>(e.id)];
  switch (e.id) {
    case msg::TopicId::vehicle_state: std::memcpy(&state, data, sizeof(state)); break;
    case msg::TopicId::commander_status: std::memcpy(&status, data, sizeof(status)); break;
    case msg::TopicId::estimator_status: std::memcpy(&estimator, data, sizeof(estimator)); break;
    case msg::TopicId::aero_estimate: std::memcpy(&aero, data, sizeof(aero)); break;
    case msg::TopicId::wind_estimate: std::memcpy(&wind, data, sizeof(wind)); break;
    case msg::TopicId::mpc_status: std::memcpy(&mpc, data, sizeof(mpc)); break;
    case msg::TopicId::mpc_timing: std::memcpy(&mpc_timing, data, sizeof(mpc_timing)); break;
    case msg::TopicId::dds_bridge_status: std::memcpy(&bridge, data, sizeof(bridge)); break;
    case msg::TopicId::trajectory:
      std::memcpy(&active_trajectory, data, sizeof(active_trajectory));
      break;
    default: break;
  }
}

void GcsLink::handle_answers(const dds::TopicEntry& e, const void* data) {
  if (e.id == msg::TopicId::vehicle_command_ack) {
    const auto* a = static_cast<const msg::VehicleCommandAck*>(data);
    answers_.push_back(
        {a->sequence, a->result == msg::VehicleCommandAck::RESULT_ACCEPTED,
         std::string(a->reason_text, strnlen(a->reason_text, sizeof(a->reason_text)))});
  } else if (e.id == msg::TopicId::mission_ack) {
    const auto* a = static_cast<const msg::MissionAck*>(data);
    const bool ok = a->result == msg::MissionAck::RESULT_ACCEPTED;
    char text[256];
    if (ok) {
      std::snprintf(text, sizeof text, "trajectory %u, %.1f s, planned in %.1f ms%s",
                    a->trajectory_id, a->duration_s, a->plan_ms,
                    a->handover_us != 0 ? ", takes over in flight" : ", start it with `start`");
    } else {
      std::snprintf(text, sizeof text, "%.*s", static_cast<int>(sizeof(a->reason_text)),
                    a->reason_text);
    }
    answers_.push_back({a->sequence, ok, text});
  } else if (e.id == msg::TopicId::dds_bridge_status) {
    const auto* b = static_cast<const msg::DdsBridgeStatus*>(data);
    if (b->last_rejected_us != 0 && b->last_rejected_us != last_rejection_us_ &&
        (b->last_rejected_topic == msg::DdsBridgeStatus::TOPIC_VEHICLE_COMMAND ||
         b->last_rejected_topic == msg::DdsBridgeStatus::TOPIC_PARAMETER_REQUEST ||
         b->last_rejected_topic == msg::DdsBridgeStatus::TOPIC_MISSION_REQUEST)) {
      answers_.push_back(
          {b->last_rejected_sequence, false, std::string("bridge: ") + b->last_reason_text});
    }
    last_rejection_us_ = b->last_rejected_us;
  }
  if (answers_.size() > 64) answers_.erase(answers_.begin(), answers_.end() - 64);
}

int GcsLink::poll(const std::function<void(const Received&)>& on_sample) {
  int total = 0;
  const std::size_t stride = scratch_.size() / kMaxTake;
  for (const Endpoint& ep : endpoints_) {
    if (ep.entry->direction != dds::Direction::kOut) continue;
    void* samples[kMaxTake];
    dds_sample_info_t infos[kMaxTake];
    for (int i = 0; i < kMaxTake; ++i) samples[i] = scratch_.data() + stride * i;
    dds_return_t n;
    while ((n = dds_take(ep.endpoint, samples, infos, kMaxTake, kMaxTake)) > 0) {
      const uint64_t now = monotonic_us();
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        keep(*ep.entry, samples[i]);
        handle_answers(*ep.entry, samples[i]);
        const Received r{ep.entry, samples[i], now};
        if (observer_) observer_(r);
        if (on_sample) on_sample(r);
        ++total;
      }
    }
  }
  return total;
}

bool GcsLink::write(msg::TopicId topic, const void* sample) {
  for (const Endpoint& ep : endpoints_) {
    if (ep.entry->id == topic && ep.entry->direction == dds::Direction::kIn)
      return dds_write(ep.endpoint, sample) == DDS_RETCODE_OK;
  }
  return false;
}

uint32_t GcsLink::send_command(uint16_t command, double param0) {
  const double param[4] = {param0, 0.0, 0.0, 0.0};
  return send_command_params(command, param);
}

uint32_t GcsLink::send_mission_request(uint8_t kind, const std::string& scenario_yaml,
                                       const double (&target_ned_m)[3]) {
  msg::MissionRequest m{};
  if (!trajectory_msg::set_mission_text(scenario_yaml, &m)) return 0;
  m.timestamp = monotonic_us();
  m.kind = kind;
  m.source = msg::VehicleCommand::SOURCE_OFFBOARD;
  m.sequence = next_sequence_++;
  for (int a = 0; a < 3; ++a) m.target_ned_m[a] = target_ned_m[a];
  return write(msg::TopicId::mission_request, &m) ? m.sequence : 0;
}

uint32_t GcsLink::send_command_params(uint16_t command, const double (&param)[4]) {
  msg::VehicleCommand c{};
  c.timestamp = monotonic_us();
  c.command = command;
  for (int i = 0; i < 4; ++i) c.param[i] = param[i];
  c.source = msg::VehicleCommand::SOURCE_OFFBOARD;
  c.sequence = next_sequence_++;
  return write(msg::TopicId::vehicle_command, &c) ? c.sequence : 0;
}

bool GcsLink::send_trajectory(const msg::Trajectory& t) {
  return write(msg::TopicId::trajectory, &t);
}

uint32_t GcsLink::send_parameter_request(uint8_t kind, const std::string& name, uint16_t index,
                                         double value) {
  msg::ParameterRequest r{};
  if (name.size() >= sizeof(r.name)) return 0;
  r.timestamp = monotonic_us();
  r.kind = kind;
  std::memcpy(r.name, name.data(), name.size());
  r.index = index;
  r.value = value;
  r.sequence = next_sequence_++;
  return write(msg::TopicId::parameter_request, &r) ? r.sequence : 0;
}

bool GcsLink::refused_by_bridge(uint32_t sequence, std::string* text) const {
  for (const Answer& a : answers_) {
    if (a.sequence == sequence && !a.accepted) {
      *text = a.text;
      return true;
    }
  }
  return false;
}

bool GcsLink::wait_command_matched(double timeout_s) {
  const uint64_t until = monotonic_us() + static_cast<uint64_t>(timeout_s * 1e6);
  for (const Endpoint& ep : endpoints_) {
    if (ep.entry->direction != dds::Direction::kIn) continue;
    for (;;) {
      dds_publication_matched_status_t st{};
      if (dds_get_publication_matched_status(ep.endpoint, &st) == DDS_RETCODE_OK &&
          st.current_count > 0)
        break;
      if (monotonic_us() >= until) return false;
      poll();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return true;
}

void GcsLink::heartbeat() {
  const uint64_t now = monotonic_us();
  if (now - last_heartbeat_us_ < kHeartbeatPeriodUs) return;
  last_heartbeat_us_ = now;
  send_command(msg::VehicleCommand::CMD_LINK_HEARTBEAT);
}

bool GcsLink::wait_answer(uint32_t sequence, double timeout_s, std::string* text) {
  const uint64_t until = monotonic_us() + static_cast<uint64_t>(timeout_s * 1e6);
  while (monotonic_us() < until) {
    poll();
    for (const Answer& a : answers_) {
      if (a.sequence == sequence) {
        *text = a.text;
        return a.accepted;
      }
    }
    heartbeat();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  *text = "no answer within " + std::to_string(timeout_s) + " s";
  return false;
}

}  // namespace apflight::gcs
