// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include <string>

#include "planner/planner.hpp"
#include "planner/route.hpp"
#include "planner/scenario.hpp"

namespace {

// Optimisation only (no dense check): the 12 m/s, 25 m circle from sitl/scenarios/circle.yaml.
void BM_PlanCircle12(benchmark::State& state) {
  const std::string path = std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios/circle.yaml";
  apflight::planner::ScenarioOverrides ov;
  ov.speed_mps = 12.0;
  const auto sc = apflight::planner::load_scenario_file(path, ov);
  if (!sc.ok) {
    state.SkipWithError(sc.error.c_str());
    return;
  }
  const auto built = apflight::planner::make_problem(sc.scenario);
  int iterations = 0;
  for (auto _ : state) {
    const auto r = apflight::planner::plan(built.problem, sc.scenario.planner, false);
    if (!r.ok) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["lbfgs_iterations"] = iterations;
}
BENCHMARK(BM_PlanCircle12)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The whole onboard answer to a mission (route checks, optimisation of every segment, the 1 kHz
// check that accepts or refuses it): sitl/scenarios/mission10.yaml, 10 waypoints at 12 m/s.
void BM_PlanMission10(benchmark::State& state) {
  const std::string path = std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios/mission10.yaml";
  const auto sc = apflight::planner::load_scenario_file(path);
  if (!sc.ok) {
    state.SkipWithError(sc.error.c_str());
    return;
  }
  int iterations = 0;
  double check_ms = 0.0;
  for (auto _ : state) {
    const auto r = apflight::planner::plan_scenario(sc.scenario);
    if (!r.ok) {
      state.SkipWithError(r.error.c_str());
      return;
    }
    iterations = r.iterations;
    check_ms = r.check_ms;
    benchmark::DoNotOptimize(r.cost);
  }
  state.counters["lbfgs_iterations"] = iterations;
  state.counters["check_ms"] = check_ms;
}
BENCHMARK(BM_PlanMission10)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
