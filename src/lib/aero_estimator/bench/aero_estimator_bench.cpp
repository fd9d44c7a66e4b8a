// SPDX-License-Identifier: BSD-3-Clause
// The estimator module's per-IMU-sample aerodynamic work at 400 Hz: the c_z estimate, one
// sample into the c_z(alpha) table and the slope at the current alpha (a full neighbourhood).
#include <benchmark/benchmark.h>

#include <cmath>

#include "aero_estimator/cz_estimator.hpp"
#include "aero_estimator/cz_slope_estimator.hpp"

namespace {

void BM_CzAndSlopeEstimatorStep(benchmark::State& state) {
  apflight::aero_estimator::CzEstimator cz;
  apflight::aero_estimator::CzSlopeEstimator slope;
  // a learnt table around 14 deg first, so that every query fits a full neighbourhood
  for (int i = 0; i < 20000; ++i) {
    const double alpha = 0.24 + 0.15 * std::sin(i * 1e-3);
    slope.update(alpha, -0.1 * alpha, 14.0);
  }
  double t = 0.0;
  for (auto _ : state) {
    t += 2.5e-3;
    const double alpha = 0.24 + 0.05 * std::sin(t);
    const auto e = cz.update(-9.8 - 0.5 * std::sin(t), 14.0);
    const double a = slope.update(alpha, e.cz_per_m, 14.0);
    benchmark::DoNotOptimize(slope.slope(a));
  }
}
BENCHMARK(BM_CzAndSlopeEstimatorStep);

}  // namespace
