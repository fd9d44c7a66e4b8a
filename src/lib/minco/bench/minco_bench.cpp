// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include "minco/minco_s4.hpp"

namespace {

// Generate (build + banded LU + solve) for M pieces; expected O(M).
void BM_MincoSolve(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  apflight::minco::BoundaryPvaj head = apflight::minco::BoundaryPvaj::Zero();
  apflight::minco::BoundaryPvaj tail = head;
  tail(0, 0) = 10.0 * m;
  Eigen::Matrix3Xd q(3, m - 1);
  for (int i = 0; i < m - 1; ++i) q.col(i) = Eigen::Vector3d(10.0 * (i + 1), (i % 3) - 1.0, 0.5);
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(m, 1.3);
  apflight::minco::MincoS4 mc;
  mc.setup(head, tail, m);
  for (auto _ : state) {
    benchmark::DoNotOptimize(mc.generate(q, t));
    benchmark::DoNotOptimize(mc.coefficients().data());
  }
  state.SetComplexityN(m);
}
BENCHMARK(BM_MincoSolve)->RangeMultiplier(2)->Range(4, 256)->Complexity(benchmark::oN);

}  // namespace
