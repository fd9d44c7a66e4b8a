// SPDX-License-Identifier: BSD-3-Clause
#include "tests/support/run_command.hpp"

#include <sys/wait.h>

#include <cstdio>

namespace apflight::test_support {

int run_command(const std::string& command, std::string* output) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  char buf[4096];
  while (std::fgets(buf, sizeof(buf), p)) {
    if (output != nullptr) *output += buf;
  }
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace apflight::test_support
