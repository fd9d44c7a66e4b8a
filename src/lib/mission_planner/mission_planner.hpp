// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Onboard mission planning: turns a mission request (a scenario YAML text, a goto or a return)
// into the trajectory to fly. On the ground or in hold it plans from rest (the mission is then
// started by CMD_MISSION_START); in a mission it replans from the active reference's state at
// the hand-over time and keeps that reference up to the hand-over, so the reference has no
// step. Knows nothing of topics or threads (the planner module wires it); allocates and runs
// for milliseconds: for a low-priority thread only.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "planner/planner.hpp"
#include "planner/replan.hpp"
#include "planner/scenario.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::mission_planner {

enum class RequestKind { kMission, kGoto, kReturn };

struct Request {
  RequestKind kind = RequestKind::kMission;
  std::string scenario_yaml;                               // kMission
  Eigen::Vector3d target_ned_m = Eigen::Vector3d::Zero();  // kGoto
};

struct Limits {
  double max_plan_ms = 250.0;        // a longer optimisation is refused
  double max_violation_frac = 0.05;  // a plan beyond its bounds by more (1 kHz check) is refused
};

// The reference the vehicle flies when the request arrives, on that trajectory's clock.
struct ActiveReference {
  const trajectory::PolyTrajectory* trajectory = nullptr;  // nullptr: not in a mission
  double now_s = 0.0;                                      // the reference time now
  double handover_s = 0.0;  // the reference time the new plan takes over (> now_s)
};

struct Outcome {
  bool ok = false;
  std::string reason;  // why refused
  trajectory::PolyTrajectory trajectory;
  double plan_ms = 0.0;
  // In flight: the new trajectory starts at the active reference's now_s and reaches the
  // hand-over at this time of its own clock. 0 on the ground.
  double handover_s = 0.0;
  planner::TrajectoryMetrics metrics;
};

class MissionPlanner {
 public:
  void set_limits(const Limits& l) { limits_ = l; }
  // Where `return` flies to (the hover point the first mission departed from).
  void set_home(const Eigen::Vector3d& home_ned_m) { home_ned_m_ = home_ned_m; }
  void clear_home() { home_ned_m_.reset(); }
  bool has_home() const { return home_ned_m_.has_value(); }

  // hold_point_m: where the vehicle hovers outside a mission (the start of a goto or return
  // from hold). Goto and return use the speed and bounds of the last accepted mission.
  Outcome plan(const Request& request, const ActiveReference& active,
               const Eigen::Vector3d& hold_point_m);

 private:
  // *whole_route: a waypoint route uploaded on the ground, planned by planner::plan_scenario
  // (its holds and per-point speed limits included) instead of from *problem.
  bool build(const Request& request, const planner::StartState& start, int max_pieces,
             bool in_flight, planner::PlanProblem* problem, planner::Scenario* scenario,
             bool* whole_route, std::string* error) const;

  Limits limits_;
  std::optional<Eigen::Vector3d> home_ned_m_;
  planner::Scenario last_scenario_;  // defaults until a mission is accepted
};

}  // namespace apflight::mission_planner
