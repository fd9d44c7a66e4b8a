// SPDX-License-Identifier: BSD-3-Clause
// BM_PlantStep: max(1 ms, dt) of simulated flight per iteration, in physics steps of dt, with
// the lyu_global aerodynamics from sitl/airframes via the aero loader (the phi test model if
// that file cannot be loaded: see the label); with parts = 2 each step also evaluates the
// outputs and ticks the four sensor models, as the SITL lockstep will.
// Args: physics step in microseconds; restart CVODE every step (0/1, for comparison); what runs
// per step: 0 plant.step only without aerodynamics, 1 plant.step with aero, 2 the full SITL
// tick (+ outputs + sensors). BM_PlantStep/1000/0/2 is "one 1 ms physics step".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "aero/airframe_loader.hpp"
#include "plant/plant.hpp"
#include "sensors/barometer.hpp"
#include "sensors/gnss.hpp"
#include "sensors/imu.hpp"
#include "sensors/magnetometer.hpp"
#include "sitl/plant/test/test_aero_models.hpp"

namespace apflight::sitl {
namespace {

std::unique_ptr<aero::AeroModel> bench_aero_model() {
  std::string error;
  if (auto model = aero::load_airframe("lyu_global", aero::default_airframe_dir(), &error))
    return model;
  return std::make_unique<test::PhiTestAero>();
}

// Level flight north at 12 m/s, belly down (B = NED), thrust near the level-flight trim.
PlantState cruise_state() {
  PlantState s;
  s.position_ned_m = Eigen::Vector3d(0.0, 0.0, -100.0);
  s.velocity_ned_mps = Eigen::Vector3d(12.0, 0.0, 0.5);
  s.attitude_b_to_ned = Eigen::Quaterniond(Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitY()));
  s.motor_thrust_n = {1.5, 1.5, 1.5, 1.5};
  return s;
}

void BM_PlantStep(benchmark::State& bm) {
  const double dt_s = 1e-6 * static_cast<double>(bm.range(0));
  const int steps_per_ms = std::max(1, static_cast<int>(std::lround(1e-3 / dt_s)));
  const std::uint64_t dt_us = static_cast<std::uint64_t>(bm.range(0));
  PlantParams params;
  params.integrator.reinit_every_step = bm.range(1) != 0;
  const int parts = static_cast<int>(bm.range(2));
  const std::unique_ptr<aero::AeroModel> aero = bench_aero_model();
  Plant plant(params, parts >= 1 ? aero.get() : nullptr);
  sensors::Imu imu(sensors::ImuParams{});
  sensors::Gnss gnss(sensors::GnssParams{});
  sensors::Barometer baro(sensors::BaroParams{});
  sensors::Magnetometer mag(sensors::MagParams{});
  plant.reset(cruise_state());
  plant.set_wind_ned(Eigen::Vector3d(2.0, -1.0, 0.0));
  std::uint64_t now_us = 0;
  long iterations = 0;
  const long stats_steps0 = plant.stats().steps;
  // Varying throttles, precomputed (the input generation is not the plant's cost).
  std::array<std::array<double, 4>, 1000> throttle_table{};
  for (std::size_t j = 0; j < throttle_table.size(); ++j) {
    const double t = 0.001 * static_cast<double>(j);
    for (std::size_t i = 0; i < 4; ++i) {
      throttle_table[j][i] =
          0.25 + 0.05 * std::sin(6.0 * t + i) + 0.02 * std::sin(40.0 * t + 2 * i);
    }
  }
  std::size_t input_index = 0;
  for (auto _ : bm) {
    for (int k = 0; k < steps_per_ms; ++k) {
      plant.set_motor_throttle(throttle_table[input_index]);
      input_index = (input_index + 1) % throttle_table.size();
      if (!plant.step(dt_s)) bm.SkipWithError(plant.error());
      now_us += dt_us;
      if (parts < 2) continue;
      const PlantOutputs& out = plant.outputs();
      const PlantState& s = plant.state();
      sensors::VehicleTruth truth{now_us,
                                  s.position_ned_m,
                                  s.velocity_ned_mps,
                                  s.attitude_b_to_ned,
                                  out.body_rate_radps,
                                  out.specific_force_b_mps2};
      benchmark::DoNotOptimize(imu.update(truth));
      benchmark::DoNotOptimize(gnss.update(truth));
      benchmark::DoNotOptimize(baro.update(truth));
      benchmark::DoNotOptimize(mag.update(truth));
    }
    if (++iterations % 2000 == 0) {  // keep flying: restart the 2 s uncontrolled glide
      bm.PauseTiming();
      PlantState s = cruise_state();
      s.time_s = plant.state().time_s;
      plant.reset(s);
      plant.set_wind_ned(Eigen::Vector3d(2.0, -1.0, 0.0));
      bm.ResumeTiming();
    }
  }
  const double steps = static_cast<double>(plant.stats().steps - stats_steps0);
  bm.counters["rhs_per_step"] =
      static_cast<double>(plant.stats().rhs_evaluations) / std::max(steps, 1.0);
  bm.counters["internal_per_step"] =
      static_cast<double>(plant.stats().internal_steps) / std::max(steps, 1.0);
  bm.SetLabel(parts >= 1 ? aero->name() : "no aero");
}

BENCHMARK(BM_PlantStep)
    ->ArgNames({"dt_us", "reinit", "parts"})
    ->Args({1000, 0, 2})
    ->Args({1000, 0, 1})
    ->Args({1000, 0, 0})
    ->Args({500, 0, 2})
    ->Args({1250, 0, 2})
    ->Args({2500, 0, 2})
    ->Args({1000, 1, 2})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace apflight::sitl
