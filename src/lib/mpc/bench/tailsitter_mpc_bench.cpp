// SPDX-License-Identifier: BSD-3-Clause
// MPC timing on realistic problems, flown in closed loop against the MPC's prediction model as
// the plant with a c_z that follows the angle of attack (flat plate), the MPC receiving c_z as
// its estimate.
//   BM_MpcStep        every step of the planned 12 m/s circle flight of sitl/scenarios (hover,
//                     forward transition, level circles, backward transition, hover), configured
//                     as the flight module runs it (50 Hz, no shift, dual warm start); each
//                     benchmark iteration is one step: median, p99 and worst step (/1 with
//                     the dual warm start, /0 with cold QP starts)
//   BM_MpcStepGust    full SQP-RTI step (prepare + feedback) at a mid-transition snapshot (9 m/s)
//                     hit by a gust-like disturbance of the measured state (pitch rate +1.2 rad/s,
//                     yaw rate 0.6 rad/s, 2 m/s sideways), so that rate and thrust-rate bounds
//                     are active over several stages: a stress case
//   BM_MpcPrepare     shift + linearisation + QP assembly only
//   BM_MpcFeedback    x0 embedding + QP solve + update only
//   BM_MpcStepTransition  every step of the whole manoeuvre in turn; median and worst step
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mpc/tailsitter_mpc.hpp"
#include "mpc/test/transition_scenario.hpp"
#include "mpc/trajectory_reference.hpp"
#include "planner/planner.hpp"
#include "planner/scenario.hpp"
#include "trajectory/flight_phases.hpp"

namespace {

using namespace apflight::mpc;

constexpr double kFlatPlateCz = -0.0941;

scenario::Acceleration aggressive() {
  scenario::Acceleration sc;
  sc.duration_s = 2.0;
  sc.cruise_mps = 12.0;
  return sc;
}

double plant_cz(const StateVec& x) {
  const Eigen::Vector3d vb = attitude(x).conjugate() * x.segment<3>(sidx::kVel);
  if (vb.norm() < 0.5) return kFlatPlateCz;
  return kFlatPlateCz * std::sin(std::atan2(vb.z(), vb.x()));
}

// One closed-loop step of the plant over a stage with the MPC's thrust rates.
StateVec plant_step(const TailsitterModel& plant, StateVec x, const InputVec& u, double dt) {
  for (int j = 0; j < 10; ++j) {
    x(sidx::kCz) = plant_cz(x);
    x = plant.step(x, u, dt / 10, 1);
  }
  return x;
}

MpcModelParams plant_params() {
  MpcModelParams p;
  p.cz_alpha_gain_per_m_rad = 0.0;
  return p;
}

struct Snapshot {
  std::unique_ptr<TailsitterMpc> mpc;
  StateVec x;
  double t = 0.0;
  MpcState disturbed() const {
    MpcState m = scenario::measure(x);
    m.body_rate_radps += Eigen::Vector3d(0.0, 1.2, 0.6);
    m.velocity_mps += Eigen::Vector3d(0.0, 2.0, 0.0);
    return m;
  }
};

// Flies the manoeuvre until the speed first reaches min_speed and returns the MPC and plant.
MpcParams bench_params() {
  return MpcParams{};
}

Snapshot mid_transition(double min_speed) {
  const scenario::Acceleration sc = aggressive();
  Snapshot s;
  s.mpc = std::make_unique<TailsitterMpc>(bench_params());
  const TailsitterModel plant(plant_params());
  s.x = scenario::hover_state(plant.params(), sc.altitude_m, kFlatPlateCz);
  s.mpc->initialize(scenario::measure(s.x), s.x.segment<4>(sidx::kThrust));
  MpcOutput out;
  const double dt = s.mpc->stage_dt_s();
  for (int i = 0; i < 400 && s.x.segment<3>(sidx::kVel).norm() < min_speed; ++i) {
    s.t = i * dt;
    scenario::set_references(sc, s.t, s.mpc.get());
    s.mpc->feedback(scenario::measure(s.x), &out);
    s.x = plant_step(plant, s.x, out.thrust_rate_nps, dt);
  }
  s.t += dt;
  scenario::set_references(sc, s.t, s.mpc.get());
  return s;
}

int active_bounds(const MpcOutput& out, const MpcParams& p) {
  int n = 0;
  const double u_max = p.limits.thrust_rate_max_mps3 * p.model.mass_kg;
  for (int k = 0; k < out.num_stages; ++k) {
    n += (out.predicted_input[k].cwiseAbs().array() > u_max - 1e-3).count();
    const StateVec& x = out.predicted_state[k + 1];
    n += (x.segment<3>(sidx::kRate).cwiseAbs() - p.limits.body_rate_max_radps)
             .array()
             .
             operator>(-1e-3)
             .count();
    n += (x.segment<4>(sidx::kThrust).array() > p.limits.motor_thrust_max_n - 1e-3).count();
    n += (x.segment<4>(sidx::kThrust).array() < p.limits.motor_thrust_min_n + 1e-3).count();
  }
  return n;
}

void report(benchmark::State& state, const Snapshot& s, const MpcOutput& out) {
  state.counters["speed_mps"] = s.x.segment<3>(sidx::kVel).norm();
  state.counters["qp_iterations"] = out.qp_iterations;
  state.counters["active_bounds"] = active_bounds(out, s.mpc->params());
  if (!usable(out.status)) state.SkipWithError(to_string(out.status));
}

// CPU time of this thread: on the shared benchmark machine wall time also counts preemption.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

// Median, 99th percentile and worst of per-step times, as counters <prefix>_median_us etc.
void report_step_percentiles(benchmark::State& state, const std::string& prefix,
                             std::vector<double>* times_us) {
  if (times_us->empty()) return;
  std::sort(times_us->begin(), times_us->end());
  state.counters[prefix + "_median_us"] = (*times_us)[times_us->size() / 2];
  state.counters[prefix + "_p99_us"] = (*times_us)[times_us->size() * 99 / 100];
  state.counters[prefix + "_max_us"] = times_us->back();
}

struct StepTimes {
  std::vector<double> cpu_us;
  int failures = 0;
  double qp_iterations = 0.0;
  double sq_error_m2 = 0.0;
  int steps = 0;
  void report(benchmark::State& state) {
    report_step_percentiles(state, "cpu", &cpu_us);
    state.counters["qp_iterations"] = qp_iterations / std::max(1, steps);
    state.counters["failures"] = failures;
    state.counters["pos_rmse_m"] = std::sqrt(sq_error_m2 / std::max(1, steps));
  }
};

// The planned 12 m/s circle of sitl/scenarios/circle.yaml, flown from hover at its start.
void BM_MpcStep(benchmark::State& state) {
  using namespace apflight;
  planner::ScenarioOverrides ov;
  ov.speed_mps = 12.0;
  const auto sc = planner::load_scenario_file(
      std::string(APFLIGHT_SOURCE_DIR) + "/sitl/scenarios/circle.yaml", ov);
  if (!sc.ok) {
    state.SkipWithError(sc.error.c_str());
    return;
  }
  const planner::ProblemBuildResult pb = planner::make_problem(sc.scenario);
  const planner::PlanResult plan = planner::plan(pb.problem, sc.scenario.planner, false);
  if (!pb.ok || !plan.ok) {
    state.SkipWithError("planning failed");
    return;
  }
  const trajectory::PolyTrajectory& traj = plan.trajectory;
  const flatness::FlatnessConfig flat_cfg{};
  const TailsitterModel plant(plant_params());
  MpcParams params = bench_params();
  params.shift_stages = 0;  // as the flight module (MPC_SHIFT): 50 Hz, 50 ms stages
  params.control_period_s = 0.02;
  if (state.range(0) == 0) params.qp.warm_start_dual_mu = 0.0;  // /0: cold QP starts
  auto mpc = std::make_unique<TailsitterMpc>(params);
  const double period_s = params.control_period_s;
  const int steps = static_cast<int>(std::round((traj.total_duration_s() + 2.0) / period_s));
  StateVec x;
  int i = steps;
  StepTimes times;
  times.cpu_us.reserve(1 << 20);
  MpcOutput out;
  const auto set_refs = [&](double t) {
    for (int k = 0; k <= mpc->num_stages(); ++k) {
      const StageReference r = sample_stage_reference(traj, t + k * mpc->stage_dt_s(), flat_cfg);
      mpc->set_reference(k, r.position_m, r.velocity_mps,
                         r.yb_valid ? r.yb : Eigen::Vector3d::UnitY());
    }
  };
  // APFLIGHT_RECORD_QP_DIR=DIR: write the QP of four steps of the first flight (forward
  // transition, level flight twice, backward transition) for BM_QpSolveFile and other solvers.
  const char* record_dir = std::getenv("APFLIGHT_RECORD_QP_DIR");
  const trajectory::FlightPhaseTimes phases = trajectory::flight_phase_times(traj);
  const std::array<std::pair<double, const char*>, 4> record_at{{
      {0.5 * phases.forward_end_s + 1.0, "circle12_forward_transition"},
      {phases.forward_end_s + 3.0, "circle12_level_entry"},
      {0.5 * (phases.forward_end_s + phases.backward_start_s), "circle12_level_turn"},
      {phases.backward_start_s + 1.0, "circle12_backward_transition"},
  }};
  // The first flight is a warm-up, not counted: it pre-faults the MPC's memory and warms the
  // caches (the flight binary does both before its loops start: mlockall at start-up).
  int flight = -1;
  for (auto _ : state) {
    if (i == steps) {
      ++flight;
      x = scenario::hover_state(plant.params(), 0.0, kFlatPlateCz);
      x.segment<3>(sidx::kPos) = traj.position(0.0);
      mpc->initialize(scenario::measure(x), x.segment<4>(sidx::kThrust));
      set_refs(0.0);
      mpc->prepare();
      i = 0;
    }
    const double t = i * period_s;
    const MpcState meas = scenario::measure(x);
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    const MpcStatus st = mpc->feedback(meas, &out);
    if (record_dir != nullptr && flight == 0) {
      for (const auto& [t_record, name] : record_at) {
        if (t <= t_record && t_record < t + period_s) {
          std::ofstream os(std::string(record_dir) + "/" + name + ".qp");
          mpc->write_last_qp(os);
        }
      }
    }
    set_refs(t + period_s);  // preparation for the next cycle, as the module does
    mpc->prepare();
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_us();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    if (flight > 0) {
      if (times.cpu_us.size() < times.cpu_us.capacity()) times.cpu_us.push_back(c1 - c0);
      times.failures += usable(st) ? 0 : 1;
      times.qp_iterations += out.qp_iterations;
      times.sq_error_m2 +=
          (x.segment<3>(sidx::kPos) - traj.position(std::min(t, traj.total_duration_s())))
              .squaredNorm();
      ++times.steps;
    }
    x = plant_step(plant, x, out.thrust_rate_nps, period_s);
    ++i;
  }
  times.report(state);
  state.counters["steps_per_flight"] = steps;
}
// Argument: 1 dual warm start (the default), 0 cold QP starts. Three flights of 1001 steps:
// the warm-up and two counted.
BENCHMARK(BM_MpcStep)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(3003)
    ->Arg(1)
    ->Arg(0);

void BM_MpcStepGust(benchmark::State& state) {
  const Snapshot snap = mid_transition(9.0);
  auto mpc = std::make_unique<TailsitterMpc>(*snap.mpc);
  MpcOutput out;
  const MpcState meas = snap.disturbed();
  double qp_us = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    *mpc = *snap.mpc;
    state.ResumeTiming();
    mpc->prepare();
    mpc->feedback(meas, &out);
    benchmark::DoNotOptimize(out.body_rate_radps.data());
    qp_us += out.qp_solve_time_us;
  }
  state.counters["qp_solve_us"] = qp_us / static_cast<double>(state.iterations());
  report(state, snap, out);
}
BENCHMARK(BM_MpcStepGust)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

void BM_MpcPrepare(benchmark::State& state) {
  const Snapshot snap = mid_transition(9.0);
  auto mpc = std::make_unique<TailsitterMpc>(*snap.mpc);
  for (auto _ : state) {
    state.PauseTiming();
    *mpc = *snap.mpc;
    state.ResumeTiming();
    benchmark::DoNotOptimize(mpc->prepare());
  }
}
BENCHMARK(BM_MpcPrepare)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_MpcFeedback(benchmark::State& state) {
  const Snapshot snap = mid_transition(9.0);
  auto mpc = std::make_unique<TailsitterMpc>(*snap.mpc);
  MpcOutput out;
  const MpcState meas = snap.disturbed();
  for (auto _ : state) {
    state.PauseTiming();
    *mpc = *snap.mpc;
    mpc->prepare();
    state.ResumeTiming();
    mpc->feedback(meas, &out);
    benchmark::DoNotOptimize(out.body_rate_radps.data());
  }
  report(state, snap, out);
}
BENCHMARK(BM_MpcFeedback)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The whole manoeuvre (hover, transition, 12 m/s cruise; 8 s), restarted at the end; each
// benchmark iteration is one real closed-loop step, timed on its own. Argument: N (1 s horizon).
void BM_MpcStepTransition(benchmark::State& state) {
  const scenario::Acceleration sc = aggressive();
  const TailsitterModel plant(plant_params());
  MpcParams params = bench_params();
  params.num_stages = static_cast<int>(state.range(0));  // horizon stays 1 s
  auto mpc = std::make_unique<TailsitterMpc>(params);
  const double dt = mpc->stage_dt_s();
  const int steps = static_cast<int>(std::round(8.0 / dt));
  StateVec x;
  int i = steps;
  MpcOutput out;
  std::vector<double> times_us, cpu_us;
  times_us.reserve(1 << 20);
  cpu_us.reserve(1 << 20);
  int failures = 0, steps_with_active_bounds = 0;
  double qp_iterations = 0.0;
  for (auto _ : state) {
    if (i == steps) {
      x = scenario::hover_state(plant.params(), sc.altitude_m, kFlatPlateCz);
      mpc->initialize(scenario::measure(x), x.segment<4>(sidx::kThrust));
      i = 0;
    }
    scenario::set_references(sc, i * dt, mpc.get());
    const MpcState meas = scenario::measure(x);
    const double c0 = thread_cpu_us();
    const auto t0 = std::chrono::steady_clock::now();
    mpc->prepare();
    const MpcStatus st = mpc->feedback(meas, &out);
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = thread_cpu_us();
    const double us = std::chrono::duration<double, std::micro>(t1 - t0).count();
    state.SetIterationTime(us * 1e-6);
    if (times_us.size() < times_us.capacity()) {
      times_us.push_back(us);
      cpu_us.push_back(c1 - c0);
    }
    steps_with_active_bounds += active_bounds(out, mpc->params()) > 0 ? 1 : 0;
    failures += usable(st) ? 0 : 1;
    qp_iterations += out.qp_iterations;
    x = plant_step(plant, x, out.thrust_rate_nps, dt);
    ++i;
  }
  report_step_percentiles(state, "wall", &times_us);
  report_step_percentiles(state, "cpu", &cpu_us);
  state.counters["active_bound_steps"] = steps_with_active_bounds;
  state.counters["qp_iterations"] = qp_iterations / static_cast<double>(state.iterations());
  state.counters["failures"] = failures;
}
BENCHMARK(BM_MpcStepTransition)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(1600)
    ->Arg(20)
    ->Arg(10);

}  // namespace
