// SPDX-License-Identifier: BSD-3-Clause
// BM_AeroWrench/<airframe>: one wrench() call on a sweep of air velocities (all attitudes).
#include <benchmark/benchmark.h>

#include <array>

#include "aero/air_angles.hpp"
#include "aero/airframe_loader.hpp"

namespace {

void BM_AeroWrench(benchmark::State& state, const char* name) {
  std::string error;
  const auto model =
      apflight::aero::load_airframe(name, apflight::aero::default_airframe_dir(), &error);
  if (!model) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::array<Eigen::Vector3d, 64> velocities;
  for (std::size_t i = 0; i < velocities.size(); ++i) {
    const double alpha = -3.1 + 6.2 * static_cast<double>(i) / 63.0;
    const double beta = 0.3 * static_cast<double>(i % 7) - 0.9;
    velocities[i] = apflight::aero::air_velocity_b(5.0 + static_cast<double>(i % 5), alpha, beta);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const apflight::aero::AeroWrench w = model->wrench(velocities[i]);
    benchmark::DoNotOptimize(w);
    i = (i + 1) & 63;
  }
}

BENCHMARK_CAPTURE(BM_AeroWrench, phi_theory, "phi_theory");
BENCHMARK_CAPTURE(BM_AeroWrench, ma_bspline, "ma_bspline");
BENCHMARK_CAPTURE(BM_AeroWrench, lyu_global, "lyu_global");

}  // namespace
