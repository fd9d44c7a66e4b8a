// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the mission protocol state machine on arbitrary message sequences from two ground
// stations, with the clock advancing and planner verdicts in between. Input: records of
// [operation, clock step (10 ms units), 38 payload bytes]. Properties: no crash; every item
// requested or sent is within the mission's bounds; the stored mission never exceeds kMaxItems.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "mavlink/mission_protocol.hpp"

namespace {

using namespace apflight::mavlink;

class CheckingOutbox final : public MissionOutbox {
 public:
  void send_request(const MissionPartner&, uint16_t seq) override {
    if (seq >= MissionProtocol::kMaxItems) std::abort();
  }
  void send_ack(const MissionPartner&, uint8_t, uint8_t) override {}
  void send_count(const MissionPartner&, uint16_t count) override {
    if (count > MissionProtocol::kMaxItems) std::abort();
  }
  void send_item(const MissionPartner&, const MissionItemInt& item) override {
    if (protocol == nullptr || item.seq >= protocol->stored_count()) std::abort();
  }
  bool submit_plan(const char* yaml, bool) override { return yaml != nullptr && yaml[0] != '\0'; }
  void statustext(const char*) override {}
  const MissionProtocol* protocol = nullptr;
};

constexpr std::size_t kRecord = 2 + MissionItemInt::kMaxLength;

// The message decoded from the record's payload, handed to the protocol.
template <class Message, class Handle>
void with(const uint8_t* payload, Handle handle) {
  Message m;
  decode(payload, Message::kMaxLength, &m);
  handle(m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  CheckingOutbox out;
  MissionProtocol p(&out);
  out.protocol = &p;
  p.set_home({47.39, 8.54, 400.0});
  uint64_t now_us = 1'000'000;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    const uint8_t op = data[at];
    now_us += 10'000ULL * data[at + 1];
    const uint8_t* payload = data + at + 2;
    const MissionPartner from{255, 190, (op & 0x80) != 0 ? 1 : 0};
    switch (op & 0x07) {
      case 0:
        with<MissionCount>(payload, [&](const auto& m) { p.on_count(m, from, now_us); });
        break;
      case 1:
        with<MissionItemInt>(payload, [&](const auto& m) { p.on_item(m, from, now_us); });
        break;
      case 2:
        with<MissionRequestList>(payload,
                                 [&](const auto& m) { p.on_request_list(m, from, now_us); });
        break;
      case 3:
        with<MissionRequestInt>(payload, [&](const auto& m) { p.on_request(m, from, now_us); });
        break;
      case 4: with<MissionAck>(payload, [&](const auto& m) { p.on_ack(m, from); }); break;
      case 5:
        with<MissionClearAll>(payload, [&](const auto& m) { p.on_clear_all(m, from); });
        break;
      case 6: p.on_plan_verdict((payload[0] & 1) != 0, "fuzz"); break;
      default: p.tick(now_us); break;
    }
    if (p.stored_count() < 0 || p.stored_count() > MissionProtocol::kMaxItems) std::abort();
  }
  return 0;
}
