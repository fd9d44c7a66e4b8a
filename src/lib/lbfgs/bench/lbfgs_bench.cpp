// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include "lbfgs/lbfgs.hpp"

namespace {

double rosenbrock(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  double f = 0.0;
  for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
    const double t1 = 1.0 - x(i), t2 = x(i + 1) - x(i) * x(i);
    f += t1 * t1 + 100.0 * t2 * t2;
    g(i) = -2.0 * t1 - 400.0 * x(i) * t2;
    g(i + 1) = 200.0 * t2;
  }
  return f;
}

// Full solve of the extended Rosenbrock function from the classic start (-1.2, 1, ...).
void BM_LbfgsRosenbrock(benchmark::State& state) {
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Eigen::VectorXd start(n);
  for (Eigen::Index i = 0; i < n; i += 2) {
    start(i) = -1.2;
    start(i + 1) = 1.0;
  }
  int evaluations = 0;
  for (auto _ : state) {
    Eigen::VectorXd x = start;
    const auto r = apflight::lbfgs::minimize(x, rosenbrock);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_LbfgsRosenbrock)->Arg(2)->Arg(100);

}  // namespace
