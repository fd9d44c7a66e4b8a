// SPDX-License-Identifier: BSD-3-Clause
#include "tests/support/pty_pair.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

namespace apflight::test_support {

PtyPair::PtyPair() {
  master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ >= 0 && (grantpt(master_) != 0 || unlockpt(master_) != 0)) {
    ::close(master_);
    master_ = -1;
  }
  if (master_ >= 0) slave_ = ptsname(master_);
}

PtyPair::~PtyPair() {
  if (master_ >= 0) ::close(master_);
}

}  // namespace apflight::test_support
