// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A pseudo-terminal pair for the serial-link tests: the test holds the master side
// (non-blocking), the code under test opens the slave device like a serial port.
#include <string>

namespace apflight::test_support {

class PtyPair {
 public:
  PtyPair();
  ~PtyPair();
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;

  bool ok() const { return master_ >= 0; }
  int master() const { return master_; }
  const std::string& slave() const { return slave_; }  // e.g. /dev/pts/3

 private:
  int master_ = -1;
  std::string slave_;
};

}  // namespace apflight::test_support
