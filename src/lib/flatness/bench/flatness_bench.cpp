// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include "flatness/flatness.hpp"

namespace {

using apflight::flatness::FlatnessConfig;

// A banked, accelerating transition sample (typical of the planner's constraint checks).
const Eigen::Vector3d kVel(8.0, 3.0, -1.0), kAcc(1.5, -2.0, 0.5), kJerk(-3.0, 4.0, 1.0);

void BM_FlatnessForward(benchmark::State& state) {
  const FlatnessConfig cfg;
  Eigen::Vector3d v = kVel;
  for (auto _ : state) {
    benchmark::DoNotOptimize(v);
    auto s = apflight::flatness::forward<double>(v, kAcc, kJerk, cfg);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_FlatnessForward);

void BM_FlatnessJacobian(benchmark::State& state) {
  const FlatnessConfig cfg;
  Eigen::Vector3d v = kVel;
  for (auto _ : state) {
    benchmark::DoNotOptimize(v);
    auto s = apflight::flatness::forward_with_jacobian(v, kAcc, kJerk, cfg);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_FlatnessJacobian);

}  // namespace
