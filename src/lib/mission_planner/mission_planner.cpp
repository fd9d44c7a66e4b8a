// SPDX-License-Identifier: BSD-3-Clause
#include "mission_planner/mission_planner.hpp"

#include <algorithm>
#include <cstdio>

#include "planner/replan.hpp"
#include "planner/route.hpp"
#include "trajectory/window.hpp"

namespace apflight::mission_planner {

namespace {
std::string format_fixed(double x, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}
}  // namespace

bool MissionPlanner::build(const Request& request, const planner::StartState& start, int max_pieces,
                           bool in_flight, planner::PlanProblem* problem,
                           planner::Scenario* scenario, bool* whole_route,
                           std::string* error) const {
  planner::ProblemBuildResult pb;
  *whole_route = false;
  *scenario = last_scenario_;
  switch (request.kind) {
    case RequestKind::kMission: {
      const planner::ScenarioLoadResult sc = planner::parse_scenario_yaml(request.scenario_yaml);
      if (!sc.ok) {
        *error = "scenario: " + sc.error;
        return false;
      }
      *scenario = sc.scenario;
      if (sc.scenario.path.type == planner::PathType::kWaypoints) {
        // The route's own checks (bounds, repeated points, turn radius, climb, pieces) first.
        const planner::RouteBuildResult route = planner::make_route(sc.scenario);
        if (!route.ok) {
          *error = route.error;
          return false;
        }
        if (!in_flight) {
          *whole_route = true;
          return true;
        }
        // In flight the route is planned from the moving start as one piece of flight; a hover
        // hold inside it would need the rest-to-rest segments of a ground plan.
        if (route.segments.size() > 1) {
          *error = "a route with holds (hold_s) can be uploaded only before take-off";
          return false;
        }
      }
      pb = in_flight ? planner::make_problem_from_state(sc.scenario, start, max_pieces)
                     : planner::make_problem(sc.scenario);
      break;
    }
    case RequestKind::kGoto:
    case RequestKind::kReturn: {
      if (request.kind == RequestKind::kReturn && !home_ned_m_) {
        *error = "no home: return needs a mission flown first";
        return false;
      }
      const Eigen::Vector3d target =
          request.kind == RequestKind::kReturn ? *home_ned_m_ : request.target_ned_m;
      planner::RouteOptions o = planner::route_options(last_scenario_);
      o.max_pieces = max_pieces;
      pb = planner::make_goto_problem(target, start, o);
      break;
    }
  }
  if (!pb.ok) {
    *error = pb.error;
    return false;
  }
  *problem = pb.problem;
  return true;
}

Outcome MissionPlanner::plan(const Request& request, const ActiveReference& active,
                             const Eigen::Vector3d& hold_point_m) {
  Outcome out;
  const bool in_flight = active.trajectory != nullptr && !active.trajectory->empty();
  planner::StartState start;
  start.position_m = hold_point_m;
  trajectory::PolyTrajectory prefix;
  if (in_flight) {
    const double total_s = active.trajectory->total_duration_s();
    const double handover_s = std::min(active.handover_s, total_s);
    if (!(active.now_s >= 0.0) || !(handover_s > active.now_s)) {
      out.reason = "the active mission ends before the hand-over";
      return out;
    }
    if (!trajectory::append_window(*active.trajectory, active.now_s, handover_s, &prefix)) {
      out.reason = "cannot cut the active trajectory at the hand-over";
      return out;
    }
    start = planner::state_at(*active.trajectory, handover_s);
    out.handover_s = handover_s - active.now_s;
  } else if (!hold_point_m.allFinite()) {
    out.reason = "no valid hold point to plan from";
    return out;
  }
  planner::PlanProblem problem;
  planner::Scenario scenario;
  const int max_pieces = trajectory::kMaxPieces - prefix.num_pieces();
  bool whole_route = false;
  if (!build(request, start, max_pieces, in_flight, &problem, &scenario, &whole_route,
             &out.reason))
    return out;
  const planner::PlanResult r = whole_route ? planner::plan_scenario(scenario)
                                            : planner::plan(problem, scenario.planner, false);
  out.plan_ms = r.plan_ms;
  if (!r.ok) {
    out.reason = "planning failed: " + r.error;
    return out;
  }
  // A new mission slower than the hand-over speed cannot meet its speed bound at once: the
  // plan is planned against it (and so slows down at the deceleration bound), but checked
  // against the faster of the two.
  planner::PlannerConfig check = scenario.planner;
  check.v_max_mps = std::max(check.v_max_mps, start.velocity_mps.norm());
  out.metrics = planner::evaluate_trajectory(r.trajectory, check);
  if (r.plan_ms > limits_.max_plan_ms) {
    out.reason = "plan took " + format_fixed(r.plan_ms, 1) + " ms, more than the " +
                 format_fixed(limits_.max_plan_ms, 1) + " ms allowed";
    return out;
  }
  if (r.metrics.max_violation_frac > limits_.max_violation_frac) {
    out.reason = "the route exceeds the flight envelope by " +
                 format_fixed(100.0 * r.metrics.max_violation_frac, 1) + " % (limit " +
                 format_fixed(100.0 * limits_.max_violation_frac, 1) + " %)";
    return out;
  }
  out.trajectory = prefix;
  if (!trajectory::append_all(r.trajectory, &out.trajectory)) {
    out.reason = "the plan does not fit in 64 pieces after the hand-over";
    return out;
  }
  if (request.kind == RequestKind::kMission) last_scenario_ = scenario;
  out.ok = true;
  return out;
}

}  // namespace apflight::mission_planner
