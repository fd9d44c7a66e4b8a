// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/pending_commands.hpp"

namespace apflight::mavlink {

bool PendingCommands::add(const PendingCommand& c) {
  for (PendingCommand& s : slots_) {
    if (!s.used) {
      s = c;
      s.used = true;
      return true;
    }
  }
  return false;
}

bool PendingCommands::take(uint32_t sequence, PendingCommand* out) {
  for (PendingCommand& s : slots_) {
    if (s.used && s.sequence == sequence) {
      *out = s;
      s.used = false;
      return true;
    }
  }
  return false;
}

bool PendingCommands::mark_in_progress(uint64_t now_us, uint64_t plan_timeout_us,
                                       PendingCommand* out) {
  for (PendingCommand& s : slots_) {
    if (s.used && s.planned && !s.in_progress && now_us >= s.deadline_us) {
      s.in_progress = true;
      s.deadline_us = s.sent_us + plan_timeout_us;
      *out = s;
      return true;
    }
  }
  return false;
}

bool PendingCommands::take_expired(uint64_t now_us, PendingCommand* out) {
  for (PendingCommand& s : slots_) {
    if (s.used && now_us >= s.deadline_us) {
      *out = s;
      s.used = false;
      return true;
    }
  }
  return false;
}

}  // namespace apflight::mavlink
