// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the scenario file parser and the planning problem built from it (everything
// apflight-plan and apflight-sitl do with a scenario before the optimiser runs).
// Property: rejected with a message, or a scenario whose problem builds or is rejected with a
// message; never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "planner/route.hpp"
#include "planner/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace apflight::planner;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const ScenarioLoadResult r = parse_scenario_yaml(text);
  if (!r.ok) {
    if (r.error.empty()) std::abort();
    return 0;
  }
  const RouteBuildResult rb = make_route(r.scenario);
  if (!rb.ok && rb.error.empty()) std::abort();
  return 0;
}
