// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the telemetry streams cost a serial link: the bytes per second of every stream at its
// rate (MAVLink 2 frames at their full payload, unsigned: the worst case, as a zero-trimmed
// payload is only ever shorter) against what the baud rate carries (8N1: 10 bits a byte).
#include <array>
#include <cstddef>

#include "apflight/mavlink/messages.hpp"
#include "mavlink/frame.hpp"
#include "mavlink/stream_schedule.hpp"

namespace apflight::mavlink {

// The bytes of one frame of each message at its full payload, unsigned, summed.
template <class... Messages>
constexpr std::size_t frames_bytes() {
  return ((kHeaderBytesV2 + Messages::kMaxLength + kChecksumBytes) + ...);
}

// The frames one emission of a stream sends (the mavlink module's send_telemetry), in bytes.
std::size_t stream_frame_bytes(Stream s);

struct LinkBudget {
  double needed_bytes_per_s = 0.0;
  double capacity_bytes_per_s = 0.0;
  double load() const {
    return capacity_bytes_per_s > 0.0 ? needed_bytes_per_s / capacity_bytes_per_s : 0.0;
  }
  bool fits() const { return needed_bytes_per_s <= capacity_bytes_per_s; }
};

// Each stream's rate as the MAV_RATE_* parameters set it (the heartbeat at 1 Hz).
std::array<double, StreamSchedule::kCount> configured_stream_rates_hz();

// rates_hz[s]: each stream's rate (<= 0 or not finite: off).
LinkBudget link_budget(const std::array<double, StreamSchedule::kCount>& rates_hz, int baud);

}  // namespace apflight::mavlink
