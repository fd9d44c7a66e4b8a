// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory/trajectory_json.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace apflight::trajectory {

using nlohmann::json;

bool trajectory_to_json(const PolyTrajectory& trajectory, const json& planner_params, json* out,
                        std::string* error) {
  const TrajectoryError e = trajectory.validate();
  if (e != TrajectoryError::kNone) {
    if (error) *error = std::string("cannot write trajectory: ") + to_string(e);
    return false;
  }
  if (!planner_params.is_object()) {
    if (error) *error = "cannot write trajectory: planner parameters must be a JSON object";
    return false;
  }
  json pieces = json::array();
  for (int i = 0; i < trajectory.num_pieces(); ++i) {
    const Piece& p = trajectory.piece(i);
    json rows = json::array();
    for (int k = 0; k < kNumCoeffs; ++k) {
      rows.push_back({p.coeffs(k, 0), p.coeffs(k, 1), p.coeffs(k, 2)});
    }
    pieces.push_back({{"duration_s", p.duration_s}, {"coefficients", rows}});
  }
  *out = json{{"format", kTrajectoryFormat},
              {"version", kTrajectoryFormatVersion},
              {"frame", "NED"},
              {"total_duration_s", trajectory.total_duration_s()},
              {"pieces", pieces},
              {"planner", planner_params}};
  return true;
}

bool write_trajectory_file(const std::string& path, const PolyTrajectory& trajectory,
                           const json& planner_params, std::string* error) {
  json j;
  if (!trajectory_to_json(trajectory, planner_params, &j, error)) return false;
  std::ofstream f(path);
  if (!f) {
    if (error) *error = "cannot open '" + path + "' for writing";
    return false;
  }
  f << j.dump(2) << '\n';
  f.close();
  if (!f) {
    if (error) *error = "failed writing '" + path + "'";
    return false;
  }
  return true;
}

namespace {

TrajectoryReadResult fail(std::string msg) {
  TrajectoryReadResult r;
  r.ok = false;
  r.error = std::move(msg);
  return r;
}

// A finite JSON number (integers accepted), else false.
bool finite_number(const json& v, double* out) {
  if (!v.is_number()) return false;
  *out = v.get<double>();
  return std::isfinite(*out);
}

}  // namespace

TrajectoryReadResult trajectory_from_json(const json& j) {
  if (!j.is_object()) return fail("trajectory: top level must be a JSON object");
  static const std::set<std::string> kKeys = {"format",           "version", "frame",
                                              "total_duration_s", "pieces",  "planner"};
  for (const auto& item : j.items()) {
    if (!kKeys.count(item.key())) return fail("trajectory: unknown key '" + item.key() + "'");
  }
  if (!j.contains("format") || !j["format"].is_string() ||
      j["format"].get<std::string>() != kTrajectoryFormat) {
    return fail(std::string("trajectory: missing or wrong \"format\" (expected \"") +
                kTrajectoryFormat + "\")");
  }
  if (!j.contains("version") || !j["version"].is_number_integer()) {
    return fail("trajectory: missing or non-integer \"version\"");
  }
  if (j["version"].get<long long>() != kTrajectoryFormatVersion) {
    return fail("trajectory: unsupported version " + std::to_string(j["version"].get<long long>()) +
                " (this reader understands version " + std::to_string(kTrajectoryFormatVersion) +
                ")");
  }
  if (j.contains("frame") && (!j["frame"].is_string() || j["frame"].get<std::string>() != "NED")) {
    return fail("trajectory: \"frame\" must be \"NED\"");
  }
  if (!j.contains("pieces") || !j["pieces"].is_array()) {
    return fail("trajectory: missing \"pieces\" array");
  }
  const json& pieces = j["pieces"];
  if (pieces.empty()) return fail("trajectory: \"pieces\" is empty");
  if (pieces.size() > static_cast<size_t>(kMaxPieces)) {
    return fail("trajectory: " + std::to_string(pieces.size()) + " pieces exceed the maximum of " +
                std::to_string(kMaxPieces));
  }
  TrajectoryReadResult r;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const std::string where = "trajectory: piece " + std::to_string(i) + ": ";
    const json& p = pieces[i];
    if (!p.is_object()) return fail(where + "must be an object");
    for (const auto& item : p.items()) {
      if (item.key() != "duration_s" && item.key() != "coefficients") {
        return fail(where + "unknown key '" + item.key() + "'");
      }
    }
    double duration_s = 0.0;
    if (!p.contains("duration_s")) return fail(where + "missing \"duration_s\"");
    if (!finite_number(p["duration_s"], &duration_s)) {
      return fail(where + "\"duration_s\" is not a finite number");
    }
    if (duration_s <= 0.0) return fail(where + "\"duration_s\" must be positive");
    if (duration_s > kMaxPieceDuration_s) return fail(where + "\"duration_s\" exceeds 3600 s");
    if (!p.contains("coefficients")) return fail(where + "missing \"coefficients\"");
    const json& rows = p["coefficients"];
    if (!rows.is_array() || rows.size() != static_cast<size_t>(kNumCoeffs)) {
      return fail(where + "\"coefficients\" must be an array of 8 rows");
    }
    PieceCoeffs c;
    for (int k = 0; k < kNumCoeffs; ++k) {
      const json& row = rows[static_cast<size_t>(k)];
      if (!row.is_array() || row.size() != 3) {
        return fail(where + "coefficient row " + std::to_string(k) + " must have 3 numbers");
      }
      for (int d = 0; d < 3; ++d) {
        if (!finite_number(row[static_cast<size_t>(d)], &c(k, d))) {
          return fail(where + "coefficient [" + std::to_string(k) + "][" + std::to_string(d) +
                      "] is not a finite number");
        }
      }
    }
    if (!r.file.trajectory.push_back(duration_s, c))
      return fail(where + to_string(check_piece(duration_s, c)));
  }
  if (j.contains("total_duration_s")) {
    double total = 0.0;
    if (!finite_number(j["total_duration_s"], &total)) {
      return fail("trajectory: \"total_duration_s\" is not a finite number");
    }
    const double sum = r.file.trajectory.total_duration_s();
    if (std::abs(total - sum) > 1e-6 * std::max(1.0, sum)) {
      return fail("trajectory: \"total_duration_s\" disagrees with the sum of piece durations");
    }
  }
  if (j.contains("planner")) {
    if (!j["planner"].is_object()) return fail("trajectory: \"planner\" must be an object");
    r.file.planner_params = j["planner"];
  }
  r.ok = true;
  return r;
}

TrajectoryReadResult parse_trajectory_json(const std::string& text) {
  // allow_exceptions = false: a parse error yields a discarded value instead of throwing.
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) return fail("trajectory: not valid JSON");
  try {
    return trajectory_from_json(j);
  } catch (const std::exception& e) {  // defensive: nlohmann type errors
    return fail(std::string("trajectory: ") + e.what());
  }
}

TrajectoryReadResult read_trajectory_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) return fail("trajectory: cannot open '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  TrajectoryReadResult r = parse_trajectory_json(ss.str());
  if (!r.ok) r.error = path + ": " + r.error;
  return r;
}

}  // namespace apflight::trajectory
