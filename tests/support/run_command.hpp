// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Runs a shell command for a test (a real second process: the foxglove ULog reader, the SITL
// binary) and returns its exit status with stdout and stderr captured.
#include <string>

namespace apflight::test_support {

// Exit status of the command (-1 if it could not be started or did not exit normally).
int run_command(const std::string& command, std::string* output);

}  // namespace apflight::test_support
