// SPDX-License-Identifier: BSD-3-Clause
#include "mavlink/wait_readable.hpp"

#include <poll.h>

namespace apflight::mavlink {

void wait_readable(const int* fds, int count, int64_t timeout_us) {
  if (timeout_us <= 0) return;
  pollfd p[4];
  int n = 0;
  for (int i = 0; i < count && n < 4; ++i) {
    if (fds[i] >= 0) p[n++] = {fds[i], POLLIN, 0};
  }
  if (n == 0) return;
  ::poll(p, static_cast<nfds_t>(n), static_cast<int>((timeout_us + 999) / 1000));
}

}  // namespace apflight::mavlink
