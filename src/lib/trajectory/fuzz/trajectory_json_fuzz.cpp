// SPDX-License-Identifier: BSD-3-Clause
// Fuzz target: the trajectory file parser (apflight-plan output, --trajectory, uploads).
// Property: any byte string is either rejected with a message or gives a trajectory whose
// samples (position to snap) are finite everywhere and that survives a write/read round trip.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "trajectory/trajectory_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace apflight::trajectory;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const TrajectoryReadResult r = parse_trajectory_json(text);
  if (!r.ok) {
    if (r.error.empty()) std::abort();  // a rejection must say why
    return 0;
  }
  const PolyTrajectory& t = r.file.trajectory;
  const double total = t.total_duration_s();
  if (!std::isfinite(total) || total <= 0.0) std::abort();
  for (int i = 0; i <= 64; ++i) {
    const TrajectorySample s = t.sample(total * static_cast<double>(i) / 64.0);
    if (!s.position_m.allFinite() || !s.velocity_mps.allFinite() ||
        !s.acceleration_mps2.allFinite() || !s.jerk_mps3.allFinite() || !s.snap_mps4.allFinite())
      std::abort();
  }
  nlohmann::json j;
  std::string error;
  if (!trajectory_to_json(t, r.file.planner_params, &j, &error)) std::abort();
  const TrajectoryReadResult again = trajectory_from_json(j);
  if (!again.ok || again.file.trajectory.num_pieces() != t.num_pieces()) std::abort();
  return 0;
}
