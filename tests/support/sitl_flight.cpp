// SPDX-License-Identifier: BSD-3-Clause
#include "tests/support/sitl_flight.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "tests/support/run_command.hpp"

namespace apflight::test_support {

std::string build_dir() {
  const char* b = std::getenv("APFLIGHT_BUILD_DIR");
  return b ? b : ".";
}

FlightRun fly(const std::string& name, const std::string& args) {
  FlightRun r;
  r.out_dir = build_dir() + "/test_runs/" + name;
  std::filesystem::remove_all(r.out_dir);
  r.exit_code = run_command(
      build_dir() + "/bin/apflight-sitl --quiet --no-plots --out " + r.out_dir + " " + args,
      &r.output);
  std::ifstream f(r.out_dir + "/metrics.json");
  if (f) r.metrics = nlohmann::json::parse(f, nullptr, false);
  return r;
}

}  // namespace apflight::test_support
