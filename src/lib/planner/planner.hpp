// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Aerodynamic-prior-free spatial-temporal trajectory planner (paper Sec. III-B, Algorithm 1):
// GCOPTER-style optimisation of a MINCO s = 4 spline over the intermediate waypoints (each kept
// inside its corridor by a smooth surjection) and the piece durations (through the tau map).
//
//   min  int ||p^(4)||^2 dt + rho T_f + sum of exterior penalties, sampled K + 1 times per
//        piece with trapezoidal weights, on
//          |v| <= V_max,  -a_min <= a_t <= a_max,  |Omega_B,i| <= Omega_max,i
// where a_t and Omega_B come from the coordinated-flight flatness map (flatness::forward), and
// their gradients from flatness::forward_with_jacobian and the MINCO adjoint. With a wind
// forecast w (PlannerConfig::wind_ned_mps, constant) the map is evaluated on the air velocity
// v - w with the ground acceleration and jerk (d(v - w)/dt = dv/dt), so a_t, Omega_B and alpha
// are air-frame quantities; |v| <= V_max stays a bound on the ground speed.
// Set-up / ground-station code: allocates, runs for milliseconds, not for the flight loops.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "flatness/flatness.hpp"
#include "lbfgs/lbfgs.hpp"
#include "planner/corridor.hpp"
#include "trajectory/poly_trajectory.hpp"

namespace apflight::planner {

// L-BFGS stopping rules tuned for this cost: stop when the cost fell by less than 1e-4
// (relative) over the last 3 iterations; tighter tolerances cost ~3x the iterations for
// < 1 % of cost (measured on the 12 m/s circle).
inline lbfgs::Params default_planner_lbfgs() {
  lbfgs::Params p;
  p.mem_size = 8;
  p.past = 3;
  p.delta = 1e-4;
  p.max_iterations = 2000;
  return p;
}

// Largest wind forecast magnitude the planner accepts, m/s (more is taken for a typo).
inline constexpr double kMaxWindSpeed_mps = 30.0;

struct PlannerConfig {
  // Speed bound (the cruise speed the user sets). It bounds the GROUND speed |v|, not the air
  // speed |v - wind_ned_mps|: the user picks how fast the path is flown over the ground.
  double v_max_mps = 10.0;
  double a_max_mps2 = 3.0;  // tangential acceleration bound (forward transition)
  double a_min_mps2 = 3.0;  // tangential deceleration bound, magnitude (backward transition)
  Eigen::Vector3d omega_max_radps{1.5, 2.5, 1.5};  // body-rate bounds (paper's MPC bounds)
  // rho, weight of the total time against the snap energy (m^2/s^7 per s). 100 saturates the
  // speed bound on 25 m circles up to ~15 m/s (rho >= 7 V^8 / R^6 for a circle).
  double time_weight = 100.0;
  int samples_per_piece = 12;  // K: constraint samples per piece (K + 1 points, trapezoidal)
  // Weights of the smoothed-L1 penalties; each constraint is normalised by its bound, so a
  // weight multiplies "fraction of the bound violated" times seconds.
  double weight_speed = 2000.0;
  double weight_tangential_acc = 2000.0;
  double weight_omega = 2000.0;
  double penalty_smoothing = 0.03;  // mu of the smoothed L1 (normalised units)
  // The penalties act on bounds shrunk by this fraction, so sampling gaps and the smoothing
  // band stay inside the true bounds.
  double constraint_margin = 0.015;
  double corridor_norm_weight = 1e3;    // keeps |xi| near 1 for the corridor surjection
  flatness::FlatnessConfig flatness{};  // phi coefficients (planner_phi()) and regularisation
  // Wind forecast (velocity of the air over the ground, NED, m/s; constant in time and space).
  // The flatness map, and so the a_t, Omega_B and alpha constraints and metrics, takes the air
  // velocity v - wind_ned_mps. Zero (the default) reproduces the still-air planner exactly.
  Eigen::Vector3d wind_ned_mps = Eigen::Vector3d::Zero();
  lbfgs::Params lbfgs = default_planner_lbfgs();
  // Budget of CPU time (of the planning thread, thread_cpu_time_ms) for one plan() or
  // plan_scenario() call, ms (0: none). An operator waits for the answer to a mission upload;
  // 2 s is 40x the ~50 ms a 10-waypoint route takes here, so it trips only on a route the
  // optimiser cannot settle (or a far slower CPU). CPU time, not wall time: the planner runs at
  // low priority and a busy CPU must not turn a good route into a refusal. Past it every cost
  // evaluation returns +inf, L-BFGS stops at once and the plan is refused (Refusal::kTimeBudget).
  double time_budget_ms = 2000.0;
};

// Limits of a waypoint route, checked before planning (route.hpp).
struct RouteLimits {
  // Steepest climb or descent of a leg, deg from the horizontal. At 12 m/s, 15 deg is 3.1 m/s of
  // climb and m g sin(15 deg) = 0.26 g of thrust on top of the level-flight thrust, which keeps
  // the wing near its level-flight angle of attack and leaves most of the motors' 2.4 g for
  // control. Steeper height changes are flown in hover: hold at a point, then climb.
  double max_flight_path_angle_deg = 15.0;
  // Bank of a coordinated turn: lateral acceleration g tan(bank). 35 deg (6.9 m/s^2) covers the
  // bundled 25 m circle at 12 m/s (5.8 m/s^2, 30 deg) with a margin.
  double max_bank_deg = 35.0;
};

// Why a plan was refused (PlanResult::refusal), for the operator's acknowledgement.
enum class Refusal {
  kNone,
  kInvalidInput,         // malformed problem or configuration
  kOutOfBounds,          // a waypoint outside the geofence or flight volume
  kRepeatedPoint,        // two consecutive points closer than kMinLegLength_m
  kTurnTooTight,         // the turn needs a radius the corridor and speed do not allow
  kClimbTooSteep,        // a leg steeper than RouteLimits::max_flight_path_angle_deg
  kTooManyPieces,        // more than trajectory::kMaxPieces pieces
  kConstraintViolation,  // the planned trajectory violates a bound by more than 3 %
  kTimeBudget,           // planning exceeded PlannerConfig::time_budget_ms
  kNotConverged,         // the optimiser produced no valid trajectory
};
const char* to_string(Refusal r);

// CPU time consumed by the calling thread, ms (the clock of PlannerConfig::time_budget_ms).
double thread_cpu_time_ms();

// Returns an empty string when cfg is usable, else what is wrong.
std::string validate(const PlannerConfig& cfg);

// The optimisation problem: from start to end (at rest) through M-1 intermediate waypoints.
// The start is at rest too unless a start velocity, acceleration or jerk is given (a replan in
// flight starts from the state of the reference it takes over from, planner/replan.hpp).
struct PlanProblem {
  Eigen::Vector3d start_ned_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_jerk_mps3 = Eigen::Vector3d::Zero();
  Eigen::Vector3d end_ned_m = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> waypoints_ned_m;  // initial guess of the intermediate waypoints
  std::vector<HPolytope> corridors;              // one per intermediate waypoint, must contain it
  std::vector<double> initial_durations_s;       // M entries (empty: trapezoidal speed profile)
  // For a problem with no motion (no waypoints, start == end): length of the hover trajectory.
  double hover_duration_s = 10.0;
  // Speed bound of each piece (M entries, each <= PlannerConfig::v_max_mps); empty: v_max_mps
  // on every piece. Waypoint speed limits bound the pieces that end and start at the point.
  std::vector<double> piece_speed_max_mps;
};

// Appends the intermediate waypoint q and its corridor, the box q +- half_size_m cut by
// flight_volume if there is one, to p. False (p unchanged) if flight_volume excludes q.
bool append_box_waypoint(const Eigen::Vector3d& q, const Eigen::Vector3d& half_size_m,
                         const std::optional<HPolytope>& flight_volume, PlanProblem* p);

struct ConstraintViolation {
  double abs = 0.0;   // largest amount beyond the bound (units of the constraint), 0 if satisfied
  double frac = 0.0;  // abs / bound
};

struct TrajectoryMetrics {
  double total_time_s = 0.0;
  double peak_speed_mps = 0.0;     // ground speed |v|
  double peak_airspeed_mps = 0.0;  // |v - wind_ned_mps|; equals peak_speed_mps in still air
  // Time from rest to first reaching 90 % of the peak speed, and from last leaving 90 % of the
  // peak speed to the end (the transitions between hover and level flight).
  double forward_transition_s = 0.0;
  double backward_transition_s = 0.0;
  // Air-frame quantities (flatness map on v - wind_ned_mps): tangential acceleration dV_a/dt,
  // body rates and angle of attack.
  double peak_tangential_acc_mps2 = 0.0, min_tangential_acc_mps2 = 0.0;
  Eigen::Vector3d peak_abs_omega_radps = Eigen::Vector3d::Zero();
  double min_alpha_rad = 0.0;  // smallest angle of attack (level flight)
  ConstraintViolation speed, tangential_acc, omega_x, omega_y, omega_z;
  double max_violation_frac = 0.0;
  int num_samples = 0;
};

// Dense check of a trajectory against the bounds of cfg with the double-precision flatness map
// (on the air velocity v - cfg.wind_ned_mps; the speed bound on the ground speed).
TrajectoryMetrics evaluate_trajectory(const trajectory::PolyTrajectory& traj,
                                      const PlannerConfig& cfg, double rate_hz = 1000.0);

struct PlanResult {
  bool ok = false;
  std::string error;
  Refusal refusal = Refusal::kNone;  // kNone when ok
  trajectory::PolyTrajectory trajectory;
  lbfgs::Status status = lbfgs::Status::kInvalidParameters;
  int iterations = 0;
  int evaluations = 0;
  double cost = 0.0;
  double plan_ms = 0.0;   // wall time of the optimisation (excludes the dense check)
  double check_ms = 0.0;  // wall time of the dense check (plan_scenario only)
  TrajectoryMetrics metrics;
};

// Plans; on success result.trajectory is valid and, with dense_check, result.metrics holds the
// 1 kHz check of evaluate_trajectory().
PlanResult plan(const PlanProblem& problem, const PlannerConfig& cfg, bool dense_check = true);

}  // namespace apflight::planner
