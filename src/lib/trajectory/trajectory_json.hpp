// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The trajectory file format ("apflight-trajectory", version 1), written by apflight-plan and
// read by the commander / SITL at set-up time (allocates; not for the flight loops).
//
// {
//   "format": "apflight-trajectory", "version": 1, "frame": "NED",
//   "total_duration_s": 41.2,                         // informational, checked on read
//   "pieces": [ {"duration_s": 1.5, "coefficients": [[cx0, cy0, cz0], ... 8 rows]} ],
//   "planner": { ... }                                // parameters used (free-form object)
// }
// Row k of "coefficients" multiplies s^k, s = local time of the piece in seconds.
#include <nlohmann/json.hpp>
#include <string>

#include "trajectory/poly_trajectory.hpp"

namespace apflight::trajectory {

inline constexpr const char* kTrajectoryFormat = "apflight-trajectory";
inline constexpr int kTrajectoryFormatVersion = 1;

struct TrajectoryFile {
  PolyTrajectory trajectory;
  nlohmann::json planner_params = nlohmann::json::object();
};

struct TrajectoryReadResult {
  bool ok = false;
  std::string error;  // human-readable reason when !ok
  TrajectoryFile file;
};

// Serialises a valid trajectory; returns false with *error set if the trajectory is invalid or
// planner_params is not a JSON object.
bool trajectory_to_json(const PolyTrajectory& trajectory, const nlohmann::json& planner_params,
                        nlohmann::json* out, std::string* error);
// Writes the JSON to path (pretty-printed, doubles at round-trip precision).
bool write_trajectory_file(const std::string& path, const PolyTrajectory& trajectory,
                           const nlohmann::json& planner_params, std::string* error);

// Parses and validates; never throws.
TrajectoryReadResult trajectory_from_json(const nlohmann::json& j);
TrajectoryReadResult parse_trajectory_json(const std::string& text);
TrajectoryReadResult read_trajectory_file(const std::string& path);

}  // namespace apflight::trajectory
