// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One wait for every link of the MAVLink module (UDP socket, serial device).
#include <cstdint>

namespace apflight::mavlink {

// Waits up to timeout_us until one of the descriptors is readable; negative ones are skipped
// (a link that is not open), at most four are watched.
void wait_readable(const int* fds, int count, int64_t timeout_us);

}  // namespace apflight::mavlink
