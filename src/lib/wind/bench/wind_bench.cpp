// SPDX-License-Identifier: BSD-3-Clause
// BM_WindStep: one WindModel::step with gusts and Dryden turbulence on.
#include <benchmark/benchmark.h>

#include "wind/wind_model.hpp"

namespace {

void BM_WindStep(benchmark::State& state) {
  apflight::wind::WindConfig config;
  config.constant_ned_mps = Eigen::Vector3d(4.0, 2.0, 0.0);
  config.gusts = {{1.0, 2.0, Eigen::Vector3d(0.0, 3.0, 0.0)}};
  config.turbulence.enabled = true;
  apflight::wind::WindModel wind(config);
  double altitude = 20.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wind.step(0.0025, altitude, 14.0));
    altitude = altitude > 100.0 ? 20.0 : altitude + 0.01;
  }
}
BENCHMARK(BM_WindStep);

}  // namespace
