// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// One apflight-sitl flight for a test: a real second process (the binary in
// $APFLIGHT_BUILD_DIR/bin), its exit status, output and metrics.json.
#include <nlohmann/json.hpp>

#include <string>

namespace apflight::test_support {

struct FlightRun {
  int exit_code = -1;
  nlohmann::json metrics;
  std::string out_dir;
  std::string output;
};

// $APFLIGHT_BUILD_DIR, or "." when unset.
std::string build_dir();

// Flies `apflight-sitl --quiet --no-plots --out <build>/test_runs/<name> <args>`.
FlightRun fly(const std::string& name, const std::string& args);

}  // namespace apflight::test_support
