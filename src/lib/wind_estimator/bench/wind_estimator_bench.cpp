// SPDX-License-Identifier: BSD-3-Clause
// The estimator module's per-IMU-sample wind work at 400 Hz, averaged over a fusion window
// (19 accumulations and one lateral-force update).
#include <benchmark/benchmark.h>

#include <cmath>

#include "wind_estimator/wind_estimator.hpp"

namespace {

void BM_WindEstimatorImuSample(benchmark::State& state) {
  apflight::wind_estimator::WindEstimator est;
  apflight::wind_estimator::WindInput in;
  in.state_valid = true;
  double t = 0.0;
  for (auto _ : state) {
    t += 2.5e-3;
    in.velocity_ned_mps = Eigen::Vector3d(12.0 * std::cos(0.4 * t), 12.0 * std::sin(0.4 * t), 0.0);
    in.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.4 * t, Eigen::Vector3d::UnitZ()));
    in.specific_force_b_mps2 = Eigen::Vector3d(9.0, 0.3 * std::sin(t), -9.0);
    benchmark::DoNotOptimize(est.add_imu_sample(in));
  }
}
BENCHMARK(BM_WindEstimatorImuSample);

}  // namespace
