// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Runs a program with an argument vector and waits for it: no shell, so no quoting of paths and
// no interpretation of their characters. For the tools around a flight (log conversion,
// figures), not for the flight loops (it allocates and blocks).
#include <string>
#include <vector>

namespace apflight::process {

struct ProcessResult {
  bool started = false;  // false: the program was not found or could not be executed
  int exit_status = -1;  // the program's exit status; -1 if it did not exit normally
  std::string error;     // why it failed, for the user ("" on exit status 0)
  bool ok() const { return started && exit_status == 0; }
};

// argv[0] is looked up on PATH when it has no '/' (posix_spawnp). The child inherits the
// environment and the standard streams.
ProcessResult run_process(const std::vector<std::string>& argv);

}  // namespace apflight::process
