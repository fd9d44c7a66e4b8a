// SPDX-License-Identifier: BSD-3-Clause
#include "planner/planner.hpp"

#include <gtest/gtest.h>
#include <limits>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "planner/planning_cost.hpp"
#include "planner/scenario.hpp"

using namespace apflight::planner;

namespace {
std::string scenario_dir() {
  const char* src = std::getenv("APFLIGHT_SOURCE_DIR");
  return std::string(src ? src : ".") + "/sitl/scenarios";
}
PlanProblem problem_from(const std::string& name, Scenario* sc, const ScenarioOverrides& ov = {}) {
  const auto r = load_scenario_file(scenario_path(scenario_dir(), name), ov);
  EXPECT_TRUE(r.ok) << r.error;
  *sc = r.scenario;
  const auto p = make_problem(r.scenario);
  EXPECT_TRUE(p.ok) << p.error;
  return p.problem;
}
void expect_feasible(const PlanResult& r, const PlannerConfig& cfg, const Eigen::Vector3d& start,
                     const Eigen::Vector3d& end) {
  ASSERT_TRUE(r.ok) << r.error;
  const auto& m = r.metrics;
  EXPECT_LE(m.speed.frac, 0.03);
  EXPECT_LE(m.tangential_acc.frac, 0.03);
  EXPECT_LE(m.omega_x.frac, 0.03);
  EXPECT_LE(m.omega_y.frac, 0.03);
  EXPECT_LE(m.omega_z.frac, 0.03);
  // Rest to rest at the requested points.
  const double t_end = r.trajectory.total_duration_s();
  EXPECT_LT((r.trajectory.position(0.0) - start).norm(), 1e-6);
  EXPECT_LT((r.trajectory.position(t_end) - end).norm(), 1e-6);
  EXPECT_LT(r.trajectory.velocity(0.0).norm(), 1e-6);
  EXPECT_LT(r.trajectory.velocity(t_end).norm(), 1e-6);
  EXPECT_LT(r.trajectory.acceleration(t_end).norm(), 1e-6);
  // The time weight pushes to the speed bound: level flight near V_max.
  EXPECT_GT(m.peak_speed_mps, 0.9 * cfg.v_max_mps);
  EXPECT_GT(m.forward_transition_s, 0.0);
  EXPECT_GT(m.backward_transition_s, 0.0);
}

// The whole chain (corridor map, tau map, MINCO adjoint, flatness Jacobian, quadrature) against
// central differences, with bounds tight enough that every penalty is active somewhere. Returns
// the cost at the checked point.
double check_cost_gradient(const Eigen::Vector3d& wind_ned_mps) {
  Scenario sc;
  PlanProblem p = problem_from("circle", &sc);
  PlannerConfig cfg = sc.planner;
  cfg.v_max_mps = 6.0;
  cfg.a_max_mps2 = 0.8;
  cfg.a_min_mps2 = 0.8;
  cfg.omega_max_radps = Eigen::Vector3d(0.05, 0.2, 0.05);
  cfg.penalty_smoothing = 0.05;
  cfg.wind_ned_mps = wind_ned_mps;
  std::vector<CorridorMap> maps;
  for (const auto& c : p.corridors) maps.emplace_back(enumerate_vertices(c));
  detail::PlanningCost cost(p, cfg, maps);
  std::vector<double> dur(p.initial_durations_s.size());
  for (size_t i = 0; i < dur.size(); ++i)
    dur[i] = p.initial_durations_s[i] * (0.8 + 0.03 * (i % 5));
  Eigen::VectorXd x = cost.initial_point(p, dur);
  std::srand(4);
  x.head(x.size() - static_cast<Eigen::Index>(dur.size())) +=
      0.05 * Eigen::VectorXd::Random(x.size() - static_cast<Eigen::Index>(dur.size()));
  Eigen::VectorXd g, scratch;
  const double f0 = cost(x, g);
  EXPECT_TRUE(std::isfinite(f0));
  if (!std::isfinite(f0)) return f0;
  const double h = 1e-6;
  int checked = 0;
  for (Eigen::Index i = 0; i < x.size(); i += 7) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (cost(xp, scratch) - cost(xm, scratch)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 2e-4 * std::max(1.0, std::abs(fd))) << "component " << i;
    ++checked;
  }
  for (Eigen::Index i = x.size() - static_cast<Eigen::Index>(dur.size()); i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    const double fd = (cost(xp, scratch) - cost(xm, scratch)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 2e-4 * std::max(1.0, std::abs(fd))) << "tau " << i;
  }
  EXPECT_GT(checked, 10);
  Eigen::VectorXd bad = x;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isinf(cost(bad, scratch)));
  EXPECT_TRUE(scratch.allFinite());
  return f0;
}
}  // namespace

TEST(PlanningCost, GradientMatchesFiniteDifferences) {
  check_cost_gradient(Eigen::Vector3d::Zero());
}

// The same check with a wind forecast: the flatness map sees the air velocity v - w, its
// Jacobian's v columns are used unchanged (d(v - w)/dv = I). The wind has a vertical part so
// that every component of the air velocity is shifted.
TEST(PlanningCost, GradientMatchesFiniteDifferencesInWind) {
  const double f_still = check_cost_gradient(Eigen::Vector3d::Zero());
  const double f_wind = check_cost_gradient(Eigen::Vector3d(2.0, -3.0, 0.5));
  // The wind reaches the penalties (a wind ignored by the cost would give the same value).
  EXPECT_GT(std::abs(f_wind - f_still), 1e-3 * std::abs(f_still));
}

TEST(Planner, ShortLineConverges) {
  // A short line: 40 m at 8 m/s.
  const auto r0 = parse_scenario_yaml(
      "name: short\nstart_ned_m: [0, 0, -10]\nspeed_mps: 8\npath: {type: line, length_m: 40, "
      "heading_deg: 30}\n");
  ASSERT_TRUE(r0.ok) << r0.error;
  const auto built = make_problem(r0.scenario);
  ASSERT_TRUE(built.ok);
  const auto r = plan(built.problem, r0.scenario.planner);
  expect_feasible(r, r0.scenario.planner, built.problem.start_ned_m, built.problem.end_ned_m);
  // Stays on the line (corridor boxes are +-2 m / +-0.5 m around it).
  for (double t = 0.0; t < r.trajectory.total_duration_s(); t += 0.1) {
    const Eigen::Vector3d pos = r.trajectory.position(t);
    EXPECT_LT(std::abs(pos.z() + 10.0), 0.6);
  }
}

TEST(Planner, Circle12Converges) {
  Scenario sc;
  ScenarioOverrides ov;
  ov.speed_mps = 12.0;
  const PlanProblem p = problem_from("circle", &sc, ov);
  const auto r = plan(p, sc.planner);
  expect_feasible(r, sc.planner, p.start_ned_m, p.end_ned_m);
  // Follows the 25 m circle (centre 25 m east of the start) within the corridor width.
  const Eigen::Vector3d centre = sc.start_ned_m + Eigen::Vector3d(0, 25, 0);
  for (double t = 0.0; t < r.trajectory.total_duration_s(); t += 0.25) {
    const Eigen::Vector3d d = r.trajectory.position(t) - centre;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), 25.0, 3.0) << "t=" << t;
  }
}

// The 12 m/s circle under a 4 m/s wind towards east (wind_ned_mps from the scenario YAML): the
// reported tangential acceleration and body rates are air-frame values (flatness map on v - w)
// and stay within their bounds, while the speed bound stays on the ground speed. The same
// trajectory evaluated in still air gives different metrics (and breaks the a_t bound), and the
// still-air plan breaks the a_t bound in the air frame, so neither the metrics nor the cost may
// ignore the wind.
TEST(Planner, Circle12InWindHoldsAirFrameBounds) {
  std::ifstream f(scenario_path(scenario_dir(), "circle"));
  std::stringstream yaml;
  yaml << f.rdbuf() << "\nwind_ned_mps: [0, 4, 0]\n";
  ScenarioOverrides ov;
  ov.speed_mps = 12.0;
  const auto loaded = parse_scenario_yaml(yaml.str(), ov);
  ASSERT_TRUE(loaded.ok) << loaded.error;
  const Scenario& sc = loaded.scenario;
  ASSERT_TRUE(sc.planner.wind_ned_mps.isApprox(Eigen::Vector3d(0, 4, 0)));
  const auto built = make_problem(sc);
  ASSERT_TRUE(built.ok) << built.error;
  const PlanProblem& p = built.problem;
  const PlannerConfig& windy = sc.planner;
  PlannerConfig still = windy;
  still.wind_ned_mps.setZero();

  const auto r = plan(p, windy);
  expect_feasible(r, windy, p.start_ned_m, p.end_ned_m);  // air-frame a_t, Omega_B within 3 %
  const TrajectoryMetrics& m = r.metrics;
  EXPECT_LE(m.peak_speed_mps, windy.v_max_mps);  // ground speed (measured 11.84)
  // Head wind on the west side of the circle: air speed about 12 + 4 (measured 15.51).
  EXPECT_GT(m.peak_airspeed_mps, m.peak_speed_mps + 3.0);
  EXPECT_LE(m.peak_tangential_acc_mps2, windy.a_max_mps2 * 1.03);  // measured 2.970
  EXPECT_GE(m.min_tangential_acc_mps2, -windy.a_min_mps2 * 1.03);  // measured -2.980
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(m.peak_abs_omega_radps(i), windy.omega_max_radps(i) * 1.03) << "axis " << i;
  }

  // The same trajectory, metrics in still air (ground velocity into the flatness map).
  const TrajectoryMetrics g = evaluate_trajectory(r.trajectory, still);
  EXPECT_DOUBLE_EQ(g.peak_speed_mps, m.peak_speed_mps);  // ground speed either way
  EXPECT_DOUBLE_EQ(g.peak_airspeed_mps, g.peak_speed_mps);
  // Measured: a_t peak 4.703 (still air) vs 2.970 (air frame); |Omega_x| 0.386 vs 0.814 rad/s.
  EXPECT_GT(std::abs(g.peak_tangential_acc_mps2 - m.peak_tangential_acc_mps2), 0.5);
  EXPECT_GT(std::abs(g.peak_abs_omega_radps.x() - m.peak_abs_omega_radps.x()), 0.2);
  EXPECT_GT(g.tangential_acc.frac, 0.2);  // measured 0.57

  // The still-air plan flown in this wind: its air-frame a_t breaks the bound (measured
  // 0.186 of a_min: -3.56 m/s^2).
  const auto r_still = plan(p, still);
  ASSERT_TRUE(r_still.ok) << r_still.error;
  EXPECT_LE(r_still.metrics.max_violation_frac, 0.03);
  EXPECT_GT(evaluate_trajectory(r_still.trajectory, windy).tangential_acc.frac, 0.1);
}

TEST(Planner, HoverIsConstant) {
  Scenario sc;
  const PlanProblem p = problem_from("hover", &sc);
  const auto r = plan(p, sc.planner);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_DOUBLE_EQ(r.trajectory.total_duration_s(), 20.0);
  EXPECT_TRUE(r.trajectory.position(7.0).isApprox(sc.start_ned_m));
  EXPECT_TRUE(r.trajectory.velocity(7.0).isZero());
  EXPECT_EQ(r.metrics.max_violation_frac, 0.0);
}

TEST(Planner, RejectsBadProblems) {
  Scenario sc;
  PlanProblem p = problem_from("line", &sc);
  PlanProblem bad = p;
  bad.waypoints_ned_m[2] += Eigen::Vector3d(0, 0, 5);  // outside its box
  EXPECT_NE(plan(bad, sc.planner).error.find("outside its corridor"), std::string::npos);
  bad = p;
  bad.start_ned_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(plan(bad, sc.planner).ok);
  bad = p;
  bad.corridors.pop_back();
  EXPECT_FALSE(plan(bad, sc.planner).ok);
  bad = p;
  bad.initial_durations_s[0] = -1.0;
  EXPECT_FALSE(plan(bad, sc.planner).ok);
  PlannerConfig windy = sc.planner;
  windy.wind_ned_mps = Eigen::Vector3d(0, 31, 0);
  EXPECT_NE(plan(p, windy).error.find("wind_ned_mps"), std::string::npos);
  windy.wind_ned_mps.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(validate(windy).find("wind_ned_mps must be finite"), std::string::npos);
  PlannerConfig cfg = sc.planner;
  cfg.v_max_mps = std::numeric_limits<double>::quiet_NaN();
  const auto r = plan(p, cfg);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.trajectory.empty());
}
