// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Commands handed to the vehicle and waiting for its answer: who sent each (to address the
// COMMAND_ACK) and until when the answer may take (then the command failed). Fixed table.
#include <array>
#include <cstdint>

namespace apflight::mavlink {

struct PendingCommand {
  uint32_t sequence = 0;     // of the vehicle command
  uint16_t mav_command = 0;  // MAV_CMD, echoed in COMMAND_ACK
  uint8_t peer = 0;          // index in the peer table (or the module's serial link)
  uint8_t system_id = 0;     // of the sender (COMMAND_ACK target)
  uint8_t component_id = 0;
  uint64_t sent_us = 0;
  uint64_t deadline_us = 0;
  bool used = false;
  bool planned = false;      // answered by the planner's mission_ack (return, goto)
  bool in_progress = false;  // MAV_RESULT_IN_PROGRESS already sent
};

class PendingCommands {
 public:
  static constexpr int kCapacity = 8;
  // False when the table is full (the command is then refused, not sent).
  bool add(const PendingCommand& c);
  // The pending command with this sequence, removed from the table.
  bool take(uint32_t sequence, PendingCommand* out);
  // A planned command (return, goto) at its first deadline: it stays, marked in_progress, its
  // deadline moved to sent_us + plan_timeout_us (answer it MAV_RESULT_IN_PROGRESS). Call before
  // take_expired.
  bool mark_in_progress(uint64_t now_us, uint64_t plan_timeout_us, PendingCommand* out);
  // A command whose deadline passed, removed from the table.
  bool take_expired(uint64_t now_us, PendingCommand* out);

 private:
  std::array<PendingCommand, kCapacity> slots_{};
};

}  // namespace apflight::mavlink
