// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include "rate_control/hover_controller.hpp"
#include "rate_control/moment_observer.hpp"
#include "rate_control/rate_controller.hpp"
#include "rate_control/thrust_controller.hpp"

namespace {

// One 400 Hz inner-loop step: rate loop + thrust loop (the mixer is benchmarked on its own).
void BM_RateAndThrustStep(benchmark::State& state) {
  apflight::rate_control::RateController rc;
  apflight::rate_control::ThrustController tc;
  apflight::rate_control::RateControlInput rin;
  apflight::rate_control::ThrustControlInput tin;
  double t = 0.0;
  for (auto _ : state) {
    t += 0.0025;
    rin.rate_sp_rad_s = {0.1, 0.2 * (t - static_cast<int>(t)), -0.1};
    rin.rate_rad_s = {0.09, 0.19, -0.11};
    tin.specific_force_x_mps2 = 9.7 + 0.01 * (t - static_cast<int>(t));
    benchmark::DoNotOptimize(rc.update(rin));
    benchmark::DoNotOptimize(tc.update(tin));
  }
}
BENCHMARK(BM_RateAndThrustStep);

void BM_HoverControllerStep(benchmark::State& state) {
  apflight::rate_control::HoverController hc;
  apflight::rate_control::HoverInput in;
  in.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(-1.5, Eigen::Vector3d::UnitY()));
  in.velocity_ned_mps = {1.0, -0.5, 0.2};
  for (auto _ : state) {
    in.position_down_m += 1e-4;
    benchmark::DoNotOptimize(hc.update(in));
  }
}
BENCHMARK(BM_HoverControllerStep);

// One 400 Hz update of the external-moment observer (RC_DOB_HZ > 0).
void BM_MomentObserverStep(benchmark::State& state) {
  apflight::rate_control::MomentObserver obs;
  apflight::rate_control::MomentObserverConfig c;
  c.cutoff_hz = 10.0;
  obs.configure(c);
  Eigen::Vector3d rate(0.1, 0.2, -0.1);
  const Eigen::Vector3d motor(0.01, 0.5, -0.2);
  for (auto _ : state) {
    rate.y() += 1e-5;
    benchmark::DoNotOptimize(obs.update(rate, motor));
  }
}
BENCHMARK(BM_MomentObserverStep);

}  // namespace
