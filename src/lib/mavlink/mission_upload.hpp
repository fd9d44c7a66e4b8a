// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The MAVLink mission protocol, ground-station side of an upload
// (https://mavlink.io/en/services/mission.html): MISSION_COUNT, then each MISSION_ITEM_INT the
// vehicle asks for (MISSION_REQUEST_INT), until its MISSION_ACK. The vehicle drives the item
// requests and their retries; this side repeats MISSION_COUNT until the first request, and the
// last item if the verdict does not come (the vehicle answers a repeated last item with its ACK
// again). No sockets, no clock: the caller passes the time and a send function that takes a
// MissionCount or a MissionItemInt.
#include <array>
#include <cstddef>
#include <cstdint>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/mav_enums.hpp"
#include "mavlink/mission_protocol.hpp"

namespace apflight::mavlink {

class MissionUpload {
 public:
  enum class State : uint8_t { kIdle, kSending, kAccepted, kRefused, kTimedOut };
  static constexpr uint64_t kRetryUs = 1'000'000;  // no request for the count: sent again
  // The vehicle's own planning time, and a margin for the link.
  static constexpr uint64_t kVerdictTimeoutUs = MissionProtocol::kPlanTimeoutUs + 2'000'000;
  static constexpr int kMaxRetries = 5;

  // Starts an upload of items[0 .. count) (at most MissionProtocol::kMaxItems; false and
  // nothing sent for more or none) to the vehicle's system and component.
  template <class Send>
  bool start(const MissionItemInt* items, std::size_t count, uint8_t target_system,
             uint8_t target_component, uint64_t now_us, Send&& send) {
    if (count == 0 || count > items_.size()) return false;
    for (std::size_t i = 0; i < count; ++i) items_[i] = items[i];
    count_ = count;
    system_ = target_system;
    component_ = target_component;
    state_ = State::kSending;
    requested_ = false;
    last_sent_ = 0;
    retries_ = 0;
    result_ = 0;
    send_count(now_us, send);
    return true;
  }

  // A frame from the link: the vehicle's requests and its ACK (others are ignored).
  template <class Send>
  void on_frame(const Frame& f, uint64_t now_us, Send&& send) {
    if (state_ != State::kSending || f.system_id != system_) return;
    MissionRequestInt r{};
    MissionAck a{};
    if (f.decode_as(&r) && r.mission_type == kMissionTypeMission && r.seq < count_) {
      requested_ = true;
      retries_ = 0;
      send_item(r.seq, now_us, send);
    } else if (f.decode_as(&a) && a.mission_type == kMissionTypeMission && requested_) {
      result_ = a.type;
      state_ = a.type == kMissionAccepted ? State::kAccepted : State::kRefused;
    }
  }

  template <class Send>
  void tick(uint64_t now_us, Send&& send) {
    if (state_ != State::kSending || now_us < deadline_us_) return;
    if (++retries_ > kMaxRetries) {
      state_ = State::kTimedOut;
      return;
    }
    if (!requested_) {
      send_count(now_us, send);
    } else {
      send_item(last_sent_, now_us, send);
    }
  }

  State state() const { return state_; }
  bool done() const { return state_ != State::kIdle && state_ != State::kSending; }
  uint8_t result() const { return result_; }  // MAV_MISSION_RESULT of the vehicle's ACK

 private:
  template <class Send>
  void send_count(uint64_t now_us, Send& send) {
    MissionCount c{};
    c.count = static_cast<uint16_t>(count_);
    c.target_system = system_;
    c.target_component = component_;
    c.mission_type = kMissionTypeMission;
    send(c);
    deadline_us_ = now_us + kRetryUs;
  }
  template <class Send>
  void send_item(uint16_t seq, uint64_t now_us, Send& send) {
    MissionItemInt it = items_[seq];
    it.seq = seq;
    it.target_system = system_;
    it.target_component = component_;
    it.mission_type = kMissionTypeMission;
    send(it);
    last_sent_ = seq;
    // After the last item the vehicle plans before it answers.
    deadline_us_ = now_us + (seq + 1u == count_ ? kVerdictTimeoutUs : kRetryUs);
  }

  std::array<MissionItemInt, MissionProtocol::kMaxItems> items_{};
  std::size_t count_ = 0;
  uint8_t system_ = 1, component_ = 1;
  State state_ = State::kIdle;
  bool requested_ = false;
  uint16_t last_sent_ = 0;
  int retries_ = 0;
  uint64_t deadline_us_ = 0;
  uint8_t result_ = 0;
};

}  // namespace apflight::mavlink
