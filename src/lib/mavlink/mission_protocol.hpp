// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The MAVLink mission protocol, vehicle side (https://mavlink.io/en/services/mission.html):
// upload (MISSION_COUNT, MISSION_REQUEST_INT / MISSION_ITEM_INT, MISSION_ACK), download
// (MISSION_REQUEST_LIST, MISSION_COUNT, MISSION_REQUEST_INT / MISSION_ITEM_INT, MISSION_ACK)
// and clear (MISSION_CLEAR_ALL). One transaction at a time: another ground station gets
// MAV_MISSION_DENIED until it ends. An uploaded mission is converted (mission_to_scenario) and
// handed to the planner; the final MISSION_ACK is the planner's verdict. Only accepted missions
// replace the stored one (which a download returns).
//
// No sockets, no clock: the caller passes the time and an Outbox that sends; timeouts and
// retries follow from tick(). Fixed storage, no heap outside the conversion.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/telemetry.hpp"

namespace apflight::mavlink {

// Who a transaction is with: the sender's ids and the link peer its answers go to.
struct MissionPartner {
  uint8_t system_id = 0;
  uint8_t component_id = 0;
  int peer = 0;
  bool operator==(const MissionPartner&) const = default;
};

class MissionOutbox {
 public:
  virtual void send_request(const MissionPartner& to, uint16_t seq) = 0;
  virtual void send_ack(const MissionPartner& to, uint8_t result, uint8_t mission_type) = 0;
  virtual void send_count(const MissionPartner& to, uint16_t count) = 0;
  virtual void send_item(const MissionPartner& to, const MissionItemInt& item) = 0;
  // Hands the scenario to the planner; false when it cannot be sent (then the upload fails).
  virtual bool submit_plan(const char* scenario_yaml, bool land_at_end) = 0;
  virtual void statustext(const char* text) = 0;

 protected:
  ~MissionOutbox() = default;
};

struct MissionProtocolStats {
  uint32_t uploads_accepted = 0;
  uint32_t uploads_refused = 0;  // by the conversion or the planner
  uint32_t denied = 0;           // a second ground station during a transaction
  uint32_t timeouts = 0;         // transactions abandoned after the retries
  uint32_t malformed = 0;        // out-of-sequence items, unexpected or bad messages
};

class MissionProtocol {
 public:
  static constexpr int kMaxItems = 64;
  static constexpr uint64_t kRetryTimeoutUs = 250'000;  // re-request an item not received
  static constexpr int kMaxRetries = 5;
  static constexpr uint64_t kDownloadTimeoutUs = 5'000'000;  // no request: the GCS went away
  static constexpr uint64_t kPlanTimeoutUs = 10'000'000;     // no verdict from the planner

  explicit MissionProtocol(MissionOutbox* out) : out_(out) {}
  void set_home(const Home& home) { home_ = home; }
  // The hover point of a vehicle in the air (an upload then starts there); empty on the ground.
  void set_start(const std::optional<Eigen::Vector3d>& start_ned_m) { start_ned_m_ = start_ned_m; }

  void on_count(const MissionCount& m, const MissionPartner& from, uint64_t now_us);
  void on_item(const MissionItemInt& m, const MissionPartner& from, uint64_t now_us);
  void on_request_list(const MissionRequestList& m, const MissionPartner& from, uint64_t now_us);
  void on_request(const MissionRequestInt& m, const MissionPartner& from, uint64_t now_us);
  void on_ack(const MissionAck& m, const MissionPartner& from);
  void on_clear_all(const MissionClearAll& m, const MissionPartner& from);
  // The planner's answer to the last submit_plan().
  void on_plan_verdict(bool accepted, const char* reason);
  void tick(uint64_t now_us);

  bool idle() const { return state_ == State::kIdle; }
  bool planning() const { return state_ == State::kPlanning; }
  int stored_count() const { return stored_count_; }
  const MissionItemInt& stored_item(int i) const { return stored_[static_cast<std::size_t>(i)]; }
  const MissionItemInt* stored_items() const { return stored_.data(); }
  const MissionProtocolStats& stats() const { return stats_; }

 private:
  enum class State : uint8_t { kIdle, kReceiving, kPlanning, kSending };

  // False (and MAV_MISSION_DENIED to `from`) when another partner's transaction is open.
  bool admit(const MissionPartner& from, uint8_t mission_type);
  void request_next(uint64_t now_us);
  void finish_upload(uint64_t now_us);
  void end_upload(uint8_t result, const char* reason);

  MissionOutbox* out_;
  Home home_;
  std::optional<Eigen::Vector3d> start_ned_m_;
  State state_ = State::kIdle;
  MissionPartner partner_;
  std::array<MissionItemInt, kMaxItems> incoming_{};
  std::array<MissionItemInt, kMaxItems> stored_{};
  int incoming_count_ = 0;
  int next_seq_ = 0;
  int stored_count_ = 0;
  int retries_ = 0;
  uint64_t deadline_us_ = 0;
  // The last upload's partner and result, re-sent if its last item arrives again (the ACK lost).
  MissionPartner last_upload_partner_;
  uint8_t last_upload_result_ = 0;
  bool last_upload_done_ = false;
  MissionProtocolStats stats_;
};

}  // namespace apflight::mavlink
