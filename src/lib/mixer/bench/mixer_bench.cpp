// SPDX-License-Identifier: BSD-3-Clause
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "mixer/mixer.hpp"

namespace {

std::vector<apflight::mixer::Wrench> demands(double scale) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<apflight::mixer::Wrench> w(256);
  for (auto& d : w)
    d = apflight::mixer::Wrench(20.0 + 10.0 * scale * u(rng), 0.1 * scale * u(rng),
                                0.5 * scale * u(rng), 1.0 * scale * u(rng));
  return w;
}

// scale 0.2: mostly feasible demands; scale 4: mostly saturated (all three LP stages work).
void BM_MixerMix(benchmark::State& state) {
  const apflight::mixer::Mixer m;
  const auto w = demands(state.range(0) / 10.0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.mix(w[i++ & 255]));
  }
}
BENCHMARK(BM_MixerMix)->Arg(2)->Arg(40);

}  // namespace
