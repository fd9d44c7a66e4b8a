// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The ground side of the offboard link: one DDS participant with a reader for every fmu/out
// topic and a writer for every fmu/in topic of the generated table (msg/dds_topics.yaml),
// keeping the newest telemetry and counting what arrives.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "apflight/msg/topics.hpp"
#include "dds_topics/dds_participant.hpp"

namespace apflight::gcs {

// One received sample: its table entry, its bytes (the bus struct) and the receive time.
struct Received {
  const dds::TopicEntry* entry;
  const void* data;
  uint64_t receive_mono_us;  // CLOCK_MONOTONIC [us]
};

uint64_t monotonic_us();

class GcsLink {
 public:
  GcsLink() = default;
  ~GcsLink();
  GcsLink(const GcsLink&) = delete;
  GcsLink& operator=(const GcsLink&) = delete;

  // Joins the domain. An empty vehicle namespace is discovered (the first vehicle seen within
  // discover_s). False with a message in *error.
  bool open(int domain, const std::string& vehicle_ns, double discover_s, std::string* error);
  const std::string& vehicle() const { return ns_; }

  // Vehicle namespaces publishing fmu/out/vehicle_state on the domain, seen within wait_s.
  std::vector<std::string> discover(double wait_s);

  // Takes everything that arrived; calls the observer and on_sample (either may be empty) for
  // each. Returns the count.
  int poll(const std::function<void(const Received&)>& on_sample = {});
  // Sees every sample any poll() takes (also those taken while waiting for an answer).
  void set_observer(std::function<void(const Received&)> observer) {
    observer_ = std::move(observer);
  }

  // Sends a command (source offboard); returns its sequence number, 0 if the write failed.
  uint32_t send_command(uint16_t command, double param0 = 0.0);
  bool send_trajectory(const msg::Trajectory& t);
  // Sends a parameter request (kind, name or index, value: parameter_request.msg); returns its
  // sequence number, 0 if the name does not fit or the write failed.
  uint32_t send_parameter_request(uint8_t kind, const std::string& name, uint16_t index = 0,
                                  double value = 0.0);
  // The bridge's refusal of a command or parameter request seen by poll(), if any.
  bool refused_by_bridge(uint32_t sequence, std::string* text) const;
  // Sends a mission_request (the scenario YAML text for KIND_MISSION, the target for
  // KIND_GOTO); returns its sequence number (answered in mission_ack), 0 if the write failed
  // or the text does not fit.
  uint32_t send_mission_request(uint8_t kind, const std::string& scenario_yaml,
                                const double (&target_ned_m)[3]);
  // Sends a command with all four parameters.
  uint32_t send_command_params(uint16_t command, const double (&param)[4]);
  // Waits (polling, heartbeating) for the answer to a command: the commander's ack or
  // the bridge's rejection. True if accepted; *text says why not.
  bool wait_answer(uint32_t sequence, double timeout_s, std::string* text);
  // Waits (polling) until the vehicle's readers (commands, trajectories, parameter requests)
  // have matched our writers: with DDS Security that follows the authentication handshake.
  // False at the timeout.
  bool wait_command_matched(double timeout_s);
  // Heartbeat (CMD_LINK_HEARTBEAT) at most every 0.1 s; call often.
  void heartbeat();

  // Newest telemetry (zero until received) and receive counts per topic.
  msg::VehicleState state{};
  msg::CommanderStatus status{};
  msg::EstimatorStatus estimator{};
  msg::AeroEstimate aero{};
  msg::WindEstimate wind{};
  msg::MpcStatus mpc{};
  msg::MpcTiming mpc_timing{};
  msg::DdsBridgeStatus bridge{};
  msg::Trajectory active_trajectory{};
  std::array<uint64_t, msg::kTopicCount> received{};

 private:
  struct Endpoint {
    const dds::TopicEntry* entry;
    dds_entity_t topic;
    dds_entity_t endpoint;
  };
  void keep(const dds::TopicEntry& e, const void* data);
  void handle_answers(const dds::TopicEntry& e, const void* data);
  bool write(msg::TopicId topic, const void* sample);

  dds_entity_t participant_ = 0;
  std::string ns_;
  std::vector<Endpoint> endpoints_;
  std::vector<unsigned char> scratch_;
  uint32_t next_sequence_ = 1;
  uint64_t last_heartbeat_us_ = 0;
  // Answers seen by poll(): sequence -> accepted / text
  struct Answer {
    uint32_t sequence;
    bool accepted;
    std::string text;
  };
  std::vector<Answer> answers_;
  std::function<void(const Received&)> observer_;
  uint64_t last_rejection_us_ = 0;
};

}  // namespace apflight::gcs
